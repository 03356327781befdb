"""An organism's genome library: which sub-networks a replication needs, how each is
trained, and reading a directory of them (`replicate --genomes DIR`).

Names are `<behaviour>-<servos>`: `forward-2`, `forward-3`, `anticlockwise-2`,
`anticlockwise-3` for eq. 4.2's composition (`compose`), or `forward-N` and
`anticlockwise-N` per servo count (`retrain`). Clockwise is always the mirror image.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from selfrep_cli.brain.compose import GenomeLibrary, Growth
from selfrep_cli.brain.genome import Genome, check_made_for, load_genome
from selfrep_cli.brain.recipe import GenomeRecipe
from selfrep_cli.errors import UserError
from selfrep_cli.signals import fundamental_period, wave_from_dict

MAX_SERVOS = 5  # stage 4: six modules
# `genomes=evolved`: the library shipped with the package, one network per stage body,
# its turns evolved (`selfrep evolve --library` at its defaults; its summary.json beside).
EVOLVED = "evolved"
SHIPPED_LIBRARY = Path(__file__).resolve().parent.parent / "genomes" / "evolved"


@dataclass(frozen=True)
class TurnSettings:
    """How the turning sub-networks are trained (`turn.*`): the 3-servo turn holds its
    head servo at a pulse (as manoeuvre's); the 2-servo turn bends both waves by an
    offset, because a 3-module chain with a held joint does not move. The 2-servo default
    is forward's wave bent as far as the servo range allows with the training noise
    unclipped (0.4 + 0.08 + 0.02 = 0.5 rad); `python -m bench.gaits` measures the turn
    of each bend with an ideal CPG (docs/physics.md)."""

    pulse_level: float = 0.3
    steer_amplitude: float = 0.4
    steer_offset: float = 0.08

    def validate(self, servo_limit: float) -> None:
        if not 0 < self.pulse_level <= servo_limit:
            raise UserError(
                f"turn.pulse_level must be in (0, the servo range], got {self.pulse_level}"
            )


def _stage_servos(stages: int) -> range:
    """The servo counts of the bodies that scan: a body of 2 + stages modules after its
    last dock (5 servos at most: the sixth module is the one fission follows), and copies
    after fission start again at 3 modules."""
    return range(2, min(MAX_SERVOS, 2 + stages) + 1)


def subnet_names(growth: Growth, stages: int) -> list[str]:
    """Every network a run may need (`_stage_servos`)."""
    servos = _stage_servos(stages)
    if growth == Growth.retrain:
        return [f"{b}-{n}" for n in servos for b in ("forward", "anticlockwise")]
    library = GenomeLibrary(Growth.compose, {})
    return sorted({name for n in servos for name in library.needs(n)})


def bodies_using(growth: Growth, name: str, stages: int) -> tuple[int, ...]:
    """The stage bodies (modules) whose brains run the sub-network `name`: under
    composition one sub-network drives several (anticlockwise-3 turns 4 and 6 modules),
    under retraining each body has its own."""
    library = GenomeLibrary(growth, {})
    return tuple(n + 1 for n in _stage_servos(stages) if name in library.needs(n))


def check_evolved_for(genomes: dict[str, Genome], growth: Growth, stages: int) -> None:
    """Refuse a given sub-network evolved on fewer bodies than this run drives with it: an
    `evolve --library brain.growth=retrain` turn was scored on one body and would turn
    others it never met."""
    for name, genome in genomes.items():
        evolved_on = genome.training.get("evolved_on_bodies")
        if evolved_on is None:
            continue
        driven = bodies_using(growth, name, stages)
        if not set(driven) <= set(evolved_on):
            raise UserError(
                f"--genomes: {name} was evolved on {_modules(evolved_on)}, but growth="
                f"{growth.value} drives {_modules(driven)} with it; run with the growth it "
                f"was evolved for (brain.growth=retrain for a library of one sub-network per "
                f"stage body)"
            )


def _modules(bodies: Iterable[int]) -> str:
    return " and ".join(str(b) for b in bodies) + " modules"


def subnet_recipe(base: GenomeRecipe, name: str, turn: TurnSettings) -> GenomeRecipe:
    """The training set-up of one sub-network: the configured wave, for its servos."""
    behaviour, servos = name.rsplit("-", 1)
    n = int(servos)
    wave = replace(base.wave, servos=n)
    if behaviour == "anticlockwise" and n == 2:
        # A 3-module chain with a held joint does not move; both waves bent to one side
        # steer it (negative: a negative joint angle bends the front anticlockwise).
        wave = replace(wave, amplitude=turn.steer_amplitude, offset=-turn.steer_offset)
    elif behaviour == "anticlockwise":
        wave = replace(wave, pulse_servos=(0,), pulse_level=-turn.pulse_level)  # the head joint
    wave.validate()
    return replace(base, wave=wave, topology=replace(base.topology, servos=n), signal_name=name)


def check_subnet(genome: Genome, name: str, delays: int, where: str) -> None:
    """Refuse a genome that cannot be the sub-network `name`."""
    servos = int(name.rsplit("-", 1)[1])
    if genome.topology.servos != servos or genome.kind == "lrn":
        raise UserError(
            f"genome {where} is a {genome.topology.servos}-servo {genome.kind}; "
            f"{name} needs a {servos}-servo FTDNN"
        )
    if genome.topology.delays != delays:
        raise UserError(f"genome {where} has {genome.topology.delays} delays, not {delays}")
    wave = wave_from_dict(genome.signal)
    if wave.lag != 0:
        raise UserError(
            f"genome {where} was trained with lag {wave.lag:g}; sub-networks are trained in "
            f"phase (the dispatch makes the travelling wave)"
        )
    if name.startswith("forward") and wave.pulse_servos:
        raise UserError(f"genome {where} holds a pulse: {name} must be a walking network")


def load_subnets(
    directory: str | Path, names: list[str], delays: int, made_for: dict[str, Any]
) -> dict[str, Genome]:
    """The sub-networks among `names` that `directory` holds (`<name>.json`), checked
    against the run's body and tick (`made_for`)."""
    root = Path(directory)
    if not root.is_dir():
        raise UserError(f"--genomes {root} is not a directory")
    given = {}
    for name in names:
        path = root / f"{name}.json"
        if path.exists():
            genome = load_genome(path)
            check_subnet(genome, name, delays, str(path))
            check_made_for(genome, made_for, str(path))
            given[name] = genome
    if not given:
        raise UserError(f"--genomes {root} holds none of {', '.join(f'{n}.json' for n in names)}")
    return given


def plan_library(
    base: GenomeRecipe,
    turn: TurnSettings,
    growth: Growth,
    stages: int,
    given_dir: str | Path | None,
    delays: int,
    periods: dict[str, int] | None = None,
) -> tuple[dict[str, Genome], dict[str, GenomeRecipe]]:
    """The sub-networks a run needs: those given (`--genomes`), and the recipes of the
    rest (`periods`: a sub-network's own training period in ticks, under retraining).
    Retraining is compared with composition, so it needs composition's too; a composed
    brain runs its sub-networks on one period, one retrained network per body needs not."""
    growths = {growth, Growth.compose}
    names = sorted({n for g in growths for n in subnet_names(g, stages)})
    if str(given_dir) == EVOLVED:
        given = _shipped(names, growth, stages, delays, base.made_for or {})
    else:
        given = load_subnets(given_dir, names, delays, base.made_for or {}) if given_dir else {}
        check_evolved_for(given, growth, stages)
    recipes = {n: subnet_recipe(base, n, turn) for n in names if n not in given}
    for name, period in (periods or {}).items():
        if name in recipes:
            recipes[name] = replace(recipes[name], wave=replace(recipes[name].wave, period=period))
    found = {n: fundamental_period(r.wave) for n, r in recipes.items()}
    found |= {n: g.period_ticks() for n, g in given.items()}
    if growth == Growth.compose and len(set(found.values())) > 1:
        raise UserError(
            f"the sub-networks' wave periods differ ({_periods(found)}); a composed brain "
            f"runs them on one (signal.period, or --genomes of one period)"
        )
    return given, recipes


def _periods(found: dict[str, float]) -> str:
    return ", ".join(f"{n} {p:g}" for n, p in sorted(found.items()))


def composable(genomes: dict[str, Genome], stages: int) -> bool:
    """Whether composition's sub-networks among `genomes` share one period (a library
    retrained per body with its own turn periods is not composed)."""
    names = subnet_names(Growth.compose, stages)
    return len({genomes[n].period_ticks() for n in names if n in genomes}) <= 1


def _shipped(
    names: list[str], growth: Growth, stages: int, delays: int, made_for: dict[str, Any]
) -> dict[str, Genome]:
    """The shipped library, or one line saying why this run cannot use it and what to do."""
    if growth != Growth.retrain:
        raise UserError(
            f"genomes=evolved is the shipped library of one network per stage body "
            f"(brain.growth=retrain); with brain.growth={growth.value} give genomes=null "
            f"(trained for this run) or --genomes DIR"
        )
    try:
        return load_subnets(SHIPPED_LIBRARY, names, delays, made_for)
    except UserError as error:
        raise UserError(
            f"{error}; the shipped library (genomes=evolved) is for the default body and brain: "
            f"give genomes=null to train the networks for this one, or --genomes DIR from "
            f"`selfrep evolve --library` with the same settings"
        ) from None


def genome_libraries(
    genomes: dict[str, Genome], growth: Growth, stages: int
) -> dict[str, GenomeLibrary]:
    """The run's library, and composition's beside retraining (its summary compares),
    where its sub-networks share one period."""
    growths = [growth, Growth.compose] if composable(genomes, stages) else [growth]
    return {
        g: GenomeLibrary(g, {n: genomes[n] for n in subnet_names(g, stages)})
        for g in dict.fromkeys(growths)
    }


def shipped_library(stages: int = 4, delays: int = 2) -> GenomeLibrary:
    """The shipped library (genomes=evolved) as one organism's brain: what an env's agents
    run to move as `selfrep replicate`'s organisms do by default."""
    names = subnet_names(Growth.retrain, stages)
    return GenomeLibrary(Growth.retrain, _shipped(names, Growth.retrain, stages, delays, {}))
