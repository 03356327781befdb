"""Typed configs (Hydra structured configs) for every job.

They are registered in Hydra's ConfigStore as the first entry of each primary config's
defaults list, so a value of the wrong type (`train.epochs=abc`) or an unknown key fails
while the config is composed, before any work starts. Ranges are checked by the rooms'
own `validate()` methods, which know what a value means.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from hydra.core.config_store import ConfigStore


@dataclass
class SignalConfig:
    """The CPG wave a brain is trained on (see `selfrep_cli.signals.WaveSpec`)."""

    name: str = "travelling"
    servos: int = 2
    shape: str = "sine"
    amplitude: float = 0.4
    period: float = 24.0
    lag: float = 6.0
    x_step: float = 0.25
    order: list[int] | None = None
    pulse_servos: list[int] = field(default_factory=list)
    pulse_level: float = 0.3
    noise: float = 0.0
    servo_limit: float = 0.5
    # Seconds per control step: the time axis of the logs and figures.
    dt: float = 0.1
    # Length of the training trajectory, in periods of the wave.
    train_periods: float = 10.0


@dataclass
class BrainConfig:
    kind: str = "ftdnn"
    delays: int = 2
    hidden: int = 5


@dataclass
class TrainConfig:
    method: str = "lm"
    epochs: int = 200
    seed: int = 0
    lr: float = 0.01
    mu: float = 1e-3
    mu_dec: float = 0.1
    mu_inc: float = 10.0
    mu_max: float = 1e10
    # Share of the samples, taken from the end of the trajectory, held out for validation.
    val_fraction: float = 0.2


@dataclass
class FreeRunConfig:
    # Length of the closed-loop free run, in periods of the training wave.
    periods: float = 60.0


@dataclass
class TrainCpgConfig:
    signal: SignalConfig = field(default_factory=SignalConfig)
    brain: BrainConfig = field(default_factory=BrainConfig)
    train: TrainConfig = field(default_factory=TrainConfig)
    freerun: FreeRunConfig = field(default_factory=FreeRunConfig)


def register() -> None:
    """Make the schemas known to Hydra; safe to call more than once."""
    cs = ConfigStore.instance()
    cs.store(name="train_cpg_schema", node=TrainCpgConfig)
