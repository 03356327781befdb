"""Figures of bodies moving: a rollout's path, a sweep's table, evolution's fitness
curves and paths."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from selfrep_cli.analysis.figures.style import (
    plt,
    save,
    save_ground_plan,
)

if TYPE_CHECKING:  # tables come in as DataFrames; drawing one needs no pandas import
    import pandas as pd


def plot_path(
    com_xy: np.ndarray,
    heading: np.ndarray,
    time: np.ndarray,
    outlines: tuple[np.ndarray, np.ndarray],
    title: str,
    path: Path,
) -> Path:
    """Centre-of-mass path in the plane, with the body at start and end, and the heading."""
    fig, (ax, axh) = plt.subplots(
        1, 2, figsize=(11, 4.6), constrained_layout=True, gridspec_kw={"width_ratios": [3, 2]}
    )
    ax.plot(com_xy[:, 0], com_xy[:, 1], color="tab:blue", lw=1.2, label="centre of mass")
    ax.plot(*com_xy[0], "o", color="tab:green", label="start")
    ax.plot(*com_xy[-1], "s", color="tab:red", label="end")
    for modules, colour, label in (
        (outlines[0], "tab:green", "body at start"),
        (outlines[1], "tab:red", "body at end"),
    ):
        ax.plot(modules[:, 0], modules[:, 1], "-o", color=colour, alpha=0.45, ms=4, label=label)
        ax.plot(*modules[0, :2], "*", color=colour, ms=11)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title("path in the ground plane (★ = head)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small", loc="best")
    axh.plot(time, np.degrees(np.unwrap(heading)), color="tab:purple")
    axh.set_xlabel("simulated time (s)")
    axh.set_ylabel("heading, tail → head (deg)")
    axh.set_title("heading (anticlockwise positive)")
    axh.grid(True, alpha=0.3)
    fig.suptitle(title)
    return save(fig, path)


def plot_sweep(table, by: str, path: Path) -> Path:
    """Distance and turn per 100 iterations across a sweep, with the thesis's values:
    lines over module counts (the §5.4 question), bars over anything categorical."""
    fig, (ax_d, ax_t) = plt.subplots(1, 2, figsize=(10, 4.5), constrained_layout=True)
    numeric = by == "modules"
    x = table[by] if numeric else table[by].astype(str).str.replace("behaviour=", "")
    for ax, metric, colour, label in (
        (ax_d, "displacement / 100 it (m)", "tab:blue", "ours (net displacement)"),
        (ax_t, "turn / 100 it (deg)", "tab:purple", "ours"),
    ):
        if numeric:
            ax.plot(x, table[metric], "o-", color=colour, label=label)
        else:
            ax.bar(x, table[metric], color=colour, alpha=0.8, label=label)
            ax.tick_params(axis="x", labelrotation=30)
            for tick in ax.get_xticklabels():
                tick.set_horizontalalignment("right")
        thesis = table["thesis metric"] == metric
        if thesis.any():
            ax.plot(x[thesis], table["thesis"][thesis], "s", color="tab:red", ms=8, label="thesis")
        ax.set_xlabel(by)
        ax.grid(True, alpha=0.3)
        ax.legend()
    ax_d.set_ylabel("displacement per 100 iterations (m)")
    if numeric:
        ax_d.set_yscale("log")
    ax_t.set_ylabel("heading change per 100 iterations (deg)")
    ax_t.axhline(0.0, color="black", lw=0.8)
    fig.suptitle("manoeuvre sweep: " + ", ".join(sorted(set(table["behaviour"]))))
    return save(fig, path)


def plot_fitness_curve(
    generations: pd.DataFrame,
    start_fitness: float,
    units: Sequence[str],
    title: str,
    path: Path,
    phases: Sequence[str] = ("exploring", "refining"),
) -> Path:
    """Best, mean and range of each generation's fitness, the best so far, and the
    starting genome's fitness as a reference line; a panel per phase of the evolution,
    each in its own fitness (`units` per phase)."""
    present = sorted(generations["phase"].unique()) if "phase" in generations else [0]
    fig, axes = plt.subplots(
        1, len(present), figsize=(7.0 * len(present), 4.2), constrained_layout=True, squeeze=False
    )
    for ax, phase in zip(axes[0], present, strict=True):
        g = generations[generations["phase"] == phase] if "phase" in generations else generations
        _fitness_panel(ax, g, start_fitness if phase == 0 else None, units[phase])
        ax.set_title(f"{title}: {phases[phase]}" if len(present) > 1 else title)
    return save(fig, path)


def _fitness_panel(ax, g: pd.DataFrame, start_fitness: float | None, units: str) -> None:
    ax.fill_between(
        g["generation"],
        g["worst"],
        g["best"],
        color="tab:blue",
        alpha=0.15,
        label="range of the generation",
    )
    ax.plot(g["generation"], g["mean"], color="tab:blue", lw=1.0, label="mean")
    ax.plot(g["generation"], g["best"], color="tab:blue", lw=1.8, label="best of the generation")
    ax.plot(
        g["generation"], g["best_so_far"], color="tab:red", lw=1.4, ls="--", label="best so far"
    )
    if start_fitness is not None:
        ax.axhline(start_fitness, color="0.3", lw=1.0, ls=":", label="starting genome")
    ax.set_xlabel("generation")
    ax.set_ylabel(f"fitness ({units})")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small", loc="best")


def plot_paths(paths: Sequence[tuple[str, np.ndarray, np.ndarray]], title: str, path: Path) -> Path:
    """Centre-of-mass paths of several rollouts from the same start (●), each with the
    body's final pose (★ = head): `paths` holds (label, com_xy, final module positions)."""
    fig, ax = plt.subplots(figsize=(7.0, 5.0), constrained_layout=True)
    colours = ("0.45", "tab:red", "tab:blue", "tab:green")
    for (label, com, modules), colour in zip(paths, colours, strict=False):
        ax.plot(com[:, 0], com[:, 1], color=colour, lw=1.4, label=label)
        ax.plot(*com[0], "o", color=colour, ms=5)
        ax.plot(modules[:, 0], modules[:, 1], "-o", color=colour, alpha=0.5, ms=4)
        ax.plot(*modules[0, :2], "*", color=colour, ms=11)
    return save_ground_plan(fig, ax, title, path)
