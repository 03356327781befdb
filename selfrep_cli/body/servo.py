"""The Webots servo law (thesis eqs. 4.4–4.9), applied every physics step.

    Vc = P·(Pt − Pc)                      (4.4)  proportional velocity command
    |Vc| ≤ Vd                             (4.5)  capped at the maximum velocity
    a = (Vc − Vp)/ts, |a| ≤ A, Vc = Vp + a·ts   (4.6–4.9)  acceleration limit, if A ≠ −1

Without an acceleration limit (A = −1, the default) the law is exactly Bullet's own joint
motor, which computes rhs = kp·(Pt − Pc)/dt + kd·(Vt − v) + v and clamps it at its maximum
velocity: with kp = P·dt, kd = 1 and Vt = 0 that is eqs. 4.4–4.5 (the test measures the two
paths equal to 1e-15 rad). The body then hands the law to Bullet, and nothing of it runs in
Python on the physics step. With an acceleration limit the law below drives a velocity
motor instead. Either way the servo's maximum force bounds the torque physically.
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

    @property
    def runs_in_bullet(self) -> bool:
        """True when Bullet's joint motor is this law: no acceleration limit, and a P gain
        whose one-step correction P·dt never overshoots the target."""
        return all(a < 0 for a in self.acceleration) and all(
            p * self.dt <= 1.0 for p in self.p_gain
        )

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
