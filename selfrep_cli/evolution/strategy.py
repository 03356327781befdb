"""CMA-ES (pycma) over a genome's flattened weights, with a random stream of its own.

pycma draws its samples from `numpy.random` unless given a `randn`; here it gets one
backed by its own seeded Generator. The stream is then part of the strategy's state, and
pickling the strategy (a checkpoint) keeps it, so a resumed run draws exactly what an
uninterrupted one would.
"""

from __future__ import annotations

import math
import warnings
from typing import Any

import numpy as np

from selfrep_cli.evolution.settings import StrategySettings
from selfrep_cli.evolution.state_data import restore, snapshot


class SeededRandn:
    """`randn(*shape)` as pycma calls it, from a private, picklable Generator."""

    def __init__(self, seed: int) -> None:
        self.rng = np.random.default_rng(seed)

    def __call__(self, *shape: int) -> np.ndarray:
        return self.rng.standard_normal(shape)


class CmaStrategy:
    """Maximises a fitness: pycma minimises, so fitnesses go in negated."""

    def __init__(self, x0: np.ndarray, settings: StrategySettings, seed: int) -> None:
        self.settings, self.seed = settings, seed
        self.x0 = np.asarray(x0, float)
        self.randn = SeededRandn(seed)
        options = {
            "popsize": settings.population,
            "randn": self.randn,
            "seed": float("nan"),  # "do nothing" to numpy.random's global state
            "verbose": -9,
            "verb_log": 0,
            "verb_disp": 0,
            "tolfun": 0,
            "tolx": 0,
            "tolstagnation": 10**9,
            "tolfunhist": 0,
            "CMA_elitist": "initial" if settings.elitist else False,
        }
        import cma  # half a second to import: only where a strategy is made

        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            self.es = cma.CMAEvolutionStrategy(np.asarray(x0, float), settings.sigma0, options)
        self.generation = 0

    def hold_start(self, fitness: float) -> None:
        """With elitism, the start x0 scored `fitness`: pycma keeps it in the recombination
        of every generation whose best is worse (it reads the start's loss from `es.f0`)."""
        if self.settings.elitist and math.isfinite(fitness):
            self.es.f0 = -fitness

    def ask(self) -> list[np.ndarray]:
        return [np.asarray(x, float) for x in self.es.ask()]

    def tell(self, candidates: list[np.ndarray], fitnesses: list[float]) -> None:
        # A failed rollout (NaN) ranks last rather than stopping the strategy.
        losses = [-f if math.isfinite(f) else math.inf for f in fitnesses]
        self.es.tell(candidates, losses)
        self.generation += 1

    @property
    def sigma(self) -> float:
        return float(self.es.sigma)

    def state(self, arrays: dict[str, np.ndarray]) -> dict[str, Any]:
        """Everything ask and tell depend on, as data (arrays go into `arrays`)."""
        return {
            "generation": self.generation,
            "randn": self.randn.rng.bit_generator.state,
            "es": snapshot(self.es, arrays),
        }

    @classmethod
    def rebuilt(
        cls,
        x0: np.ndarray,
        settings: StrategySettings,
        seed: int,
        state: dict[str, Any],
        arrays: dict[str, np.ndarray],
    ) -> CmaStrategy:
        """The strategy built afresh from its settings, with a saved `state` laid on it:
        it asks and tells exactly as the one that saved it would have."""
        strategy = cls(x0, settings, seed)
        restore(strategy.es, state["es"], arrays)
        strategy.randn.rng.bit_generator.state = state["randn"]
        strategy.generation = int(state["generation"])
        return strategy
