"""Faults a colony meets: a dock that does not latch, a noisy camera, servos that do not
hold their targets (`faults.*`, the `faults` config group). Each is off at 0.

- `dock_failure`: the probability that a touch fails to latch the spare. The organism feels
  it (`Change.latch_failed`: the head touched and nothing held), backs off and comes in
  again; the latch tries again only once the head has lost contact and touches anew.
- `camera_noise`: σ of Gaussian noise on every pixel of every picture, in grey levels of
  0–255, before the eye judges it (and as the log keeps it).
- `servo_noise_rad`: σ of a position error on each servo's target, drawn afresh every
  control tick and held for it (backlash, a servo that settles off its target).

Every draw comes from the run's seed: a run with faults is fixed by its config and seed.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from selfrep_cli.errors import UserError


@dataclass(frozen=True)
class Faults:
    dock_failure: float = 0.0
    camera_noise: float = 0.0
    servo_noise_rad: float = 0.0

    def validate(self) -> None:
        if not 0 <= self.dock_failure < 1:
            raise UserError(f"faults.dock_failure must be in [0, 1), got {self.dock_failure}")
        if not 0 <= self.camera_noise <= 128:
            raise UserError(
                f"faults.camera_noise must be in [0, 128] grey levels, got {self.camera_noise}"
            )
        if not 0 <= self.servo_noise_rad <= 0.5:
            raise UserError(
                f"faults.servo_noise_rad must be in [0, 0.5], got {self.servo_noise_rad}"
            )

    @property
    def any(self) -> bool:
        return bool(self.dock_failure or self.camera_noise or self.servo_noise_rad)


def fault_rng(seed: int, stream: int) -> np.random.Generator:
    """An independent stream of draws per kind of fault, from the run's seed."""
    return np.random.default_rng([seed, 7919, stream])


def noisy_picture(rgb: np.ndarray, sigma: float, rng: np.random.Generator) -> np.ndarray:
    """`rgb` with Gaussian pixel noise of σ `sigma` grey levels, clipped to 0–255."""
    noise = rng.normal(0.0, sigma, rgb.shape)
    return np.clip(rgb.astype(float) + noise, 0, 255).astype(np.uint8)


class ServoNoise:
    """Each organism's servos settle off their targets by an error drawn every control tick
    (σ `sigma` rad) and held for it."""

    def __init__(self, sigma: float, tick_steps: int, rng: np.random.Generator) -> None:
        self.sigma, self.tick_steps, self.rng = sigma, tick_steps, rng
        self._error: dict[str, list[float]] = {}

    def apply(self, who: str, targets: list[float], step: int) -> list[float]:
        error = self._error.get(who)
        if error is None or len(error) != len(targets) or step % self.tick_steps == 0:
            error = self._error[who] = self.rng.normal(0.0, self.sigma, len(targets)).tolist()
        return [t + e for t, e in zip(targets, error, strict=True)]
