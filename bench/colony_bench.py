"""What a colony costs as it grows: 1, 16 and 64 three-module organisms in one world.

Each organism stands in a cell of its own (a square grid, `CELL_M` apart) facing a
dispenser `AHEAD_M` ahead, so every organism has the same work at every colony size: it
scans with its own camera, homes and docks, as in `selfrep replicate`. Whatever grows
faster than the colony comes from sharing the world: a camera renders only what can reach
into its view (world/culling.py), but Bullet steps every body, and the factory checks the
bodies against the dispensers. The ratio is the wall time per simulated organism-second at
64 over that at 1 (the colony's goal: at most 1.5). The eye's classifier is trained once
(or read from the artefact cache); the sub-networks are the ideal CPG's, so no network
training enters the figure.
"""

from __future__ import annotations

import math
import os
import time
from pathlib import Path
from typing import Any

from selfrep_cli.behaviour import Scene
from selfrep_cli.behaviour.eyes import CameraEye, build_eye
from selfrep_cli.behaviour.organism import Organism
from selfrep_cli.behaviour.policy import ReplicationPolicy, ReplicationSettings
from selfrep_cli.behaviour.replication import Replication, replicating_mind
from selfrep_cli.body import BodyGenotype, ModuleGene, ServoGene
from selfrep_cli.brain.ideal import ideal_library
from selfrep_cli.vision.eye import EyeSettings
from selfrep_cli.vision.training import trained_eye
from selfrep_cli.world import FrictionModel, PhysicsSettings, World
from selfrep_cli.world.factory import DispenserSpec, Factory, FactorySettings

SIZES = (1, 16, 64)
SIMULATED_S = 20.0  # all still scanning or homing: the first docks at about 21 s
REPEATS = 5  # rounds; each size's fastest counts (the others met other load on the machine)
CELL_M = 2.5
AHEAD_M = 0.6
TICK_STEPS = 24


def _cells(n: int) -> list[tuple[float, float]]:
    side = math.ceil(math.sqrt(n))
    return [(CELL_M * (k % side), CELL_M * (k // side)) for k in range(n)]


def _colony(world: World, n: int, eye: CameraEye) -> Scene:
    """`n` organisms, each facing its own dispenser, under the replication rules."""
    module, start = ModuleGene(), BodyGenotype.chain(3, ModuleGene(), ServoGene())
    cells = _cells(n)
    dispensers = tuple(DispenserSpec(x + AHEAD_M, y, math.pi / 2, 1) for x, y in cells)
    factory = Factory(world, FactorySettings(dispensers), module)
    rules = Replication(factory, ReplicationSettings(stages=1, generations=1))
    scene = Scene(world, TICK_STEPS, eye=eye, rules=rules)
    library = ideal_library()
    for k, (x, y) in enumerate(cells):
        body = world.add_body(start, (x, y), 0.0)
        mind = replicating_mind(scene, body, library, ReplicationPolicy(rules.settings))
        rules.start(scene, Organism(f"o{k + 1}", body, mind))
    return scene


def _wall_per_organism_second(n: int, eye: CameraEye) -> dict[str, float]:
    with World(PhysicsSettings(), FrictionModel()) as world:
        scene = _colony(world, n, eye)
        end = scene.steps(SIMULATED_S)
        began = time.perf_counter()
        scene.run(end)
        wall = time.perf_counter() - began
        ledger = scene.rules.stages.values()
        looks = sum(entry.counters["snapshots"] for entry in ledger)
    return {"wall_s": wall, "per_organism_s": wall / (n * SIMULATED_S), "looks": looks}


def _wall(measured: dict[str, float]) -> float:
    return measured["wall_s"]


def run() -> list[dict[str, Any]]:
    settings = EyeSettings(width_margin=None, regions=1)  # the thesis's eye: shape alone
    cache = Path(os.environ.get("SELFREP_CACHE", "runs/cache"))
    classifier, _, _ = trained_eye(settings.camera, settings.training, settings.module, cache)
    eye = build_eye(settings, classifier, obstacle_cue=False)
    # The sizes in turn, round after round (1, 16, 64, 1, 16, 64, …), the fastest of each
    # kept: the host's speed drifts over minutes, and measuring every repeat of one size
    # before the next put that drift into the ratio (0.95 and 1.72 in two runs in a row).
    rounds = [{n: _wall_per_organism_second(n, eye) for n in SIZES} for _ in range(REPEATS)]
    measured = {n: min((r[n] for r in rounds), key=_wall) for n in SIZES}
    figures = {f"wall_s_per_organism_s_{n}": m["per_organism_s"] for n, m in measured.items()}
    figures |= {f"wall_s_{n}": m["wall_s"] for n, m in measured.items()}
    figures |= {f"snapshots_per_organism_{n}": m["looks"] / n for n, m in measured.items()}
    return [
        {
            "name": "colony_1_16_64_organisms_camera_on",
            "figures": figures,
            "ratio_name": (
                "wall s per simulated organism-second, 64 organisms / 1 (colony goal ≤ 1.5)"
            ),
            "ratio": measured[64]["per_organism_s"] / measured[1]["per_organism_s"],
        }
    ]


if __name__ == "__main__":
    for result in run():
        print(result)
