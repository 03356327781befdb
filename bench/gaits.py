"""How far a 3-module chain walks and turns under an ideal CPG: the measurements behind
the two-servo dispatch lag and the 2-servo turn's bend (docs/physics.md).

Not part of `make bench` (it measures gaits, not speed): `.venv/bin/python -m bench.gaits`.
Sine targets drive the servos directly (no network), in replicate's default world, for 100
iterations (10 s) from rest; servo 0 is the head joint and each servo further back lags
by the dispatch lag, as forward dispatches.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from hydra import compose, initialize_config_dir

from selfrep_cli.jobs.parts import chain_genotype, parse_world
from selfrep_cli.jobs.schema import register

CONF = str(Path(__file__).resolve().parents[1] / "conf")
PERIOD_TICKS = 24
ITERATIONS = 100


def _heading(body) -> float:
    positions, _ = body.module_poses()
    d = positions[0] - positions[-1]
    return math.atan2(d[1], d[0])


def walk(cfg, lag_periods: float, amplitude: float, offset: float) -> tuple[float, float]:
    """Heading change (°) and distance of the centre of mass (m) after 100 iterations."""
    from selfrep_cli.world import World

    physics, friction = parse_world(cfg)
    tick_steps = round(cfg.controller.tick / physics.dt)
    world = World(physics, friction)
    try:
        body = world.add_body(chain_genotype(cfg, 3))
        start, previous, turned = body.centre_of_mass()[:2].copy(), _heading(body), 0.0
        for step in range(ITERATIONS * tick_steps):
            phase = step / tick_steps / PERIOD_TICKS
            body.drive(
                [
                    amplitude * math.sin(2 * math.pi * (phase - i * lag_periods)) - offset
                    for i in range(2)
                ]
            )
            world.step()
            if step % tick_steps == 0:
                now = _heading(body)
                turned += math.atan2(math.sin(now - previous), math.cos(now - previous))
                previous = now
        moved = float(np.linalg.norm(body.centre_of_mass()[:2] - start))
    finally:
        world.close()
    return math.degrees(turned), moved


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
