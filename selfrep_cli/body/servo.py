"""The Webots servo law (thesis eqs. 4.4–4.9), applied every physics step.

    Vc = P·(Pt − Pc)                      (4.4)  proportional velocity command
    |Vc| ≤ Vd                             (4.5)  capped at the maximum velocity
    a = (Vc − Vp)/ts, |a| ≤ A, Vc = Vp + a·ts   (4.6–4.9)  acceleration limit, if A ≠ −1

The result drives a PyBullet velocity motor with the servo's maximum force, so torque is
bounded physically and the joint limits stay hard.
"""

from __future__ import annotations

import numpy as np


class ServoLaw:
    def __init__(
        self,
        p_gain: np.ndarray,
        max_velocity: np.ndarray,
        acceleration: np.ndarray,
        dt: float,
    ) -> None:
        self.p_gain = np.asarray(p_gain, dtype=float)
        self.max_velocity = np.asarray(max_velocity, dtype=float)
        self.acceleration = np.asarray(acceleration, dtype=float)
        self.dt = dt
        self.previous = np.zeros_like(self.p_gain)

    def reset(self) -> None:
        self.previous[:] = 0.0

    def __call__(self, target: np.ndarray, position: np.ndarray) -> np.ndarray:
        """The velocity command for this step, from targets and current positions."""
        v = np.clip(self.p_gain * (target - position), -self.max_velocity, self.max_velocity)
        limited = self.acceleration >= 0
        if limited.any():
            dv = np.clip(
                v - self.previous,
                -self.acceleration * self.dt,
                self.acceleration * self.dt,
            )
            v = np.where(limited, self.previous + dv, v)
        self.previous = v
        return v
