"""What evolution maximises, measured on a rollout's centre-of-mass path (thesis eq. 4.1).

- `thesis`: eq. 4.1 as written, α·(X_f − X_i)² − β·(Y_f − Y_i)², in the world frame (the
  body starts heading +x). Squared, so going backwards scores as well as forwards.
- `signed` (forward and backward): progress p along the start heading, in the behaviour's
  direction, and lateral drift d across it: α·p·|p| − β·d². Backward progress scores
  negative for forward, and forward for backward.
- `spin` (clockwise and anticlockwise): the heading change θ (rad) in the behaviour's
  sense, discounted by how far the centre of mass moved, c (m): α·θ / (1 + β·c) (§5.3: "a
  sharp turn, the centre of mass nearly fixed"; with β = 20, 5 cm of travel halves it).
- `turn`: the same as a difference, α·θ − β·c. Measured (README): from the trained turn
  genome, 8° and 0.21 m of travel, evolution under `turn` all but stops walking (10°,
  5 mm): any β that makes travel matter makes not moving the easiest gain. Under `spin`
  standing still scores 0, below the start, so it keeps turning (26° and 298° on two seeds).

- `pivot` (turns): θ in the behaviour's sense, kept while the centre of mass stays within
  about β metres and fading beyond: α·θ·β²/(β² + c²) (β = 0.03: 3 cm keeps half, 5 cm a
  quarter, a walk of 25 cm 1 %), for a turn on the spot rather than a walk round a circle.
- `stride` (walks): progress p in the behaviour's direction, kept while the lateral drift
  stays within about β of the distance: α·p·exp(−(|d|/(β·p))²), p itself when p ≤ 0.

`auto` picks `stride` or `pivot` from the behaviour (docs/evolution.md says why). Every
fitness is in the units of its formula (m², m or rad), larger is better.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import StrEnum

from selfrep_cli.errors import UserError

SCALED_BY_BETA = ("stride", "pivot")  # β is the drift or travel they tolerate


class FitnessKind(StrEnum):
    """auto: signed for forward/backward, spin for the turns; thesis: eq. 4.1."""

    auto = "auto"
    thesis = "thesis"
    signed = "signed"
    turn = "turn"
    spin = "spin"
    pivot = "pivot"
    stride = "stride"


KINDS = tuple(k.value for k in FitnessKind)
TURNS = ("turn", "spin", "pivot")
# β when the config leaves it unset: drift costs ten times progress, squared (a 5 % drift
# then costs 2.5 % of the score); for turns, 1 cm of travel costs 0.1 rad (5.7°).
DEFAULT_BETA = {
    "thesis": 1.0,
    "signed": 10.0,
    "turn": 0.5,
    "spin": 20.0,
    "pivot": 0.03,
    "stride": 0.03,
}


@dataclass(frozen=True)
class FitnessSettings:
    """`fitness.*`: the kind, α, and β (null = the kind's default, `DEFAULT_BETA`)."""

    kind: FitnessKind = FitnessKind.auto
    alpha: float = 1.0
    beta: float | None = None
    # The fitness of the refining CMA-ES (evolve.refine_generations); auto: the
    # behaviour's `stride` or `pivot`.
    refine_kind: FitnessKind = FitnessKind.auto
    refine_beta: float | None = None


@dataclass(frozen=True)
class Fitness:
    kind: str  # resolved: thesis | signed | turn
    alpha: float
    beta: float
    direction: float  # +1 forward / anticlockwise, −1 backward / clockwise

    @classmethod
    def for_behaviour(
        cls,
        kind: str,
        behaviour: str,
        alpha: float = 1.0,
        beta: float | None = None,
        refining: bool = False,
    ) -> Fitness:
        """Resolve `auto` (for the exploring or the refining phase) and a missing β for
        `behaviour`; UserError for bad values."""
        if kind not in KINDS:
            raise UserError(f"fitness.kind must be one of {', '.join(KINDS)}, got {kind!r}")
        turning = behaviour in ("clockwise", "anticlockwise")
        if kind == "auto":  # turns: find a sharp turn first, then keep it on the spot
            kind = ("pivot" if refining else "turn") if turning else "stride"
        if kind in TURNS and not turning:
            raise UserError(f"fitness.kind={kind} scores turns; behaviour {behaviour} walks")
        if kind in ("signed", "stride") and turning:
            raise UserError(f"fitness.kind={kind} scores walks; behaviour {behaviour} turns")
        beta = DEFAULT_BETA[kind] if beta is None else beta
        if not math.isfinite(alpha) or alpha <= 0:
            raise UserError(f"fitness.alpha must be a positive number, got {alpha}")
        if not math.isfinite(beta) or beta < 0:
            raise UserError(f"fitness.beta must be ≥ 0, got {beta}")
        if beta == 0 and kind in SCALED_BY_BETA:  # β is a length these kinds divide by
            raise UserError(f"fitness.kind={kind} needs fitness.beta > 0 (a length), got 0")
        direction = -1.0 if behaviour in ("backward", "clockwise") else 1.0
        return cls(kind, alpha, beta, direction)

    @property
    def formula(self) -> str:
        return {
            "thesis": "α·(X_f − X_i)² − β·(Y_f − Y_i)²",
            "signed": "α·p·|p| − β·d², p progress along the start heading, d drift across",
            "turn": "α·θ − β·c, θ heading change (rad) in the turn's sense, c com travel (m)",
            "spin": "α·θ / (1 + β·c), θ heading change (rad) in the turn's sense, c com travel (m)",
            "pivot": "α·θ·β²/(β² + c²), θ heading change (rad) in the turn's sense, c com travel",
            "stride": "α·p·exp(−(|d|/(β·p))²), p progress along the start heading, d drift across",
        }[self.kind]

    def score(self, metrics: dict[str, float]) -> float:
        """The fitness of a rollout from its locomotion metrics."""
        a, b = self.alpha, self.beta
        if self.kind == "thesis":
            dx = metrics["x_end_m"] - metrics["x_start_m"]
            dy = metrics["y_end_m"] - metrics["y_start_m"]
            return a * dx * dx - b * dy * dy
        if self.kind == "signed":
            p = self.direction * metrics["progress_along_heading_m"]
            d = metrics["lateral_drift_m"]
            return a * p * abs(p) - b * d * d
        if self.kind == "stride":
            p = self.direction * metrics["progress_along_heading_m"]
            if p <= 0:
                return a * p
            return a * p * math.exp(-((metrics["lateral_drift_m"] / (b * p)) ** 2))
        theta = self.direction * math.radians(metrics["heading_change_deg"])
        if self.kind == "spin":
            return a * theta / (1.0 + b * metrics["displacement_m"])
        if self.kind == "pivot":
            return a * theta * b * b / (b * b + metrics["displacement_m"] ** 2)
        return a * theta - b * metrics["displacement_m"]


def annealed_beta(final: float, start_travel: float, done: int, generations: int) -> float:
    """The travel tolerance of refining generation `done` (0: the first) over
    `generations`: the start's travel (at least `final`) at the first, shrinking
    geometrically to `final` at the last, and `final` after it (and throughout a schedule
    of one generation)."""
    top = max(final, start_travel)
    share = 1.0 if generations <= 1 else min(1.0, done / (generations - 1))
    return top * (final / top) ** share
