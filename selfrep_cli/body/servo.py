"""The Webots servo law (thesis eqs. 4.4–4.9), applied every physics step.

    Vc = P·(Pt − Pc)                      (4.4)  proportional velocity command
    |Vc| ≤ Vd                             (4.5)  capped at the maximum velocity
    a = (Vc − Vp)/ts, |a| ≤ A, Vc = Vp + a·ts   (4.6–4.9)  acceleration limit, if A ≠ −1

The result drives a PyBullet velocity motor with the servo's maximum force, so torque is
bounded physically and the joint limits stay hard.
"""

from __future__ import annotations

from collections.abc import Sequence

# Per physics step on a handful of joints, plain floats beat numpy's per-call overhead
# several times over; this sits on the hot path of every simulation.


class ServoLaw:
    def __init__(
        self,
        p_gain: Sequence[float],
        max_velocity: Sequence[float],
        acceleration: Sequence[float],
        dt: float,
    ) -> None:
        self.p_gain = [float(v) for v in p_gain]
        self.max_velocity = [float(v) for v in max_velocity]
        self.acceleration = [float(v) for v in acceleration]
        self.dt = dt
        self.previous = [0.0] * len(self.p_gain)

    def reset(self) -> None:
        self.previous = [0.0] * len(self.p_gain)

    def __call__(self, target: Sequence[float], position: Sequence[float]) -> list[float]:
        """The velocity command of every joint for this step (rad/s)."""
        out = []
        for i, (pt, pc) in enumerate(zip(target, position, strict=True)):
            vmax = self.max_velocity[i]
            v = min(max(self.p_gain[i] * (pt - pc), -vmax), vmax)
            a = self.acceleration[i]
            if a >= 0:
                vp = self.previous[i]
                step = a * self.dt
                v = vp + min(max(v - vp, -step), step)
            out.append(v)
        self.previous = out
        return out
