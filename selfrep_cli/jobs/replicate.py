"""`selfrep replicate`: a 3-module organism sees spare modules, homes, docks, grows to 6
modules and splits into two copies that carry its genome (thesis §4.2, stages 1–4).

The job composes the rooms: it trains (or loads) the classifier in the world the organisms
live in and the sub-networks their brains are composed of, builds the world, the factory
and the first organism, steps the population until every organism rests, logs the whole
run for Foxglove, and measures each stage's forward gait with the rollout manoeuvre uses
(the fig. 5.6 analogue).
"""

from __future__ import annotations

import hashlib
import json
import math
import time
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from omegaconf import DictConfig, OmegaConf

from selfrep_cli.analysis.figures import (
    plot_population,
    plot_replication_paths,
    plot_stage_distance,
    plot_timeline,
)
from selfrep_cli.analysis.replication import snapshot_agreement, state_intervals
from selfrep_cli.behaviour import RolloutSpec, manoeuvre_plan, rollout
from selfrep_cli.behaviour.eyes import CameraEye, OracleEye
from selfrep_cli.behaviour.manoeuvres import mirror_lag_periods
from selfrep_cli.behaviour.organism import Organism, repertoire
from selfrep_cli.behaviour.policy import ReplicationSettings
from selfrep_cli.behaviour.replication import Replication
from selfrep_cli.behaviour.scene import Scene, Watcher
from selfrep_cli.body import BodyGenotype, ModuleGene
from selfrep_cli.brain import Genome, GenomeLibrary, GenomeRecipe, load_genome
from selfrep_cli.brain.compose import GROWTH
from selfrep_cli.errors import RunFailed, UserError
from selfrep_cli.jobs.common import (
    console,
    from_config,
    live_server,
    progress_bar,
    require_valid_numbers,
    run_metadata,
    start_run,
    write_json,
)
from selfrep_cli.jobs.parts import (
    chain_genotype,
    parse_recipe,
    parse_world,
    refuse_what_the_behaviour_sets,
)
from selfrep_cli.record import RunLog
from selfrep_cli.record.replication import ReplicationRecorder
from selfrep_cli.record.schemas import STAGE_ROLLOUT
from selfrep_cli.signals import fundamental_period, wave_from_dict
from selfrep_cli.vision.camera import CameraSpec
from selfrep_cli.vision.classifier import GaussianBayes, load_classifier
from selfrep_cli.vision.features import FEATURE_NAMES
from selfrep_cli.vision.flow import StereoRig
from selfrep_cli.vision.pipeline import Detector
from selfrep_cli.vision.training import VisionTraining, train_vision
from selfrep_cli.world import FrictionModel, PhysicsSettings, World
from selfrep_cli.world.factory import DispenserSpec, Factory

COMMAND = "replicate"
SENSING = ("camera", "oracle")
MAX_SERVOS = 5  # stage 4: six modules
START_MODULES = 3
# What the thesis reports of the forward gait per stage (§5.2: stage 2 covers 0.05 m in 100
# iterations; §5.4: stage 4 about twice that).
THESIS_FORWARD = {2: 0.05, 4: 0.1}
ROLLOUT_ITERATIONS = 100


@dataclass(frozen=True)
class ReplicateParts:
    seed: int
    stages: int
    generations: int
    sensing: str
    growth: str
    module: ModuleGene
    start: BodyGenotype
    physics: PhysicsSettings
    friction: FrictionModel
    tick_steps: int
    lag_periods: float | None
    sample_every: int
    camera: CameraSpec
    vision: VisionTraining
    classifier: GaussianBayes | None
    given: dict[str, Genome]
    recipes: dict[str, GenomeRecipe]
    attempts: int
    dispensers: list[DispenserSpec]
    clearance: float
    tolerance: float
    settings: ReplicationSettings
    live: tuple[str, int] | None
    obstacle_cue: bool
    width_margin: float | None


def _subnet_names(growth: str, stages: int) -> list[str]:
    """Every network a run may need: a body of 2 + stages modules after its last dock (5
    servos at most: the sixth module is the one fission follows), and copies after fission
    start again at 3 modules."""
    top = min(MAX_SERVOS, 2 + stages)
    servos = range(2, top + 1)
    if growth == "retrain":
        return [f"{b}-{n}" for n in servos for b in ("forward", "anticlockwise")]
    library = GenomeLibrary("compose", {})
    return sorted({name for n in servos for name in library.needs(n)})


def _recipe(cfg: DictConfig, name: str) -> GenomeRecipe:
    """The training set-up of one network, from the signal, brain and train groups."""
    behaviour, servos = name.rsplit("-", 1)
    n = int(servos)
    trained = OmegaConf.structured(OmegaConf.to_object(cfg))
    s, t = trained.signal, cfg.turn
    s.servos, s.name = n, name
    if behaviour == "anticlockwise" and n == 2:
        # A 3-module chain with a held joint does not move; both waves bent to one side
        # steer it (negative: a negative joint angle bends the front anticlockwise).
        s.amplitude, s.offset = t.steer_amplitude, -t.steer_offset
    elif behaviour == "anticlockwise":
        s.pulse_servos, s.pulse_level = [0], -t.pulse_level  # the head joint, as manoeuvre
    trained.train.seed = cfg.seed
    return parse_recipe(trained)


def _load_given(directory: str, names: list[str], delays: int) -> dict[str, Genome]:
    root = Path(directory)
    if not root.is_dir():
        raise UserError(f"--genomes {root} is not a directory")
    given = {}
    for name in names:
        path = root / f"{name}.json"
        if not path.exists():
            continue
        genome = load_genome(path)
        servos = int(name.rsplit("-", 1)[1])
        if genome.topology.servos != servos or genome.kind == "lrn":
            raise UserError(
                f"genome {path} is a {genome.topology.servos}-servo {genome.kind}; "
                f"{name} needs a {servos}-servo FTDNN"
            )
        if genome.topology.delays != delays:
            raise UserError(f"genome {path} has {genome.topology.delays} delays, not {delays}")
        wave = wave_from_dict(genome.signal)
        if wave.lag != 0:
            raise UserError(
                f"genome {path} was trained with lag {wave.lag:g}; sub-networks are trained in "
                f"phase (the dispatch makes the travelling wave)"
            )
        if name.startswith("forward") and wave.pulse_servos:
            raise UserError(f"genome {path} holds a pulse: {name} must be a walking network")
        given[name] = genome
    periods = {n: g.period_ticks() for n, g in given.items()}
    if len(set(periods.values())) > 1:
        raise UserError(
            f"--genomes {root}: the networks' waves have different periods {periods}; a "
            f"composed brain needs one"
        )
    if not given:
        raise UserError(f"--genomes {root} holds none of {', '.join(f'{n}.json' for n in names)}")
    return given


def _load_classifier(path: str) -> GaussianBayes:
    model = load_classifier(path)
    if "module" not in model.classes:
        raise UserError(f"classifier {path} has no 'module' class (it has {model.classes})")
    if model.mean.shape[1] != len(FEATURE_NAMES):
        raise UserError(
            f"classifier {path} takes {model.mean.shape[1]} features; this pipeline makes "
            f"{len(FEATURE_NAMES)} (train one with selfrep train-vision)"
        )
    return model


def parse_replicate(cfg: DictConfig) -> ReplicateParts:
    """Validate everything before any work; UserError names the bad value."""
    require_valid_numbers(cfg)
    if not 1 <= cfg.stages <= 4:
        raise UserError(f"--stages must be 1 to 4 (stage 4 ends with fission), got {cfg.stages}")
    if not 1 <= cfg.generations <= 6:
        raise UserError(f"--generations must be 1 to 6, got {cfg.generations}")
    if cfg.generations > 1 and cfg.stages < 4:
        raise UserError("--generations > 1 needs --stages 4: only fission makes a new generation")
    if cfg.sensing not in SENSING:
        raise UserError(f"sensing must be one of {', '.join(SENSING)}, got {cfg.sensing!r}")
    if cfg.brain.growth not in GROWTH:
        raise UserError(
            f"brain.growth must be one of {', '.join(GROWTH)}, got {cfg.brain.growth!r}"
        )
    if not 1 <= cfg.genome_attempts <= 50:
        raise UserError(f"genome_attempts must be 1 to 50, got {cfg.genome_attempts}")
    refuse_what_the_behaviour_sets(cfg.signal)
    start = chain_genotype(cfg, START_MODULES)
    physics, friction = parse_world(cfg)
    tick_steps = round(cfg.controller.tick / physics.dt)
    if tick_steps < 1:
        raise UserError(f"controller.tick must be at least one physics step ({physics.dt:.4g} s)")
    lag = cfg.controller.lag_periods
    if lag is not None and not 0 <= lag <= 1:
        raise UserError(f"controller.lag_periods must be in [0, 1], got {lag}")
    if not 30 <= cfg.record.rate_hz <= 1 / physics.dt:
        raise UserError(
            f"record.rate_hz must be 30 to {1 / physics.dt:g}, got {cfg.record.rate_hz}"
        )
    camera = from_config(CameraSpec, cfg.camera)
    camera.validate()
    vision = from_config(VisionTraining, cfg.vision)
    vision.validate(camera)
    settings = replace(
        from_config(ReplicationSettings, cfg.replication),
        stages=cfg.stages,
        generations=cfg.generations,
    )
    for key in ("stage_budget_s", "look_s", "scan_turn_s", "depart_s"):
        if getattr(settings, key) <= 0:
            raise UserError(f"replication.{key} must be positive seconds")
    t = cfg.turn
    if not 0 < t.pulse_level <= start.edges[0].servo.upper:
        raise UserError(f"turn.pulse_level must be in (0, the servo range], got {t.pulse_level}")
    dispensers = [from_config(DispenserSpec, d) for d in cfg.factory.dispensers]
    for i, d in enumerate(dispensers):
        d.validate(i)
    if not dispensers or sum(d.stock for d in dispensers) == 0:
        raise UserError("the factory has no stock: give factory.dispensers with stock ≥ 1")
    if not 0 < cfg.factory.touch_tolerance <= 0.05:
        raise UserError("factory.touch_tolerance must be in (0, 0.05] m")
    if cfg.factory.clearance < 0:
        raise UserError(f"factory.clearance must be ≥ 0 m, got {cfg.factory.clearance}")
    if not 0 < settings.split_tolerance <= 0.5:
        raise UserError(
            f"replication.split_tolerance must be in (0, 0.5] rad, got {settings.split_tolerance}"
        )
    if not settings.steer_deg > 0 or settings.lost_looks < 1 or settings.blend_s < 0:
        raise UserError("replication.steer_deg must be positive, lost_looks ≥ 1 and blend_s ≥ 0")
    if settings.blind_s < 0:
        raise UserError(f"replication.blind_s must be ≥ 0, got {settings.blind_s}")
    if cfg.width_margin is not None and not cfg.width_margin >= 1:
        raise UserError(f"width_margin must be ≥ 1 or null, got {cfg.width_margin}")
    if not 0 <= settings.farther_share <= 1:
        raise UserError(
            f"replication.farther_share must be in [0, 1], got {settings.farther_share}"
        )
    names = _subnet_names(cfg.brain.growth, cfg.stages)
    if cfg.brain.growth == "retrain":  # the summary compares it with composition
        names += _subnet_names("compose", cfg.stages)
    given = _load_given(cfg.genomes, names, cfg.brain.delays) if cfg.genomes else {}
    recipes = {name: _recipe(cfg, name) for name in sorted(set(names)) if name not in given}
    periods = {fundamental_period(r.wave) for r in recipes.values()}
    periods |= {g.period_ticks() for g in given.values()}
    if len(periods) > 1:
        raise UserError(
            f"the given genomes' wave period is not the one the missing sub-networks would be "
            f"trained on (signal.period): {sorted(periods)}; a composed brain needs one"
        )
    classifier = None
    if cfg.classifier is not None:
        if cfg.sensing != "camera":
            raise UserError("--classifier is the camera's; sensing=oracle uses none")
        classifier = _load_classifier(cfg.classifier)
    return ReplicateParts(
        cfg.seed,
        cfg.stages,
        cfg.generations,
        cfg.sensing,
        cfg.brain.growth,
        start.modules[0],
        start,
        physics,
        friction,
        tick_steps,
        lag,
        max(1, round(1.0 / (cfg.record.rate_hz * physics.dt))),
        camera,
        vision,
        classifier,
        given,
        recipes,
        cfg.genome_attempts,
        dispensers,
        cfg.factory.clearance,
        cfg.factory.touch_tolerance,
        settings,
        (cfg.live_host, cfg.live_port) if cfg.live else None,
        cfg.obstacle_cue,
        cfg.width_margin,
    )


def _train_networks(parts: ReplicateParts, advance) -> tuple[dict[str, Genome], dict]:
    """The given networks, and the rest trained (each until it holds its wave closed
    loop, as manoeuvre's genomes are)."""
    from selfrep_cli.brain import select_genome  # torch: only when something is trained

    genomes, attempts = dict(parts.given), {}
    for name, recipe in parts.recipes.items():
        genomes[name], attempts[name] = select_genome(recipe, parts.attempts)
        advance(1)
    return genomes, attempts


def _lag(parts: ReplicateParts, servos: int) -> float:
    return mirror_lag_periods(servos, parts.lag_periods)


def _stage_rollouts(parts: ReplicateParts, libraries: dict[str, GenomeLibrary]) -> list[dict]:
    """Each stage's brains on their body, alone, for 100 iterations from rest: the same
    rollout as `selfrep manoeuvre` (forward distance per stage is the thesis's fig. 5.6)."""
    rows = []
    for growth, library in libraries.items():
        for stage in range(1, parts.stages + 1):
            servos = stage + 1
            brains = library.brains(servos)
            genotype = BodyGenotype.chain(
                servos + 1, parts.module, parts.start.edges[0].servo, gap=parts.start.gap
            )
            row = {"growth": growth, "stage": stage, "modules": servos + 1}
            for behaviour in ("forward", "anticlockwise"):
                spec = RolloutSpec(
                    genotype,
                    parts.physics,
                    parts.friction,
                    manoeuvre_plan("forward", servos),
                    _lag(parts, servos),
                    parts.tick_steps,
                    ROLLOUT_ITERATIONS,
                    sample_every=parts.sample_every,
                )
                m = rollout(spec, brains[behaviour]).metrics
                if behaviour == "forward":
                    row["distance_per_100_iterations_m"] = m["progress_per_100_iterations_m"]
                    row["forward_lateral_drift_m"] = m["lateral_drift_m"]
                else:
                    row["turn_per_100_iterations_deg"] = m["heading_change_per_100_iterations_deg"]
                    row["turn_com_travel_m"] = m["displacement_m"]
            row["composition"] = {b: [p.name for p in brain.parts] for b, brain in brains.items()}
            rows.append(row)
    return rows


def _detector(parts: ReplicateParts, classifier: GaussianBayes) -> Detector:
    """The eye's classifier, with the width test sized to the organism's own module: the
    widest a lying module can look is its side's diagonal; the lens sits on the head's top."""
    m = parts.module
    widest = math.hypot(m.length, 2 * m.radius)
    return Detector(
        classifier,
        parts.camera,
        max_width=None if parts.width_margin is None else parts.width_margin * widest,
        lens_height=2 * m.radius,
    )


def _simulate(parts: ReplicateParts, library: GenomeLibrary, classifier, log: RunLog):
    """The world, the factory, the first organism, and the scene stepped to its end."""
    world = World(parts.physics, parts.friction)
    try:
        factory = Factory(world, parts.dispensers, parts.module, parts.clearance, parts.tolerance)
        recorder = ReplicationRecorder(log, factory, parts.module, parts.sensing == "camera")
        if parts.sensing == "camera":
            rig = (
                StereoRig(replace(parts.camera, width=64, height=64))
                if parts.obstacle_cue
                else None
            )
            eye = CameraEye(_detector(parts, classifier), rig=rig)
        else:
            # As far as the camera's classifier was trained to see (vision.max_distance).
            eye = OracleEye(factory, parts.camera.fov_deg, range_m=parts.vision.max_distance)
        rules = Replication(factory, parts.settings, parts.lag_periods)
        scene = Scene(world, parts.tick_steps, eye, rules, on_event=recorder.on_event)
        scene.on_look = recorder.look_logger(scene)
        blend = max(1, round(parts.settings.blend_s / parts.physics.dt))
        body = world.add_body(parts.start)
        rules.start(
            scene,
            Organism(
                "o1",
                body,
                repertoire(library, body.genotype.servo_count, parts.lag_periods),
                parts.tick_steps,
                blend_steps=blend,
                library=library,
            ),
        )
        expected = parts.stages * (2**parts.generations - 1)
        with progress_bar(f"replicate ({parts.stages} stages)", expected) as advance:
            shown = [0]

            def progress(s: Scene) -> None:
                if len(rules.finished) > shown[0]:
                    advance(len(rules.finished) - shown[0])
                    shown[0] = len(rules.finished)

            scene.run(
                scene.done,
                [
                    Watcher(parts.sample_every, recorder.sample, final=True),
                    Watcher(parts.tick_steps, progress),
                ],
            )
        return scene, rules, recorder, factory, world.time
    finally:
        world.close()


def _file_digest(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def _write_organisms(run_dir: Path, organisms: dict[str, Organism]) -> dict[str, str]:
    """Per organism: the genome it carries (the library of networks it builds its brains
    from) and those sub-networks, as files; returns each genome file's SHA-256, so that the
    copies fission made can be compared byte for byte."""
    digests = {}
    for name, organism in organisms.items():
        library = organism.library
        text = json.dumps(library.to_dict(), indent=1) + "\n"
        folder = run_dir / "organisms" / name
        (folder / "subnets").mkdir(parents=True, exist_ok=True)
        (folder / "genome.json").write_text(text)
        for subnet, genome in sorted(library.genomes.items()):
            genome.save(folder / "subnets" / f"{subnet}.json")
        digests[name] = _file_digest(folder / "genome.json")
    return digests


def main(cfg: DictConfig) -> dict[str, Any]:
    """The Hydra task of `selfrep replicate`."""
    run_dir, parts = start_run(parse_replicate, cfg)
    timing: dict[str, float] = {}
    vision_metrics = None
    with RunLog(run_dir / "log.mcap", run_metadata(COMMAND, cfg, parts.seed)) as log:
        host, port = parts.live or ("", 0)
        with live_server(log, host, port, parts.live is not None, "selfrep replicate"):
            clock = time.perf_counter()
            classifier = parts.classifier
            if parts.sensing == "camera" and classifier is None:
                scenes = parts.vision.scenes_per_class * 5
                with progress_bar("train the eye (render scenes)", scenes) as advance:
                    trained = train_vision(
                        parts.camera, parts.vision, parts.seed, parts.module, advance
                    )
                classifier, vision_metrics = trained.model, trained.metrics()
                classifier.save(run_dir / "classifier.json")
            timing["vision_training_s"] = time.perf_counter() - clock
            clock = time.perf_counter()
            with progress_bar("train the sub-networks", len(parts.recipes)) as advance:
                genomes, attempts = _train_networks(parts, advance)
            timing["brain_training_s"] = time.perf_counter() - clock
            libraries = {
                growth: GenomeLibrary(
                    growth, {n: genomes[n] for n in _subnet_names(growth, parts.stages)}
                )
                for growth in dict.fromkeys(
                    [parts.growth, *(["compose"] if parts.growth == "retrain" else [])]
                )
            }
            library = libraries[parts.growth]
            clock = time.perf_counter()
            scene, population, recorder, factory, simulated_s = _simulate(
                parts, library, classifier, log
            )
            timing["simulation_s"] = time.perf_counter() - clock
            clock = time.perf_counter()
            stage_rows = _stage_rollouts(parts, libraries)
            log.json_channel("/replicate/stage_rollout", STAGE_ROLLOUT)
            for row in stage_rows:
                log.log("/replicate/stage_rollout", row, simulated_s)
            timing["stage_rollouts_s"] = time.perf_counter() - clock
    clock = time.perf_counter()
    digests = _write_organisms(run_dir, scene.everyone)
    alive = [o.name for o in scene.organisms]
    stages = pd.DataFrame(population.finished)
    stages.to_csv(run_dir / "stages.csv", index=False)
    rollouts = pd.DataFrame(stage_rows)
    rollouts.drop(columns="composition").to_csv(run_dir / "stage_rollouts.csv", index=False)
    _figures(run_dir, parts, recorder, population, rollouts, simulated_s)
    timing["writing_s"] = time.perf_counter() - clock
    final = {o.name: o.modules for o in scene.organisms}
    summary = {
        "command": COMMAND,
        "stages": parts.stages,
        "generations": parts.generations,
        "sensing": parts.sensing,
        "growth": parts.growth,
        "outcome": "failed" if population.failure else "completed",
        "failure": population.failure,
        "organisms": {
            "final": final,
            "count": len(final),
            "genome_sha256": {n: digests[n] for n in alive},
            "identical_genomes": len({digests[n] for n in alive}) <= 1,
            "parents": population.parent_of,
        },
        "factory": {
            "dispensers": [d.__dict__ for d in parts.dispensers],
            "modules_taken": sum(e["event"] == "docked" for e in recorder.events),
            "left": factory.remaining,
        },
        "detections": {
            "by": parts.sensing,
            "count": sum(e["event"] == "detected" for e in recorder.events),
        },
        "snapshots": snapshot_agreement(
            recorder.snapshots,
            parts.vision.min_distance if parts.sensing == "camera" else None,
        ),
        "vision_training": vision_metrics,
        "stages_table": population.finished,
        "stage_rollouts": stage_rows,
        "thesis_forward_per_100_iterations_m": THESIS_FORWARD,
        "sub_networks": {n: {"attempts": a} for n, a in attempts.items()},
        "timing": {
            **timing,
            "simulated_s": simulated_s,
            "real_time_factor": simulated_s / timing["simulation_s"]
            if timing["simulation_s"]
            else None,
            "camera": parts.sensing == "camera",
        },
        "run_directory": str(run_dir),
    }
    write_json(run_dir / "summary.json", summary)
    print_report(summary)
    if population.failure:
        raise RunFailed(f"{population.failure}; the log and summary are in {run_dir}")
    return summary


def _figures(
    run_dir: Path, parts, recorder: ReplicationRecorder, population, rollouts, end: float
) -> None:
    figures = run_dir / "figures"
    intervals, marks = state_intervals(recorder.events, end)
    plot_timeline(
        intervals,
        marks,
        f"replication, {parts.stages} stages: states per organism",
        figures / "timeline.png",
    )
    docks = [tuple(e["head_xy"]) for e in recorder.events if e["event"] == "docked"]
    plot_replication_paths(
        {n: np.array(p) for n, p in recorder.paths.items()},
        recorder.colours,
        [(d.x, d.y) for d in parts.dispensers],
        docks,
        f"centre-of-mass paths ({parts.sensing} sensing)",
        figures / "paths.png",
    )
    plot_stage_distance(
        rollouts,
        {s: v for s, v in THESIS_FORWARD.items() if s <= parts.stages},
        "forward distance per stage (fig. 5.6 analogue)",
        figures / "stage_distance.png",
    )
    if parts.generations > 1:
        times, counts, alive = [0.0], [1], 1
        for e in recorder.events:
            if e["event"] == "split":
                alive += 1
                times.append(e["time_s"])
                counts.append(alive)
        times.append(end)
        counts.append(alive)
        plot_population(
            np.array(times), np.array(counts), "population over time", figures / "population.png"
        )


def print_report(summary: dict[str, Any]) -> None:
    from rich.table import Table

    table = Table(title=f"replication: {summary['outcome']}")
    columns = ("who", "stage", "modules", "end", "sim s", "walked m", "scans", "looks", "seen")
    for col in columns:
        table.add_column(col, justify="right")
    for r in summary["stages_table"]:
        table.add_row(
            r["organism"],
            str(r["stage"]),
            str(r["modules"]),
            r["ended_by"],
            f"{r['simulated_s']:.1f}",
            f"{r['walked_m']:.2f}",
            str(r["scan_turns"]),
            str(r["snapshots"]),
            str(r["seen"]),
        )
    console.print(table)
    o = summary["organisms"]
    console.print(
        f"organisms at the end: {', '.join(f'{n} ({m} modules)' for n, m in o['final'].items())}; "
        f"genomes {'identical' if o['identical_genomes'] else 'differ'}"
    )
    s = summary["snapshots"]
    if s["count"]:
        console.print(
            f"snapshots: {s['count']}, classifier agrees with what was in view in "
            f"{s['accuracy']:.0%} ({summary['detections']['count']} detections by "
            f"{summary['detections']['by']}); something else taken for a module in "
            f"{s['other_thing_taken_for_module']}"
        )
        near, rest = s.get("nearer_than_trained", {}), s.get("in_trained_range", {})
        if near.get("count") and rest.get("count"):
            console.print(
                f"  {rest['accuracy']:.0%} of {rest['count']} with no module nearer than "
                f"{near['from_m']:g} m (the classifier's nearest training view), "
                f"{near['accuracy']:.0%} of the {near['count']} just before a dock"
            )
    for growth in dict.fromkeys(r["growth"] for r in summary["stage_rollouts"]):
        rows = [r for r in summary["stage_rollouts"] if r["growth"] == growth]
        console.print(
            f"forward per 100 iterations by stage ({growth}): "
            + ", ".join(f"{r['stage']}: {r['distance_per_100_iterations_m']:.3f} m" for r in rows)
            + " (thesis: stage 2 0.05, stage 4 0.1)"
        )
    t = summary["timing"]
    console.print(
        f"{t['simulated_s']:.0f} s simulated in {t['simulation_s']:.1f} s "
        f"({t['real_time_factor']:.0f}× real time, camera {'on' if t['camera'] else 'off'})"
    )
    if summary["failure"]:
        console.print(f"[bold red]failed[/bold red]: {summary['failure']}")
    console.print(f"run directory: {summary['run_directory']}")
