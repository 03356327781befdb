"""Figures of training and free runs: the MSE curve (fig. 5.1), the closed-loop free run
(fig. 5.2), and the network comparison's traces and sustained rates (fig. 5.3)."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from selfrep_cli.analysis.figures.style import (
    NETWORK_COLOURS,
    plt,
    save,
)

if TYPE_CHECKING:  # tables come in as DataFrames; drawing one needs no pandas import
    pass


def plot_mse_curve(
    epochs: Sequence[int],
    train_mse: Sequence[float],
    val_mse: Sequence[float | None],
    title: str,
    path: Path,
) -> Path:
    """Training and validation MSE per epoch on a log scale."""
    fig, ax = plt.subplots(figsize=(6.4, 4.0), constrained_layout=True)
    ax.semilogy(epochs, train_mse, label="train", color="tab:blue")
    if any(v is not None for v in val_mse):
        ax.semilogy(
            epochs,
            [np.nan if v is None else v for v in val_mse],
            label="validation (held-out tail)",
            color="tab:orange",
        )
    ax.set_xlabel("epoch")
    ax.set_ylabel("mean squared error (scaled units)")
    ax.set_title(title)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    return save(fig, path)


def plot_free_run(
    target: np.ndarray,
    generated: np.ndarray,
    dt: float,
    period_steps: float,
    servo_limit: float,
    title: str,
    path: Path,
    periods_shown: float = 4.0,
) -> Path:
    """Closed-loop output against the training wave, per servo, at the start and the end.

    The right-hand column is the end of the long free run, where a network that only
    looked good at first has settled into whatever it really does.
    """
    steps, servos = generated.shape
    span = min(steps // 2, max(round(periods_shown * period_steps), 10))
    windows = [
        ("start of free run", slice(0, span)),
        ("end of free run", slice(steps - span, steps)),
    ]
    fig, axes = plt.subplots(
        servos,
        2,
        figsize=(10, 1.9 * servos + 1.0),
        sharey=True,
        squeeze=False,
        constrained_layout=True,
    )
    t = np.arange(steps) * dt
    for row in range(servos):
        for col, (label, win) in enumerate(windows):
            ax = axes[row, col]
            ax.plot(t[win], target[win, row], color="0.6", lw=2.2, label="training wave")
            ax.plot(
                t[win], generated[win, row], color="tab:red", lw=1.1, label="network, closed loop"
            )
            for lim in (-servo_limit, servo_limit):
                ax.axhline(lim, color="k", lw=0.6, ls=":")
            ax.set_ylabel(f"servo {row + 1} (rad)")
            if row == 0:
                ax.set_title(label)
            if row == servos - 1:
                ax.set_xlabel("time (s)")
    axes[0, 0].legend(loc="upper right", fontsize="small")
    fig.suptitle(title)
    return save(fig, path)


def plot_compare_traces(dataset: str, traces: dict, seed: int, path: Path) -> Path:
    """Servo 1's free run per network against the wave, start and end (fig. 5.3 analogue)."""
    networks = list(traces)
    fig, axes = plt.subplots(
        max(len(networks), 1),
        2,
        figsize=(10, 2.0 * max(len(networks), 1) + 1.0),
        squeeze=False,
        sharey="row",
        constrained_layout=True,
    )
    for row, network in enumerate(networks):
        trace = traces[network]
        target, generated = np.asarray(trace["target"]), np.asarray(trace["generated"])
        span = min(len(target) // 2, max(round(4 * trace["period"]), 10))
        for col, win in enumerate((slice(0, span), slice(len(target) - span, len(target)))):
            ax = axes[row, col]
            steps = np.arange(len(target))[win]
            ax.plot(steps, target[win, 0], color="0.6", lw=2.0, label="training wave")
            ax.plot(
                steps,
                generated[win, 0],
                color=NETWORK_COLOURS.get(network, "k"),
                lw=1.1,
                label=f"{network}, closed loop",
            )
            ax.set_ylabel("servo 1 (rad)")
            ax.legend(loc="upper right", fontsize="x-small")
            if row == 0:
                ax.set_title("start of free run" if col == 0 else "end of free run")
            if row == len(networks) - 1:
                ax.set_xlabel("control step")
    fig.suptitle(f"free runs on the {dataset} dataset (seed {seed})")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_sustained_rates(table, path: Path) -> Path:
    """Share of seeds whose free run is sustained, and the share that is the trained wave."""
    datasets = list(dict.fromkeys(table["dataset"]))
    networks = list(dict.fromkeys(table["network"]))
    width = 0.8 / max(len(networks), 1)
    fig, ax = plt.subplots(figsize=(8, 4), constrained_layout=True)
    x = np.arange(len(datasets))
    for i, network in enumerate(networks):
        rows = table[table["network"] == network].set_index("dataset").reindex(datasets)
        colour = NETWORK_COLOURS.get(network, "k")
        ax.bar(
            x + i * width,
            rows["sustained"],
            width,
            color=colour,
            alpha=0.35,
            label=f"{network}: sustained",
        )
        ax.bar(
            x + i * width,
            rows["trained wave"],
            width * 0.5,
            color=colour,
            label=f"{network}: the trained wave",
        )
    ax.set_xticks(x + width * (len(networks) - 1) / 2, datasets)
    ax.set_ylim(0, 1.05)
    ax.set_ylabel("share of seeds")
    ax.set_title("closed-loop free runs that keep oscillating")
    ax.legend(
        fontsize="x-small", ncol=len(networks), loc="upper center", bbox_to_anchor=(0.5, -0.1)
    )
    ax.grid(True, axis="y", alpha=0.3)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
