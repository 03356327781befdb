"""The head's gyro against its true turn: what the flow cue's derotation rests on.

    .venv/bin/python -m bench.gyro_check

Drives 3-, 4- and 6-module chains with the ideal CPG (no network) and, at 60 looks a body,
integrates the head's yaw rate (`BuiltBody.head_yaw_rate`, what `behaviour/gyro.py`
reads, without its noise) over the control tick before the look, as the flow cue does,
against the head's true yaw change over the same tick (`head_pose`). Prints a Markdown
table: the head's swing per tick and the integration's error, median and largest, in
degrees. The gyro's noise and offset (`gyro.*`) come on top of this.
"""

from __future__ import annotations

import math
import sys

import numpy as np

from selfrep_cli.behaviour import Scene
from selfrep_cli.behaviour.organism import Organism, repertoire, rollout_mind
from selfrep_cli.body import BodyGenotype, ModuleGene, ServoGene
from selfrep_cli.brain.ideal import ideal_library
from selfrep_cli.vision.camera import head_pose
from selfrep_cli.world import FrictionModel, PhysicsSettings, World

BODIES = ((3, "anticlockwise"), (4, "forward"), (6, "forward"))
LOOKS, LOOK_STEPS, TICK_STEPS = 60, 240, 24


def measure(world: World, modules: int, manoeuvre: str) -> dict[str, float]:
    world.reset()
    body = world.add_body(BodyGenotype.chain(modules, ModuleGene(), ServoGene()))
    moves = repertoire(ideal_library(), modules - 1, None)
    scene = Scene(world, TICK_STEPS)
    scene.add(Organism("o", body, rollout_mind(body, moves, manoeuvre, TICK_STEPS, 0)))
    errors, swings = [], []
    for _ in range(LOOKS):
        scene.run(world.steps + LOOK_STEPS - TICK_STEPS)
        _, before = head_pose(body)
        turned = 0.0
        for _ in range(TICK_STEPS):
            scene.run(world.steps + 1)
            turned += body.head_yaw_rate() * world.physics.dt
        _, after = head_pose(body)
        true = math.atan2(math.sin(after - before), math.cos(after - before))
        errors.append(abs(turned - true))
        swings.append(abs(true))
    return {
        "swing_median_deg": math.degrees(float(np.median(swings))),
        "swing_max_deg": math.degrees(max(swings)),
        "error_median_deg": math.degrees(float(np.median(errors))),
        "error_max_deg": math.degrees(max(errors)),
    }


def main() -> int:
    print("| modules | gait | swing median ° | swing max ° | error median ° | error max ° |")
    print("|---|---|---|---|---|---|")
    with World(PhysicsSettings(), FrictionModel()) as world:
        for modules, manoeuvre in BODIES:
            m = measure(world, modules, manoeuvre)
            print(
                f"| {modules} | {manoeuvre} | {m['swing_median_deg']:.2f} | "
                f"{m['swing_max_deg']:.2f} | {m['error_median_deg']:.1e} | "
                f"{m['error_max_deg']:.1e} |"
            )
    return 0


if __name__ == "__main__":
    sys.exit(main())
