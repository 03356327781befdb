"""The evolution itself: score the start once, then generation after generation ask the
strategy for candidates, score them on the evaluator, tell the strategy, keep the best,
and hand each generation's record to the caller (which logs it and checkpoints)."""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from selfrep_cli.brain import Genome
from selfrep_cli.evolution.anneal import annealed, tell
from selfrep_cli.evolution.backends import Evaluation, Evaluator, Task, make_evaluator
from selfrep_cli.evolution.checkpoint import Best, EvolutionState, save_checkpoint
from selfrep_cli.evolution.fitness import Fitness
from selfrep_cli.evolution.settings import EvolveSettings, StrategySettings
from selfrep_cli.evolution.strategy import CmaStrategy
from selfrep_cli.terminal import progress_bar


def generation_record(
    generation: int, evaluations: list[Evaluation], best_so_far: float, sigma: float, seconds: float
) -> dict[str, Any]:
    """Best, mean, spread and speed of one generation (a failed rollout, NaN, counts in no
    statistic)."""
    fitnesses = np.array([e.fitness for e in evaluations])
    finite = np.isfinite(fitnesses)
    champion = evaluations[int(np.argmax(np.where(finite, fitnesses, -np.inf)))]
    scored = fitnesses[finite]
    best, mean, std, worst = (
        (scored.max(), scored.mean(), scored.std(), scored.min()) if scored.size else (np.nan,) * 4
    )
    return {
        "generation": generation,
        "best": float(best),
        "mean": float(mean),
        "std": float(std),
        "worst": float(worst),
        "best_so_far": best_so_far,
        "sigma": sigma,
        "evaluations": len(evaluations),
        "evaluations_per_s": len(evaluations) / seconds if seconds > 0 else None,
        "best_progress_m": champion.metrics["progress_along_heading_m"],
        "best_heading_change_deg": champion.metrics["heading_change_deg"],
        "best_displacement_m": champion.metrics["displacement_m"],
    }


@dataclass(frozen=True)
class FreshStarts:
    """Where a new starting genome comes from when a share stalls (`evolve.fresh_starts`):
    `genome(state)` trains the next one (with what its training tried), or None when none
    can be made (a run given its genome); `evaluator(genome)` closes the evaluator scoring
    the old start's candidates and returns one for the new start's (a genome carries its
    own scaling, so candidates are weights of one base genome only)."""

    genome: Callable[[EvolutionState], tuple[Genome, list[dict[str, Any]]] | None]
    evaluator: Callable[[Genome], Evaluator]


def run_generations(
    state: EvolutionState,
    evaluator: Evaluator,
    settings: EvolveSettings,
    after_each: Callable[[dict[str, Any] | None], None],
    fresh: FreshStarts | None = None,
    anneal: Fitness | None = None,
) -> None:
    """Evolve `state` up to the settings' generations, then refine; `after_each(record)`
    runs after the start is scored (record None), at the switch to refining (None), and
    after every generation, once `state` holds it (the moment to checkpoint). Resumes
    where `state` stands. With `fresh`, a share that ended at its start hands the rest of
    exploring to a newly trained start (at most `settings.fresh_starts` times). With
    `anneal` (the refining fitness), refining runs rank by it at a tolerance that shrinks
    to its own (evolution/anneal.py)."""
    if state.evaluations == 0:  # the starting genome, scored once
        [first] = evaluator.evaluate([state.start_evaluation.weights])
        state.start_evaluation = Best(state.start.flat_weights(), first.fitness, first.metrics, 0)
        state.best = state.start_evaluation
        state.strategy.hold_start(first.fitness)
        state.evaluations += 1
        state.runs = [run_record(state, "first")]
        after_each(None)
    while state.generation < settings.total_generations:
        if state.phase == 0 and state.generation >= settings.generations:
            _start_refining(state, evaluator, settings, anneal=anneal)
            after_each(None)
        elif state.phase == 1 and (share := _next_refining_due(state, settings)):
            _start_refining(state, evaluator, settings, share, anneal)
            after_each(None)
        elif state.phase == 0 and (why := _restart_due(state, settings)):
            if why == "scheduled" and (made := _fresh_start_due(state, settings, fresh)):
                evaluator = fresh.evaluator(made[0])  # type: ignore[union-attr]
                _take_fresh_start(state, evaluator, *made)
                why = "a fresh start"
            _restart(state, settings, why)
            after_each(None)
        began = time.perf_counter()
        candidates = state.strategy.ask()
        evaluations = evaluator.evaluate(candidates, state.phase)
        tell(state, candidates, evaluations, settings, anneal)
        state.evaluations += len(evaluations)
        run = len(state.runs) - 1
        for x, e in zip(candidates, evaluations, strict=True):
            if not math.isfinite(e.fitness):
                continue
            if run not in state.run_bests or e.fitness > state.run_bests[run].fitness:
                state.run_bests[run] = Best(x, e.fitness, e.metrics, state.generation)
            if not e.fitness <= state.best.fitness:
                state.best = Best(x, e.fitness, e.metrics, state.generation)
                state.best_run = run
        record = generation_record(
            state.generation,
            evaluations,
            state.best.fitness,
            state.strategy.sigma,
            time.perf_counter() - began,
        )
        record["phase"] = state.phase
        state.history.append(record)
        after_each(record)


def _restart_due(state: EvolutionState, settings: EvolveSettings) -> str | None:
    """Why a new exploring run starts now, or None. The exploring generations are split
    into `restarts` shares (the last takes what is left over), each begun by a run at the
    settings' own step; a run that has stalled at the start gives the rest of its share,
    if at least `stall_generations` are left, to a run with a smaller step."""
    ran, done = state.strategy.generation, state.generation
    if ran == 0:
        return None
    share = done // settings.restart_every
    if done % settings.restart_every == 0 and share < settings.restarts:
        return "scheduled"
    share_end = (
        settings.generations
        if share >= settings.restarts - 1
        else (share + 1) * settings.restart_every
    )
    stalled = (
        settings.stall_generations
        and ran >= settings.stall_generations
        and share_end - done >= settings.stall_generations
        and _stalled(state)
    )
    return "after a stall" if stalled else None


def _stalled(state: EvolutionState) -> bool:
    """No candidate of any run from the present start has beaten it."""
    return state.best.generation == state.start_evaluation.generation


def fresh_starts_taken(state: EvolutionState) -> int:
    return sum(r["why"] == "a fresh start" for r in state.runs)


def _fresh_start_due(
    state: EvolutionState, settings: EvolveSettings, fresh: FreshStarts | None
) -> tuple[Genome, list[dict[str, Any]]] | None:
    """A new start, trained now, where the present start has ended the last
    `fresh_start_after` shares (all since it was taken) without a gain and fresh starts
    are left; else None."""
    if fresh is None or not _stalled(state):
        return None
    if fresh_starts_taken(state) >= settings.fresh_starts:
        return None
    shares_from_start = (
        state.generation - state.start_evaluation.generation
    ) // settings.restart_every
    if shares_from_start < settings.fresh_start_after:
        return None
    return fresh.genome(state)


def _take_fresh_start(
    state: EvolutionState, evaluator: Evaluator, genome: Genome, tried: list[dict[str, Any]]
) -> None:
    """Explore from `genome` from now on: it is scored, and it is the best (the old start's
    weights mean nothing on the new genome's scaling)."""
    [first] = evaluator.evaluate([genome.flat_weights()])
    state.start = genome
    state.start_attempts = [*state.start_attempts, *tried]
    state.start_evaluation = Best(
        genome.flat_weights(), first.fitness, first.metrics, state.generation
    )
    state.best = state.start_evaluation
    state.best_run = len(state.runs)  # the run about to start from it
    state.run_bests = {}  # the old start's candidates are weights of another genome
    state.evaluations += 1


RESTART_SEED_STEP = 7919  # a prime: restarts of nearby seeds draw apart


def _restart(state: EvolutionState, settings: EvolveSettings, why: str) -> None:
    """Explore again from the starting genome (the best is kept). A scheduled run, or one
    from a fresh start, draws with its share's own seed at the settings' step, so it draws
    exactly what it would without any stall before it; a run after a stall takes the
    stalled run's step times `stall_sigma_factor` (and population times
    `stall_population_factor`)."""
    done = state.generation
    share = done // settings.restart_every
    seed = state.runs[0]["seed"] + min(share, settings.restarts - 1) * RESTART_SEED_STEP
    strategy = StrategySettings(
        settings.population, settings.sigma0, settings.generations, settings.elitist
    )
    if why == "after a stall":
        last = state.strategy.settings
        population = round(last.population * settings.stall_population_factor)
        sigma0 = last.sigma0 * settings.stall_sigma_factor
        strategy = replace(strategy, population=population, sigma0=sigma0)
        seed = state.strategy.seed + 1
    state.earlier_generations = done
    state.strategy = CmaStrategy(state.start.flat_weights(), strategy, seed)
    state.strategy.hold_start(state.start_evaluation.fitness)
    state.runs.append(run_record(state, why))


def run_record(state: EvolutionState, why: str) -> dict[str, Any]:
    """What a CMA-ES run of the evolution started from, for the summary (a fresh start's
    also names the training seed of its genome and that genome's fitness)."""
    record = {
        "phase": "refine" if state.phase else "explore",
        "first_generation": state.generation + 1,
        "sigma0": state.strategy.settings.sigma0,
        "population": state.strategy.settings.population,
        "elitist": state.strategy.settings.elitist,
        "seed": state.strategy.seed,
        "why": why,
    }
    if why in ("first", "a fresh start"):
        record["start_fitness"] = state.start_evaluation.fitness
        if state.start_attempts:
            record["start_train_seed"] = state.start_attempts[-1]["seed"]
    return record


def _refining_starts(state: EvolutionState) -> list[tuple[int, Best]]:
    """What the refining runs start from, in turn: the exploring runs' bests (since the
    present start) that beat the start, best first; the start alone where none did."""
    exploring = [
        (run, best)
        for run, best in state.run_bests.items()
        if state.runs[run]["phase"] == "explore" and best.fitness > state.start_evaluation.fitness
    ]
    if not exploring:
        return [(state.best_run, state.start_evaluation)]
    return sorted(exploring, key=lambda item: -item[1].fitness)


def _next_refining_due(state: EvolutionState, settings: EvolveSettings) -> int | None:
    """Which refining start a new refining run takes now (1, 2, …), or None."""
    done = state.generation - settings.generations
    share = done // settings.refine_every
    if state.strategy.generation == 0 or done % settings.refine_every or share < 1:
        return None
    if share >= settings.refine_starts or share >= len(_refining_starts(state)):
        return None
    return share


def _start_refining(
    state: EvolutionState,
    evaluator: Evaluator,
    settings: EvolveSettings,
    share: int = 0,
    anneal: Fitness | None = None,
) -> None:
    """A CMA-ES scored by the refining fitness, from the best so far (share 0) or from the
    next exploring run's best (`evolve.refine_starts`): that start is scored under it, so
    that refining keeps only what beats it, and the best under it is kept across runs.
    Annealing (evolution/anneal.py), the run record keeps the start's travel and turn."""
    stuck = share == 0 and _stalled(state)  # every exploring step broke the start's gait
    if share == 0:
        state.phase_best.append(
            {"fitness": state.best.fitness, "generation": state.best.generation}
        )
    run, start = _refining_starts(state)[share]  # share 0: the best so far
    [again] = evaluator.evaluate([start.weights], phase=1)
    state.evaluations += 1
    if share == 0 or (math.isfinite(again.fitness) and again.fitness > state.best.fitness):
        state.best = Best(start.weights, again.fitness, again.metrics, state.generation)
        state.best_run = run
    state.earlier_generations = state.generation
    seed = state.strategy.seed + 1
    state.strategy = CmaStrategy(start.weights, settings.refine(stuck), seed)
    state.phase = 1
    why = "refine the start" if stuck else "refine the best" if share == 0 else "refine another"
    state.runs.append(run_record(state, why))
    state.strategy.hold_start(again.fitness)
    state.runs[-1].update(from_run=run, start_refine_fitness=again.fitness)
    if anneal is not None:  # what the tolerance starts from, and the start's turn
        metrics = again.metrics
        state.runs[-1]["start_travel_m"] = metrics["displacement_m"]
        state.runs[-1]["start_turn_deg"] = metrics["heading_change_deg"]


def evolve(
    state: EvolutionState,
    task: Task,
    settings: EvolveSettings,
    run_dir: Path,
    on_generation: Callable[[dict[str, Any]], None],
    fresh_genome: Callable[[EvolutionState], tuple[Genome, list[dict[str, Any]]] | None]
    | None = None,
) -> None:
    """The evolution on the chosen back-end, each generation handed to `on_generation`
    (the log) and checkpointed in `run_dir`; the wall time goes into `state.wall_s`.
    `fresh_genome` trains a new start where a share stalls (`evolve.fresh_starts`)."""

    def evaluator_for(base: Genome) -> Evaluator:
        nonlocal evaluator
        evaluator.close()
        evaluator = make_evaluator(
            str(settings.backend),
            replace(task, base=base),
            settings.worker_count,
            settings.ray_address,
        )
        return evaluator

    evaluator = make_evaluator(
        str(settings.backend), task, settings.worker_count, settings.ray_address
    )
    fresh = (
        FreshStarts(fresh_genome, evaluator_for)
        if fresh_genome is not None and settings.fresh_starts
        else None
    )
    clock, spent = time.perf_counter(), state.wall_s.get("evolution_s", 0.0)
    try:
        with progress_bar("evolve (generations)", settings.total_generations) as advance:
            advance(state.generation)

            def after_each(record: dict[str, Any] | None) -> None:
                if record is not None:
                    on_generation(record)
                    advance(1)
                state.wall_s["evolution_s"] = spent + time.perf_counter() - clock
                save_checkpoint(state, run_dir)

            run_generations(state, evaluator, settings, after_each, fresh, annealed(task, settings))
    finally:
        evaluator.close()
        state.wall_s["evolution_s"] = spent + time.perf_counter() - clock
