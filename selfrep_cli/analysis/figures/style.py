"""The one plotting style every figure shares: the back-end, how a figure is saved, the
report's paper style, the thesis's reference line and the colours of networks and states."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np


def save(fig, path: Path) -> Path:
    """One resolution for every figure; the figure is closed (jobs make many)."""
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


NETWORK_COLOURS = {"ftdnn": "tab:red", "mlp": "tab:blue", "lrn": "tab:green"}

STATE_COLOURS = {
    "scan": "tab:orange",
    "home": "tab:blue",
    "split": "tab:purple",
    "depart": "tab:green",
    "done": "0.8",
}

PAPER = {
    "font.size": 9,
    "axes.titlesize": 10,
    "axes.labelsize": 9,
    "legend.fontsize": 8,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "axes.spines.top": False,
    "axes.spines.right": False,
}

THESIS_STYLE = {"color": "k", "ls": "--", "lw": 1.0}


def median_iqr_bars(ax, groups: list[tuple[str, np.ndarray]], colour: str) -> None:
    for k, (_, values) in enumerate(groups):
        q1, med, q3 = np.percentile(values, [25, 50, 75])
        ax.bar(k, med, color=colour, alpha=0.75, width=0.6)
        ax.errorbar(k, med, yerr=[[med - q1], [q3 - med]], color="k", capsize=3, lw=1)
        ax.plot(np.full(len(values), k) + np.linspace(-0.12, 0.12, len(values)), values, "k.", ms=3)
    ax.set_xticks(range(len(groups)), [g for g, _ in groups])


def save_ground_plan(fig, ax, title: str, path: Path) -> Path:
    """A top-down plot of the ground (x, y in metres, to scale), titled and saved."""
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small", loc="best")
    return save(fig, path)
