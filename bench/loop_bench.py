"""The manoeuvre loop against raw PyBullet stepping of the same body, in one run.

Whole loop: brain (numpy, every tick), dispatch and interpolation, servo law, the lateral
friction model, and MCAP logging of the 3D scene, pose and joints at 30 Hz. Raw: the same
body with fixed position-motor targets, `stepSimulation` alone.
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np
import torch

from selfrep_cli.behaviour import CpgController, DispatchPlan, manoeuvre_plan
from selfrep_cli.behaviour.loop import run_controller
from selfrep_cli.body import BodyGenotype, ModuleGene, ServoGene
from selfrep_cli.body.pybullet_quiet import pb
from selfrep_cli.brain import FocusedTDNN, FtdnnTopology, Genome, MinMaxScaling
from selfrep_cli.record import RunLog
from selfrep_cli.record.scene import ModuleShape, SceneRecorder
from selfrep_cli.signals import WaveSpec, generate
from selfrep_cli.world import FrictionModel, PhysicsSettings, World

STEPS = 4800  # 20 s simulated
TICK = 24  # 0.1 s at 1/240 s
SAMPLE_EVERY = 8  # 30 Hz


def _genome(servos: int) -> tuple[Genome, np.ndarray]:
    torch.manual_seed(0)
    wave = generate(WaveSpec(servos=servos, lag=0), 40)
    model = FocusedTDNN(FtdnnTopology(servos=servos)).double()
    return Genome.from_model(model, MinMaxScaling.fit(wave), 0.5, {}, {}), wave[:3]


def _raw(modules: int) -> float:
    with World(PhysicsSettings(), FrictionModel()) as world:
        body = world.add_body(BodyGenotype.chain(modules, ModuleGene(), ServoGene()))
        pb.setJointMotorControlArray(
            body.body_id,
            body.joints,
            pb.POSITION_CONTROL,
            targetPositions=[0.3] * len(body.joints),
            forces=[2.0] * len(body.joints),
            physicsClientId=world.client,
        )
        start = time.perf_counter()
        for _ in range(STEPS):
            pb.stepSimulation(physicsClientId=world.client)
        return STEPS / (time.perf_counter() - start)


class _StepTimer:
    """Times every pb.stepSimulation while installed: the physics share of the loop."""

    def __init__(self) -> None:
        self.seconds = 0.0
        self._step = pb.stepSimulation

    def __call__(self, *args: Any, **kwargs: Any) -> Any:
        start = time.perf_counter()
        try:
            return self._step(*args, **kwargs)
        finally:
            self.seconds += time.perf_counter() - start

    def __enter__(self) -> _StepTimer:
        pb.stepSimulation = self
        return self

    def __exit__(self, *exc: object) -> None:
        pb.stepSimulation = self._step


def _loop(modules: int, log_dir: Path, timer: _StepTimer | None = None) -> float:
    genome, seed = _genome(modules - 1)
    plan = manoeuvre_plan("forward", modules - 1)
    controller = CpgController(
        genome.numpy_brain(), seed, DispatchPlan(plan.order, 24 / max(modules - 1, 3)), TICK
    )
    genotype = BodyGenotype.chain(modules, ModuleGene(), ServoGene())
    with (
        RunLog(log_dir / f"loop{modules}-{time.monotonic_ns()}.mcap") as log,
        World(PhysicsSettings(), FrictionModel()) as world,
    ):
        body = world.add_body(genotype)
        shapes = [ModuleShape(m.radius, m.length, m.colour) for m in genotype.modules]
        scene = SceneRecorder(log, "organism", shapes)
        start = time.perf_counter()
        run_controller(
            world,
            body,
            controller,
            STEPS,
            SAMPLE_EVERY,
            lambda s: scene.record(s.time, s.positions.tolist(), s.orientations.tolist()),
        )
        return STEPS / (time.perf_counter() - start)


def run() -> list[dict[str, Any]]:
    results = []
    with tempfile.TemporaryDirectory() as tmp:
        for modules in (3, 6):
            _raw(modules), _loop(modules, Path(tmp))  # warm-up
            raw = _raw(modules)
            loop = _loop(modules, Path(tmp))
            with _StepTimer() as timer:
                timed_loop = _loop(modules, Path(tmp))
            physics_share = timer.seconds / (STEPS / timed_loop)
            results.append(
                {
                    "name": f"manoeuvre_loop_{modules}_modules",
                    "figures": {
                        "loop_steps_per_s": loop,
                        "raw_steps_per_s": raw,
                        "loop_real_time_factor": loop / 240.0,
                        "raw_real_time_factor": raw / 240.0,
                        # The moving body's contacts cost more than the resting raw body's.
                        "physics_share_of_loop": physics_share,
                    },
                    "ratio_name": "whole loop / raw stepping, steps per second (goal ≥ 0.85)",
                    "ratio": loop / raw,
                }
            )
    return results
