"""A recipe into a genome: training it, or its untrained start, or training until one holds.

Every command that needs a trained brain (train-cpg, manoeuvre, compare-lrn-mlp, evolve,
replicate) trains it through `train_genome`, so that a genome trained by one command is
the genome any other would train from the same recipe and seed.
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np
import torch

from selfrep_cli.artefacts import cached
from selfrep_cli.brain.ftdnn import FtdnnTopology
from selfrep_cli.brain.ftdnn_torch import FocusedTDNN
from selfrep_cli.brain.genome import Genome, load_genome
from selfrep_cli.brain.judge import JUDGE_PERIODS, judge_free_run
from selfrep_cli.brain.lrn import LrnTopology
from selfrep_cli.brain.lrn_torch import LayeredRecurrent
from selfrep_cli.brain.recipe import EpochReport, GenomeRecipe
from selfrep_cli.brain.scaling import MinMaxScaling
from selfrep_cli.brain.training import train_network
from selfrep_cli.errors import UserError
from selfrep_cli.signals import (
    fundamental_period,
    generate,
    tapped_delay_samples,
)


def _single_threaded() -> None:
    """Our networks have tens of weights: torch's thread pool only adds overhead (a 106×106
    inverse took 18 ms on two threads), and one thread keeps runs deterministic."""
    torch.set_num_threads(1)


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
    _single_threaded()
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
            **({"made_for": recipe.made_for} if recipe.made_for else {}),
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


def select_genome(
    recipe: GenomeRecipe,
    attempts: int,
    on_epoch: Callable[[EpochReport], None] | None = None,
) -> tuple[Genome, list[dict[str, Any]]]:
    """Whether a trained network keeps oscillating closed loop depends on its initial
    weights (train-cpg's free runs show it), and the thesis tunes its circuits by
    "initialising with different Gaussian samples".

    Train from seed, seed+1, … (at most `attempts`) and keep the first genome that
    holds its trained wave over JUDGE_PERIODS, seeded as a controller seeds it (the
    noise-free wave). Every attempt is reported; if none holds, the last is returned and
    the report says so. `on_epoch` sees the first attempt's epochs."""
    tried: list[dict[str, Any]] = []
    for k in range(attempts):
        seeded = replace(recipe, seed=recipe.seed + k)
        genome, _, _ = train_genome(seeded, on_epoch if k == 0 else None)
        judged = judge_free_run(genome, seeded.wave, JUDGE_PERIODS)
        match = judged.match
        tried.append(
            {
                "seed": seeded.seed,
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
    return genome, tried


def select_next_genome(
    recipe: GenomeRecipe, attempts: int, tried: list[dict[str, Any]]
) -> tuple[Genome, list[dict[str, Any]]]:
    """`select_genome` from the seed after every one in `tried` (an earlier selection's
    report): another trained start, where evolution could not move the first
    (`evolve.fresh_starts`)."""
    return select_genome(replace(recipe, seed=max(a["seed"] for a in tried) + 1), attempts)


def selected_genome(
    recipe: GenomeRecipe, attempts: int, cache: Path | None
) -> tuple[Genome, list[dict[str, Any]], dict[str, str]]:
    """`select_genome`, or the genome selected before from the same recipe and attempts
    (artefacts.py); also where it came from."""

    def save(made: tuple[Genome, list[dict[str, Any]]], folder: Path) -> None:
        made[0].save(folder / "genome.json")
        (folder / "attempts.json").write_text(json.dumps(made[1]))

    def load(folder: Path) -> tuple[Genome, list[dict[str, Any]]]:
        return load_genome(folder / "genome.json"), json.loads(
            (folder / "attempts.json").read_text()
        )

    inputs = {"recipe": recipe, "attempts": attempts}
    made, source = cached(
        cache, "genome", inputs, lambda: select_genome(recipe, attempts), save, load, ("torch",)
    )
    return made[0], made[1], source


def train_subnets(
    recipes: dict[str, GenomeRecipe], attempts: int, cache: Path | None = None
) -> tuple[dict[str, Genome], dict[str, list[dict[str, Any]]], dict[str, dict[str, str]]]:
    """Every sub-network of `recipes`, each trained until it holds its wave closed loop
    (as manoeuvre's genomes are), or kept from before; also every attempt's report and
    where each came from, by name."""
    from selfrep_cli.terminal import progress_bar

    genomes, tried, sources = {}, {}, {}
    with progress_bar("train the sub-networks", len(recipes)) as advance:
        for name, recipe in recipes.items():
            genomes[name], tried[name], sources[name] = selected_genome(recipe, attempts, cache)
            advance(1)
    return genomes, tried, sources
