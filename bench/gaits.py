"""How far a 3-module chain walks and turns under an ideal CPG: the measurements behind
the two-servo dispatch lag and the 2-servo turn's bend (docs/physics.md).

Not part of `make bench` (it measures gaits, not speed): `.venv/bin/python -m bench.gaits`.
An ideal CPG (no network: `selfrep_cli.brain.ideal`) drives the servos through the
organisms' own controller, in replicate's default world, for 100 iterations (10 s) from
rest; servo 0 is the head joint and each servo further back lags by the dispatch lag, as
forward dispatches.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from hydra import compose, initialize_config_dir

from selfrep_cli.behaviour import RolloutSpec, manoeuvre_plan, rollout
from selfrep_cli.brain.ideal import IdealCpg
from selfrep_cli.config.parse import chain_genotype, parse_world
from selfrep_cli.config.schema import register

CONF = str(Path(__file__).resolve().parents[1] / "conf")
PERIOD_TICKS = 24
ITERATIONS = 100


def walk(cfg, lag_periods: float, amplitude: float, offset: float) -> tuple[float, float]:
    """Heading change (°) and distance of the centre of mass (m) after 100 iterations."""
    physics, friction = parse_world(cfg)
    spec = RolloutSpec(
        chain_genotype(cfg, 3),
        physics,
        friction,
        manoeuvre_plan("forward", 2),
        lag_periods,
        round(cfg.controller.tick / physics.dt),
        ITERATIONS,
        sample_every=round(cfg.controller.tick / physics.dt),
    )
    result = rollout(spec, IdealCpg(2, PERIOD_TICKS, amplitude, -offset))
    turned = np.unwrap(result.trace.array("heading"))
    return math.degrees(turned[-1] - turned[0]), result.metrics["displacement_m"]


def main() -> None:
    register()
    with initialize_config_dir(config_dir=CONF, version_base=None):
        cfg = compose(config_name="replicate")
    print("3 modules, ideal CPG, 100 iterations from rest")
    print("| lag (periods) | amplitude + bend (rad) | turn (°) | centre of mass moved (m) |")
    print("|---|---|---|---|")
    for lag in (1 / 3, 1 / 4, 1 / 5):
        turn, moved = walk(cfg, lag, 0.4, 0.0)
        print(f"| {lag:.3f} | 0.4 + 0 | {turn:.1f} | {moved:.3f} |")
    for lag, amplitude, bend in (
        (1 / 3, 0.32, 0.16),
        (0.25, 0.32, 0.16),
        (0.25, 0.4, 0.08),
        (0.25, 0.4, 0.1),
    ):
        turn, moved = walk(cfg, lag, amplitude, bend)
        print(f"| {lag:.3f} | {amplitude} + {bend} | {abs(turn):.1f} | {moved:.3f} |")


if __name__ == "__main__":
    main()
