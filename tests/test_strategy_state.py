"""A strategy written as data and read back asks and tells exactly as the one that wrote
it, at every generation: the resume guarantee that the kill -9 test samples by chance."""

from __future__ import annotations

import io
import json

import numpy as np
import pytest

from selfrep_cli.evolution.settings import StrategySettings
from selfrep_cli.evolution.strategy import CmaStrategy

TARGET = np.linspace(-1.0, 1.0, 12)


def fitness(x: np.ndarray) -> float:
    return -float(np.sum((x - TARGET) ** 2))


def generation(strategy: CmaStrategy) -> list[np.ndarray]:
    candidates = strategy.ask()
    strategy.tell(candidates, [fitness(x) for x in candidates])
    return candidates


def written_and_read(strategy: CmaStrategy) -> CmaStrategy:
    """Through the checkpoint's own formats: JSON for the state, npz for its arrays."""
    arrays: dict[str, np.ndarray] = {}
    state = json.loads(json.dumps(strategy.state(arrays)))
    buffer = io.BytesIO()
    np.savez(buffer, **arrays)
    buffer.seek(0)
    with np.load(buffer, allow_pickle=False) as saved:
        read = {k: saved[k] for k in saved.files}
    return CmaStrategy.rebuilt(strategy.x0, strategy.settings, strategy.seed, state, read)


# Population 4 turns on pycma's selective mirrors (a `range` in its state); 10 does not.
# Elitism adds the start's loss (`es.f0`) to the state: the start (fitness −1.2, better than
# most early candidates) joins the recombination where a generation is worse.
@pytest.mark.parametrize("population, elitist", [(4, False), (10, False), (10, True)])
def test_a_strategy_read_back_at_any_generation_continues_bit_for_bit(population, elitist):
    settings = StrategySettings(population=population, sigma0=0.3, generations=20, elitist=elitist)
    for written_at in range(8):
        original = CmaStrategy(np.zeros(TARGET.size) + 0.5 * TARGET, settings, seed=5)
        original.hold_start(fitness(original.x0))
        for _ in range(written_at):
            generation(original)
        copy = written_and_read(original)
        for later in range(6):
            a, b = generation(original), generation(copy)
            assert all(np.array_equal(x, y) for x, y in zip(a, b, strict=True)), (
                f"candidates differ {later + 1} generations after a copy at {written_at}"
            )
            assert original.sigma == copy.sigma


def test_arrays_the_strategy_shares_stay_shared_when_read_back():
    """pycma's sampler and strategy hold one covariance matrix and update it in place."""
    strategy = CmaStrategy(np.zeros(TARGET.size), StrategySettings(10, 0.3, 20), seed=1)
    for _ in range(3):
        generation(strategy)
    assert strategy.es.C is strategy.es.sm.C
    copy = written_and_read(strategy)
    assert copy.es.C is copy.es.sm.C
    assert np.shares_memory(copy.es.dC, copy.es.C)
