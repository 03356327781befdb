"""The manoeuvre loop against raw PyBullet stepping of the same body, in one run.

Whole loop: brain (numpy, every tick), dispatch and interpolation, servo law, the friction
model, and MCAP logging of the 3D scene, pose and joints at 30 Hz (manoeuvre's own
logger). Raw: the same body in the same world with fixed targets (its straight rest pose),
`stepSimulation` alone.

Two more figures say where the time goes. The loop's own physics (the time spent inside
`stepSimulation` during the loop) is the ceiling of any loop: a body that moves costs
Bullet more per step than one at rest (its contacts slide and change), so even a loop
with nothing else in it cannot reach raw stepping. And the same loop under the
anisotropic friction model, which needs no Python per step, hints at what the lateral
model's per-step Python costs (only hints: the body also moves differently under it).
"""

from __future__ import annotations

import functools
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np
import torch

from selfrep_cli.behaviour import RolloutSpec, manoeuvre_plan, rollout
from selfrep_cli.behaviour.manoeuvres import mirror_lag_periods
from selfrep_cli.body import BodyGenotype, ModuleGene, ServoGene
from selfrep_cli.body.pybullet_quiet import pb
from selfrep_cli.brain import (
    FocusedTDNN,
    FtdnnTopology,
    Genome,
    MinMaxScaling,
    TrainSettings,
    train_network,
)
from selfrep_cli.record import RunLog
from selfrep_cli.record.organism import sample_logger
from selfrep_cli.signals import WaveSpec, generate, tapped_delay_samples, wave_to_dict
from selfrep_cli.world import FrictionModel, PhysicsSettings, World

STEPS = 4800  # 20 s simulated
TICK = 24  # 0.1 s at 1/240 s
SAMPLE_EVERY = 8  # 30 Hz


@functools.cache
def _genome(servos: int) -> tuple[Genome, np.ndarray]:
    """A genome trained as manoeuvre trains one (in phase, 200 LM epochs), so the body
    swings as in a real run: an untrained network barely moves it, which flatters physics."""
    torch.manual_seed(0)
    spec = WaveSpec(servos=servos, lag=0, noise=0.02)
    wave = generate(spec, 243)
    scaling = MinMaxScaling.fit(wave)
    taps, targets = tapped_delay_samples(wave, 2)
    model = FocusedTDNN(FtdnnTopology(servos=servos)).double()
    data = (
        torch.as_tensor(scaling.scale(taps, servo_axis=1)),
        torch.as_tensor(scaling.scale(targets)),
    )
    train_network(model, data, None, TrainSettings(method="lm", epochs=200))
    # The signal is the genome's: a controller seeds its delay line from it.
    return Genome.from_model(model, scaling, 0.5, wave_to_dict(spec), {}), wave[:3]


FRICTION = {
    "lateral": FrictionModel(),
    "anisotropic": FrictionModel(model="anisotropic"),
}


def _raw(modules: int, friction: str) -> float:
    with World(PhysicsSettings(), FRICTION[friction]) as world:
        body = world.add_body(BodyGenotype.chain(modules, ModuleGene(), ServoGene()))
        body.drive([0.0] * len(body.joints))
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


def _loop(modules: int, friction: str, log_dir: Path) -> float:
    genome, _ = _genome(modules - 1)
    genotype = BodyGenotype.chain(modules, ModuleGene(), ServoGene())
    spec = RolloutSpec(
        genotype,
        PhysicsSettings(),
        FRICTION[friction],
        manoeuvre_plan("forward", modules - 1),
        mirror_lag_periods(modules - 1),
        TICK,
        STEPS // TICK,
        sample_every=SAMPLE_EVERY,
    )
    with RunLog(log_dir / f"loop{modules}-{time.monotonic_ns()}.mcap") as log:
        on_sample = sample_logger(log, genotype)
        start = time.perf_counter()
        rollout(spec, genome, on_sample=on_sample)
        return STEPS / (time.perf_counter() - start)


def run() -> list[dict[str, Any]]:
    results = []
    with tempfile.TemporaryDirectory() as tmp:
        for friction in FRICTION:
            for modules in (3, 6):
                _raw(modules, friction), _loop(modules, friction, Path(tmp))  # warm-up
                raw = _raw(modules, friction)
                loop = _loop(modules, friction, Path(tmp))
                with _StepTimer() as timer:
                    timed_loop = _loop(modules, friction, Path(tmp))
                loop_physics = STEPS / timer.seconds
                results.append(
                    {
                        "name": f"manoeuvre_loop_{modules}_modules_{friction}",
                        "figures": {
                            "loop_steps_per_s": loop,
                            "raw_steps_per_s": raw,
                            "loop_real_time_factor": loop / 240.0,
                            "raw_real_time_factor": raw / 240.0,
                            "physics_share_of_loop": timer.seconds / (STEPS / timed_loop),
                            "python_share_of_loop": 1 - timer.seconds / (STEPS / timed_loop),
                            # stepSimulation alone, inside the loop: no loop can be faster.
                            "loop_physics_steps_per_s": loop_physics,
                            "ceiling_ratio": loop_physics / raw,
                            "loop_over_raw_at_rest": loop / raw,
                        },
                        "ratio_name": "whole loop / its own stepSimulation calls, steps per "
                        "second (goal ≥ 0.7)",
                        "ratio": timer.seconds / (STEPS / timed_loop),
                    }
                )
    return results
