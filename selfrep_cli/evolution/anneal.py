"""Refining that tightens (`evolve.refine_anneal`): while a turn is refined under `pivot`,
CMA-ES ranks each candidate at a travel tolerance that starts at the refining run's start's
own travel and shrinks to `pivot`'s β, so an arc is pulled onto the spot in steps instead of
scoring near nothing from the first generation (docs/experiments-previous.md, "Refining that
tightens"). The evolution keeps its best by the fitness itself; only what CMA-ES is told
changes. Everything read here is in the checkpoint, so a resumed run tells the same."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from selfrep_cli.evolution.backends import Evaluation, EvaluationTask, Task
from selfrep_cli.evolution.checkpoint import EvolutionState
from selfrep_cli.evolution.fitness import Fitness, annealed_beta
from selfrep_cli.evolution.library import SubnetTask
from selfrep_cli.evolution.settings import EvolveSettings


def annealed(task: Task, settings: EvolveSettings) -> Fitness | None:
    """The refining fitness to anneal (`evolve.refine_anneal`): a turn's `pivot`, whose β
    is the travel it tolerates; None for every other kind, and for a library task scored on
    more than one body (a candidate there scores its worst body, which one set of metrics
    cannot score again; a retrained library's turn has one body and a baseline of 1)."""
    refining = task.fitnesses[-1]
    one_body = isinstance(task, EvaluationTask) or (
        isinstance(task, SubnetTask)
        and len(task.trials) == 1
        and task.trials[0].behaviour != "forward"  # a turn's score is not divided by a baseline
    )
    return refining if settings.refine_anneal and one_body and refining.kind == "pivot" else None


def _tolerant(
    state: EvolutionState, settings: EvolveSettings, anneal: Fitness | None
) -> Fitness | None:
    """While a turn is refined under `anneal`: that fitness at this generation's tolerance,
    from the run's start's travel (at least its own β) down to its own β by the run's
    generation `refine_every`, and held there after (a lone refining run lasts longer);
    else None."""
    if anneal is None or state.phase == 0:
        return None
    done, travel = state.strategy.generation, state.runs[-1]["start_travel_m"]
    return replace(anneal, beta=annealed_beta(anneal.beta, travel, done, settings.refine_every))


def tell(
    state: EvolutionState,
    candidates: list[np.ndarray],
    evaluations: list[Evaluation],
    settings: EvolveSettings,
    anneal: Fitness | None,
) -> None:
    """Tell CMA-ES each candidate's fitness or, while annealing, its score at this
    generation's tolerance, the start held at its own score at it (what pycma's elitism
    compares a generation's best with). The best is kept by the fitness itself either way."""
    tolerant = _tolerant(state, settings, anneal)
    if tolerant is None:
        state.strategy.tell(candidates, [e.fitness for e in evaluations])
        return
    run = state.runs[-1]
    start = {"heading_change_deg": run["start_turn_deg"], "displacement_m": run["start_travel_m"]}
    state.strategy.hold_start(tolerant.score(start))
    told = [
        tolerant.score(e.metrics) if math.isfinite(e.fitness) else e.fitness for e in evaluations
    ]
    state.strategy.tell(candidates, told)
