"""`selfrep evolve`: CMA-ES tunes a trained genome's weights against a fitness in physics.

The thesis trains its network on CPG waves and then reaches "bounded stochasticity
through evolution" (§3.4, §4.2, eq. 4.1), freezing the best. Here every candidate is
scored by the same rollout `selfrep manoeuvre` replays, the strategy is pycma's CMA-ES
around the trained weights, the rollouts run on a pool of long-lived workers (or Ray),
and every generation is checkpointed so that `--resume` continues a stopped run to the
same result.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from omegaconf import DictConfig

from selfrep_cli.behaviour import Rollout, rollout
from selfrep_cli.brain import Genome
from selfrep_cli.brain.judge import free_run_verdict
from selfrep_cli.config.parse import RolloutParts, parse_rollout
from selfrep_cli.config.values import from_config
from selfrep_cli.errors import UserError
from selfrep_cli.evolution.backends import EvaluationTask
from selfrep_cli.evolution.checkpoint import (
    EvolutionState,
    fresh_state,
    keep_interrupted_log,
    resume_overrides,
    resumed_state,
)
from selfrep_cli.evolution.fitness import Fitness, FitnessSettings
from selfrep_cli.evolution.goals import evolved_genome, out_of_sample
from selfrep_cli.evolution.loop import evolve
from selfrep_cli.evolution.settings import EvolveSettings, Start
from selfrep_cli.evolution.strategy import CmaStrategy
from selfrep_cli.evolution.summary import evolve_summary
from selfrep_cli.jobs.run import start_run
from selfrep_cli.record import RunLog
from selfrep_cli.record.channels import EvolveGeneration, EvolveResult
from selfrep_cli.record.files import write_summary
from selfrep_cli.record.metadata import run_metadata
from selfrep_cli.record.organism import sample_logger
from selfrep_cli.record.training import loss_logger

COMMAND = "evolve"
__all__ = ["main", "parse", "resume_overrides"]


@dataclass(frozen=True)
class EvolveParts:
    rollout: RolloutParts
    fitnesses: tuple[Fitness, Fitness]  # exploring, refining
    settings: EvolveSettings
    resume: bool

    @property
    def fitness(self) -> Fitness:
        """The fitness the evolved genome is finally scored by."""
        return self.settings.final(self.fitnesses)


def parse(cfg: DictConfig) -> EvolveParts:
    """Validate everything before any work; UserError names the bad value."""
    parts = parse_rollout(cfg)
    f = from_config(FitnessSettings, cfg.fitness)
    explore = Fitness.for_behaviour(f.kind, cfg.behaviour, f.alpha, f.beta)
    refine = Fitness.for_behaviour(f.refine_kind, cfg.behaviour, f.alpha, f.refine_beta, True)
    settings = from_config(EvolveSettings, cfg.evolve)
    settings.validate()
    if settings.start == Start.scratch and cfg.genome is not None:
        raise UserError("evolve.start=scratch starts from initial weights; drop --genome")
    return EvolveParts(parts, (explore, refine), settings, cfg.resume is not None)


def _start(parts: EvolveParts, cfg: DictConfig, log: RunLog) -> EvolutionState:
    rp = parts.rollout
    genome, attempts = rp.genome, []
    if genome is None and parts.settings.start == Start.scratch:
        from selfrep_cli.brain import untrained_genome  # torch: only without --genome

        genome = untrained_genome(rp.recipe)
    elif genome is None:
        from selfrep_cli.brain import select_genome

        genome, attempts = select_genome(
            rp.recipe, rp.genome_attempts, loss_logger(log, epoch_seconds=0.0)
        )
    strategy = CmaStrategy(genome.flat_weights(), parts.settings, rp.seed)
    return fresh_state(cfg, genome, attempts, strategy)


def _fresh_genome(
    parts: EvolveParts, run_dir: Path
) -> Callable[[EvolutionState], tuple[Genome, list[dict[str, Any]]] | None] | None:
    """Where a stalled share's fresh start comes from (`evolve.fresh_starts`), kept as the
    run's start_genome.json; None for a run given its genome or from scratch."""
    rp, settings = parts.rollout, parts.settings
    if rp.recipe is None or settings.start != Start.trained or not settings.fresh_starts:
        return None

    def fresh(state: EvolutionState) -> tuple[Genome, list[dict[str, Any]]] | None:
        from selfrep_cli.brain import select_next_genome

        if not state.start_attempts:  # the run began from a given genome
            return None
        genome, tried = select_next_genome(rp.recipe, rp.genome_attempts, state.start_attempts)
        genome.save(run_dir / "start_genome.json")
        return genome, tried

    return fresh


def _replay(parts: EvolveParts, genome: Genome, log: RunLog | None) -> tuple[Rollout, float]:
    spec = parts.rollout.spec
    on_sample = sample_logger(log, spec.genotype) if log is not None else None
    began = time.perf_counter()
    result = rollout(spec, genome, on_sample=on_sample)
    return result, time.perf_counter() - began


def main(cfg: DictConfig) -> dict[str, Any]:
    """The Hydra task of `selfrep evolve`."""
    run_dir, parts = start_run(parse, cfg)
    clock = time.perf_counter()
    interrupted_log = None
    if parts.resume:
        state = resumed_state(run_dir, cfg)
        interrupted_log = keep_interrupted_log(run_dir)
    with RunLog(run_dir / "log.mcap", run_metadata(COMMAND, cfg, parts.rollout.seed)) as log:
        log.json_channel("/evolve/generation", EvolveGeneration)
        if parts.resume:
            for record in state.history:  # the new log holds the whole run
                log.log("/evolve/generation", EvolveGeneration(**record), 0.0)
        else:
            state = _start(parts, cfg, log)
            state.start.save(run_dir / "start_genome.json")
            state.wall_s["training_s"] = time.perf_counter() - clock
        task = EvaluationTask(parts.rollout.spec, state.start, parts.fitnesses)
        evolve(
            state,
            task,
            parts.settings,
            run_dir,
            lambda record: log.log("/evolve/generation", EvolveGeneration(**record), 0.0),
            _fresh_genome(parts, run_dir),
        )
        clock = time.perf_counter()
        best = evolved_genome(state, parts.fitness, parts.settings, parts.rollout.seed)
        best.save(run_dir / "genome.json")
        start_replay, start_s = _replay(parts, state.start, None)
        best_replay, best_s = _replay(parts, best, log)
        verdict, judged = free_run_verdict(best)
        unseen = out_of_sample(parts.rollout.spec, state.start, best)
        log.json_channel("/evolve/result", EvolveResult)
        result = EvolveResult(
            parts.rollout.spec.plan.behaviour,
            {"fitness": state.start_evaluation.fitness, **start_replay.metrics},
            {"fitness": state.best.fitness, **best_replay.metrics},
            parts.fitness.kind,
            state.generation,
            verdict["in_words"],
            unseen,
        )
        log.log("/evolve/result", result, best_replay.simulated_s)
    # pandas and matplotlib only now: a bad option or an early error is reported at once
    import pandas as pd

    from selfrep_cli.analysis.evolution import evolve_figures, print_evolve_report

    table = pd.DataFrame(state.history)
    table.to_csv(run_dir / "generations.csv", index=False)
    summary = evolve_summary(
        parts.rollout.spec,
        parts.fitnesses,
        parts.settings,
        state,
        (start_replay, best_replay),
        verdict,
        run_dir,
    )
    summary["resumed"] = {"interrupted_log": interrupted_log} if parts.resume else None
    summary["out_of_sample"] = unseen
    replays = {"starting": start_replay, "evolved": best_replay}
    evolve_figures(run_dir / "figures", table, summary, replays, best.signal, judged)
    spec, evolution_s = parts.rollout.spec, state.wall_s["evolution_s"]
    simulated_s = state.evaluations * spec.iterations * spec.tick_s
    summary["timing"] = {
        "training_s": state.wall_s.get("training_s", 0.0),
        "evolution_s": evolution_s,
        "replay_s": start_s + best_s,
        "writing_s": time.perf_counter() - clock - start_s - best_s,
        "evaluations": state.evaluations,
        "evaluations_per_s": state.evaluations / evolution_s if evolution_s else None,
        "simulated_s": simulated_s,
        "real_time_factor": simulated_s / evolution_s if evolution_s else None,
    }
    write_summary(run_dir, summary)
    print_evolve_report(summary)
    return summary
