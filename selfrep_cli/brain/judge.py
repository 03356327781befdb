"""Does a genome hold its trained wave closed loop? Its free run, measured."""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from selfrep_cli.brain.freerun import free_run
from selfrep_cli.brain.genome import Genome
from selfrep_cli.signals import WaveSpec, fundamental_period, generate, wave_from_dict
from selfrep_cli.signals.oscillation import (
    OscillationReport,
    compare_to_target,
    measure_oscillation,
)

# The closed-loop horizon every command judges a genome over, in periods of its wave.
JUDGE_PERIODS = 60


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

    def report(self) -> dict[str, Any]:
        """What a summary says of a genome's free run."""
        match = self.match
        return {
            "periods": len(self.generated) / self.period,
            "verdict": self.oscillation.verdict,
            "holds_the_trained_wave": bool(match["matches_target"]),
            "amplitude_error": match["amplitude_error"],
            "period_error": match["period_error"],
            "period_steps": self.oscillation.period,
            "target_period_steps": self.target_oscillation.period,
            "amplitude_early": self.oscillation.amplitude_early,
            "amplitude_late": self.oscillation.amplitude_late,
            "within_servo_range": self.oscillation.within_limit,
        }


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


def free_run_verdict(genome: Genome) -> tuple[dict[str, Any], FreeRunJudgement]:
    """The genome alone, closed loop, against its training wave: the report with the
    verdict in words, and the judgement (its trajectories) for the figure."""
    judged = judge_free_run(genome, wave_from_dict(genome.signal), JUDGE_PERIODS)
    report = judged.report()
    if report["holds_the_trained_wave"]:
        words = "still the trained wave"
    elif report["verdict"] == "sustained":
        words = "another cycle than the trained wave"
    else:
        words = f"no oscillation ({report['verdict'].replace('_', ' ')})"
    return {**report, "in_words": words}, judged
