"""`selfrep replicate`: a 3-module organism sees spare modules, homes, docks, grows to 6
modules and splits into two copies that carry its genome (thesis §4.2, stages 1–4).

The job composes the rooms: it trains (or loads) the classifier in the world the organisms
live in and the sub-networks their brains are composed of, builds the replication scene,
runs it until every organism rests, logs the whole run for Foxglove, and measures each
stage's forward gait with the rollout manoeuvre uses (the fig. 5.6 analogue).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import pandas as pd
from omegaconf import DictConfig

from selfrep_cli import reference
from selfrep_cli.analysis.replication import (
    print_replication_report,
    replication_figures,
    replication_outcome,
)
from selfrep_cli.behaviour import Scene, Watcher
from selfrep_cli.behaviour.eyes import CameraEye, OracleEye, Sensing
from selfrep_cli.behaviour.policy import ReplicationSettings
from selfrep_cli.behaviour.replication import ReplicationSetup, replication_scene
from selfrep_cli.behaviour.rollout import stage_walks
from selfrep_cli.body import BodyGenotype
from selfrep_cli.brain import Genome, GenomeLibrary, GenomeRecipe
from selfrep_cli.brain.compose import Growth
from selfrep_cli.brain.library import TurnSettings, genome_libraries, plan_library
from selfrep_cli.config.parse import (
    chain_genotype,
    made_for,
    parse_controller,
    parse_recipe,
    parse_record,
    parse_world,
    refuse_what_the_behaviour_sets,
)
from selfrep_cli.config.values import from_config, require_valid_numbers
from selfrep_cli.errors import RunFailed, UserError
from selfrep_cli.jobs.run import start_run
from selfrep_cli.record import RunLog
from selfrep_cli.record.channels import StageRollout
from selfrep_cli.record.files import with_real_time, write_genomes, write_summary
from selfrep_cli.record.live import live_server
from selfrep_cli.record.metadata import run_metadata
from selfrep_cli.record.replication import ReplicationRecorder
from selfrep_cli.terminal import progress_bar
from selfrep_cli.vision.camera import CameraSpec
from selfrep_cli.vision.classifier import GaussianBayes, load_module_classifier
from selfrep_cli.vision.flow import StereoRig
from selfrep_cli.vision.pipeline import Detector, check_eye_settings
from selfrep_cli.vision.training import VisionTraining, made_with, trained_eye
from selfrep_cli.world import World
from selfrep_cli.world.factory import FactorySettings

COMMAND = "replicate"


@dataclass(frozen=True)
class ReplicateParts:
    cfg: DictConfig
    start: BodyGenotype
    tick_steps: int
    sample_every: int
    camera: CameraSpec
    vision: VisionTraining
    classifier: GaussianBayes | None
    given: dict[str, Genome]
    recipes: dict[str, GenomeRecipe]
    factory: FactorySettings
    settings: ReplicationSettings


def parse_replicate(cfg: DictConfig) -> ReplicateParts:
    """Validate everything before any work; UserError names the bad value."""
    require_valid_numbers(cfg)
    settings = from_config(
        ReplicationSettings, cfg.replication, stages=cfg.stages, generations=cfg.generations
    )
    settings.validate()
    if not 1 <= cfg.genome_attempts <= 50:
        raise UserError(f"genome_attempts must be 1 to 50, got {cfg.genome_attempts}")
    refuse_what_the_behaviour_sets(cfg.signal)
    start = chain_genotype(cfg, 3)
    physics, _ = parse_world(cfg)
    _, tick_steps = parse_controller(cfg, physics)
    sample_every = parse_record(cfg, physics)
    camera = from_config(CameraSpec, cfg.camera)
    camera.validate()
    vision = from_config(VisionTraining, cfg.vision)
    vision.validate(camera)
    factory = from_config(FactorySettings, cfg.factory)
    factory.validate()
    factory = factory.placed(cfg.seed, cfg.generations)
    check_eye_settings(cfg.width_margin, cfg.eye_regions)
    body = made_for(start, cfg.controller.tick)
    base = replace(parse_recipe(cfg), seed=cfg.seed, made_for=body)
    turn = from_config(TurnSettings, cfg.turn)
    turn.validate(start.edges[0].servo.upper)
    given, recipes = plan_library(
        base, turn, Growth(cfg.brain.growth), cfg.stages, cfg.genomes, cfg.brain.delays
    )
    classifier = None
    if cfg.classifier is not None:
        if cfg.sensing != Sensing.camera:
            raise UserError("--classifier is the camera's; sensing=oracle uses none")
        expected = made_with(camera, vision, start.modules[0])
        classifier = load_module_classifier(cfg.classifier, expected)
    return ReplicateParts(
        cfg,
        start,
        tick_steps,
        sample_every,
        camera,
        vision,
        classifier,
        given,
        recipes,
        factory,
        settings,
    )


def _eye(parts: ReplicateParts, classifier: GaussianBayes | None):
    """The organisms' eye, made once the factory exists (the oracle reads it)."""
    cfg, module = parts.cfg, parts.start.modules[0]
    if cfg.sensing != Sensing.camera:  # as far as the classifier would be trained to see
        return lambda factory: OracleEye(factory, parts.camera.fov_deg, parts.vision.max_distance)
    detector = Detector.for_module(
        classifier, parts.camera, module, cfg.width_margin, parts.vision.threshold, cfg.eye_regions
    )
    rig = StereoRig(replace(parts.camera, width=64, height=64)) if cfg.obstacle_cue else None
    return lambda factory: CameraEye(detector, rig=rig)


def _simulate(parts: ReplicateParts, library: GenomeLibrary, classifier, log: RunLog):
    """The replication scene, run until every organism rests or a stage fails."""
    cfg = parts.cfg
    physics, friction = parse_world(cfg)
    camera = cfg.sensing == Sensing.camera
    recorder = ReplicationRecorder(log, parts.start.modules[0], camera, parts.camera)
    setup = ReplicationSetup(
        parts.factory,
        parts.start.modules[0],
        parts.start,
        library,
        parts.settings,
        _eye(parts, classifier),
        cfg.controller.lag_periods,
        parts.settings.blend_s,
    )
    with World(physics, friction) as world:
        scene = replication_scene(world, setup, parts.tick_steps, recorder.on_event)
        scene.on_look = recorder.look_logger(scene)
        rules = scene.rules
        with progress_bar(
            f"replicate ({cfg.stages} stages)", cfg.stages * (2**cfg.generations - 1)
        ) as advance:
            shown = [0]

            def progress(s: Scene) -> None:
                advance(len(rules.finished) - shown[0])
                shown[0] = len(rules.finished)

            samplers = [Watcher(parts.sample_every, recorder.sample, final=True)]
            scene.run(scene.done, [*samplers, Watcher(parts.tick_steps, progress)])
        return scene, recorder, world.time


def main(cfg: DictConfig) -> dict[str, Any]:
    """The Hydra task of `selfrep replicate`."""
    from selfrep_cli.brain import train_subnets  # torch: only when something is trained

    run_dir, parts = start_run(parse_replicate, cfg)
    timing, vision_metrics = {}, None
    with (
        RunLog(run_dir / "log.mcap", run_metadata(COMMAND, cfg, cfg.seed)) as log,
        live_server(log, cfg.live_host, cfg.live_port, cfg.live, "selfrep replicate"),
    ):
        clock, cache = time.perf_counter(), Path(cfg.cache_dir) if cfg.cache_dir else None
        classifier, sources = parts.classifier, {}
        if cfg.sensing == Sensing.camera and classifier is None:
            eye = (parts.camera, parts.vision, cfg.seed, parts.start.modules[0], cache)
            classifier, vision_metrics, sources["eye"] = trained_eye(*eye)
            classifier.save(run_dir / "classifier.json")
        timing["vision_training_s"] = time.perf_counter() - clock
        clock = time.perf_counter()
        trained_nets, attempts, made = train_subnets(parts.recipes, cfg.genome_attempts, cache)
        sources.update(made)
        timing["brain_training_s"] = time.perf_counter() - clock
        libraries = genome_libraries(
            {**parts.given, **trained_nets}, Growth(cfg.brain.growth), cfg.stages
        )
        clock = time.perf_counter()
        scene, recorder, simulated_s = _simulate(
            parts, libraries[Growth(cfg.brain.growth)], classifier, log
        )
        timing["simulation_s"] = time.perf_counter() - clock
        clock = time.perf_counter()
        physics, friction = parse_world(cfg)
        stage_rows = stage_walks(
            libraries,
            cfg.stages,
            lambda modules: chain_genotype(cfg, modules),
            physics,
            friction,
            cfg.controller.lag_periods,
            parts.tick_steps,
            parts.sample_every,
        )
        log.json_channel("/replicate/stage_rollout", StageRollout)
        for row in stage_rows:
            log.log("/replicate/stage_rollout", StageRollout(**row), simulated_s)
        timing["stage_rollouts_s"] = time.perf_counter() - clock
    clock = time.perf_counter()
    rules, digests = scene.rules, write_genomes(run_dir, scene.everyone)
    pd.DataFrame(rules.finished).to_csv(run_dir / "stages.csv", index=False)
    rollouts = pd.DataFrame(stage_rows)
    rollouts.drop(columns="composition").to_csv(run_dir / "stage_rollouts.csv", index=False)
    camera = cfg.sensing == Sensing.camera
    nearest = parts.vision.min_distance if camera else None
    outcome = replication_outcome(scene, digests, recorder, str(cfg.sensing), nearest)
    summary = {
        "command": COMMAND,
        "stages": cfg.stages,
        "generations": cfg.generations,
        "sensing": str(cfg.sensing),
        "growth": str(cfg.brain.growth),
        **outcome,
        "vision_training": vision_metrics,
        "stage_rollouts": stage_rows,
        "thesis_forward_per_100_iterations_m": reference.FORWARD_BY_STAGE,
        "sub_networks": {n: {"attempts": a} for n, a in attempts.items()},
        "artefacts": sources,  # which it made and which it reused (artefacts.py)
        "run_directory": str(run_dir),
    }
    summary |= replication_figures(run_dir / "figures", recorder, summary, rollouts, simulated_s)
    timing["writing_s"] = time.perf_counter() - clock
    summary["timing"] = {**with_real_time(timing, simulated_s), "camera": camera}
    write_summary(run_dir, summary)
    print_replication_report(summary)
    if rules.failure:
        raise RunFailed(f"{rules.failure}; the log and summary are in {run_dir}")
    return summary
