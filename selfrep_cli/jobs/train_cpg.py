"""`selfrep train-cpg`: train an FTDNN on a CPG wave, then let it run closed loop.

Reproduces thesis §5.2 (fig. 5.1, the MSE curve; fig. 5.2, the network's own output
against the training wave) and asks the question the thesis answers only by eye: over
a long free run, does the network hold the oscillation or settle to a fixed point?
Training itself lives in `brain` (`train_genome`), so every command trains alike.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from omegaconf import DictConfig
from rich.table import Table

from selfrep_cli.analysis.figures import plot_free_run, plot_mse_curve
from selfrep_cli.analysis.floquet import cycle_stability
from selfrep_cli.brain import EpochReport, Genome, GenomeRecipe, judge_free_run, train_genome
from selfrep_cli.config.parse import parse_recipe
from selfrep_cli.jobs.run import start_run
from selfrep_cli.record import RunLog
from selfrep_cli.record.channels import ServoAngles
from selfrep_cli.record.files import write_summary
from selfrep_cli.record.metadata import run_metadata
from selfrep_cli.record.training import loss_logger
from selfrep_cli.signals.oscillation import OscillationReport, compare_to_target, tracking_error
from selfrep_cli.terminal import console, progress_bar

COMMAND = "train-cpg"
# The (and the thesis comparison's) long horizon; shorter runs are flagged.
LONG_HORIZON_PERIODS = 50


@dataclass
class CpgTraining:
    genome: Genome
    history: list[EpochReport]
    period: float
    target: np.ndarray
    generated: np.ndarray
    oscillation: OscillationReport
    target_oscillation: OscillationReport


def run_train_cpg(parts: GenomeRecipe, log: RunLog, advance: Callable[[int], None]) -> CpgTraining:
    """Train, free-run and measure, logging every epoch and step to `log`."""
    on_epoch = loss_logger(log, advance)
    log.json_channel("/cpg/target", ServoAngles)
    log.json_channel("/cpg/generated", ServoAngles)

    genome, history, trajectory = train_genome(parts, on_epoch)
    judged = judge_free_run(genome, parts.wave, parts.freerun_periods, trajectory)
    for step in range(len(judged.generated)):
        t = step * parts.dt
        log.log("/cpg/target", ServoAngles(step, judged.target[step].tolist()), t)
        log.log("/cpg/generated", ServoAngles(step, judged.generated[step].tolist()), t)
    return CpgTraining(
        genome,
        history,
        judged.period,
        judged.target,
        judged.generated,
        judged.oscillation,
        judged.target_oscillation,
    )


def _summary(parts: GenomeRecipe, result: CpgTraining, files: dict[str, str]) -> dict[str, Any]:
    first, last = result.history[0], result.history[-1]
    two_periods = max(2, round(2 * result.period))
    rms_early, rms_late = tracking_error(result.generated, result.target, two_periods)
    return {
        "command": COMMAND,
        "signal": result.genome.signal,
        "brain": {"kind": "ftdnn", **parts.topology.as_dict()},
        "training": {
            "method": parts.settings.method,
            "epochs_run": last.epoch,
            "seed": parts.seed,
            "mse_units": "scaled to [-1, 1] per servo (mapminmax)",
            "validation": "the same wave sampled half a step off the training grid",
            "initial_train_mse": first.train_mse,
            "final_train_mse": last.train_mse,
            "final_val_mse": last.val_mse,
            "train_mse_reduction": first.train_mse / last.train_mse if last.train_mse else None,
        },
        "stability": cycle_stability(result.genome, result.genome.seed_window()).to_dict(),
        "free_run": {
            "steps": len(result.generated),
            "periods": len(result.generated) / result.period,
            "shorter_than_50_periods": len(result.generated) / result.period < LONG_HORIZON_PERIODS,
            **compare_to_target(result.oscillation, result.target_oscillation),
            "target_fundamental_period_steps": result.period,
            "target_dominant_period_steps": result.target_oscillation.period,
            "rms_error_first_two_periods": rms_early,
            "rms_error_last_two_periods": rms_late,
            "target_phase_lag_steps": result.target_oscillation.phase_lag,
            "target_amplitude": result.target_oscillation.amplitude_late,
            **result.oscillation.to_dict(),
        },
        "files": files,
    }


def _fmt(x: float | None, spec: str = ".3f") -> str:
    return "—" if x is None else format(x, spec)


def verdict_phrase(fr: dict[str, Any]) -> str:
    """The verdict in words: which attractor the free run ended on."""
    verdict = fr["verdict"].replace("_", " ")
    if fr["fixed_point"] is not None:
        verdict += " at [" + ", ".join(f"{v:+.3f}" for v in fr["fixed_point"]) + "] rad"
    if fr["verdict"] == "sustained":
        verdict += (
            ", the trained wave"
            if fr["matches_target"]
            else f", but another cycle than the trained wave (period {fr['period']:.1f} steps"
            f"{'' if fr['within_limit'] else ', outside the servo range'})"
        )
    return verdict


def print_report(summary: dict[str, Any], run_dir: Path) -> None:
    fr, tr = summary["free_run"], summary["training"]
    table = Table(title=f"free run: {fr['periods']:.0f} periods, closed loop")
    for col in ("servo", "amp early", "amp late", "target amp", "lag → next", "target lag"):
        table.add_column(col, justify="right")
    servos = len(fr["amplitude_early"]) or len(fr["target_amplitude"])
    for i in range(servos):
        lag = fr["phase_lag"][i] if i < len(fr["phase_lag"]) else None
        tlag = fr["target_phase_lag_steps"][i] if i < servos - 1 else None
        table.add_row(
            str(i + 1),
            _fmt(fr["amplitude_early"][i] if fr["amplitude_early"] else None),
            _fmt(fr["amplitude_late"][i] if fr["amplitude_late"] else None),
            _fmt(fr["target_amplitude"][i]),
            _fmt(lag, ".1f"),
            _fmt(tlag, ".1f"),
        )
    console.print(table)
    verdict = verdict_phrase(fr)
    console.print(f"verdict: [bold]{verdict}[/bold]")
    console.print(
        f"dominant period {_fmt(fr['period'], '.1f')} steps "
        f"(target {_fmt(fr['target_dominant_period_steps'], '.1f')}); "
        f"inside ±{fr['servo_limit']} rad: {'yes' if fr['within_limit'] else 'no'} "
        f"(max |θ| {fr['max_abs']:.3f})"
    )
    console.print(
        f"RMS error against the wave: {fr['rms_error_first_two_periods']:.3g} rad over the "
        f"first two periods, {fr['rms_error_last_two_periods']:.3g} over the last two"
    )
    console.print(
        f"MSE {tr['initial_train_mse']:.3g} → {tr['final_train_mse']:.3g} train, "
        f"{_fmt(tr['final_val_mse'], '.3g')} validation, after {tr['epochs_run']} "
        f"{tr['method'].upper()} epochs"
    )
    console.print(f"run directory: {run_dir}")


def parse(cfg: DictConfig) -> GenomeRecipe:
    """Validate the signal, brain and train groups before any work (the job protocol)."""
    return parse_recipe(cfg)


def main(cfg: DictConfig) -> dict[str, Any]:
    """The Hydra task of `selfrep train-cpg`."""
    run_dir, parts = start_run(parse, cfg)
    metadata = run_metadata(COMMAND, cfg, parts.seed)
    with (
        RunLog(run_dir / "log.mcap", metadata) as log,
        progress_bar(f"train {parts.settings.method}", parts.settings.epochs) as advance,
    ):
        result = run_train_cpg(parts, log, advance)

    genome_path = run_dir / "genome.json"
    result.genome.save(genome_path)
    name = parts.signal_name
    files = {
        "log": "log.mcap",
        "genome": genome_path.name,
        "mse_figure": "figures/mse.png",
        "freerun_figure": "figures/freerun.png",
    }
    summary = _summary(parts, result, files)
    plot_mse_curve(
        [h.epoch for h in result.history],
        [h.train_mse for h in result.history],
        [h.val_mse for h in result.history],
        f"FTDNN training on the {name} wave ({parts.settings.method.upper()}, "
        f"{parts.topology.delays} delays, {parts.topology.hidden} hidden)",
        run_dir / files["mse_figure"],
    )
    plot_free_run(
        result.target,
        result.generated,
        parts.dt,
        result.period,
        parts.wave.servo_limit,
        f"Closed-loop free run against the {name} training wave\n"
        f"verdict: {verdict_phrase(summary['free_run'])}",
        run_dir / files["freerun_figure"],
    )
    write_summary(run_dir, summary)
    print_report(summary, run_dir)
    return summary
