"""How Bullet's step grows with the colony: resting 3-module chains on a grid, 16 and 64,
with cone friction (Bullet's default, `world.cone_friction=true`) and the pyramid.

    .venv/bin/python -m bench.bullet_scale

Prints a Markdown table of the fastest of three runs of 240 steps each: milliseconds per
step and microseconds per body. Run it alone: the other core's load moves the figures.
"""

from __future__ import annotations

import sys
import time

from selfrep_cli.body import BodyGenotype, ModuleGene, ServoGene
from selfrep_cli.body.pybullet_quiet import pb
from selfrep_cli.world import FrictionModel, PhysicsSettings, World

SIZES, STEPS, REPEATS = (16, 64), 240, 3


def per_step(n: int, cone: bool) -> float:
    with World(PhysicsSettings(cone_friction=cone), FrictionModel()) as world:
        side = int(n**0.5 + 0.999)
        for k in range(n):
            xy = (2.5 * (k % side), 2.5 * (k // side))
            world.add_body(BodyGenotype.chain(3, ModuleGene(), ServoGene()), xy, 0.0)
        for _ in range(STEPS):
            pb.stepSimulation(physicsClientId=world.client)
        best = float("inf")
        for _ in range(REPEATS):
            began = time.perf_counter()
            for _ in range(STEPS):
                pb.stepSimulation(physicsClientId=world.client)
            best = min(best, (time.perf_counter() - began) / STEPS)
    return best


def main() -> int:
    print("| friction | chains | ms per step | µs per chain |")
    print("|---|---|---|---|")
    for cone in (True, False):
        for n in SIZES:
            t = per_step(n, cone)
            name = "cone" if cone else "pyramid"
            print(f"| {name} | {n} | {t * 1e3:.3f} | {t / n * 1e6:.1f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
