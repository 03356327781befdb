"""Central-pattern-generator waves for N servos (thesis §3.3, §4.2, eq. 5.1).

A wave is sampled once per control step. Servo k in the dispatch order is delayed by
k·lag steps behind the first, which is what makes the wave travel along the body.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from enum import StrEnum

import numpy as np

from selfrep_cli.errors import UserError


class Shape(StrEnum):
    """A sine, or the eq. 5.1 mixture."""

    sine = "sine"
    mixture = "mixture"


SHAPES = tuple(s.value for s in Shape)
# A wave per servo: more than a body of this many servos is a typo, not a robot.
MAX_SERVOS = 64
# eq. 5.1: F = 1/3·sin(2πX/5) + 2/3·cos(2πX/12) repeats every X = lcm(5, 12) = 60.
_MIXTURE_PERIOD_X = 60.0


def _mixture(x: np.ndarray) -> np.ndarray:
    return np.sin(2 * np.pi * x / 5) / 3 + 2 * np.cos(2 * np.pi * x / 12) / 3


# Its peak magnitude over a period, so that `amplitude` is the mixture's largest angle.
_MIXTURE_PEAK = float(np.max(np.abs(_mixture(np.linspace(0, _MIXTURE_PERIOD_X, 60001)))))


@dataclass(frozen=True)
class WaveSpec:
    """What to generate: shape, size and timing of the wave for each servo.

    `period` is in control steps for the sine; for the mixture one step advances X by
    `x_step`, so its period is 60 / x_step steps. `order` lists servos (0-based) in the
    order the wave is dispatched; None means 0, 1, ..., N-1. Servos in `pulse_servos`
    hold the constant `pulse_level` instead (the anticlockwise-turn genome of §5.3).
    """

    servos: int = 2
    shape: Shape = Shape.sine
    amplitude: float = 0.4
    period: float = 24.0
    lag: float = 6.0
    x_step: float = 0.25
    order: tuple[int, ...] | None = None
    pulse_servos: tuple[int, ...] = field(default_factory=tuple)
    pulse_level: float = 0.3
    noise: float = 0.0
    servo_limit: float = 0.5
    # Added to every oscillating servo: a wave bent to one side, which steers a chain as it
    # walks (replicate's 2-servo turns; a 3-module chain cannot turn on a held pulse).
    offset: float = 0.0
    # The wave negated (pulses and offset too): a clockwise turn is the mirror image of an
    # anticlockwise one, and `Genome.mirrored` makes the matching network exactly.
    mirror: bool = False

    def validate(self) -> None:
        """Raise UserError naming the first field that is out of range."""
        if not 1 <= self.servos <= MAX_SERVOS:
            raise UserError(f"signal.servos must be 1 to {MAX_SERVOS}, got {self.servos}")
        if self.shape not in SHAPES:
            raise UserError(f"signal.shape must be one of {', '.join(SHAPES)}, got {self.shape!r}")
        if not 0 < self.servo_limit <= math.pi:
            raise UserError(f"signal.servo_limit must be in (0, π], got {self.servo_limit}")
        if not 0 < self.amplitude <= self.servo_limit:
            raise UserError(
                f"signal.amplitude must be in (0, servo_limit={self.servo_limit}], "
                f"got {self.amplitude}"
            )
        if self.shape == "sine" and self.period < 3:
            raise UserError(f"signal.period must be at least 3 steps, got {self.period}")
        if self.shape == "mixture" and self.x_step <= 0:
            raise UserError(f"signal.x_step must be positive, got {self.x_step}")
        if self.lag < 0:
            raise UserError(f"signal.lag must be ≥ 0 steps, got {self.lag}")
        if self.noise < 0 or self.amplitude + abs(self.offset) + self.noise > self.servo_limit:
            raise UserError(
                f"signal.noise must be ≥ 0 with amplitude + |offset| + noise ≤ "
                f"{self.servo_limit}, got noise {self.noise}, offset {self.offset}"
            )
        order = self.dispatch_order()
        if sorted(order) != list(range(self.servos)):
            raise UserError(
                f"signal.order must list each servo 0..{self.servos - 1} once, got {list(order)}"
            )
        bad = [s for s in self.pulse_servos if not 0 <= s < self.servos]
        if bad:
            raise UserError(f"signal.pulse_servos must be in 0..{self.servos - 1}, got {bad}")
        if abs(self.pulse_level) > self.servo_limit:
            raise UserError(
                f"signal.pulse_level must be within ±{self.servo_limit}, got {self.pulse_level}"
            )
        if len(set(self.pulse_servos)) != len(self.pulse_servos):
            raise UserError(f"signal.pulse_servos lists a servo twice: {list(self.pulse_servos)}")
        if len(self.pulse_servos) >= self.servos:
            raise UserError("signal.pulse_servos leaves no servo oscillating")

    @property
    def held_level(self) -> float:
        """The level the pulse servos hold, mirror included."""
        return -self.pulse_level if self.mirror else self.pulse_level

    def dispatch_order(self) -> tuple[int, ...]:
        return tuple(range(self.servos)) if self.order is None else tuple(self.order)


def fundamental_period(spec: WaveSpec) -> float:
    """Period of the wave in control steps (the mixture repeats every X = 60)."""
    return spec.period if spec.shape == "sine" else _MIXTURE_PERIOD_X / spec.x_step


def generate(spec: WaveSpec, steps: int, seed: int = 0, start: float = 0.0) -> np.ndarray:
    """Sample the wave: an array of shape (steps, servos) in radians, within ±servo_limit.

    `start` shifts the sampling grid (in steps); a half-step shift gives samples of the
    same wave that a network trained on the integer grid has never seen.
    """
    spec.validate()
    t = start + np.arange(steps, dtype=float)
    out = np.empty((steps, spec.servos))
    for rank, servo in enumerate(spec.dispatch_order()):
        shifted = t - rank * spec.lag
        if spec.shape == "sine":
            out[:, servo] = spec.amplitude * np.sin(2 * np.pi * shifted / spec.period)
        else:
            out[:, servo] = spec.amplitude * _mixture(shifted * spec.x_step) / _MIXTURE_PEAK
    out += spec.offset
    for servo in spec.pulse_servos:
        out[:, servo] = spec.pulse_level
    if spec.mirror:
        out = -out
    if spec.noise > 0:
        rng = np.random.default_rng(seed)
        out += rng.uniform(-spec.noise, spec.noise, size=out.shape)
    return np.clip(out, -spec.servo_limit, spec.servo_limit)


def wave_to_dict(spec: WaveSpec) -> dict[str, object]:
    """The wave as plain JSON-ready values (stored in genome files)."""
    return {
        "servos": spec.servos,
        "shape": spec.shape,
        "amplitude": spec.amplitude,
        "period": spec.period,
        "lag": spec.lag,
        "x_step": spec.x_step,
        "order": list(spec.dispatch_order()),
        "pulse_servos": list(spec.pulse_servos),
        "pulse_level": spec.pulse_level,
        "noise": spec.noise,
        "servo_limit": spec.servo_limit,
        "offset": spec.offset,
        "mirror": spec.mirror,
    }


def wave_from_dict(values: dict[str, object]) -> WaveSpec:
    """The inverse of `wave_to_dict`; unknown keys (a signal's name, dt) are ignored."""
    fields = {k: values[k] for k in wave_to_dict(WaveSpec()) if k in values}
    for key in ("order", "pulse_servos"):
        if key in fields and fields[key] is not None:
            fields[key] = tuple(fields[key])
    return WaveSpec(**fields)
