"""What `selfrep evolve` is asked to do (`evolve.*`): the strategy, where evolution starts,
and where its candidates are scored."""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import StrEnum

from selfrep_cli.errors import UserError
from selfrep_cli.evolution.backends import Backend, default_workers, require_ray
from selfrep_cli.evolution.fitness import Fitness


@dataclass(frozen=True)
class StrategySettings:
    """CMA-ES over the genome's weights (pycma): the population per generation and the
    initial step size σ0, in weight units (small: "bounded stochasticity" around a
    trained genome; from scratch a larger σ0 makes sense)."""

    population: int = 10
    sigma0: float = 0.1
    generations: int = 30
    # pycma's initial elitism (`CMA_elitist='initial'`): while a generation's best is worse
    # than the run's start, the start joins the recombination, so the mean stays by a start
    # every step breaks instead of walking off it toward the least bad of broken candidates
    # (docs/evolution.md, "A start on a knife edge").
    elitist: bool = False

    def validate(self) -> None:
        if not 2 <= self.population <= 10_000:
            raise UserError(f"evolve.population must be 2 to 10000, got {self.population}")
        if not (math.isfinite(self.sigma0) and self.sigma0 > 0):
            raise UserError(f"evolve.sigma0 must be a positive number, got {self.sigma0}")
        if not 1 <= self.generations <= 100_000:
            raise UserError(f"evolve.generations must be 1 to 100000, got {self.generations}")


class Start(StrEnum):
    """trained: from --genome or a genome trained first; scratch: the initial weights."""

    trained = "trained"
    scratch = "scratch"


@dataclass(frozen=True)
class EvolveSettings(StrategySettings):
    # 60 exploring generations in 6 shares of 10: over seeds 0-4 a walk often first beats its
    # start only in a late share (its third to sixth), and a turn that ends far short of its
    # goal after three shares reaches it in a later one (docs/experiments-earlier.md,
    # "Six shares").
    generations: int = 60
    # The exploring generations are split between this many CMA-ES runs, each from the
    # starting genome with a seed of its own: the best of them is refined.
    restarts: int = 6
    # An exploring run none of whose candidates has beaten the start after this many
    # generations has stalled at its start: the rest of its share of the generations goes
    # to a run with a smaller step (0, the default: never). The runs that begin each share
    # keep their seeds and step, so a seed that never stalls evolves as it did without this
    # rule. pycma's own stopping tests (tolfun, tolx, stagnation) judge convergence and
    # none fires in a run this short, so this test is ours. Off by default: at 3, over the
    # walks at seeds 0-4 it met the same goals, further at 2 seeds and less far at 2 (a
    # walk's first share often gains only after its third generation; docs/experiments.md).
    stall_generations: int = 0
    # A run after a stalled one takes its σ0 times `stall_sigma_factor` and its population
    # times `stall_population_factor`: BIPOP's small-step regime by default
    # (docs/evolution.md, "A start on a knife edge"); IPOP's larger population is
    # `stall_population_factor=2`.
    stall_sigma_factor: float = 0.2
    stall_population_factor: float = 1.0
    # A share of the exploring generations that ends without any candidate beating its
    # start hands the rest of exploring to a genome trained anew (the next training seed
    # whose network holds its wave), at most this many times (0: never), once the start has
    # stalled `fresh_start_after` shares. The goal's ratio is then to the new start's
    # distance; each run's record in the summary names its start's training seed and
    # fitness (docs/evolution.md).
    fresh_starts: int = 1
    # How many shares in a row a start must end without a gain before a fresh start takes
    # over: 1 judges a start by one share, but over the walks starts that first gained in
    # their third or fourth share went far (docs/experiments.md), so 4 spares them. A run
    # of fewer shares never takes one.
    fresh_start_after: int = 4
    # A last CMA-ES, from the best of the exploring ones, under the refining fitness
    # (`fitness.refine_kind`) with its own step size; 0 generations: none.
    refine_generations: int = 30
    refine_sigma0: float = 0.05
    # Refining's generations are split between this many CMA-ES runs, each from one of the
    # exploring runs' bests, best first (under the exploring fitness), and the best under
    # the refining fitness is kept: a turn's best explored candidate may refine only into a
    # local optimum while the next run's best refines onto the spot (anticlockwise seed 3:
    # 63.67° from one, 297.89° from two; docs/experiments-previous.md, "Two refining runs").
    refine_starts: int = 2
    # Turns refined under `pivot`: each refining run's travel tolerance β starts at its
    # start's own travel and shrinks geometrically to the refining β by the run's
    # `refine_every`-th generation (its last, unless it is the lone refining run), held
    # after (evolution/anneal.py), so an arc is pulled onto the spot in steps instead of
    # scoring near nothing from the first generation; the best is kept under the refining
    # β itself (docs/experiments-previous.md, "Refining that tightens"). Off: every refining
    # generation ranks at the refining β.
    refine_anneal: bool = True
    # Where no exploring candidate beat the start (every step of σ0 broke its gait),
    # refining searches around the start with σ0 times this instead (docs/evolution.md,
    # "A start on a knife edge").
    stuck_shrink: float = 0.1
    start: Start = Start.trained
    backend: Backend = Backend.local
    # Worker processes (local) or Ray workers; null = the cores this process may use.
    workers: int | None = None
    # A running Ray cluster to join (host:port or ray://host:port); null = start Ray here.
    ray_address: str | None = None

    def final(self, fitnesses: tuple[Fitness, Fitness]) -> Fitness:
        """Of (exploring, refining), the fitness the evolved genome is finally scored by."""
        return fitnesses[1] if self.refine_generations else fitnesses[0]

    @property
    def total_generations(self) -> int:
        return self.generations + self.refine_generations

    def refine(self, stuck: bool = False) -> StrategySettings:
        """The refining strategy; `stuck`: exploring never beat the start."""
        sigma0 = self.sigma0 * self.stuck_shrink if stuck else self.refine_sigma0
        return StrategySettings(self.population, sigma0, self.refine_generations, self.elitist)

    @property
    def worker_count(self) -> int:
        if self.backend == Backend.serial:
            return 1
        return default_workers() if self.workers is None else self.workers

    @property
    def refine_every(self) -> int:
        """Refining generations per refining run (the last takes what is left over)."""
        return max(1, self.refine_generations // self.refine_starts)

    @property
    def restart_every(self) -> int:
        """Exploring generations per restart (the last takes what is left over)."""
        return max(1, self.generations // self.restarts)

    def validate(self) -> None:
        super().validate()
        if not 1 <= self.restarts <= self.generations:
            raise UserError(
                f"evolve.restarts must be 1 to evolve.generations ({self.generations}), "
                f"got {self.restarts}"
            )
        if not 0 <= self.stall_generations <= 100_000:
            raise UserError(
                f"evolve.stall_generations must be 0 to 100000, got {self.stall_generations}"
            )
        if not 0 <= self.fresh_starts <= 100:
            raise UserError(f"evolve.fresh_starts must be 0 to 100, got {self.fresh_starts}")
        if not 1 <= self.fresh_start_after <= 100:
            raise UserError(
                f"evolve.fresh_start_after must be 1 to 100, got {self.fresh_start_after}"
            )
        if not (math.isfinite(self.stall_sigma_factor) and 0 < self.stall_sigma_factor <= 1):
            raise UserError(
                f"evolve.stall_sigma_factor must be in (0, 1], got {self.stall_sigma_factor}"
            )
        if not (
            math.isfinite(self.stall_population_factor) and 1 <= self.stall_population_factor <= 10
        ):
            raise UserError(
                "evolve.stall_population_factor must be 1 to 10, "
                f"got {self.stall_population_factor}"
            )
        if not (math.isfinite(self.stuck_shrink) and 0 < self.stuck_shrink <= 1):
            raise UserError(f"evolve.stuck_shrink must be in (0, 1], got {self.stuck_shrink}")
        if not 0 <= self.refine_generations <= 100_000:
            raise UserError(
                f"evolve.refine_generations must be 0 to 100000, got {self.refine_generations}"
            )
        if not 1 <= self.refine_starts <= 100:
            raise UserError(f"evolve.refine_starts must be 1 to 100, got {self.refine_starts}")
        if not (math.isfinite(self.refine_sigma0) and self.refine_sigma0 > 0):
            raise UserError(
                f"evolve.refine_sigma0 must be a positive number, got {self.refine_sigma0}"
            )
        if not 1 <= self.worker_count <= 1024:
            raise UserError(f"evolve.workers must be 1 to 1024, got {self.workers}")
        if self.ray_address is not None and self.backend != Backend.ray:
            raise UserError("evolve.ray_address joins a Ray cluster: it needs evolve.backend=ray")
        if self.backend == Backend.ray:
            require_ray(self.ray_address)
