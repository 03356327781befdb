"""`selfrep train-cpg`: train an FTDNN on a CPG wave, then let it run closed loop.

Reproduces thesis §5.2 (fig. 5.1, the MSE curve; fig. 5.2, the network's own output
against the training wave) and asks the question the thesis answers only by eye: over
a long free run, does the network hold the oscillation or settle to a fixed point?
`train_genome` is the reusable part: later commands call it to get a genome.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np
import torch
from omegaconf import DictConfig
from rich.table import Table

from selfrep_cli.analysis.figures import plot_free_run, plot_mse_curve
from selfrep_cli.analysis.oscillation import (
    OscillationReport,
    compare_to_target,
    measure_oscillation,
    tracking_error,
)
from selfrep_cli.brain import (
    FocusedTDNN,
    FtdnnTopology,
    Genome,
    LayeredRecurrent,
    LrnTopology,
    MinMaxScaling,
    TrainSettings,
    free_run,
    train_network,
)
from selfrep_cli.brain.training import EpochReport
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
from selfrep_cli.record import RunLog
from selfrep_cli.record.schemas import SERVO_ANGLES, TRAIN_LOSS
from selfrep_cli.signals import (
    WaveSpec,
    fundamental_period,
    generate,
    tapped_delay_samples,
    wave_to_dict,
)

COMMAND = "train-cpg"
MAX_PERIOD_STEPS = 10_000
MAX_STEPS = 2_000_000
# The (and the thesis comparison's) long horizon; shorter runs are flagged.
LONG_HORIZON_PERIODS = 50


@dataclass(frozen=True)
class CpgJobParts:
    """The validated pieces of a train-cpg config."""

    wave: WaveSpec
    topology: FtdnnTopology | LrnTopology
    settings: TrainSettings
    seed: int
    val_fraction: float
    train_periods: float
    freerun_periods: float
    dt: float
    signal_name: str


@dataclass
class CpgTraining:
    genome: Genome
    history: list[EpochReport]
    period: float
    target: np.ndarray
    generated: np.ndarray
    oscillation: OscillationReport
    target_oscillation: OscillationReport


def parse_parts(cfg: DictConfig) -> CpgJobParts:
    """Turn the composed config into validated parts; UserError names a bad value."""
    require_finite(cfg)
    s, b, t = cfg.signal, cfg.brain, cfg.train
    if b.kind != "ftdnn":
        raise UserError(f"brain.kind must be ftdnn for train-cpg, got {b.kind!r}")
    wave = from_config(WaveSpec, s)
    wave.validate()
    topology = FtdnnTopology(servos=s.servos, delays=b.delays, hidden=b.hidden)
    topology.validate()
    settings = from_config(TrainSettings, t)
    settings.validate()
    if not 0 <= t.val_fraction <= 1:
        raise UserError(f"train.val_fraction must be in [0, 1], got {t.val_fraction}")
    period = fundamental_period(wave)
    if period > MAX_PERIOD_STEPS:
        raise UserError(f"the wave's period of {period:g} steps exceeds {MAX_PERIOD_STEPS}")
    train_steps = s.train_periods * period
    if not topology.delays + 3 <= train_steps <= MAX_STEPS:
        raise UserError(
            f"signal.train_periods × period must give {topology.delays + 3} to {MAX_STEPS} "
            f"training steps, got {train_steps:g}"
        )
    horizon = cfg.freerun.periods * period
    if not max(2.0, (topology.delays + 2) / period) <= cfg.freerun.periods or horizon > MAX_STEPS:
        raise UserError(
            f"freerun.periods must be at least 2 (and cover {topology.delays + 2} steps) "
            f"and give at most {MAX_STEPS} steps, got {cfg.freerun.periods}"
        )
    if s.dt <= 0:
        raise UserError(f"signal.dt must be positive seconds, got {s.dt}")
    return CpgJobParts(
        wave,
        topology,
        settings,
        t.seed,
        t.val_fraction,
        s.train_periods,
        cfg.freerun.periods,
        s.dt,
        s.name,
    )


def _tensor(x: np.ndarray) -> torch.Tensor:
    return torch.as_tensor(x, dtype=torch.float64)


def train_genome(
    parts: CpgJobParts,
    on_epoch: Callable[[EpochReport], None] | None = None,
) -> tuple[Genome, list[EpochReport], np.ndarray]:
    """Train a genome on the configured wave; returns it, its history and the trajectory."""
    torch.manual_seed(parts.seed)
    topo = parts.topology
    period = fundamental_period(parts.wave)
    steps = math.ceil(parts.train_periods * period) + topo.delays + 1
    trajectory = generate(parts.wave, steps, seed=parts.seed)
    scaling = MinMaxScaling.fit(trajectory)

    recurrent = isinstance(topo, LrnTopology)

    def samples(traj: np.ndarray) -> tuple[torch.Tensor, torch.Tensor]:
        if recurrent:  # the whole sequence in, the sequence one step later out
            scaled = _tensor(scaling.scale(traj))
            return scaled[:-1], scaled[1:]
        taps, targets = tapped_delay_samples(traj, topo.delays)
        return _tensor(scaling.scale(taps, servo_axis=1)), _tensor(scaling.scale(targets))

    train = samples(trajectory)
    # A periodic wave repeats itself, so a held-out tail of it would only repeat training
    # samples. Validation samples the same wave half a step off the training grid instead.
    val_steps = max(round(steps * parts.val_fraction), topo.delays + 2)
    val = (
        samples(generate(parts.wave, val_steps, seed=parts.seed + 1, start=0.5))
        if parts.val_fraction > 0
        else None
    )

    model = (LayeredRecurrent(topo) if recurrent else FocusedTDNN(topo)).to(torch.float64)
    history = train_network(model, train, val, parts.settings, on_epoch)
    final = history[-1]
    if not math.isfinite(final.train_mse):
        raise UserError(
            f"training diverged (MSE {final.train_mse}) with train.method={parts.settings.method}"
            f"; lower train.lr"
        )
    genome = Genome.from_model(
        model,
        scaling,
        parts.wave.servo_limit,
        signal={"name": parts.signal_name, **wave_to_dict(parts.wave), "dt": parts.dt},
        training={
            "method": parts.settings.method,
            "epochs_run": final.epoch,
            "seed": parts.seed,
            "train_mse": final.train_mse,
            "val_mse": final.val_mse,
        },
    )
    return genome, history, trajectory


def loss_logger(
    log: RunLog,
    advance: Callable[[int], None] | None = None,
    epoch_seconds: float = 1.0,
) -> Callable[[EpochReport], None]:
    """An epoch callback that logs `/train/loss` at log time epoch × `epoch_seconds`.

    train-cpg has no simulated time and spreads the epochs one second apart; a job that
    also simulates passes 0, so that training sits at the start and does not stretch the
    log's timeline (the epoch is in every message).
    """
    log.json_channel("/train/loss", TRAIN_LOSS)

    def on_epoch(rep: EpochReport) -> None:
        log.log_json(
            "/train/loss",
            {"epoch": rep.epoch, "train_mse": rep.train_mse, "val_mse": rep.val_mse},
            time_s=rep.epoch * epoch_seconds,
        )
        if rep.epoch and advance is not None:
            advance(1)

    return on_epoch


def run_train_cpg(parts: CpgJobParts, log: RunLog, advance: Callable[[int], None]) -> CpgTraining:
    """Train, free-run and measure, logging every epoch and step to `log`."""
    on_epoch = loss_logger(log, advance)
    log.json_channel("/cpg/target", SERVO_ANGLES)
    log.json_channel("/cpg/generated", SERVO_ANGLES)

    genome, history, trajectory = train_genome(parts, on_epoch)
    judged = judge_free_run(genome, parts.wave, parts.freerun_periods, trajectory)
    for step in range(len(judged.generated)):
        t = step * parts.dt
        log.log_json("/cpg/target", {"step": step, "angles": judged.target[step].tolist()}, t)
        log.log_json("/cpg/generated", {"step": step, "angles": judged.generated[step].tolist()}, t)
    return CpgTraining(
        genome,
        history,
        judged.period,
        judged.target,
        judged.generated,
        judged.oscillation,
        judged.target_oscillation,
    )


@dataclass
class FreeRunJudgement:
    period: float
    target: np.ndarray
    generated: np.ndarray
    oscillation: OscillationReport
    target_oscillation: OscillationReport

    @property
    def match(self) -> dict[str, object]:
        """compare_to_target's verdict and the errors behind it."""
        return compare_to_target(self.oscillation, self.target_oscillation)

    @property
    def holds_the_wave(self) -> bool:
        return bool(self.match["matches_target"])


def judge_free_run(
    genome: Genome, wave: WaveSpec, periods: float, trajectory: np.ndarray | None = None
) -> FreeRunJudgement:
    """Run a genome closed loop for `periods` from the wave's first samples and measure it.

    The seed window is the start of the training `trajectory` if given, else of the
    noise-free wave; the target is always the noise-free wave.
    """
    clean = replace(wave, noise=0.0)
    period = fundamental_period(wave)
    horizon = math.ceil(periods * period)
    taps = genome.topology.delays + 1
    seed_window = (trajectory if trajectory is not None else generate(clean, taps))[:taps]
    generated = free_run(genome.numpy_brain(), seed_window, horizon)
    target = generate(clean, horizon)
    limit = wave.servo_limit
    return FreeRunJudgement(
        period,
        target,
        generated,
        measure_oscillation(generated, servo_limit=limit),
        measure_oscillation(target, servo_limit=limit),
    )


def _summary(parts: CpgJobParts, result: CpgTraining, files: dict[str, str]) -> dict[str, Any]:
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


def main(cfg: DictConfig) -> dict[str, Any]:
    """The Hydra task of `selfrep train-cpg`."""
    run_dir, parts = start_run(parse_parts, cfg)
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
    write_json(run_dir / "summary.json", summary)
    print_report(summary, run_dir)
    return summary
