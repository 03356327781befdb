"""Evolving replication's genome library: each sub-network scored on the stage bodies that
run it.

Under composition (eq. 4.2, brain/library.py) the library holds forward-2, forward-3,
anticlockwise-2 and anticlockwise-3; clockwise is the mirror of anticlockwise. A body of N
servos runs `plan_parts(N)` of them: 3 modules forward-2, 4 forward-3, 5 two forward-2, 6
forward-3 and forward-2; a turn puts the turning sub-network at the head. So a candidate
for one sub-network is scored on every stage body it appears in, the others held as they
are:

    forward-2        walks of 3, 5 and 6 modules
    forward-3        walks of 4 and 6 modules
    anticlockwise-2  turns of 3 and 5 modules (forward-2 behind it on 5)
    anticlockwise-3  turns of 4 and 6 modules (forward-2 behind it on 6)

and its score is its worst body's: a walk's fitness as a share of the trained library's on
that body (so a 3-module walk counts as much as a 6-module one), a turn's fitness as it is.
Under retraining (`brain.growth=retrain`) every stage body has its own forward-N and
anticlockwise-N, each scored on its body alone, so no body's turn is traded for another's.
The walks are evolved first, so that composed turns are scored with the evolved walks
behind them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from selfrep_cli.behaviour import RolloutSpec, rollout
from selfrep_cli.brain import Genome, GenomeLibrary
from selfrep_cli.brain.compose import Growth
from selfrep_cli.brain.library import bodies_using, subnet_names
from selfrep_cli.evolution.backends import Evaluation
from selfrep_cli.evolution.fitness import Fitness
from selfrep_cli.world import World


def evolution_order(
    growth: Growth, stages: int, behaviours: list[str]
) -> dict[str, tuple[int, ...]]:
    """The sub-networks of `behaviours` in the order they are evolved, walks first, each
    with the stage bodies (modules) it is scored on."""
    names = [n for n in subnet_names(growth, stages) if n.rsplit("-", 1)[0] in behaviours]
    ordered = sorted(names, key=lambda n: (not n.startswith("forward"), n))
    return {n: bodies_using(growth, n, stages) for n in ordered}


@dataclass(frozen=True)
class Trial:
    """One stage body a sub-network is scored on."""

    modules: int
    behaviour: str  # forward | anticlockwise
    spec: RolloutSpec
    baseline: float  # a walk's score with the trained library (a turn's: 1)


@dataclass(frozen=True)
class SubnetTask:
    """CMA-ES candidates for one sub-network, each scored on every stage body that
    composes it, the rest of the library held; the fitness per phase (explore, refine)."""

    name: str
    library: GenomeLibrary
    trials: tuple[Trial, ...]
    fitnesses: tuple[Fitness, ...]

    @property
    def spec(self) -> RolloutSpec:
        return self.trials[0].spec

    @property
    def start(self) -> Genome:
        return self.library.genomes[self.name]

    def with_weights(self, weights: np.ndarray) -> GenomeLibrary:
        genome = self.start.with_flat_weights(weights, self.start.training)
        return GenomeLibrary(self.library.growth, {**self.library.genomes, self.name: genome})

    def measure(self, library: GenomeLibrary, world: World) -> list[dict[str, float]]:
        """Each trial's locomotion metrics with `library`."""
        rows = []
        for trial in self.trials:
            brain = library.brains(trial.modules - 1)[trial.behaviour]
            rows.append(rollout(trial.spec, brain, world=world).metrics)
        return rows

    def evaluate(self, world: World, weights: np.ndarray, phase: int = 0) -> Evaluation:
        metrics = self.measure(self.with_weights(weights), world)
        fitness = self.fitnesses[phase]
        scores = [fitness.score(m) / t.baseline for m, t in zip(metrics, self.trials, strict=True)]
        worst = int(np.argmin(scores))
        return Evaluation(float(scores[worst]), metrics[worst])
