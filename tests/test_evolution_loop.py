"""The evolution loop's restarts, on a made-up fitness: where every step of the first size
breaks the start (scores below it), the next strategy steps smaller, and refining steps no
larger than the exploring that found the best."""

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


def test_a_start_that_every_step_breaks_is_explored_again_with_a_smaller_step():
    settings = EvolveSettings(
        population=6,
        sigma0=0.1,
        generations=6,
        restarts=3,
        refine_generations=2,
        refine_sigma0=0.05,
        backend="serial",
    )
    # Six weights at σ 0.1: a candidate lies about 0.25 from the start, past the edge.
    state = _evolve(0.02, settings)
    assert state.best.generation > 0, "the smaller steps found what beats the start"
    sigmas = [r["sigma"] for r in state.history]
    exploring = sigmas[: settings.generations]
    assert max(exploring[4:]) < 0.2 * min(exploring[:2])
    assert max(sigmas[settings.generations :]) < settings.refine_sigma0 / 2


def test_a_start_that_the_first_step_improves_keeps_that_step():
    settings = EvolveSettings(
        population=6,
        sigma0=0.1,
        generations=6,
        restarts=3,
        refine_generations=2,
        refine_sigma0=0.05,
        backend="serial",
    )
    state = _evolve(10.0, settings)  # no edge within reach: the first strategy improves
    sigmas = [r["sigma"] for r in state.history]
    assert min(sigmas[: settings.generations]) > 0.05
    assert max(sigmas[settings.generations :]) > 0.03  # refining at its own σ0
