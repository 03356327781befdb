"""How `selfrep evolve --library` evolves each sub-network: one strategy and fitness for the
walks (`evolve`, `fitness`), the turns' fitness (`turn_fitness`), and under retraining the
turns' dispatch (`turn_order`) and, for named stage bodies, a turn evolved otherwise
(`body_turns`: each entry's `evolve` and `turn_fitness` merged over those, and its own
training `period` in ticks), because no one recipe turns every body fastest on the spot
(docs/evolution.md, "One recipe per body")."""

from __future__ import annotations

from dataclasses import dataclass, field

from omegaconf import DictConfig, OmegaConf
from omegaconf.errors import OmegaConfBaseException

from selfrep_cli.brain.compose import Growth
from selfrep_cli.config.values import from_config
from selfrep_cli.errors import UserError
from selfrep_cli.evolution.fitness import Fitness, FitnessSettings
from selfrep_cli.evolution.settings import EvolveSettings

ENTRY_KEYS = ("evolve", "turn_fitness")
# A turn's own training period: at least the shortest wave the delay line and the tick
# resolve well, at most the default's twice.
PERIOD_TICKS = (4, 48)


@dataclass(frozen=True)
class Recipe:
    """The strategy and the fitness (both phases) one sub-network is evolved with."""

    settings: EvolveSettings
    fitness: FitnessSettings

    def fitnesses(self, behaviour: str) -> tuple[Fitness, Fitness]:
        """(exploring, refining), resolved for `behaviour`."""
        f = self.fitness
        return (
            Fitness.for_behaviour(f.kind, behaviour, f.alpha, f.beta),
            Fitness.for_behaviour(f.refine_kind, behaviour, f.alpha, f.refine_beta, True),
        )


@dataclass(frozen=True)
class LibraryStrategy:
    walks: Recipe
    turns: Recipe
    body_turns: dict[int, Recipe] = field(default_factory=dict)  # modules → the turn's recipe
    turn_order: str = "forward"  # the turns' dispatch (TurnOrder), recorded in each turn
    # modules → the period (ticks) its turn is trained on, where not the signal's
    turn_periods: dict[int, int] = field(default_factory=dict)

    def for_subnet(self, name: str, bodies: tuple[int, ...]) -> Recipe:
        """The recipe of sub-network `name`, scored on `bodies` (one, under retraining)."""
        if name.startswith("forward"):
            return self.walks
        return self.body_turns.get(bodies[0], self.turns) if len(bodies) == 1 else self.turns


def _recipe(evolve: DictConfig, fitness: DictConfig, behaviour: str) -> Recipe:
    settings = from_config(EvolveSettings, evolve)
    settings.validate()
    if settings.fresh_starts:  # a library's sub-networks start from replicate's training
        raise UserError("evolve.fresh_starts applies to `selfrep evolve`, not to --library")
    recipe = Recipe(settings, from_config(FitnessSettings, fitness))
    recipe.fitnesses(behaviour)  # refuses a kind that cannot score the behaviour
    return recipe


def parse_strategy(cfg: DictConfig, growth: Growth, bodies: tuple[int, ...]) -> LibraryStrategy:
    """Validate the strategies before any work; UserError names the bad value."""
    walks = _recipe(cfg.evolve, cfg.fitness, "forward")
    turns = _recipe(cfg.evolve, cfg.turn_fitness, "anticlockwise")
    body_turns, turn_periods = {}, {}
    for n, entry in enumerate(cfg.body_turns or []):
        where = f"body_turns[{n}]"
        if not isinstance(entry, DictConfig) or set(entry) - {"modules", "period", *ENTRY_KEYS}:
            raise UserError(
                f"{where} may set modules, period, {' and '.join(ENTRY_KEYS)}, got {entry}"
            )
        modules = entry.get("modules")
        if type(modules) is not int or modules not in bodies or modules in body_turns:
            raise UserError(
                f"{where}.modules must be a stage body ({', '.join(map(str, bodies))}) named "
                f"once, got {modules}"
            )
        for key in ENTRY_KEYS:
            if entry.get(key) is not None and not isinstance(entry.get(key), DictConfig):
                raise UserError(
                    f"{where}.{key} must be a mapping of its settings, got {entry[key]}"
                )
        period = entry.get("period")
        if period is not None:
            low, high = PERIOD_TICKS
            if type(period) is not int or not low <= period <= high:
                raise UserError(f"{where}.period must be {low} to {high} ticks, got {period}")
            turn_periods[modules] = period
        try:
            evolve = OmegaConf.merge(cfg.evolve, entry.get("evolve") or {})
            fitness = OmegaConf.merge(cfg.turn_fitness, entry.get("turn_fitness") or {})
            body_turns[modules] = _recipe(evolve, fitness, "anticlockwise")
        except (OmegaConfBaseException, UserError) as error:
            raise UserError(f"{where}: {error}".splitlines()[0]) from None
    # A composed turn's sub-network turns several bodies, so under composition one recipe,
    # one period and forward's order serve them all.
    if growth != Growth.retrain:
        return LibraryStrategy(walks, turns)
    return LibraryStrategy(walks, turns, body_turns, str(cfg.turn_order), turn_periods)
