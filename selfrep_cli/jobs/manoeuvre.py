"""`selfrep manoeuvre`: a trained genome drives a cylinder chain in PyBullet (thesis §5.3–5.4).

Without `--genome` it first trains the matching genome with train-cpg's own
`train_genome` (the servo count and any turning pulse follow the behaviour). Then the
robot-server loop dispatches the network's outputs in the behaviour's servo order, the
log records the body in 3D for Foxglove, and the summary puts the measured metres and
degrees per 100 iterations beside the thesis's.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import Any

from foxglove.channels import CompressedImageChannel
from omegaconf import DictConfig, OmegaConf
from rich.table import Table

from selfrep_cli.analysis.figures import plot_path
from selfrep_cli.analysis.locomotion import locomotion_metrics
from selfrep_cli.behaviour import CpgController, DispatchPlan, ManoeuvrePlan, manoeuvre_plan
from selfrep_cli.behaviour.loop import Sample, run_controller
from selfrep_cli.body import BodyGenotype, ModuleGene, ServoGene
from selfrep_cli.brain import Genome, load_genome
from selfrep_cli.errors import UserError
from selfrep_cli.jobs.common import (
    console,
    from_config,
    progress_bar,
    require_finite,
    run_metadata,
    start_run,
    write_json,
)
from selfrep_cli.jobs.schema import ManoeuvreConfig, SignalConfig
from selfrep_cli.jobs.train_cpg import (
    CpgJobParts,
    judge_free_run,
    loss_logger,
    parse_parts,
    train_genome,
)
from selfrep_cli.record import RunLog
from selfrep_cli.record.images import compressed_png
from selfrep_cli.record.scene import ModuleShape, SceneRecorder
from selfrep_cli.record.schemas import JOINTS, ORGANISM_POSE
from selfrep_cli.signals import fundamental_period, generate, wave_from_dict
from selfrep_cli.vision.camera import CameraSpec, head_pose, render
from selfrep_cli.world import FrictionModel, PhysicsSettings, World

COMMAND = "manoeuvre"
MAX_ITERATIONS = 100_000
MAX_STEPS = 20_000_000
MIN_RECORD_HZ = 30.0
# The genome's own closed-loop free run, outside physics, reported beside the manoeuvre.
FREE_RUN_PERIODS = 60

# What the thesis reports per 100 iterations (§5.2–5.4), keyed by (behaviour, modules).
THESIS = {
    ("forward", 4): {
        "metric": "displacement_per_100_iterations_m",
        "value": 0.05,
        "source": "§5.2: the stage-2 body covers 0.05 m in 100 iterations",
    },
    ("forward", 6): {
        "metric": "displacement_per_100_iterations_m",
        "value": 0.1,
        "source": "§5.4: stage 4 covers about 0.1 m, double stage 2",
    },
    ("anticlockwise", 4): {
        "metric": "heading_change_per_100_iterations_deg",
        "value": 30.0,
        "source": "§5.3: a sharp 30° turn in 100 iterations, the centre of mass nearly fixed",
    },
}


@dataclass(frozen=True)
class ManoeuvreParts:
    behaviour: str
    modules: int
    iterations: int
    seed: int
    plan: ManoeuvrePlan
    genotype: BodyGenotype
    physics: PhysicsSettings
    friction: FrictionModel
    tick_steps: int
    tick: float
    feedback: str
    lag_periods: float
    sample_every: int
    genome_attempts: int
    camera: CameraSpec
    camera_every: int  # physics steps between head-camera frames; 0 = no camera
    genome: Genome | None
    cpg: CpgJobParts | None


def _genotype(cfg: DictConfig) -> BodyGenotype:
    module = from_config(ModuleGene, cfg.body.module)
    servo = from_config(ServoGene, cfg.body.servo)
    genotype = BodyGenotype.chain(cfg.modules, module, servo, gap=cfg.body.gap)
    genotype.validate()
    return genotype


def parse_manoeuvre(cfg: DictConfig) -> ManoeuvreParts:
    """Validate everything before any work; UserError names the bad value."""
    require_finite(cfg)
    genotype = _genotype(cfg)
    servos = genotype.servo_count
    plan = manoeuvre_plan(cfg.behaviour, servos, cfg.pulse_servo)
    w = cfg.world
    physics = from_config(PhysicsSettings, w)
    physics.validate()
    friction = from_config(FrictionModel, w.friction)
    friction.validate()
    if not 1 <= cfg.iterations <= MAX_ITERATIONS:
        raise UserError(f"iterations must be 1 to {MAX_ITERATIONS}, got {cfg.iterations}")
    c = cfg.controller
    tick_steps = round(c.tick / w.dt)
    if tick_steps < 1:
        raise UserError(f"controller.tick must be at least one physics step ({w.dt:.4g} s)")
    if c.feedback not in ("commanded", "measured"):
        raise UserError(f"controller.feedback must be commanded or measured, got {c.feedback!r}")
    lag_periods = 1.0 / max(servos, 3) if c.lag_periods is None else c.lag_periods
    if not 0 <= lag_periods <= 1:
        raise UserError(f"controller.lag_periods must be in [0, 1], got {lag_periods}")
    if not MIN_RECORD_HZ <= cfg.record.rate_hz <= 1.0 / w.dt:
        raise UserError(
            f"record.rate_hz must be {MIN_RECORD_HZ:g} to {1.0 / w.dt:g} (the physics rate), "
            f"got {cfg.record.rate_hz}"
        )
    if cfg.iterations * tick_steps > MAX_STEPS:
        raise UserError(
            f"iterations × controller.tick asks for more than {MAX_STEPS} physics steps"
        )
    sample_every = max(1, round(1.0 / (cfg.record.rate_hz * w.dt)))
    camera = from_config(CameraSpec, cfg.camera)
    camera.validate()
    if not 0 <= cfg.camera_rate_hz <= 1.0 / (tick_steps * w.dt) * 10:
        raise UserError(f"camera_rate_hz must be 0 (off) to 100, got {cfg.camera_rate_hz}")
    camera_every = round(1.0 / (cfg.camera_rate_hz * w.dt)) if cfg.camera_rate_hz else 0
    if not 1 <= cfg.genome_attempts <= 50:
        raise UserError(f"genome_attempts must be 1 to 50, got {cfg.genome_attempts}")
    if not -genotype.edges[0].servo.upper <= cfg.pulse_level <= genotype.edges[0].servo.upper:
        raise UserError(f"pulse_level must lie inside the servo range, got {cfg.pulse_level}")

    _refuse_what_the_behaviour_sets(cfg.signal)

    genome, cpg = None, None
    if cfg.genome is not None and cfg.pulse_level != ManoeuvreConfig.pulse_level:
        raise UserError(
            "pulse_level shapes a genome trained here; a --genome holds the pulse it was "
            "trained with (the summary reports it)"
        )
    if cfg.genome is not None:
        genome = load_genome(cfg.genome)
        if genome.topology.servos != servos:
            raise UserError(
                f"genome {cfg.genome} drives {genome.topology.servos} servos, but a "
                f"{cfg.modules}-module body has {servos}"
            )
        check_genome_fits(genome, plan, cfg.genome)
    else:
        trained = OmegaConf.structured(OmegaConf.to_object(cfg))
        trained.signal.servos = servos
        trained.signal.pulse_servos = list(plan.pulse_servos)
        trained.signal.pulse_level = plan.pulse_sign * cfg.pulse_level
        trained.signal.name = f"{plan.behaviour}-{servos}-servo"
        trained.train.seed = cfg.seed
        cpg = parse_parts(trained)
    return ManoeuvreParts(
        cfg.behaviour,
        cfg.modules,
        cfg.iterations,
        cfg.seed,
        plan,
        genotype,
        physics,
        friction,
        tick_steps,
        tick_steps * w.dt,
        c.feedback,
        lag_periods,
        sample_every,
        cfg.genome_attempts,
        camera,
        camera_every,
        genome,
        cpg,
    )


def _refuse_what_the_behaviour_sets(signal: DictConfig) -> None:
    """The behaviour decides the training wave's servos, pulse and (zero) lag; a value set
    for them under `signal.` would be overwritten without a word, so it is refused."""
    defaults = SignalConfig()
    if signal.servos != defaults.servos:
        raise UserError(
            f"manoeuvre trains one output per servo of the body (--modules − 1); "
            f"signal.servos cannot be set, got {signal.servos}"
        )
    if list(signal.pulse_servos) or signal.pulse_level != defaults.pulse_level:
        raise UserError(
            "manoeuvre sets the turn's pulse from the behaviour: use pulse_level=… and "
            "pulse_servo=… instead of signal.pulse_level / signal.pulse_servos"
        )
    if signal.lag != 0:
        raise UserError(
            f"manoeuvre trains in phase and dispatches the lag itself (controller.lag_periods)"
            f"; signal.lag must stay 0, got {signal.lag}"
        )


def _pulse(plan: ManoeuvrePlan, servos: int, genome: Genome) -> dict[str, Any] | None:
    """The turn's held servo (both numberings) and the level its genome was trained on;
    None for forward and backward."""
    if not plan.pulse_servos:
        return None
    index = plan.pulse_servos[0]
    return {
        "servo_thesis_numbering": servos - index,
        "servo_index_head_first": index,
        "level_rad": wave_from_dict(genome.signal).pulse_level,
    }


def check_genome_fits(genome: Genome, plan: ManoeuvrePlan, path: str) -> None:
    """Refuse a genome whose training wave contradicts the manoeuvre's dispatch.

    The dispatch makes the travelling wave, so a genome trained with its own lag would get
    the lag twice (forward then ran backwards, silently); and a turn needs the pulse it
    was trained with, or it is just the forward gait.
    """
    try:
        wave = wave_from_dict(genome.signal)
        wave.validate()
    except (TypeError, ValueError, UserError) as exc:
        raise UserError(f"genome {path} has no usable training signal: {exc}") from None
    if wave.servos != genome.topology.servos:
        raise UserError(
            f"genome {path}: its signal has {wave.servos} servos, its network "
            f"{genome.topology.servos}"
        )
    if wave.lag != 0:
        raise UserError(
            f"genome {path} was trained on a wave with lag {wave.lag:g}; manoeuvres dispatch "
            f"the lag themselves, so train one with signal.lag=0 (as manoeuvre does)"
        )
    if tuple(sorted(wave.pulse_servos)) != tuple(sorted(plan.pulse_servos)) or (
        plan.pulse_servos and math.copysign(1.0, wave.pulse_level) != plan.pulse_sign
    ):
        servos = genome.topology.servos
        held = [servos - i for i in wave.pulse_servos]  # thesis numbering, 1 = tail end
        needed = [servos - i for i in plan.pulse_servos]
        hint = f"; it fits pulse_servo={held[0]}" if len(held) == 1 and plan.pulse_servos else ""
        raise UserError(
            f"genome {path} holds a pulse on servo {held or 'none'} (thesis numbering, "
            f"level {wave.pulse_level:+g}); {plan.behaviour} needs "
            f"{needed or 'none'}"
            + (f" with a {'+' if plan.pulse_sign > 0 else '-'} level" if plan.pulse_servos else "")
            + hint
        )


def select_genome(parts: ManoeuvreParts, on_epoch) -> tuple[Genome, list[dict[str, Any]]]:
    """Train genomes from seed, seed+1, … and keep the first that holds its trained wave.

    Whether a trained network keeps oscillating closed loop depends on its initial
    weights (train-cpg's free runs show it), and the thesis tunes its circuits by
    "initialising with different Gaussian samples". The test is the genome's own free run
    against its own training wave, never the manoeuvre's outcome; every attempt is
    reported, and if none holds, the last is used and the summary says so.
    """
    attempts = []
    for k in range(parts.genome_attempts):
        cpg = replace(parts.cpg, seed=parts.cpg.seed + k)
        genome, _, _ = train_genome(cpg, on_epoch if k == 0 else None)
        # Seeded as the controller will seed it (the noise-free wave) and as long as the
        # summary's genome_free_run, so that verdict is this one for the chosen genome.
        judged = judge_free_run(genome, cpg.wave, FREE_RUN_PERIODS)
        match = judged.match
        attempts.append(
            {
                "seed": cpg.seed,
                "verdict": judged.oscillation.verdict,
                "holds_the_trained_wave": match["matches_target"],
                "period_error": match["period_error"],
                "lag_error_ticks": match["lag_error"],
                "amplitude_error": match["amplitude_error"],
                "within_servo_range": judged.oscillation.within_limit,
            }
        )
        if judged.holds_the_wave:
            break
    return genome, attempts


def sample_logger(log: RunLog, genotype: BodyGenotype) -> Callable[[Sample], None]:
    """What a manoeuvre logs of every sample: the 3D scene, the pose and the joints."""
    log.json_channel("/organism/pose", ORGANISM_POSE)
    log.json_channel("/joints", JOINTS)
    shapes = [ModuleShape(m.radius, m.length, m.colour) for m in genotype.modules]
    scene = SceneRecorder(log, "organism", shapes)

    def on_sample(s: Sample) -> None:
        scene.record(s.time, s.positions.tolist(), s.orientations.tolist())
        log.log("/organism/pose", {"x": s.com[0], "y": s.com[1], "heading": s.heading}, s.time)
        log.log("/joints", {"angle": s.angles.tolist(), "target": s.targets.tolist()}, s.time)

    return on_sample


def drive(parts: ManoeuvreParts, genome: Genome, log: RunLog, advance) -> tuple[Any, dict]:
    """Build the world and body, run the controller loop, and log it at the record rate."""
    wave = replace(wave_from_dict(genome.signal), noise=0.0)
    period_ticks = fundamental_period(wave)
    seed_window = generate(wave, genome.topology.delays + 1)
    plan = DispatchPlan(parts.plan.order, parts.lag_periods * period_ticks)
    controller = CpgController(
        genome.numpy_brain(), seed_window, plan, parts.tick_steps, parts.feedback
    )
    on_sample = sample_logger(log, parts.genotype)
    with World(parts.physics, parts.friction) as world:
        body = world.add_body(parts.genotype)

        def on_camera(step: int) -> None:
            eye, yaw = head_pose(body)
            rgb, _ = render(world.client, parts.camera, eye, yaw)
            log.log("/camera/image", compressed_png(rgb), step * parts.physics.dt)

        if parts.camera_every:
            log.typed_channel("/camera/image", CompressedImageChannel)
        trace = run_controller(
            world,
            body,
            controller,
            parts.iterations * parts.tick_steps,
            parts.sample_every,
            on_sample,
            advance,
            parts.camera_every,
            on_camera,
        )
    alone = judge_free_run(genome, wave, FREE_RUN_PERIODS)
    info = {
        "genome_free_run": {
            "periods": FREE_RUN_PERIODS,
            "verdict": alone.oscillation.verdict,
            "holds_the_trained_wave": alone.holds_the_wave,
            "amplitude_error": alone.match["amplitude_error"],
            "period_error": alone.match["period_error"],
            "amplitude_early": alone.oscillation.amplitude_early,
            "amplitude_late": alone.oscillation.amplitude_late,
        },
        "period_ticks": period_ticks,
        "dispatch_lag_ticks": plan.lag_ticks,
        "period_s": period_ticks * parts.tick,
    }
    return trace, info


def _thesis(parts: ManoeuvreParts, metrics: dict[str, float]) -> dict[str, Any] | None:
    ref = THESIS.get((parts.behaviour, parts.modules))
    if ref is None:
        return None
    return {**ref, "ours": metrics[ref["metric"]]}


def print_report(summary: dict[str, Any]) -> None:
    m = summary["metrics"]
    table = Table(
        title=f"{summary['behaviour']}, {summary['modules']} modules, "
        f"{m['iterations']} iterations ({m['seconds']:.1f} s simulated)"
    )
    table.add_column("measure")
    table.add_column("ours", justify="right")
    table.add_column("thesis", justify="right")
    ref = summary["thesis"] or {}
    rows = [
        ("displacement / 100 it (m)", "displacement_per_100_iterations_m"),
        ("progress along heading / 100 it (m)", "progress_per_100_iterations_m"),
        ("heading change / 100 it (deg)", "heading_change_per_100_iterations_deg"),
        ("lateral drift (m)", "lateral_drift_m"),
        ("straightness (net / path)", "straightness"),
    ]
    for label, key in rows:
        thesis = f"{ref['value']:g}" if ref.get("metric") == key else ""
        table.add_row(label, f"{m[key]:+.3f}", thesis)
    console.print(table)
    if ref:
        console.print(f"thesis: {ref['source']}")
    alone = summary["dispatch"]["genome_free_run"]
    tries = summary["genome"]["attempts"]
    console.print(
        f"genome alone, closed loop {alone['periods']} periods: {alone['verdict']}, "
        f"{'holds' if alone['holds_the_trained_wave'] else 'does not hold'} its trained wave"
        + (f" (seed {tries[-1]['seed']}, attempt {len(tries)})" if tries else "")
    )
    console.print(
        f"dispatch order (thesis numbering, 1 = tail-end servo): "
        f"{summary['dispatch']['thesis_order']}"
    )
    console.print(f"run directory: {summary['run_directory']}")


def main(cfg: DictConfig) -> dict[str, Any]:
    """The Hydra task of `selfrep manoeuvre`."""
    run_dir, parts = start_run(parse_manoeuvre, cfg)
    steps = parts.iterations * parts.tick_steps
    with RunLog(run_dir / "log.mcap", run_metadata(COMMAND, cfg, parts.seed)) as log:
        genome, attempts = parts.genome, []
        if genome is None:
            genome, attempts = select_genome(parts, loss_logger(log, epoch_seconds=0.0))
        genome.save(run_dir / "genome.json")
        with progress_bar(f"{parts.behaviour} ({parts.modules} modules)", steps) as advance:
            trace, info = drive(parts, genome, log, advance)

    time = trace.array("time")
    com = trace.array("com")[:, :2]
    heading = trace.array("heading")
    metrics = locomotion_metrics(time, com, heading, parts.iterations, info["period_s"])
    positions = trace.array("positions")
    plot_path(
        com,
        heading,
        time,
        (positions[0], positions[-1]),
        f"{parts.behaviour}: {parts.modules} modules, {parts.iterations} iterations, "
        f"{parts.friction.model} friction",
        run_dir / "figures" / "path.png",
    )
    summary = {
        "command": COMMAND,
        "behaviour": parts.behaviour,
        "modules": parts.modules,
        "servos": parts.genotype.servo_count,
        "iteration_s": parts.tick,
        "friction_model": parts.friction.model,
        "feedback": parts.feedback,
        "dispatch": {
            "order_head_first_indices": list(parts.plan.order),
            "thesis_order": parts.plan.thesis_order,
            "lag_periods": parts.lag_periods,
            "pulse": _pulse(parts.plan, parts.genotype.servo_count, genome),
            **info,
        },
        "genome": {
            "file": "genome.json",
            "trained_here": parts.genome is None,
            "attempts": attempts,
            **genome.training,
        },
        "metrics": metrics,
        "thesis": _thesis(parts, metrics),
        "run_directory": str(run_dir),
        "files": {"log": "log.mcap", "path_figure": "figures/path.png"},
    }
    write_json(run_dir / "summary.json", summary)
    print_report(summary)
    return summary
