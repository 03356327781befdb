"""`selfrep replicate`: a 3-module organism sees spare modules, homes, docks, grows to 6
modules and splits into two copies that carry its genome (thesis §4.2, stages 1–4).

The job composes the rooms: it parses its config once into typed parts, trains (or loads)
the eye's classifier and the sub-networks, builds the replication scene, runs it until every
organism rests, logs it for Foxglove, and measures each stage's gait (the fig. 5.6 analogue).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from omegaconf import DictConfig

from selfrep_cli.analysis.replication import (
    print_replication_report,
    replication_figures,
    replication_outcome,
    scans_by_stage,
)
from selfrep_cli.behaviour import Scene, Watcher
from selfrep_cli.behaviour.eyes import Sensing, build_eye, oracle_for
from selfrep_cli.behaviour.gyro import GyroSpec
from selfrep_cli.behaviour.policy import ReplicationSettings
from selfrep_cli.behaviour.replication import ReplicationSetup, replication_scene
from selfrep_cli.behaviour.rollout import stage_walks, turn_rates
from selfrep_cli.body.genotype import Chain
from selfrep_cli.brain import Genome, GenomeLibrary, GenomeRecipe
from selfrep_cli.brain.compose import Growth
from selfrep_cli.brain.library import TurnSettings, genome_libraries, plan_library
from selfrep_cli.config.parse import (
    check_genome_attempts,
    made_for,
    parse_chain,
    parse_controller,
    parse_eye,
    parse_recipe,
    parse_record,
    parse_world,
    refuse_what_the_behaviour_sets,
)
from selfrep_cli.config.values import from_config, require_valid_numbers, validated
from selfrep_cli.errors import RunFailed, UserError
from selfrep_cli.jobs.run import start_run
from selfrep_cli.record import RunLog
from selfrep_cli.record.files import with_real_time, write_genomes, write_summary
from selfrep_cli.record.live import live_server
from selfrep_cli.record.metadata import run_metadata
from selfrep_cli.record.replication import ReplicationRecorder, pictures_for, write_tables
from selfrep_cli.terminal import progress_bar
from selfrep_cli.vision.classifier import GaussianBayes, load_module_classifier
from selfrep_cli.vision.eye import EyeSettings
from selfrep_cli.vision.training import trained_eye
from selfrep_cli.world import FrictionModel, PhysicsSettings, World
from selfrep_cli.world.factory import FactorySettings
from selfrep_cli.world.faults import Faults

COMMAND = "replicate"


@dataclass(frozen=True)
class ReplicateParts:
    """Everything the run needs, parsed and validated once at its start."""

    seed: int
    sensing: Sensing
    growth: Growth
    chain: Chain
    physics: PhysicsSettings
    friction: FrictionModel
    tick_steps: int
    sample_every: int
    lag_periods: float | None
    eye: EyeSettings
    obstacle_cue: bool
    gyro: GyroSpec
    faults: Faults
    classifier: GaussianBayes | None
    given: dict[str, Genome]
    recipes: dict[str, GenomeRecipe]
    genome_attempts: int
    factory: FactorySettings
    settings: ReplicationSettings
    cache: Path | None

    @property
    def camera(self) -> bool:
        return self.sensing == Sensing.camera


def parse(cfg: DictConfig) -> ReplicateParts:
    """Validate everything before any work; UserError names the bad value."""
    require_valid_numbers(cfg)
    settings = from_config(
        ReplicationSettings, cfg.replication, stages=cfg.stages, generations=cfg.generations
    )
    settings.validate()
    check_genome_attempts(cfg.genome_attempts)
    refuse_what_the_behaviour_sets(cfg.signal)
    chain = parse_chain(cfg)
    start, (physics, friction) = chain.of(3), parse_world(cfg)
    controller, tick_steps = parse_controller(cfg, physics)
    eye = parse_eye(cfg)
    factory = validated(FactorySettings, cfg.factory)
    gyro, faults = validated(GyroSpec, cfg.gyro), validated(Faults, cfg.faults)
    base = replace(parse_recipe(cfg), seed=cfg.seed, made_for=made_for(start, controller.tick))
    turn = from_config(TurnSettings, cfg.turn)
    turn.validate(start.edges[0].servo.upper)
    growth = Growth(cfg.brain.growth)
    given, recipes = plan_library(base, turn, growth, cfg.stages, cfg.genomes, cfg.brain.delays)
    sensing = Sensing(cfg.sensing)
    classifier = None
    if cfg.classifier is not None:
        if sensing != Sensing.camera:
            raise UserError("--classifier is the camera's; sensing=oracle uses none")
        classifier = load_module_classifier(cfg.classifier, eye.made_with)
    return ReplicateParts(
        seed=cfg.seed,
        sensing=sensing,
        growth=growth,
        chain=chain,
        physics=physics,
        friction=friction,
        tick_steps=tick_steps,
        sample_every=parse_record(cfg, physics),
        lag_periods=controller.lag_periods,
        eye=eye,
        obstacle_cue=cfg.obstacle_cue,
        gyro=gyro,
        faults=faults,
        classifier=classifier,
        given=given,
        recipes=recipes,
        genome_attempts=cfg.genome_attempts,
        factory=factory.placed(cfg.seed, cfg.generations),
        settings=settings,
        cache=Path(cfg.cache_dir) if cfg.cache_dir else None,
    )


def _simulate(parts: ReplicateParts, library: GenomeLibrary, classifier, log: RunLog):
    """The replication scene, run until every organism rests or a stage fails."""
    module, settings = parts.chain.module, parts.settings

    def camera_eye(factory):  # the camera needs no factory; the oracle reads it
        cue, dt, noise = parts.obstacle_cue, parts.physics.dt, parts.faults.camera_noise
        return build_eye(parts.eye, classifier, cue, parts.gyro, dt, parts.seed, noise)

    make_eye = camera_eye if parts.camera else oracle_for(parts.eye)
    pictures = pictures_for(settings.generations)
    recorder = ReplicationRecorder(log, module, parts.camera, parts.eye.camera, pictures)
    setup = ReplicationSetup(
        parts.factory, module, parts.chain.of(3), library, settings, make_eye,
        parts.lag_periods, settings.blend_s, lamp=parts.eye.lamp, faults=parts.faults,
    )  # fmt: skip
    with World(parts.physics, parts.friction) as world:
        scene = replication_scene(world, setup, parts.tick_steps, recorder.on_event, parts.seed)
        scene.on_look = recorder.look_logger(scene)
        rules, total = scene.rules, settings.stages * (2**settings.generations - 1)
        with progress_bar(f"replicate ({settings.stages} stages)", total) as advance:
            shown = [0]

            def progress(s: Scene) -> None:
                advance(len(rules.finished) - shown[0])
                shown[0] = len(rules.finished)

            every = parts.sample_every * pictures  # past 16 organisms, sampled less often
            sampler = Watcher(every, recorder.sample, final=True)
            scene.run(scene.done, [sampler, Watcher(parts.tick_steps, progress)])
        return scene, recorder, world.time


def main(cfg: DictConfig) -> dict[str, Any]:
    """The Hydra task of `selfrep replicate`."""
    from selfrep_cli.brain import train_subnets  # torch: only when something is trained

    run_dir, parts = start_run(parse, cfg)
    timing, vision_metrics, settings = {}, None, parts.settings
    with (
        RunLog(run_dir / "log.mcap", run_metadata(COMMAND, cfg, cfg.seed)) as log,
        live_server(log, cfg.live_host, cfg.live_port, cfg.live, "selfrep replicate"),
    ):
        clock = time.perf_counter()
        classifier, sources = parts.classifier, {}
        if parts.camera and classifier is None:
            eye = parts.eye
            classifier, vision_metrics, sources["eye"] = trained_eye(
                eye.camera, eye.training, eye.module, parts.cache
            )
            classifier.save(run_dir / "classifier.json")
        timing["vision_training_s"] = time.perf_counter() - clock
        clock = time.perf_counter()
        trained, attempts, made = train_subnets(parts.recipes, parts.genome_attempts, parts.cache)
        sources.update(made)
        timing["brain_training_s"] = time.perf_counter() - clock
        libraries = genome_libraries({**parts.given, **trained}, parts.growth, settings.stages)
        clock = time.perf_counter()
        # Each stage body's walk and turn, alone, as `selfrep manoeuvre` drives it; the
        # organisms know their turns' rates from it (replication.turn_step_deg).
        walks = (parts.physics, parts.friction, parts.lag_periods, parts.tick_steps)
        stage_rows = stage_walks(
            libraries, settings.stages, parts.chain.of, *walks, parts.sample_every
        )
        rates = turn_rates(stage_rows, str(parts.growth))
        parts = replace(parts, settings=replace(settings, turn_rates_deg_s=rates))
        timing["stage_rollouts_s"] = time.perf_counter() - clock
        clock = time.perf_counter()
        scene, recorder, simulated_s = _simulate(parts, libraries[parts.growth], classifier, log)
        recorder.log_stage_rollouts(stage_rows, simulated_s)
        timing["simulation_s"] = time.perf_counter() - clock
    clock = time.perf_counter()
    rules, digests = scene.rules, write_genomes(run_dir, scene.everyone)
    history = recorder.history(simulated_s)  # the colony's life, from its logged events
    rollouts = write_tables(run_dir, history, stage_rows)
    nearest = parts.eye.training.min_distance if parts.camera else None
    dispensers = [d.__dict__ for d in parts.factory.dispensers]
    factory = {"dispensers": dispensers, "left": rules.factory.remaining}
    faults = {**parts.faults.__dict__, "latch_failures": rules.latch_failures}
    outcome = replication_outcome(
        history, digests, factory, recorder.snapshots, str(parts.sensing), nearest, rules.failure
    ) | {"faults": faults, "scans": scans_by_stage(history.stage_table(), settings.scan_turn_s)}
    summary = {
        "command": COMMAND,
        "stages": settings.stages,
        "generations": settings.generations,
        "sensing": str(parts.sensing),
        "growth": str(parts.growth),
        **outcome,
        "vision_training": vision_metrics,
        "stage_rollouts": stage_rows,
        "turn_rates_deg_s": dict(parts.settings.turn_rates_deg_s),  # what its organisms knew
        "sub_networks": {n: {"attempts": a} for n, a in attempts.items()},
        "artefacts": sources,  # which it made and which it reused (artefacts.py)
        "run_directory": str(run_dir),
    }
    summary |= replication_figures(run_dir / "figures", recorder, history, summary, rollouts)
    timing["writing_s"] = time.perf_counter() - clock
    summary["timing"] = {**with_real_time(timing, simulated_s), "camera": parts.camera}
    write_summary(run_dir, summary)
    print_replication_report(summary)
    if rules.failure:
        raise RunFailed(f"{rules.failure}; the log and summary are in {run_dir}")
    return summary
