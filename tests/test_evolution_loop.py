"""The evolution loop on a made-up fitness: where every exploring step breaks the start
(scores below it), refining searches around the start with a smaller step; where exploring
finds better, refining keeps its own step."""

from __future__ import annotations

import math

import numpy as np

from selfrep_cli.evolution.backends import Evaluation
from selfrep_cli.evolution.checkpoint import Best, EvolutionState
from selfrep_cli.evolution.loop import run_generations
from selfrep_cli.evolution.settings import EvolveSettings
from selfrep_cli.evolution.strategy import CmaStrategy

WEIGHTS = 6
METRICS = {"progress_along_heading_m": 0.0, "heading_change_deg": 0.0, "displacement_m": 0.0}


class _Start:
    def flat_weights(self) -> np.ndarray:
        return np.zeros(WEIGHTS)


class _KnifeEdge:
    """1 at the start; a candidate farther than `edge` from it breaks (0), a nearer one
    improves on it the nearer it is to a point `edge / 2` along the first weight."""

    workers = 1

    def __init__(self, edge: float) -> None:
        self.edge = edge

    def evaluate(self, candidates: list[np.ndarray], phase: int = 0) -> list[Evaluation]:
        goal = np.zeros(WEIGHTS)
        goal[0] = self.edge / 2
        out = []
        for x in candidates:
            if np.linalg.norm(x) > self.edge:
                out.append(Evaluation(0.0, METRICS))
            else:
                out.append(Evaluation(1.0 + self.edge - np.linalg.norm(x - goal), METRICS))
        return out

    def close(self) -> None:
        pass


def _evolve(edge: float, settings: EvolveSettings) -> EvolutionState:
    start = _Start()
    unscored = Best(start.flat_weights(), math.nan, {}, 0)
    strategy = CmaStrategy(start.flat_weights(), settings, seed=3)
    state = EvolutionState("", start, [], unscored, strategy, unscored)  # type: ignore[arg-type]
    run_generations(state, _KnifeEdge(edge), settings, lambda record: None)
    return state


SETTINGS = EvolveSettings(
    population=6,
    sigma0=0.1,
    generations=6,
    restarts=3,
    refine_generations=4,
    refine_sigma0=0.05,
    backend="serial",
)


def test_a_start_that_every_exploring_step_breaks_is_refined_with_a_smaller_step():
    # Six weights at σ 0.1: a candidate lies about 0.25 from the start, past the edge;
    # at σ 0.01, about 0.025, within it.
    state = _evolve(0.05, SETTINGS)
    sigmas = [r["sigma"] for r in state.history]
    exploring, refining = sigmas[: SETTINGS.generations], sigmas[SETTINGS.generations :]
    assert all(r["best_so_far"] == state.start_evaluation.fitness for r in state.history[:6])
    assert min(exploring) > 0.05, "exploring keeps its step"
    assert max(refining) < 0.2 * SETTINGS.refine_sigma0
    assert state.best.generation > SETTINGS.generations, "the smaller step beat the start"


def test_a_start_that_exploring_improves_is_refined_at_the_refining_step():
    state = _evolve(10.0, SETTINGS)  # no edge within reach: exploring improves
    refining = [r["sigma"] for r in state.history[SETTINGS.generations :]]
    assert min(refining) > 0.5 * SETTINGS.refine_sigma0
