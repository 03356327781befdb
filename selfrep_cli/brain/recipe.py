"""How to make a genome: the wave, the network, the training settings and the seed.

Plain dataclasses, free of torch, so that parsing a config or replaying a genome never
imports it; make_genome.py turns a recipe into a genome.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from enum import StrEnum
from typing import Any

from selfrep_cli.brain.ftdnn import FtdnnTopology
from selfrep_cli.brain.lrn import LrnTopology
from selfrep_cli.errors import UserError
from selfrep_cli.signals import WaveSpec, wave_to_dict


class TrainMethod(StrEnum):
    """Levenberg–Marquardt, Bayesian regularisation, Adam or L-BFGS."""

    lm = "lm"
    br = "br"
    adam = "adam"
    lbfgs = "lbfgs"


METHODS = tuple(m.value for m in TrainMethod)


@dataclass(frozen=True)
class TrainSettings:
    method: TrainMethod = TrainMethod.lm
    epochs: int = 200
    lr: float = 0.01
    mu: float = 1e-3
    mu_dec: float = 0.1
    mu_inc: float = 10.0
    mu_max: float = 1e10

    def validate(self) -> None:
        if self.method not in METHODS:
            raise UserError(
                f"train.method must be one of {', '.join(METHODS)}, got {self.method!r}"
            )
        if not 1 <= self.epochs <= 1_000_000:
            raise UserError(f"train.epochs must be 1 to 1000000, got {self.epochs}")
        if self.lr <= 0:
            raise UserError(f"train.lr must be positive, got {self.lr}")
        if not 0 < self.mu_dec < 1 < self.mu_inc:
            raise UserError("train.mu_dec must be in (0, 1) and train.mu_inc above 1")
        if not 0 < self.mu <= self.mu_max < float("inf"):
            raise UserError(
                f"train.mu must satisfy 0 < mu ≤ mu_max < ∞, got mu={self.mu}, mu_max={self.mu_max}"
            )


@dataclass(frozen=True)
class EpochReport:
    """MSE in the network's scaled units after `epoch` epochs (epoch 0 is the start)."""

    epoch: int
    train_mse: float
    val_mse: float | None


EpochCallback = Callable[[EpochReport], None]


@dataclass(frozen=True)
class GenomeRecipe:
    """A validated training set-up: what to learn, with which network, how, and from which
    seed; `freerun_periods` is how long its closed-loop free run is judged."""

    wave: WaveSpec
    topology: FtdnnTopology | LrnTopology
    settings: TrainSettings
    seed: int
    val_fraction: float
    train_periods: float
    freerun_periods: float
    dt: float
    signal_name: str
    # The body and control tick it is trained to drive (`made_for`); None: no body.
    made_for: dict[str, Any] | None = None

    def signal_record(self) -> dict:
        """The training signal as the genome file keeps it."""
        return {"name": self.signal_name, **wave_to_dict(self.wave), "dt": self.dt}
