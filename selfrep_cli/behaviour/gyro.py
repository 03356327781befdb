"""The head's yaw-rate gyro: how the flow cue knows how far the head turned.

The optical-flow cue compares stereo frames taken a control tick apart; the head swings
with the gait in between (up to about 5° a tick), and that turn has to be taken out of
the flow before parallax means nearness. A robot knows its turn from a gyro, not from the
world: this one reads the head's angular velocity about the vertical at every physics
step from the glance to the look (a levelled mount: the world-vertical component) and
integrates it, with the errors of a MEMS gyro of the MPU-6050 class:

- white noise on each reading, `noise_rad_s` (σ, rad/s): that part's noise density,
  0.005 °/s/√Hz, over the 120 Hz a 240 Hz reading resolves, is about 0.001 rad/s;
- a constant zero-rate offset per organism, drawn once with σ `bias_rad_s`: what is left
  after a power-on calibration, about 0.05 °/s, again about 0.001 rad/s.

Over the 0.1 s between glance and look they add up to about 1e-4 rad, against a swing of
a few degrees; the integration itself agrees with the head's true turn to 1e-5°
(docs/physics.md, "The obstacle cue"). Noise comes from the run's seed: a run is fixed by
its config and seed.
"""

from __future__ import annotations

import zlib
from dataclasses import dataclass, field

import numpy as np

from selfrep_cli.body import BuiltBody
from selfrep_cli.errors import UserError


@dataclass(frozen=True)
class GyroSpec:
    """A yaw-rate gyro on the head (`gyro.*`), errors in rad/s."""

    noise_rad_s: float = 0.001
    bias_rad_s: float = 0.001

    def validate(self) -> None:
        for key in ("noise_rad_s", "bias_rad_s"):
            value = getattr(self, key)
            if not 0 <= value <= 1:
                raise UserError(f"gyro.{key} must be in [0, 1] rad/s, got {value}")


@dataclass
class Gyro:
    """Integrates each organism's head turn from `start` to `turned`."""

    spec: GyroSpec
    dt: float
    seed: int = 0
    # Each organism's gyro draws its own noise (from the seed and its name), so what one
    # reads does not depend on when the others read theirs.
    _rng: dict[str, np.random.Generator] = field(default_factory=dict)
    _bias: dict[str, float] = field(default_factory=dict)
    _turned: dict[str, float] = field(default_factory=dict)

    def start(self, who: str) -> None:
        if who not in self._bias:
            self._rng[who] = np.random.default_rng([self.seed, zlib.crc32(who.encode())])
            self._bias[who] = float(self._rng[who].normal(0.0, self.spec.bias_rad_s))
        self._turned[who] = 0.0

    def read(self, body: BuiltBody, who: str) -> None:
        """One reading, added to the turn since `start` (none is kept before a start)."""
        if who in self._turned:
            noise = float(self._rng[who].normal(0.0, self.spec.noise_rad_s))
            rate = body.head_yaw_rate() + self._bias[who] + noise
            self._turned[who] += rate * self.dt

    def turned(self, who: str) -> float | None:
        """The turn since `start` (rad), and the integrator stopped; None if not started."""
        return self._turned.pop(who, None)
