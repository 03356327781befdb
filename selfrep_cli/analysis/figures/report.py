"""The reproduction report's figures: one style, units on every axis, the thesis's value
as a reference (reference.py), the spread over seeds shown."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from selfrep_cli import reference
from selfrep_cli.analysis.figures.style import (
    PAPER,
    THESIS_STYLE,
    median_iqr_bars,
    plt,
    save,
)

if TYPE_CHECKING:  # tables come in as DataFrames; drawing one needs no pandas import
    import pandas as pd


def plot_report_mse(curves: pd.DataFrame, path: Path) -> Path:
    """Fig. 5.1: training MSE per epoch, every train-cpg run, by training signal."""
    with plt.rc_context(PAPER):
        fig, ax = plt.subplots(figsize=(5.5, 3.6), constrained_layout=True)
        colours = {}
        for (_, signal), rows in curves.groupby(["run", "signal"]):
            c = colours.setdefault(signal, f"C{len(colours)}")
            ax.semilogy(
                rows["epoch"],
                rows["train_mse"],
                color=c,
                lw=0.9,
                alpha=0.7,
                label=signal if signal not in ax.get_legend_handles_labels()[1] else None,
            )
        ax.set_xlabel("epoch")
        ax.set_ylabel("training MSE (scaled units)")
        ax.set_title("fig. 5.1: Levenberg–Marquardt training, every run")
        ax.legend(title="wave")
        return save(fig, path)


def plot_report_manoeuvres(table: pd.DataFrame, path: Path) -> Path:
    """Fig. 5.4–5.5: distance and turn per 100 iterations per manoeuvre (4 modules), median,
    interquartile range and every seed, with the thesis's values."""
    order = ["forward", "backward", "clockwise", "anticlockwise"]
    present = [b for b in order if b in set(table["behaviour"])]
    with plt.rc_context(PAPER):
        fig, (ax_d, ax_t) = plt.subplots(1, 2, figsize=(8, 3.4), constrained_layout=True)
        median_iqr_bars(
            ax_d,
            [
                (b, table[table.behaviour == b]["progress_per_100_iterations_m"].to_numpy(float))
                for b in present
            ],
            "tab:blue",
        )
        median_iqr_bars(
            ax_t,
            [
                (b, table[table.behaviour == b]["turn_per_100_iterations_deg"].to_numpy(float))
                for b in present
            ],
            "tab:orange",
        )
        if "forward" in present:
            ax_d.plot(
                [present.index("forward") - 0.4, present.index("forward") + 0.4],
                [reference.STAGE2_FORWARD.value] * 2,
                **THESIS_STYLE,
                label="thesis",
            )
            ax_d.legend()
        if "anticlockwise" in present:
            k = present.index("anticlockwise")
            turn = [reference.SHARP_TURN.value] * 2
            ax_t.plot([k - 0.4, k + 0.4], turn, **THESIS_STYLE, label="thesis")
            ax_t.legend()
        ax_d.set_ylabel("progress along the start heading / 100 it (m)")
        ax_t.set_ylabel("heading change / 100 it (deg)")
        ax_d.set_title("distance (4 modules)")
        ax_t.set_title("turn (4 modules)")
        return save(fig, path)


def plot_report_length(manoeuvre: pd.DataFrame, stages: pd.DataFrame, path: Path) -> Path:
    """Fig. 5.6: forward distance per 100 iterations against the number of modules."""
    with plt.rc_context(PAPER):
        fig, ax = plt.subplots(figsize=(5.2, 3.6), constrained_layout=True)
        if not manoeuvre.empty:
            g = manoeuvre.groupby("modules")["displacement_per_100_iterations_m"]
            med, lo, hi = g.median(), g.quantile(0.25), g.quantile(0.75)
            ax.errorbar(
                med.index,
                med,
                yerr=[med - lo, hi - med],
                fmt="o-",
                capsize=3,
                label="manoeuvre (trained genomes)",
            )
        if not stages.empty:
            g = stages.groupby("modules")["distance_per_100_iterations_m"].median()
            ax.plot(g.index, g, "s-", label="replicate's composed brains")
        thesis = reference.FORWARD_BY_MODULES
        ax.plot(list(thesis), list(thesis.values()), "kD", mfc="none", label="thesis (stage 2, 4)")
        ax.set_yscale("log")
        ax.set_xlabel("modules")
        ax.set_ylabel("forward distance / 100 it (m)")
        ax.set_title("fig. 5.6: distance against length")
        ax.legend()
        return save(fig, path)


def plot_report_networks(compare: pd.DataFrame, path: Path) -> Path:
    """Fig. 5.3: how each network's free run ends, share of seeds, per dataset."""
    outcomes = {"trained wave": "tab:green", "other cycle": "tab:olive", "settled": "tab:red"}
    with plt.rc_context(PAPER):
        datasets = list(dict.fromkeys(compare["dataset"]))
        fig, axes = plt.subplots(
            1,
            len(datasets),
            figsize=(2.4 * len(datasets) + 1, 3.2),
            sharey=True,
            constrained_layout=True,
            squeeze=False,
        )
        for ax, dataset in zip(axes[0], datasets, strict=True):
            rows = compare[compare.dataset == dataset]
            networks = list(dict.fromkeys(rows["network"]))
            bottom = np.zeros(len(networks))
            for outcome, colour in outcomes.items():
                share = []
                for n in networks:
                    r = rows[rows.network == n]
                    wave = r["matches_target"].astype(bool)
                    sustained = r["verdict"] == "sustained"
                    share.append(
                        float(wave.mean())
                        if outcome == "trained wave"
                        else float((sustained & ~wave).mean())
                        if outcome == "other cycle"
                        else float((~sustained).mean())
                    )
                ax.bar(networks, share, bottom=bottom, color=colour, label=outcome)
                bottom += share
            ax.set_title(dataset)
        axes[0][0].set_ylabel("share of seeds")
        axes[0][-1].legend(loc="upper left", bbox_to_anchor=(1, 1))
        fig.suptitle("fig. 5.3: how the free run ends")
        return save(fig, path)


def plot_report_evolution(curves: pd.DataFrame, path: Path) -> Path:
    """Best fitness so far per generation, every evolve run, by behaviour."""
    with plt.rc_context(PAPER):
        behaviours = list(dict.fromkeys(curves["behaviour"]))
        fig, axes = plt.subplots(
            1,
            len(behaviours),
            figsize=(4 * len(behaviours), 3.2),
            constrained_layout=True,
            squeeze=False,
        )
        for ax, behaviour in zip(axes[0], behaviours, strict=True):
            for run, rows in curves[curves.behaviour == behaviour].groupby("run"):
                ax.plot(rows["generation"], rows["best_so_far"], lw=1.2, label=Path(run).name)
            ax.set_xlabel("generation")
            ax.set_ylabel("best fitness so far (m² or rad)")
            ax.set_title(f"CMA-ES, {behaviour}")
        return save(fig, path)
