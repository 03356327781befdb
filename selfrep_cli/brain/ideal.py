"""An ideal CPG in place of a trained network: it holds its sine waves exactly.

A sine obeys x[t+1] = 2·cos(ω)·x[t] − x[t−1], so this brain never drifts off its wave;
what is left to measure is the dispatch, the pulse, the bend and the body (tests of the
manoeuvres' mechanism, `python -m bench.gaits`). It has what any brain has (`Brain`).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from selfrep_cli.brain.compose import GenomeLibrary
from selfrep_cli.brain.ftdnn import FtdnnTopology


@dataclass(frozen=True)
class IdealCpg:
    servos: int
    period: float = 24.0  # ticks
    amplitude: float = 0.4
    offset: float = 0.0  # added to every oscillating servo (a wave bent to one side)
    held: dict[int, float] = field(default_factory=dict)  # servo → constant level
    taps: int = 3

    def numpy_brain(self) -> Callable[[np.ndarray], np.ndarray]:
        c = 2 * math.cos(2 * math.pi / self.period)
        held = np.zeros(self.servos, dtype=bool)
        level = np.zeros(self.servos)
        for servo, value in self.held.items():
            held[servo], level[servo] = True, value
        offset = self.offset

        def brain(window: np.ndarray) -> np.ndarray:  # (servos, taps), newest first
            wave = offset + c * (window[:, 0] - offset) - (window[:, 1] - offset)
            return np.where(held, level, wave)

        return brain

    def seed_window(self) -> np.ndarray:
        omega = 2 * math.pi / self.period
        return np.array(
            [
                [
                    self.held.get(s, self.offset + self.amplitude * math.sin(omega * t))
                    for s in range(self.servos)
                ]
                for t in range(self.taps)
            ]
        )

    def period_ticks(self) -> float:
        return self.period

    @property
    def topology(self) -> FtdnnTopology:
        """As a composed brain sees a part: its servos and its delay line."""
        return FtdnnTopology(self.servos, delays=self.taps - 1)

    def mirrored(self) -> IdealCpg:
        """The mirror image (the clockwise turn of an anticlockwise one)."""
        held = {s: -v for s, v in self.held.items()}
        return IdealCpg(self.servos, self.period, self.amplitude, -self.offset, held, self.taps)


def ideal_library() -> GenomeLibrary:
    """Ideal-CPG sub-networks for eq. 4.2's composition: replication without a network
    trained first (the PettingZoo colony, the colony benchmark)."""
    genomes = {
        "forward-2": IdealCpg(2),
        "forward-3": IdealCpg(3),
        "anticlockwise-2": IdealCpg(2, offset=-0.08),
        "anticlockwise-3": IdealCpg(3, held={0: -0.3}),
    }
    return GenomeLibrary("compose", genomes)  # type: ignore[arg-type]
