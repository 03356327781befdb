"""The thesis's numbers and the goals our runs are judged by, in one table.

Every job, figure and claim that compares with the thesis (Dutta 2007) or judges a goal
imports its number from here, so a reference value is written once. Units are SI; "per
100 iterations" means per 100 control ticks of 0.1 s.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Reference:
    value: float
    unit: str
    source: str


# What the thesis reports (§5.2–5.4).
STAGE2_FORWARD = Reference(
    0.05,
    "m per 100 iterations",
    "§5.2: the stage-2 body covers 0.05 m in 100 iterations",
)
STAGE4_FORWARD = Reference(
    0.1, "m per 100 iterations", "§5.4: stage 4 covers about 0.1 m, double stage 2"
)
SHARP_TURN = Reference(
    30.0,
    "° per 100 iterations",
    "§5.3: a sharp 30° turn in 100 iterations, the centre of mass nearly fixed",
)
# "Stage 4 covers about twice stage 2" (§5.4, fig. 5.6): the ratio of the two above.
LENGTH_RATIO = Reference(
    STAGE4_FORWARD.value / STAGE2_FORWARD.value,
    "× stage 2's distance",
    "§5.4: stage 4 covers about twice stage 2",
)
# Forward distance per stage (stage → m per 100 iterations), as replicate's figure shows it.
FORWARD_BY_STAGE = {2: STAGE2_FORWARD.value, 4: STAGE4_FORWARD.value}
# Forward distance by body length (modules → m per 100 iterations), fig. 5.6's two points.
FORWARD_BY_MODULES = {4: STAGE2_FORWARD.value, 6: STAGE4_FORWARD.value}

# How claims are judged (analysis/verdicts.py, analysis/claims.py).
WITHIN_SHARE = 0.25  # a number reproduces when our median is within ±25 % of the thesis's
SHARE_REPRODUCED = 0.8  # a share of runs reproduces at 80 % of the runs or more
STRAIGHT_DRIFT_SHARE = 0.05  # "dead straight": lateral drift under 5 % of the distance
FIXED_CENTRE_M = 0.05  # "the centre of mass nearly fixed": under 5 cm
MSE_FALL = 100.0  # "drives the MSE down fast": by a hundredfold or more in its epochs (ours)

# The eye's goal (the thesis gives no number): held-out accuracy, module against the rest.
VISION_GOAL = 0.95

# The goals of `selfrep evolve` (its summary's `goal`).
EVOLVED_TURN_DEG = 90.0  # ° per 100 iterations
EVOLVED_TURN_TRAVEL_M = 0.05  # centre-of-mass travel per 100 iterations while turning
EVOLVED_WALK_RATIO = 3.0  # × the starting genome's distance per 100 iterations
EVOLVED_WALK_DRIFT_SHARE = 0.05  # drift as a share of the distance
# The goal of `selfrep evolve --library`: a full look round (360°) on every stage body within
# this many simulated seconds, turning on the spot (EVOLVED_TURN_TRAVEL_M).
LIBRARY_SCAN_S = 60.0
