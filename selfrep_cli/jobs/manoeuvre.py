"""`selfrep manoeuvre`: a trained genome drives a cylinder chain in PyBullet (thesis §5.3–5.4).

Without `--genome` it first trains the matching genome as train-cpg does (the servo
count and any turning pulse follow the behaviour). Then the
robot-server loop dispatches the network's outputs in the behaviour's servo order, the
log records the body in 3D for Foxglove, and the summary puts the measured metres and
degrees per 100 iterations beside the thesis's.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Any

from omegaconf import DictConfig

from selfrep_cli import reference
from selfrep_cli.analysis.manoeuvre import print_manoeuvre_report
from selfrep_cli.behaviour import ManoeuvrePlan, Rollout, Scene, Watcher, rollout
from selfrep_cli.brain import JUDGE_PERIODS, Genome, judge_free_run
from selfrep_cli.config.parse import RolloutParts, parse_rollout
from selfrep_cli.config.values import from_config
from selfrep_cli.errors import UserError
from selfrep_cli.jobs.run import start_run
from selfrep_cli.record import RunLog
from selfrep_cli.record.camera import CameraLog
from selfrep_cli.record.events import EventLog
from selfrep_cli.record.files import write_summary
from selfrep_cli.record.live import live_server
from selfrep_cli.record.metadata import run_metadata
from selfrep_cli.record.organism import sample_logger
from selfrep_cli.record.training import loss_logger
from selfrep_cli.signals import wave_from_dict
from selfrep_cli.terminal import progress_bar
from selfrep_cli.vision.camera import CameraSpec, head_pose, render

COMMAND = "manoeuvre"

# What the thesis reports per 100 iterations (§5.2–5.4), keyed by (behaviour, modules).
THESIS = {
    ("forward", 4): ("displacement_per_100_iterations_m", reference.STAGE2_FORWARD),
    ("forward", 6): ("displacement_per_100_iterations_m", reference.STAGE4_FORWARD),
    ("anticlockwise", 4): ("heading_change_per_100_iterations_deg", reference.SHARP_TURN),
}


@dataclass(frozen=True)
class ManoeuvreParts:
    rollout: RolloutParts
    camera: CameraSpec
    camera_every: int  # physics steps between head-camera frames; 0 = no camera

    @property
    def behaviour(self) -> str:
        return self.rollout.spec.plan.behaviour

    @property
    def modules(self) -> int:
        return len(self.rollout.spec.genotype.modules)


def parse(cfg: DictConfig) -> ManoeuvreParts:
    """Validate everything before any work; UserError names the bad value."""
    parts = parse_rollout(cfg)
    camera = from_config(CameraSpec, cfg.camera)
    camera.validate()
    tick_s = parts.spec.tick_s
    if not 0 <= cfg.camera_rate_hz <= 1.0 / tick_s * 10:
        raise UserError(f"camera_rate_hz must be 0 (off) to 100, got {cfg.camera_rate_hz}")
    dt = parts.spec.physics.dt
    camera_every = round(1.0 / (cfg.camera_rate_hz * dt)) if cfg.camera_rate_hz else 0
    return ManoeuvreParts(parts, camera, camera_every)


def _pulse(plan: ManoeuvrePlan, servos: int, genome: Genome) -> dict[str, Any] | None:
    """The turn's held servo (both numberings) and the level its genome was trained on;
    None for forward and backward."""
    if not plan.pulse_servos:
        return None
    index = plan.pulse_servos[0]
    return {
        "servo_thesis_numbering": servos - index,
        "servo_index_head_first": index,
        "level_rad": wave_from_dict(genome.signal).held_level,
    }


def drive(parts: ManoeuvreParts, genome: Genome, log: RunLog, advance) -> tuple[Rollout, dict]:
    """One rollout, logged at the record rate, with the head camera at its own rate."""
    spec = parts.rollout.spec

    watchers = []
    if parts.camera_every:
        camera = CameraLog(log, "o1", parts.camera, spec.genotype.modules[0])

        def on_camera(scene: Scene) -> None:
            lens, yaw = head_pose(scene.organisms[0].body)
            rgb, _ = render(scene.world.client, parts.camera, lens, yaw)
            camera.log_frame(rgb, scene.time_s)

        watchers.append(Watcher(parts.camera_every, on_camera))
    events = EventLog(log)
    events.note(
        0.0, "o1", f"{parts.behaviour}, {parts.modules} modules, {spec.iterations} iterations"
    )
    started = time.perf_counter()
    result = rollout(
        spec,
        genome,
        on_sample=sample_logger(log, spec.genotype),
        on_progress=advance,
        watchers=watchers,
    )
    wall = time.perf_counter() - started
    m = result.metrics
    events.note(
        m["seconds"],
        "o1",
        f"done: {m['displacement_per_100_iterations_m']:.3f} m and "
        f"{m['heading_change_per_100_iterations_deg']:+.1f}° per 100 iterations",
    )
    alone = judge_free_run(genome, wave_from_dict(genome.signal), JUDGE_PERIODS)
    info = {
        "genome_free_run": alone.report(),
        "period_ticks": result.period_ticks,
        "dispatch_lag_ticks": result.lag_ticks,
        "period_s": result.period_ticks * spec.tick_s,
        "wall_s": wall,
    }
    return result, info


def _thesis(parts: ManoeuvreParts, metrics: dict[str, float]) -> dict[str, Any] | None:
    if (parts.behaviour, parts.modules) not in THESIS:
        return None
    metric, ref = THESIS[(parts.behaviour, parts.modules)]
    return {"metric": metric, "value": ref.value, "source": ref.source, "ours": metrics[metric]}


def main(cfg: DictConfig) -> dict[str, Any]:
    """The Hydra task of `selfrep manoeuvre`."""
    run_dir, parts = start_run(parse, cfg)
    rp, spec = parts.rollout, parts.rollout.spec
    clock = time.perf_counter()
    with (
        RunLog(run_dir / "log.mcap", run_metadata(COMMAND, cfg, rp.seed)) as log,
        live_server(log, cfg.live_host, cfg.live_port, cfg.live, "selfrep manoeuvre"),
    ):
        genome, attempts = rp.genome, []
        if genome is None:
            from selfrep_cli.brain import select_genome  # torch: a replay never imports it

            genome, attempts = select_genome(
                rp.recipe, rp.genome_attempts, loss_logger(log, epoch_seconds=0.0)
            )
        genome.save(run_dir / "genome.json")
        training_s = time.perf_counter() - clock
        with progress_bar(f"{parts.behaviour} ({parts.modules} modules)", spec.steps) as advance:
            result, info = drive(parts, genome, log, advance)
        clock = time.perf_counter()

    from selfrep_cli.analysis.figures import plot_path  # matplotlib: after the physics

    trace, metrics = result.trace, result.metrics
    positions = trace.array("positions")
    plot_path(
        trace.array("com")[:, :2],
        trace.array("heading"),
        trace.array("time"),
        (positions[0], positions[-1]),
        f"{parts.behaviour}: {parts.modules} modules, {spec.iterations} iterations, "
        f"{spec.friction.model} friction",
        run_dir / "figures" / "path.png",
    )
    simulation_s = info.pop("wall_s")
    summary = {
        "command": COMMAND,
        "behaviour": parts.behaviour,
        "modules": parts.modules,
        "servos": spec.genotype.servo_count,
        "iteration_s": spec.tick_s,
        "friction_model": spec.friction.model,
        "feedback": spec.feedback,
        "dispatch": {
            "order_head_first_indices": list(spec.plan.order),
            "thesis_order": spec.plan.thesis_order,
            "lag_periods": spec.lag_periods,
            "pulse": _pulse(spec.plan, spec.genotype.servo_count, genome),
            **info,
        },
        "genome": {
            "file": "genome.json",
            "trained_here": rp.genome is None,
            "attempts": attempts,
            **genome.training,
        },
        "metrics": metrics,
        "thesis": _thesis(parts, metrics),
        "run_directory": str(run_dir),
        "files": {"log": "log.mcap", "path_figure": "figures/path.png"},
    }
    summary["timing"] = {
        "training_s": training_s,
        "simulation_s": simulation_s,
        "writing_s": time.perf_counter() - clock,
        "simulated_s": metrics["seconds"],
        "real_time_factor": metrics["seconds"] / simulation_s if simulation_s > 0 else None,
        "camera_rate_hz": cfg.camera_rate_hz,
    }
    write_summary(run_dir, summary)
    print_manoeuvre_report(summary)
    return summary
