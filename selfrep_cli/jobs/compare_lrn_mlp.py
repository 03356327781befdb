"""`selfrep compare-lrn-mlp`: does the FTDNN keep oscillating where an MLP and an LRN do not?

The thesis (§3.3, §5.2, fig. 5.3) says a feedforward network trained on the CPG data falls
to ±1 and stops, and a layered recurrent network (8 hidden units, Bayesian regularisation,
50 epochs) oscillates at first and then settles into an attractor, while the FTDNN holds a
limit cycle. Here every network × dataset × seed is trained on the same data, run closed
loop for a long free run and judged by the same measure as train-cpg; optionally each
3-servo controller also drives the 4-module body. The table is what was measured.
"""

from __future__ import annotations

import math
from concurrent.futures import ProcessPoolExecutor
from contextlib import nullcontext
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from omegaconf import DictConfig, OmegaConf

from selfrep_cli.analysis.compare import log_traces, write_outputs
from selfrep_cli.analysis.floquet import cycle_stability
from selfrep_cli.behaviour import ManoeuvrePlan, RolloutSpec, rollout
from selfrep_cli.brain import (
    FtdnnTopology,
    GenomeRecipe,
    LrnTopology,
    judge_free_run,
    train_genome,
)
from selfrep_cli.config.parse import chain_genotype, parse_controller, parse_recipe, parse_world
from selfrep_cli.config.schema import Dataset, Network
from selfrep_cli.errors import UserError
from selfrep_cli.jobs.run import start_run
from selfrep_cli.record import RunLog
from selfrep_cli.record.channels import CompareResult, CompareTrace
from selfrep_cli.record.files import write_summary
from selfrep_cli.record.metadata import run_metadata
from selfrep_cli.signals.oscillation import compare_to_target
from selfrep_cli.terminal import progress_bar

COMMAND = "compare-lrn-mlp"
# Datasets of the comparison: changes to the configured wave (signal.*).
DATASETS: dict[str, dict[str, Any]] = {
    "single": {"servos": 1, "shape": "sine"},
    "travelling2": {"servos": 2, "shape": "sine"},
    "travelling3": {"servos": 3, "shape": "sine"},
    "mixture": {"servos": 2, "shape": "mixture"},
}
# Scaled outputs this close to ±1 count as saturated (the thesis's "settles at ±1").
SATURATION = 0.95


@dataclass(frozen=True)
class Task:
    network: str
    dataset: str
    seed: int
    parts: GenomeRecipe
    drive: RolloutSpec | None  # the 4-module body a 3-servo controller drives; None: no physics
    keep_trace: bool  # the first seed's free run goes on the traces figure


def _network_parts(base: GenomeRecipe, network: str, cmp: DictConfig) -> GenomeRecipe:
    servos = base.wave.servos
    if network == "ftdnn":
        return base
    if network == "mlp":
        return replace(base, topology=FtdnnTopology(servos, delays=0, hidden=cmp.mlp_hidden))
    settings = replace(base.settings, method=cmp.lrn_method, epochs=cmp.lrn_epochs)
    settings.validate()
    return replace(base, topology=LrnTopology(servos, hidden=cmp.lrn_hidden), settings=settings)


def parse(cfg: DictConfig) -> list[Task]:
    """Every run of the comparison, validated before any starts."""
    cmp = cfg.compare
    if cmp.seeds < 1:
        raise UserError(f"compare.seeds must be at least 1, got {cmp.seeds}")
    for chosen, allowed, what in (
        (cmp.networks, Network, "network"),
        (cmp.datasets, Dataset, "dataset"),
    ):
        if not chosen:
            raise UserError(
                f"compare.{what}s must name at least one of {', '.join(a.value for a in allowed)}"
            )
    if cmp.lrn_hidden < 1 or cmp.mlp_hidden < 1:
        raise UserError("compare.lrn_hidden and compare.mlp_hidden must be at least 1")
    if cmp.lrn_epochs < 1 or cmp.physics_iterations < 1 or cmp.workers < 1:
        raise UserError("compare.lrn_epochs, physics_iterations and workers must be ≥ 1")
    drive = _drive_spec(cfg, cmp.physics_iterations)
    tasks = []
    for dataset in cmp.datasets:
        dcfg = OmegaConf.structured(OmegaConf.to_object(cfg))
        for key, value in DATASETS[dataset].items():
            dcfg.signal[key] = value
        dcfg.signal.name = dataset
        base = parse_recipe(dcfg)
        for network in cmp.networks:
            parts = _network_parts(base, network, cmp)
            for k in range(cmp.seeds):
                physics = drive if cmp.physics and dataset == Dataset.travelling3 else None
                seed = cfg.train.seed + k
                tasks.append(
                    Task(network, dataset, seed, replace(parts, seed=seed), physics, k == 0)
                )
    return tasks


# The dataset's own lag makes the travelling wave, so the outputs are dispatched in servo
# order with no extra lag: the wave runs head to tail and the body goes head first.
IN_SERVO_ORDER = ManoeuvrePlan("forward", (0, 1, 2), (), 1.0, "servo order, no lag")


def _drive_spec(cfg: DictConfig, iterations: int) -> RolloutSpec:
    """The configured 4-module body, world and controller tick, driven in servo order."""
    physics, friction = parse_world(cfg)
    _, tick_steps = parse_controller(cfg, physics)
    return RolloutSpec(
        chain_genotype(cfg, 4),
        physics,
        friction,
        IN_SERVO_ORDER,
        lag_periods=0.0,
        tick_steps=tick_steps,
        iterations=iterations,
        sample_every=tick_steps,
    )


def run_task(task: Task) -> dict[str, Any]:
    """Train, free-run and measure one network on one dataset with one seed."""
    genome, history, trajectory = train_genome(task.parts)
    judged = judge_free_run(genome, task.parts.wave, task.parts.freerun_periods, trajectory)
    osc, target = judged.oscillation, judged.target_oscillation
    match = compare_to_target(osc, target)
    half = len(judged.generated) // 2
    scaled = genome.scaling.scale(judged.generated[half:])
    finite = np.isfinite(scaled).all()
    # The wave itself touches ±1 at its peaks (scaling maps its range onto [-1, 1]), so the
    # network's share of saturated outputs is only meaningful beside the wave's own.
    wave_saturated = float(
        np.mean(np.abs(genome.scaling.scale(judged.target[half:])) >= SATURATION)
    )
    window = max(2, round(2 * judged.period))
    early_mse = float(np.mean((judged.generated[:window] - judged.target[:window]) ** 2))
    ratios = [r for r in osc.amplitude_ratio if r is not None]
    result = {
        "network": task.network,
        "dataset": task.dataset,
        "seed": task.seed,
        "train_mse": history[-1].train_mse,
        "verdict": osc.verdict,
        "fixed_point": osc.fixed_point,
        "matches_target": match["matches_target"],
        "amplitude_ratio": max(ratios) if ratios else None,
        "period_error": match["period_error"],
        "saturated_fraction": float(np.mean(np.abs(scaled) >= SATURATION)) if finite else None,
        "wave_saturated_fraction": wave_saturated,
        "fixed_at_limit": bool(
            osc.fixed_point is not None
            and np.max(np.abs(genome.scaling.scale(np.asarray(osc.fixed_point)))) >= SATURATION
        ),
        "early_mse_rad2": early_mse if math.isfinite(early_mse) else None,
        "within_limit": osc.within_limit,
        # The FTDNN and MLP: is the attractor the free run ends on stable (Floquet)?
        "stability": (
            None
            if genome.kind == "lrn"
            else cycle_stability(genome, trajectory[: genome.topology.delays + 1]).verdict
        ),
        "distance_m": (
            rollout(task.drive, genome).metrics["progress_along_heading_m"]
            if task.drive is not None
            else None
        ),
    }
    if task.keep_trace:
        result["trace"] = {
            "target": judged.target.tolist(),
            "generated": judged.generated.tolist(),
            "period": judged.period,
        }
    return result


def main(cfg: DictConfig) -> dict[str, Any]:
    """The Hydra task of `selfrep compare-lrn-mlp`."""
    run_dir, tasks = start_run(parse, cfg)
    first_seed = cfg.train.seed
    results: list[dict[str, Any]] = []
    with RunLog(run_dir / "log.mcap", run_metadata(COMMAND, cfg, first_seed)) as log:
        log.json_channel("/compare/result", CompareResult)
        log.json_channel("/compare/trace", CompareTrace)
        with progress_bar("compare", len(tasks)) as advance:
            workers = min(cfg.compare.workers, len(tasks))
            with ProcessPoolExecutor(workers) if workers > 1 else nullcontext() as pool:
                outcomes = pool.map(run_task, tasks) if pool else map(run_task, tasks)
                # Each run is logged as it arrives, so a stopped comparison keeps its runs.
                for index, result in enumerate(outcomes):
                    results.append(result)
                    row = {k: v for k, v in result.items() if k != "trace"}
                    log.log("/compare/result", CompareResult(**row), float(index))
                    advance(1)
        log_traces(log, results)
        summary = write_outputs(cfg.compare, run_dir, results, first_seed, log)
    summary = {"command": COMMAND, **summary}
    write_summary(run_dir, summary)
    return summary
