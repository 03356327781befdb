"""CMA-ES (pycma) over a genome's flattened weights, with a random stream of its own.

pycma draws its samples from `numpy.random` unless given a `randn`; here it gets one
backed by its own seeded Generator. The stream is then part of the strategy's state, and
pickling the strategy (a checkpoint) keeps it, so a resumed run draws exactly what an
uninterrupted one would.
"""

from __future__ import annotations

import math
import pickle
import warnings

import numpy as np

from selfrep_cli.evolution.settings import StrategySettings


class SeededRandn:
    """`randn(*shape)` as pycma calls it, from a private, picklable Generator."""

    def __init__(self, seed: int) -> None:
        self.rng = np.random.default_rng(seed)

    def __call__(self, *shape: int) -> np.ndarray:
        return self.rng.standard_normal(shape)


class CmaStrategy:
    """Maximises a fitness: pycma minimises, so fitnesses go in negated."""

    def __init__(self, x0: np.ndarray, settings: StrategySettings, seed: int) -> None:
        options = {
            "popsize": settings.population,
            "randn": SeededRandn(seed),
            "seed": float("nan"),  # "do nothing" to numpy.random's global state
            "verbose": -9,
            "verb_log": 0,
            "verb_disp": 0,
            "tolfun": 0,
            "tolx": 0,
            "tolstagnation": 10**9,
            "tolfunhist": 0,
        }
        import cma  # half a second to import: only where a strategy is made

        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            self.es = cma.CMAEvolutionStrategy(np.asarray(x0, float), settings.sigma0, options)
        self.generation = 0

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

    def to_bytes(self) -> bytes:
        return pickle.dumps(self)

    @staticmethod
    def from_bytes(data: bytes) -> CmaStrategy:
        strategy = pickle.loads(data)
        if not isinstance(strategy, CmaStrategy):
            raise ValueError("not a pickled CmaStrategy")
        return strategy
