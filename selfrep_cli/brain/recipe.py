"""How to make a genome: the wave, the network, the training, and the training itself.

Every command that needs a trained brain (train-cpg, manoeuvre, compare-lrn-mlp, evolve,
replicate) trains it through `train_genome`, so that a genome trained by one command is
the genome any other would train from the same recipe and seed.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import torch

from selfrep_cli.brain.ftdnn import FocusedTDNN, FtdnnTopology
from selfrep_cli.brain.genome import Genome
from selfrep_cli.brain.lrn import LayeredRecurrent, LrnTopology
from selfrep_cli.brain.scaling import MinMaxScaling
from selfrep_cli.brain.training import EpochReport, TrainSettings, train_network
from selfrep_cli.errors import UserError
from selfrep_cli.signals import (
    WaveSpec,
    fundamental_period,
    generate,
    tapped_delay_samples,
    wave_to_dict,
)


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

    def signal_record(self) -> dict:
        """The training signal as the genome file keeps it."""
        return {"name": self.signal_name, **wave_to_dict(self.wave), "dt": self.dt}


def _tensor(x: np.ndarray) -> torch.Tensor:
    return torch.as_tensor(x, dtype=torch.float64)


def _model(topology: FtdnnTopology | LrnTopology) -> FocusedTDNN | LayeredRecurrent:
    if isinstance(topology, LrnTopology):
        return LayeredRecurrent(topology).to(torch.float64)
    return FocusedTDNN(topology).to(torch.float64)


def _trajectory(recipe: GenomeRecipe) -> np.ndarray:
    period = fundamental_period(recipe.wave)
    steps = math.ceil(recipe.train_periods * period) + recipe.topology.delays + 1
    return generate(recipe.wave, steps, seed=recipe.seed)


def train_genome(
    recipe: GenomeRecipe,
    on_epoch: Callable[[EpochReport], None] | None = None,
) -> tuple[Genome, list[EpochReport], np.ndarray]:
    """Train a genome on the recipe's wave; returns it, its history and the trajectory."""
    torch.manual_seed(recipe.seed)
    topo = recipe.topology
    trajectory = _trajectory(recipe)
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
    val_steps = max(round(len(trajectory) * recipe.val_fraction), topo.delays + 2)
    val = (
        samples(generate(recipe.wave, val_steps, seed=recipe.seed + 1, start=0.5))
        if recipe.val_fraction > 0
        else None
    )

    model = _model(topo)
    history = train_network(model, train, val, recipe.settings, on_epoch)
    final = history[-1]
    if not math.isfinite(final.train_mse):
        raise UserError(
            f"training diverged (MSE {final.train_mse}) with train.method={recipe.settings.method}"
            f"; lower train.lr"
        )
    genome = Genome.from_model(
        model,
        scaling,
        recipe.wave.servo_limit,
        signal=recipe.signal_record(),
        training={
            "method": recipe.settings.method,
            "epochs_run": final.epoch,
            "seed": recipe.seed,
            "train_mse": final.train_mse,
            "val_mse": final.val_mse,
        },
    )
    return genome, history, trajectory


def untrained_genome(recipe: GenomeRecipe) -> Genome:
    """The recipe's network at its initial weights (seeded), with the wave's scaling and
    signal: the starting point of an evolution from scratch."""
    torch.manual_seed(recipe.seed)
    scaling = MinMaxScaling.fit(_trajectory(recipe))
    training = {"method": "none", "epochs_run": 0, "seed": recipe.seed}
    return Genome.from_model(
        _model(recipe.topology),
        scaling,
        recipe.wave.servo_limit,
        signal=recipe.signal_record(),
        training=training,
    )
