"""Evolve's throughput: rollouts per second on 1 and 2 workers, and a rollout's speed.

Both pools evaluate the same candidates (a trained 3-servo genome and perturbations of it,
as a generation of CMA-ES would) on the same 100-iteration rollout, after a warm-up batch
that starts the workers; the ratio says how well the second core is used. A rollout's
simulated seconds per wall second is measured in one process for 4 and 6 modules.

The host's own ceiling for two processes is measured beside: the same pure-Python loop (no
memory traffic, no messages) in one worker process, then in two at once. A virtual machine's
two CPUs may share one physical core; the pool can then not reach 2× whatever it does.
"""

from __future__ import annotations

import time
from dataclasses import replace
from typing import Any

import numpy as np

from bench.loop_bench import _genome
from selfrep_cli.behaviour import RolloutSpec, manoeuvre_plan
from selfrep_cli.behaviour.manoeuvres import mirror_lag_periods
from selfrep_cli.body import BodyGenotype, ModuleGene, ServoGene
from selfrep_cli.evolution.backends import EvaluationTask, LocalPoolEvaluator, SerialEvaluator
from selfrep_cli.evolution.fitness import Fitness
from selfrep_cli.signals import WaveSpec, wave_to_dict
from selfrep_cli.world import FrictionModel, PhysicsSettings

CANDIDATES = 24
ROUNDS = 3
SPIN_LOOPS = 40_000_000  # about a second of pure Python here


def _spin(loops: int) -> int:
    """CPU work and nothing else: `loops` additions (the caller times them)."""
    total = 0
    for i in range(loops):
        total += i
    return total


def host_two_process_ratio() -> dict[str, Any]:
    """Loops per second in two worker processes at once over one alone."""
    from concurrent.futures import ProcessPoolExecutor

    rates = {}
    for workers in (1, 2):
        with ProcessPoolExecutor(workers) as pool:
            list(pool.map(_spin, [SPIN_LOOPS // 10] * 2 * workers))  # warm-up: all started
            began = time.perf_counter()
            list(pool.map(_spin, [SPIN_LOOPS] * workers))
            rates[workers] = workers * SPIN_LOOPS / (time.perf_counter() - began)
    return {
        "name": "host_two_processes_pure_python",
        "figures": {"loops_per_s_1_process": rates[1], "loops_per_s_2_processes": rates[2]},
        "ratio_name": "2 processes / 1, loops per second: the ceiling of any 2-worker pool here",
        "ratio": rates[2] / rates[1],
    }


def _task(modules: int) -> EvaluationTask:
    trained, _ = _genome(modules - 1)
    wave = WaveSpec(servos=modules - 1, lag=0, noise=0.02)  # the wave _genome trains on
    genome = replace(trained, signal=wave_to_dict(wave))
    spec = RolloutSpec(
        BodyGenotype.chain(modules, ModuleGene(), ServoGene()),
        PhysicsSettings(),
        FrictionModel(),
        manoeuvre_plan("forward", modules - 1),
        lag_periods=mirror_lag_periods(modules - 1),
        tick_steps=24,
        iterations=100,
    )
    return EvaluationTask(spec, genome, (Fitness.for_behaviour("auto", "forward"),))


def _candidates(task: EvaluationTask) -> list[np.ndarray]:
    x0 = task.base.flat_weights()
    rng = np.random.default_rng(0)
    return [x0 + 0.01 * rng.standard_normal(x0.size) for _ in range(CANDIDATES)]


def _rate(evaluator, candidates: list[np.ndarray]) -> float:
    evaluator.evaluate(candidates[:4])  # warm-up: workers started, worlds built
    start = time.perf_counter()
    for _ in range(ROUNDS):
        evaluator.evaluate(candidates)
    return ROUNDS * len(candidates) / (time.perf_counter() - start)


def run() -> list[dict[str, Any]]:
    task = _task(4)
    candidates = _candidates(task)
    rates = {}
    for workers in (1, 2):
        pool = LocalPoolEvaluator(task, workers)
        try:
            rates[workers] = _rate(pool, candidates)
        finally:
            pool.close()
    results = [
        {
            "name": "evolve_local_pool_4_modules",
            "figures": {
                "rollouts_per_s_1_worker": rates[1],
                "rollouts_per_s_2_workers": rates[2],
            },
            "ratio_name": "2 workers / 1 worker, rollouts per second (goal ≥ 1.8)",
            "ratio": rates[2] / rates[1],
        },
        host_two_process_ratio(),
    ]
    speeds = {}
    for modules in (4, 6):
        task = _task(modules)
        serial = SerialEvaluator(task)
        try:
            speeds[modules] = _rate(serial, _candidates(task)[:8]) * task.spec.iterations * 0.1
        finally:
            serial.close()
    results.append(
        {
            "name": "rollout_simulated_s_per_wall_s",
            "figures": {"4_modules": speeds[4], "6_modules": speeds[6]},
            "ratio_name": "6 modules / 4 modules, simulated seconds per wall second",
            "ratio": speeds[6] / speeds[4],
        }
    )
    return results
