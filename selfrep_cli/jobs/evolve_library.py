"""`selfrep evolve --library`: replication's sub-networks, each evolved on the stage bodies
that run it (eq. 4.2's composition, or one network per body with `brain.growth=retrain`:
evolution/library.py), written as one directory that `selfrep replicate --genomes DIR`
reads.

It trains the starting sub-networks as replicate trains them (or takes `--genomes DIR`),
measures every stage body (3 to 6 modules) walking and turning with them, evolves the
sub-networks in turn, each candidate scored on its bodies by its worst, and measures every
stage body again with the evolved library.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from omegaconf import DictConfig, OmegaConf

from selfrep_cli.analysis.library import library_table, print_library_report
from selfrep_cli.behaviour import rollout, stage_spec, turn_spec
from selfrep_cli.behaviour.manoeuvres import turn_plan
from selfrep_cli.brain import Genome, GenomeLibrary, GenomeRecipe
from selfrep_cli.brain.compose import Growth
from selfrep_cli.brain.library import TurnSettings, plan_library
from selfrep_cli.config.library_strategy import LibraryStrategy, parse_strategy
from selfrep_cli.config.parse import (
    chain_genotype,
    check_genome_attempts,
    made_for,
    parse_controller,
    parse_recipe,
    parse_world,
    refuse_what_the_behaviour_sets,
)
from selfrep_cli.config.values import from_config, require_valid_numbers
from selfrep_cli.errors import UserError
from selfrep_cli.evolution.checkpoint import fresh_state
from selfrep_cli.evolution.goals import library_goal
from selfrep_cli.evolution.library import SubnetTask, Trial, evolution_order
from selfrep_cli.evolution.loop import evolve
from selfrep_cli.evolution.strategy import CmaStrategy
from selfrep_cli.jobs.run import start_run
from selfrep_cli.record import RunLog
from selfrep_cli.record.channels import EvolveGeneration
from selfrep_cli.record.files import write_summary
from selfrep_cli.record.metadata import run_metadata
from selfrep_cli.world import World

COMMAND = "evolve-library"
STAGES = 4
STAGE_BODIES = tuple(range(3, 3 + STAGES))  # 3 to 6 modules


@dataclass(frozen=True)
class LibraryParts:
    cfg: DictConfig
    given: dict[str, Genome]
    recipes: dict[str, GenomeRecipe]
    strategy: LibraryStrategy  # each sub-network's settings and fitness
    tick_steps: int
    growth: Growth
    order: dict[str, tuple[int, ...]]  # sub-network → the stage bodies it is scored on


def parse(cfg: DictConfig) -> LibraryParts:
    """Validate everything before any work; UserError names the bad value."""
    require_valid_numbers(cfg)
    refuse_what_the_behaviour_sets(cfg.signal)
    start = chain_genotype(cfg, 3)
    physics, _ = parse_world(cfg)
    controller, tick_steps = parse_controller(cfg, physics)
    if not 10 <= cfg.iterations <= 10_000:
        raise UserError(f"iterations must be 10 to 10000, got {cfg.iterations}")
    check_genome_attempts(cfg.genome_attempts)
    growth = Growth(cfg.brain.growth)
    strategy = parse_strategy(cfg, growth, STAGE_BODIES)
    behaviours = list(cfg.behaviours)
    if not behaviours or not set(behaviours) <= {"forward", "anticlockwise"}:
        raise UserError(
            f"behaviours must list forward and/or anticlockwise (clockwise is the mirror), "
            f"got {behaviours}"
        )
    turn = from_config(TurnSettings, cfg.turn)
    turn.validate(start.edges[0].servo.upper)
    base = replace(parse_recipe(cfg), seed=cfg.seed, made_for=made_for(start, controller.tick))
    periods = {f"anticlockwise-{m - 1}": p for m, p in strategy.turn_periods.items()}
    given, recipes = plan_library(
        base, turn, growth, STAGES, cfg.genomes, cfg.brain.delays, periods
    )
    order = evolution_order(growth, STAGES, behaviours)
    for name in sorted(set(periods) & set(order) & set(given)):  # evolved from a given start
        if given[name].period_ticks() != periods[name]:
            raise UserError(
                f"--genomes holds {name} on a {given[name].period_ticks():g}-tick wave; "
                f"body_turns asks {periods[name]} ticks (body_turns=[] keeps the given wave)"
            )
    turn_order = strategy.turn_order
    for name, genome in given.items():  # a kept turn is replayed in the order it was scored in
        recorded, servos = genome.training.get("turn_order", "forward"), genome.topology.servos
        kept = name.startswith("anticlockwise") and name not in order
        if kept and turn_plan(servos, recorded).order != turn_plan(servos, turn_order).order:
            raise UserError(
                f"--genomes: {name} was evolved with turn_order={recorded}; give "
                f"turn_order={recorded} (or train it anew: genomes=null)"
            )
    return LibraryParts(
        cfg,
        given,
        recipes,
        strategy,
        tick_steps,
        growth,
        order,
    )


def _trial(parts: LibraryParts, modules: int, behaviour: str, baseline: float) -> Trial:
    cfg = parts.cfg
    physics, friction = parse_world(cfg)
    spec = stage_spec(
        lambda n: chain_genotype(cfg, n),
        modules,
        physics,
        friction,
        cfg.controller.lag_periods,
        parts.tick_steps,
        cfg.iterations,
    )
    if behaviour != "forward":
        spec = turn_spec(spec, parts.strategy.turn_order)
    return Trial(modules, behaviour, spec, max(baseline, 1e-6))


def measure_stages(parts: LibraryParts, library: GenomeLibrary) -> list[dict[str, Any]]:
    """Every stage body walking and turning with `library`: distance, drift, turn, travel,
    and how long a full scan (360°) takes at that turn."""
    rows = []
    physics, friction = parse_world(parts.cfg)
    with World(physics, friction) as world:
        for modules in STAGE_BODIES:
            brains = library.brains(modules - 1)
            walk, turn = (
                rollout(_trial(parts, modules, b, 1.0).spec, brains[b], world=world).metrics
                for b in ("forward", "anticlockwise")
            )
            degrees = turn["heading_change_per_100_iterations_deg"]
            rows.append(
                {
                    "modules": modules,
                    "forward_per_100_iterations_m": walk["progress_per_100_iterations_m"],
                    "forward_drift_m": walk["lateral_drift_m"],
                    "turn_per_100_iterations_deg": degrees,
                    "turn_com_travel_per_100_iterations_m": turn[
                        "displacement_per_100_iterations_m"
                    ],
                    "scan_360_s": 360.0 / degrees * 100 * parts.tick_steps * physics.dt
                    if degrees > 0
                    else None,
                }
            )
    return rows


def _evolve_one(
    parts: LibraryParts, name: str, library: GenomeLibrary, before: list[dict], run_dir: Path, log
) -> Genome:
    cfg = parts.cfg
    behaviour = "forward" if name.startswith("forward") else "anticlockwise"
    recipe = parts.strategy.for_subnet(name, parts.order[name])
    fitnesses = recipe.fitnesses(behaviour)
    baseline = {r["modules"]: r["forward_per_100_iterations_m"] for r in before}
    trials = tuple(
        _trial(parts, m, behaviour, baseline[m] if behaviour == "forward" else 1.0)
        for m in parts.order[name]
    )
    task = SubnetTask(name, library, trials, fitnesses)
    start = task.start
    settings = recipe.settings
    state = fresh_state(cfg, start, [], CmaStrategy(start.flat_weights(), settings, cfg.seed))
    folder = run_dir / name
    folder.mkdir(exist_ok=True)
    topic = f"/evolve/{name}/generation"
    log.json_channel(topic, EvolveGeneration)
    evolve(state, task, settings, folder, lambda r: log.log(topic, EvolveGeneration(**r), 0))
    training = {
        **start.training,
        "evolved_on_bodies": list(parts.order[name]),
        "fitness": state.best.fitness,
    }
    return start.with_flat_weights(state.best.weights, training)


def main(cfg: DictConfig) -> dict[str, Any]:
    """The Hydra task of `selfrep evolve --library`."""
    from selfrep_cli.brain import train_subnets  # torch: only to train the starting ones

    run_dir, parts = start_run(parse, cfg)
    clock, timing = time.perf_counter(), {}
    with RunLog(run_dir / "log.mcap", run_metadata(COMMAND, cfg, cfg.seed)) as log:
        cache = Path(cfg.cache_dir) if cfg.cache_dir else None
        trained, attempts, sources = train_subnets(parts.recipes, cfg.genome_attempts, cache)
        start = GenomeLibrary(parts.growth, {**parts.given, **trained})
        timing["training_s"] = time.perf_counter() - clock
        clock = time.perf_counter()
        before = measure_stages(parts, start)
        library = start
        for name in parts.order:
            evolved = _evolve_one(parts, name, library, before, run_dir, log)
            library = GenomeLibrary(parts.growth, {**library.genomes, name: evolved})
        after = measure_stages(parts, library)
        timing["evolution_s"] = time.perf_counter() - clock
    folder = run_dir / "library"
    folder.mkdir()
    for name, genome in sorted(library.genomes.items()):
        if name.startswith("anticlockwise"):  # replayed in the dispatch it was scored in
            genome = replace(
                genome, training={**genome.training, "turn_order": parts.strategy.turn_order}
            )
        genome.save(folder / f"{name}.json")
    stages = [
        {"modules": b["modules"], "trained": b, "evolved": a}
        for b, a in zip(before, after, strict=True)
    ]
    goal = library_goal(stages)
    summary = {
        "command": COMMAND,
        "library": str(folder),
        "growth": parts.growth.value,
        "turn_order": parts.strategy.turn_order,
        "body_turns": OmegaConf.to_container(parts.cfg.body_turns)
        if parts.strategy.body_turns
        else [],
        "stages": stages,
        "goal": goal,
        "sub_networks": {n: {"attempts": a} for n, a in attempts.items()},
        "artefacts": sources,
        "timing": timing,
        "run_directory": str(run_dir),
    }
    write_summary(run_dir, summary)
    (run_dir / "stages.md").write_text(library_table(summary))
    print_library_report(summary)
    return summary
