"""Metrics recomputed from runs' logs (not from their summaries), one extractor per command.

Each extractor takes a run's `LogContents` (and its directory, for the genome file a run
wrote) and returns tidy rows, one per thing measured, each naming the run it came from. A
log cut off by a crash gives what it holds; what it lacks is simply not there.
"""

from __future__ import annotations

import hashlib
import math
from collections.abc import Callable
from dataclasses import asdict
from pathlib import Path
from typing import Any

import numpy as np
from omegaconf import DictConfig, OmegaConf

from selfrep_cli.analysis.replication import colony_outcome, snapshot_agreement
from selfrep_cli.behaviour.locomotion import locomotion_metrics
from selfrep_cli.record import LogContents
from selfrep_cli.record.channels import (
    CompareResult,
    EvolveGeneration,
    EvolveResult,
    OrganismPose,
    ServoAngles,
    StageRollout,
    TrainLoss,
    VisionSample,
    VisionSnapshot,
    from_message,
)
from selfrep_cli.record.history import history_of
from selfrep_cli.signals.oscillation import compare_to_target, measure_oscillation

Row = dict[str, Any]


def run_config(log: LogContents) -> DictConfig:
    yaml = log.metadata.get("config", {}).get("yaml")
    return OmegaConf.create(yaml) if yaml else OmegaConf.create({})


def run_command(log: LogContents) -> str | None:
    return log.metadata.get("run", {}).get("command")


def _seed(log: LogContents) -> int | None:
    seed = log.metadata.get("run", {}).get("seed")
    return int(seed) if seed not in (None, "") else None


def config_digest(log: LogContents) -> str:
    """What the run was asked to do: two runs with one digest are the same experiment (a
    sweep's default point often reappears in another sweep) and count once."""
    import hashlib

    return hashlib.sha256(log.metadata.get("config", {}).get("yaml", "").encode()).hexdigest()[:16]


def _base(log: LogContents, run_dir: Path) -> Row:
    return {
        "run": str(run_dir),
        "seed": _seed(log),
        "complete_log": log.complete,
        "config": config_digest(log),
    }


def train_cpg_rows(log: LogContents, run_dir: Path) -> list[Row]:
    cfg = run_config(log)
    loss = log.read("/train/loss", TrainLoss)
    target = np.array([m.angles for m in log.read("/cpg/target", ServoAngles)])
    generated = np.array([m.angles for m in log.read("/cpg/generated", ServoAngles)])
    row = {
        **_base(log, run_dir),
        "signal": OmegaConf.select(cfg, "signal.name"),
        "servos": OmegaConf.select(cfg, "signal.servos"),
        "epochs": max((m.epoch for m in loss), default=None),
        "initial_mse": loss[0].train_mse if loss else None,
        "final_mse": loss[-1].train_mse if loss else None,
    }
    if row["initial_mse"] and row["final_mse"]:
        row["mse_reduction"] = row["initial_mse"] / row["final_mse"]
    if len(generated) >= 20 and len(target) == len(generated):
        limit = float(OmegaConf.select(cfg, "signal.servo_limit") or 0.5)
        run, wave = measure_oscillation(generated, limit), measure_oscillation(target, limit)
        row["free_run_verdict"] = run.verdict
        row["holds_the_trained_wave"] = bool(compare_to_target(run, wave)["matches_target"])
    genome = run_dir / "genome.json"
    if genome.is_file():
        row.update(_stability(genome))
    return [row]


def _stability(path: Path) -> Row:
    from selfrep_cli.analysis.floquet import cycle_stability
    from selfrep_cli.brain import load_genome

    genome = load_genome(path)
    if genome.kind == "lrn":
        return {}
    s = cycle_stability(genome, genome.seed_window())
    return {
        "attractor": s.kind,
        "floquet_verdict": s.verdict,
        "largest_other_multiplier": s.largest_other,
    }


def loss_curve_rows(log: LogContents, run_dir: Path) -> list[Row]:
    cfg = run_config(log)
    return [
        {"run": str(run_dir), "signal": OmegaConf.select(cfg, "signal.name"), **asdict(m)}
        for m in log.read("/train/loss", TrainLoss)
    ]


def manoeuvre_rows(log: LogContents, run_dir: Path) -> list[Row]:
    cfg = run_config(log)
    stamped = [m for m in log.messages if m.topic == "/organism/o1/pose"]
    if len(stamped) < 4:
        return []
    time = np.array([m.log_time_ns for m in stamped]) / 1e9
    poses = [from_message(OrganismPose, m.data) for m in stamped]
    com = np.array([[p.x, p.y] for p in poses])
    heading = np.array([p.heading for p in poses])
    iterations = int(OmegaConf.select(cfg, "iterations") or round(time[-1] / 0.1))
    tick = float(OmegaConf.select(cfg, "controller.tick") or 0.1)
    period_ticks = float(OmegaConf.select(cfg, "signal.period") or 24)
    genome = run_dir / "genome.json"
    if genome.is_file():
        from selfrep_cli.brain import load_genome

        period_ticks = load_genome(genome).period_ticks()
    m = locomotion_metrics(time, com, heading, iterations, period_ticks * tick)
    return [
        {
            **_base(log, run_dir),
            "behaviour": OmegaConf.select(cfg, "behaviour"),
            "modules": OmegaConf.select(cfg, "modules"),
            "friction": OmegaConf.select(cfg, "world.friction.model"),
            "feedback": OmegaConf.select(cfg, "controller.feedback") or "commanded",
            "pulse_servo": OmegaConf.select(cfg, "pulse_servo"),
            "trained_lag": float(OmegaConf.select(cfg, "trained_lag") or 0.0),
            # The dispatch lag between servos, in periods; "1/N" when it follows the body.
            "lag_periods": str(OmegaConf.select(cfg, "controller.lag_periods") or "1/N"),
            "given_genome": OmegaConf.select(cfg, "genome") is not None,
            "displacement_per_100_iterations_m": m["displacement_per_100_iterations_m"],
            "progress_per_100_iterations_m": m["progress_per_100_iterations_m"],
            "turn_per_100_iterations_deg": m["heading_change_per_100_iterations_deg"],
            "lateral_drift_m": m["lateral_drift_m"],
            "drift_share": abs(m["lateral_drift_m"]) / max(m["displacement_m"], 1e-9),
            "com_travel_m": m["displacement_m"],
            "straightness": m["straightness"],
        }
    ]


def compare_rows(log: LogContents, run_dir: Path) -> list[Row]:
    return [{"run": str(run_dir), **asdict(m)} for m in log.read("/compare/result", CompareResult)]


def vision_rows(log: LogContents, run_dir: Path) -> list[Row]:
    samples = log.read("/vision/sample", VisionSample)
    if not samples:
        return []
    binary = [(s.label == "module") == (s.predicted == "module") for s in samples]
    errors = [
        abs(math.degrees(s.bearing_estimate - s.bearing))
        for s in samples
        if s.label == "module" and s.predicted == "module" and s.bearing_estimate is not None
    ]
    cfg = run_config(log)
    return [
        {
            **_base(log, run_dir),
            "width_px": OmegaConf.select(cfg, "camera.width"),
            "threshold": OmegaConf.select(cfg, "vision.threshold"),
            "held_out": len(samples),
            "accuracy_module_vs_rest": float(np.mean(binary)),
            "accuracy_5_classes": float(np.mean([s.label == s.predicted for s in samples])),
            "bearing_error_median_deg": float(np.median(errors)) if errors else None,
        }
    ]


def evolve_rows(log: LogContents, run_dir: Path) -> list[Row]:
    results = log.read("/evolve/result", EvolveResult)
    if not results:
        return []
    r = results[-1]
    start, evolved = r.start, r.evolved
    return [
        {
            **_base(log, run_dir),
            "behaviour": r.behaviour,
            "fitness_kind": r.fitness_kind,
            "generations": r.generations,
            "start_fitness": start["fitness"],
            "evolved_fitness": evolved["fitness"],
            "start_progress_per_100_iterations_m": start["progress_per_100_iterations_m"],
            "evolved_progress_per_100_iterations_m": evolved["progress_per_100_iterations_m"],
            "start_turn_per_100_iterations_deg": start["heading_change_per_100_iterations_deg"],
            "evolved_turn_per_100_iterations_deg": evolved["heading_change_per_100_iterations_deg"],
            "evolved_com_travel_m": evolved["displacement_m"],
            "evolved_drift_share": abs(evolved["lateral_drift_m"])
            / max(evolved["displacement_m"], 1e-9),
            "evolved_free_run": r.evolved_free_run,
            **_unseen(r.out_of_sample),
        }
    ]


def _unseen(scored: dict[str, Any]) -> Row:
    """Both genomes on rollouts they were not evolved on (empty for a run logged before)."""
    if not scored:
        return {}
    start, evolved = scored["start"], scored["evolved"]
    return {
        "unseen_start_progress_per_100_iterations_m": start["progress_per_100_iterations_m"],
        "unseen_evolved_progress_per_100_iterations_m": evolved["progress_per_100_iterations_m"],
        "unseen_evolved_turn_per_100_iterations_deg": evolved[
            "heading_change_per_100_iterations_deg"
        ],
        "unseen_evolved_com_travel_m": evolved["displacement_m"],
    }


def evolve_curve_rows(log: LogContents, run_dir: Path) -> list[Row]:
    results = log.read("/evolve/result", EvolveResult)
    behaviour = results[-1].behaviour if results else None
    generations = log.read("/evolve/generation", EvolveGeneration)
    return [{"run": str(run_dir), "behaviour": behaviour, **asdict(g)} for g in generations]


def replicate_rows(log: LogContents, run_dir: Path) -> list[Row]:
    cfg = run_config(log)
    history = history_of(log)
    if not history.born:
        return []  # a log without the colony's lifecycle channels (or cut off before one)
    snapshots = log.read("/vision/snapshot", VisionSnapshot)
    agreement = snapshot_agreement(snapshots)
    genomes = {p.parent.name: p.read_bytes() for p in (run_dir / "organisms").glob("*/genome.json")}
    digests = {name: hashlib.sha256(data).hexdigest() for name, data in genomes.items()}
    organisms = colony_outcome(history, digests)
    homing = history.homing_times()
    return [
        {
            **_base(log, run_dir),
            "stages": OmegaConf.select(cfg, "stages"),
            "generations": OmegaConf.select(cfg, "generations"),
            "sensing": OmegaConf.select(cfg, "sensing"),
            "growth": OmegaConf.select(cfg, "brain.growth"),
            "organisms_at_end": organisms["count"],
            "all_three_modules": bool(organisms["final"])
            and set(organisms["final"].values()) == {3},
            "identical_genomes": organisms["identical_genomes"],
            "docks": len(history.docks),
            "splits": len(history.splits),
            "failed": history.failed,
            "simulated_s": history.end_s,
            "snapshot_agreement": agreement.get("accuracy"),
            "organism_taken_for_module": agreement.get("organism_taken_for_module"),
            "factory": OmegaConf.select(cfg, "factory.rule.kind"),
            "doublings_s": ", ".join(f"{t:.0f}" for t in history.doubling_times()),
            "homing_longest_s": homing["longest_s"],
            "homing_gave_up": homing["gave_up"],
        }
    ]


def stage_rollout_rows(log: LogContents, run_dir: Path) -> list[Row]:
    return [
        {"run": str(run_dir), **{k: v for k, v in asdict(m).items() if k != "composition"}}
        for m in log.read("/replicate/stage_rollout", StageRollout)
    ]


# Per command, the tables its logs feed: table name → extractor.
EXTRACTORS: dict[str, dict[str, Callable[[LogContents, Path], list[Row]]]] = {
    "train-cpg": {"train_cpg": train_cpg_rows, "mse_curves": loss_curve_rows},
    "manoeuvre": {"manoeuvre": manoeuvre_rows},
    "compare-lrn-mlp": {"compare": compare_rows},
    "train-vision": {"vision": vision_rows},
    "evolve": {"evolve": evolve_rows, "evolve_curves": evolve_curve_rows},
    "replicate": {"replicate": replicate_rows, "stage_rollouts": stage_rollout_rows},
}
