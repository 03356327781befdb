"""`selfrep evolve`: CMA-ES tunes a trained genome's weights against a fitness in physics.

The thesis trains its network on CPG waves and then reaches "bounded stochasticity
through evolution" (§3.4, §4.2, eq. 4.1), freezing the best. Here every candidate is
scored by the same rollout `selfrep manoeuvre` replays, the strategy is pycma's CMA-ES
around the trained weights, the rollouts run on a pool of long-lived workers (or Ray),
and every generation is checkpointed so that `--resume` continues a stopped run to the
same result.
"""

from __future__ import annotations

import math
import shutil
import time
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import pandas as pd
from omegaconf import DictConfig, OmegaConf

from selfrep_cli.analysis.figures import plot_fitness_curve, plot_free_run, plot_paths
from selfrep_cli.behaviour import Rollout, rollout
from selfrep_cli.brain import JUDGE_PERIODS, Genome, judge_free_run
from selfrep_cli.errors import UserError
from selfrep_cli.evolution.backends import (
    BACKENDS,
    EvaluationTask,
    default_workers,
    make_evaluator,
    require_ray,
)
from selfrep_cli.evolution.checkpoint import (
    Best,
    EvolutionState,
    load_checkpoint,
    save_checkpoint,
)
from selfrep_cli.evolution.fitness import Fitness
from selfrep_cli.evolution.loop import run_generations
from selfrep_cli.evolution.strategy import CmaStrategy, StrategySettings
from selfrep_cli.jobs.common import (
    console,
    from_config,
    progress_bar,
    run_metadata,
    start_run,
    write_json,
)
from selfrep_cli.jobs.parts import RolloutParts, parse_rollout
from selfrep_cli.record import RunLog
from selfrep_cli.record.organism import sample_logger
from selfrep_cli.record.schemas import EVOLVE_GENERATION, EVOLVE_RESULT
from selfrep_cli.record.training import loss_logger
from selfrep_cli.signals import wave_from_dict

COMMAND = "evolve"
STARTS = ("trained", "scratch")
UNITS = {"thesis": "m²", "signed": "m²", "turn": "rad", "spin": "rad"}


@dataclass(frozen=True)
class EvolveParts:
    rollout: RolloutParts
    fitness: Fitness
    strategy: StrategySettings
    start: str
    backend: str
    workers: int
    ray_address: str | None
    resume: bool


def parse_evolve(cfg: DictConfig) -> EvolveParts:
    """Validate everything before any work; UserError names the bad value."""
    parts = parse_rollout(cfg)
    e, f = cfg.evolve, cfg.fitness
    fitness = Fitness.for_behaviour(f.kind, cfg.behaviour, f.alpha, f.beta)
    strategy = from_config(StrategySettings, e)
    strategy.validate()
    if e.start not in STARTS:
        raise UserError(f"evolve.start must be one of {', '.join(STARTS)}, got {e.start!r}")
    if e.start == "scratch" and cfg.genome is not None:
        raise UserError("evolve.start=scratch starts from initial weights; drop --genome")
    if e.backend not in BACKENDS:
        raise UserError(f"evolve.backend must be one of {', '.join(BACKENDS)}, got {e.backend!r}")
    workers = default_workers() if e.workers is None else e.workers
    if e.backend == "serial":
        workers = 1
    if not 1 <= workers <= 1024:
        raise UserError(f"evolve.workers must be 1 to 1024, got {workers}")
    if e.ray_address is not None and e.backend != "ray":
        raise UserError("evolve.ray_address joins a Ray cluster: it needs evolve.backend=ray")
    if e.backend == "ray":
        require_ray(e.ray_address)
    return EvolveParts(
        parts, fitness, strategy, e.start, e.backend, workers, e.ray_address, cfg.resume is not None
    )


def _config_yaml(cfg: DictConfig) -> str:
    """The resolved config that a checkpoint must match on resume."""
    plain = OmegaConf.to_container(cfg, resolve=True)
    plain.pop("resume", None)
    return OmegaConf.to_yaml(OmegaConf.create(plain))


def _start_genome(parts: EvolveParts, log: RunLog) -> tuple[Genome, list[dict[str, Any]]]:
    from selfrep_cli.brain import select_genome, untrained_genome  # torch, only to train

    rp = parts.rollout
    if rp.genome is not None:
        return rp.genome, []
    if parts.start == "scratch":
        return untrained_genome(rp.recipe), []
    return select_genome(rp.recipe, rp.genome_attempts, loss_logger(log, epoch_seconds=0.0))


def _fresh_state(parts: EvolveParts, cfg: DictConfig, log: RunLog) -> EvolutionState:
    start, attempts = _start_genome(parts, log)
    x0 = start.flat_weights()
    strategy = CmaStrategy(x0, parts.strategy, parts.rollout.seed)
    unscored = Best(x0, math.nan, {}, 0)  # scored first thing in evolve()
    return EvolutionState(_config_yaml(cfg), start, attempts, unscored, strategy, unscored)


def _resumed_state(run_dir: Path, cfg: DictConfig) -> EvolutionState:
    state = load_checkpoint(run_dir)
    if state.config_yaml != _config_yaml(cfg):
        raise UserError(
            f"{run_dir}: the config differs from the one its checkpoint was written under "
            f"(resume takes no overrides; the selfrep version may have changed)"
        )
    return state


def _keep_interrupted_log(run_dir: Path) -> str | None:
    """A stopped run's log has no footer; keep it beside the new one rather than lose it."""
    log = run_dir / "log.mcap"
    if not log.exists():
        return None
    k = 1
    while (run_dir / f"log.interrupted-{k}.mcap").exists():
        k += 1
    kept = run_dir / f"log.interrupted-{k}.mcap"
    shutil.move(log, kept)
    return kept.name


def evolve(parts: EvolveParts, state: EvolutionState, run_dir: Path, log: RunLog) -> None:
    """The evolution on the chosen back-end, each generation logged and checkpointed."""
    task = EvaluationTask(parts.rollout.spec, state.start, parts.fitness)
    evaluator = make_evaluator(parts.backend, task, parts.workers, parts.ray_address)
    clock, spent = time.perf_counter(), state.wall_s.get("evolution_s", 0.0)
    try:
        with progress_bar("evolve (generations)", parts.strategy.generations) as advance:
            advance(state.generation)

            def after_each(record: dict[str, Any] | None) -> None:
                if record is not None:
                    log.log("/evolve/generation", record, 0.0)
                    advance(1)
                state.wall_s["evolution_s"] = spent + time.perf_counter() - clock
                save_checkpoint(state, run_dir)

            run_generations(state, evaluator, parts.strategy.generations, after_each)
    finally:
        evaluator.close()
        state.wall_s["evolution_s"] = spent + time.perf_counter() - clock


def _verdict(genome: Genome) -> dict[str, Any]:
    judged = judge_free_run(genome, wave_from_dict(genome.signal), JUDGE_PERIODS)
    report = judged.report()
    if report["holds_the_trained_wave"]:
        words = "still the trained wave"
    elif report["verdict"] == "sustained":
        words = "another cycle than the trained wave"
    else:
        words = f"no oscillation ({report['verdict'].replace('_', ' ')})"
    return {**report, "in_words": words, "_judged": judged}


def _evolved_genome(state: EvolutionState, parts: EvolveParts) -> Genome:
    training = {
        **state.start.training,
        "evolved": {
            "strategy": "CMA-ES (pycma)",
            "fitness": parts.fitness.kind,
            "formula": parts.fitness.formula,
            "alpha": parts.fitness.alpha,
            "beta": parts.fitness.beta,
            "fitness_value": state.best.fitness,
            "start_fitness": state.start_evaluation.fitness,
            "generation_found": state.best.generation,
            "generations": state.generation,
            "population": parts.strategy.population,
            "sigma0": parts.strategy.sigma0,
            "seed": parts.rollout.seed,
        },
    }
    return state.start.with_flat_weights(state.best.weights, training)


def _metrics_row(metrics: dict[str, float]) -> dict[str, float]:
    keys = (
        "progress_per_100_iterations_m",
        "displacement_per_100_iterations_m",
        "lateral_drift_m",
        "heading_change_per_100_iterations_deg",
        "displacement_m",
        "straightness",
    )
    return {k: metrics[k] for k in keys}


def _goal(parts: EvolveParts, start: dict[str, float], best: dict[str, float]) -> dict[str, Any]:
    """The issue's goal for the behaviour, judged on the replayed rollouts."""
    if parts.fitness.kind in ("turn", "spin"):
        turn = parts.fitness.direction * best["heading_change_per_100_iterations_deg"]
        travel = best["displacement_per_100_iterations_m"]
        return {
            "goal": "≥ 90° per 100 iterations with the centre of mass moving < 5 cm in them",
            "turn_per_100_iterations_deg": turn,
            "centre_of_mass_travel_per_100_iterations_m": travel,
            "met": bool(turn >= 90 and travel < 0.05),
        }
    d = parts.fitness.direction
    ratio = (
        best["progress_per_100_iterations_m"] / start["progress_per_100_iterations_m"]
        if d * start["progress_per_100_iterations_m"] > 0
        else None
    )
    drift_share = abs(best["lateral_drift_m"]) / max(abs(best["displacement_m"]), 1e-9)
    return {
        "goal": "≥ 3× the starting genome's distance per 100 iterations, drift < 5 % of it",
        "distance_ratio": ratio,
        "drift_share": drift_share,
        "met": bool(ratio is not None and ratio >= 3 and drift_share < 0.05),
    }


def _replay(parts: EvolveParts, genome: Genome, log: RunLog | None) -> tuple[Rollout, float]:
    spec = parts.rollout.spec
    on_sample = sample_logger(log, spec.genotype) if log is not None else None
    began = time.perf_counter()
    result = rollout(spec, genome, on_sample=on_sample)
    return result, time.perf_counter() - began


def main(cfg: DictConfig) -> dict[str, Any]:
    """The Hydra task of `selfrep evolve`."""
    run_dir, parts = start_run(parse_evolve, cfg)
    clock = time.perf_counter()
    interrupted_log = None
    if parts.resume:
        state = _resumed_state(run_dir, cfg)
        interrupted_log = _keep_interrupted_log(run_dir)
    with RunLog(run_dir / "log.mcap", run_metadata(COMMAND, cfg, parts.rollout.seed)) as log:
        log.json_channel("/evolve/generation", EVOLVE_GENERATION)
        if parts.resume:
            for record in state.history:  # the new log holds the whole run
                log.log("/evolve/generation", record, 0.0)
        else:
            state = _fresh_state(parts, cfg, log)
            state.start.save(run_dir / "start_genome.json")
            state.wall_s["training_s"] = time.perf_counter() - clock
        evolve(parts, state, run_dir, log)
        clock = time.perf_counter()
        best = _evolved_genome(state, parts)
        best.save(run_dir / "genome.json")
        start_replay, start_s = _replay(parts, state.start, None)
        best_replay, best_s = _replay(parts, best, log)
        verdict = _verdict(best)
        judged = verdict.pop("_judged")
        log.json_channel("/evolve/result", EVOLVE_RESULT)
        log.log(
            "/evolve/result",
            {
                "behaviour": parts.rollout.spec.plan.behaviour,
                "fitness_kind": parts.fitness.kind,
                "start": {"fitness": state.start_evaluation.fitness, **start_replay.metrics},
                "evolved": {"fitness": state.best.fitness, **best_replay.metrics},
                "generations": state.generation,
                "evolved_free_run": verdict["in_words"],
            },
            best_replay.simulated_s,
        )
    replay_s = start_s + best_s

    table = pd.DataFrame(state.history)
    table.to_csv(run_dir / "generations.csv", index=False)
    units = UNITS[parts.fitness.kind]
    behaviour = parts.rollout.spec.plan.behaviour
    plot_fitness_curve(
        table,
        state.start_evaluation.fitness,
        units,
        f"CMA-ES, {behaviour}: fitness {parts.fitness.formula.split(',')[0]}",
        run_dir / "figures" / "fitness.png",
    )
    plot_paths(
        [
            (
                "starting genome",
                start_replay.trace.array("com")[:, :2],
                start_replay.trace.samples[-1].positions,
            ),
            (
                "evolved genome",
                best_replay.trace.array("com")[:, :2],
                best_replay.trace.samples[-1].positions,
            ),
        ],
        f"{behaviour}, {len(parts.rollout.spec.genotype.modules)} modules, "
        f"{parts.rollout.spec.iterations} iterations",
        run_dir / "figures" / "paths.png",
    )
    wave = replace(wave_from_dict(best.signal), noise=0.0)
    plot_free_run(
        judged.target,
        judged.generated,
        best.signal.get("dt", 0.1),
        judged.period,
        wave.servo_limit,
        f"Evolved genome, closed loop, against its training wave: {verdict['in_words']}",
        run_dir / "figures" / "freerun.png",
    )
    spec = parts.rollout.spec
    simulated_s = state.evaluations * spec.iterations * spec.tick_s
    evolution_s = state.wall_s["evolution_s"]
    start_metrics = _metrics_row(start_replay.metrics)
    best_metrics = _metrics_row(best_replay.metrics)
    summary = {
        "command": COMMAND,
        "behaviour": behaviour,
        "modules": len(spec.genotype.modules),
        "iterations": spec.iterations,
        "fitness": {
            "kind": parts.fitness.kind,
            "formula": parts.fitness.formula,
            "units": units,
            "alpha": parts.fitness.alpha,
            "beta": parts.fitness.beta,
        },
        "strategy": {
            "name": "CMA-ES (pycma)",
            "population": parts.strategy.population,
            "sigma0": parts.strategy.sigma0,
            "generations": state.generation,
            "start": parts.start,
            "weights": int(state.start.flat_weights().size),
            "final_sigma": state.strategy.sigma,
        },
        "backend": {
            "name": parts.backend,
            "workers": parts.workers,
            "ray_address": parts.ray_address,
        },
        "start": {
            "fitness": state.start_evaluation.fitness,
            "file": "start_genome.json",
            "attempts": state.start_attempts,
            **start_metrics,
        },
        "evolved": {
            "fitness": state.best.fitness,
            "replayed_fitness": parts.fitness.score(best_replay.metrics),
            "generation_found": state.best.generation,
            "file": "genome.json",
            **best_metrics,
        },
        "goal": _goal(parts, start_metrics, best_metrics),
        "evolved_free_run": verdict,
        "timing": {
            "training_s": state.wall_s.get("training_s", 0.0),
            "evolution_s": evolution_s,
            "replay_s": replay_s,
            "writing_s": time.perf_counter() - clock - replay_s,
            "evaluations": state.evaluations,
            "evaluations_per_s": state.evaluations / evolution_s if evolution_s else None,
            "simulated_s": simulated_s,
            "real_time_factor": simulated_s / evolution_s if evolution_s else None,
        },
        "resumed": {"interrupted_log": interrupted_log} if parts.resume else None,
        "run_directory": str(run_dir),
        "files": {
            "genome": "genome.json",
            "start_genome": "start_genome.json",
            "checkpoint": "checkpoint.pkl",
            "generations": "generations.csv",
            "log": "log.mcap",
            "figures": ["figures/fitness.png", "figures/paths.png", "figures/freerun.png"],
        },
    }
    write_json(run_dir / "summary.json", summary)
    print_report(summary)
    return summary


def print_report(summary: dict[str, Any]) -> None:
    from rich.table import Table

    s, e = summary["start"], summary["evolved"]
    table = Table(
        title=f"evolve {summary['behaviour']}, {summary['modules']} modules: "
        f"{summary['strategy']['generations']} generations × {summary['strategy']['population']}"
    )
    for col in ("measure", "starting genome", "evolved"):
        table.add_column(col, justify="right")
    units = summary["fitness"]["units"]
    table.add_row(f"fitness ({units})", f"{s['fitness']:+.4f}", f"{e['fitness']:+.4f}")
    for label, key in (
        ("progress / 100 it (m)", "progress_per_100_iterations_m"),
        ("lateral drift (m)", "lateral_drift_m"),
        ("heading change / 100 it (deg)", "heading_change_per_100_iterations_deg"),
        ("centre-of-mass travel (m)", "displacement_m"),
    ):
        table.add_row(label, f"{s[key]:+.3f}", f"{e[key]:+.3f}")
    console.print(table)
    g = summary["goal"]
    console.print(f"goal: {g['goal']}: {'met' if g['met'] else 'not met'}")
    console.print(f"evolved genome alone, closed loop: {summary['evolved_free_run']['in_words']}")
    t = summary["timing"]
    console.print(
        f"{t['evaluations']} rollouts in {t['evolution_s']:.1f} s on "
        f"{summary['backend']['workers']} × {summary['backend']['name']} "
        f"({t['evaluations_per_s']:.1f}/s, {t['real_time_factor']:.0f}× real time)"
    )
    console.print(f"run directory: {summary['run_directory']}")
