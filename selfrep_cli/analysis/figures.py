"""Figures of every job in one style: training, free runs, paths, sweeps, vision, evolution."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

if TYPE_CHECKING:  # tables come in as DataFrames; drawing one needs no pandas import
    import pandas as pd


def _save(fig, path: Path) -> Path:
    """One resolution for every figure; the figure is closed (jobs make many)."""
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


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
    return _save(fig, path)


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
    return _save(fig, path)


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
    return _save(fig, path)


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
    return _save(fig, path)


NETWORK_COLOURS = {"ftdnn": "tab:red", "mlp": "tab:blue", "lrn": "tab:green"}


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


def plot_confusion(truth: list[str], predicted: list[str], classes: list[str], path: Path) -> Path:
    """Held-out confusion matrix: rows are the true class, counts and row shares."""
    index = {c: i for i, c in enumerate(classes)}
    counts = np.zeros((len(classes), len(classes)), dtype=int)
    for t, p in zip(truth, predicted, strict=True):
        counts[index[t], index[p]] += 1
    shares = counts / np.maximum(counts.sum(axis=1, keepdims=True), 1)
    fig, ax = plt.subplots(figsize=(5.6, 4.8), constrained_layout=True)
    ax.imshow(shares, cmap="Blues", vmin=0, vmax=1)
    for i in range(len(classes)):
        for j in range(len(classes)):
            ax.text(
                j,
                i,
                f"{counts[i, j]}\n{shares[i, j]:.0%}",
                ha="center",
                va="center",
                fontsize=8,
                color="white" if shares[i, j] > 0.6 else "black",
            )
    ax.set_xticks(range(len(classes)), classes, rotation=30)
    ax.set_yticks(range(len(classes)), classes)
    ax.set_xlabel("predicted")
    ax.set_ylabel("true")
    ax.set_title("held-out confusion matrix")
    return _save(fig, path)


def plot_vision_samples(seen: list, path: Path) -> Path:
    """One rendered view per class, beside its largest segmented region."""
    fig, axes = plt.subplots(
        2,
        max(len(seen), 1),
        figsize=(2.2 * max(len(seen), 1), 4.6),
        squeeze=False,
        constrained_layout=True,
    )
    for k, s in enumerate(seen):
        axes[0, k].imshow(s.scene.rgb)
        axes[0, k].set_title(s.scene.label, fontsize=9)
        region = s.region if s.region is not None else np.zeros(s.scene.rgb.shape[:2])
        axes[1, k].imshow(region, cmap="gray", vmin=0, vmax=1)
        axes[1, k].set_title(
            "largest region" + ("" if s.region is not None else ": none"), fontsize=8
        )
        for ax in axes[:, k]:
            ax.set_xticks([])
            ax.set_yticks([])
    fig.suptitle("rendered head-camera views and their segmentation")
    return _save(fig, path)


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
    return _save(fig, path)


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
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small", loc="best")
    return _save(fig, path)


STATE_COLOURS = {
    "scan": "tab:orange",
    "home": "tab:blue",
    "split": "tab:purple",
    "depart": "tab:green",
    "done": "0.8",
}


def plot_timeline(
    intervals: dict[str, list[tuple[float, float, str]]],
    marks: list[tuple[str, float, str]],
    title: str,
    path: Path,
) -> Path:
    """One row per organism: its state over simulated time, and its docks and split."""
    names = list(intervals)
    fig, ax = plt.subplots(figsize=(10, 0.6 * len(names) + 1.6), constrained_layout=True)
    for row, name in enumerate(names):
        for start, end, state in intervals[name]:
            ax.barh(row, end - start, left=start, color=STATE_COLOURS.get(state, "0.5"), height=0.6)
    for name, t, label in marks:
        row = names.index(name)
        ax.plot(t, row, "kv" if label == "docked" else "k*", ms=8)
    ax.set_yticks(range(len(names)), names)
    ax.invert_yaxis()
    ax.set_xlabel("simulated time (s)")
    handles = [plt.Rectangle((0, 0), 1, 1, color=c) for c in STATE_COLOURS.values()]
    handles += [
        plt.Line2D([], [], marker="v", color="k", ls=""),
        plt.Line2D([], [], marker="*", color="k", ls=""),
    ]
    ax.legend(
        handles,
        [*STATE_COLOURS, "docked", "split"],
        fontsize="small",
        ncol=7,
        loc="upper center",
        bbox_to_anchor=(0.5, -0.25),
    )
    ax.set_title(title)
    ax.grid(True, axis="x", alpha=0.3)
    return _save(fig, path)


def plot_replication_paths(
    paths: dict[str, np.ndarray],
    colours: dict[str, tuple[float, float, float, float]],
    dispensers: list[tuple[float, float]],
    docks: list[tuple[float, float]],
    title: str,
    path: Path,
) -> Path:
    """Every organism's centre-of-mass path in the plane, the dispensers and the docks."""
    fig, ax = plt.subplots(figsize=(7.5, 6.5), constrained_layout=True)
    for name, xy in paths.items():
        if len(xy):
            ax.plot(xy[:, 0], xy[:, 1], color=colours[name][:3], lw=1.3, label=name)
            ax.plot(*xy[0], "o", color=colours[name][:3], ms=4)
    if dispensers:
        d = np.array(dispensers)
        ax.plot(d[:, 0], d[:, 1], "s", mfc="none", mec="k", ms=11, label="dispenser")
    if docks:
        k = np.array(docks)
        ax.plot(k[:, 0], k[:, 1], "kx", ms=8, label="dock")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small", loc="best")
    return _save(fig, path)


def plot_stage_distance(
    table: pd.DataFrame, thesis: dict[int, float], title: str, path: Path
) -> Path:
    """Forward distance per 100 iterations at each stage (the fig. 5.6 analogue), one line
    per brain growth, with the thesis's values."""
    fig, ax = plt.subplots(figsize=(6.4, 4.2), constrained_layout=True)
    for growth, rows in table.groupby("growth"):
        ax.plot(
            rows["stage"], rows["distance_per_100_iterations_m"], "o-", label=f"ours ({growth})"
        )
    stages = sorted(thesis)
    ax.plot(stages, [thesis[s] for s in stages], "ks--", mfc="none", label="thesis (§5.2, §5.4)")
    ax.set_xticks(sorted(table["stage"].unique()))
    ax.set_xlabel("stage (modules − 2)")
    ax.set_ylabel("forward distance per 100 iterations (m)")
    ax.set_yscale("log")
    ax.set_title(title)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize="small")
    return _save(fig, path)


def plot_population(
    times: np.ndarray, counts: np.ndarray, generations: int, title: str, path: Path
) -> Path:
    """Organisms alive over simulated time, against the 2^g of each generation g."""
    fig, ax = plt.subplots(figsize=(6.4, 3.6), constrained_layout=True)
    for g in range(generations + 1):
        ax.axhline(2**g, color="0.6", lw=0.8, ls=":")
        ax.annotate(f"2^{g}", (0, 2**g), xytext=(2, 2), textcoords="offset points", fontsize=8)
    ax.step(times, counts, where="post", color="tab:blue", label="organisms")
    ax.set_xlabel("simulated time (s)")
    ax.set_ylabel("organisms")
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    return _save(fig, path)


# -- the reproduction report's figures: one style, units on every axis, the thesis's value
# as a reference, the spread over seeds shown.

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
        return _save(fig, path)


def _median_iqr_bars(ax, groups: list[tuple[str, np.ndarray]], colour: str) -> None:
    for k, (_, values) in enumerate(groups):
        q1, med, q3 = np.percentile(values, [25, 50, 75])
        ax.bar(k, med, color=colour, alpha=0.75, width=0.6)
        ax.errorbar(k, med, yerr=[[med - q1], [q3 - med]], color="k", capsize=3, lw=1)
        ax.plot(np.full(len(values), k) + np.linspace(-0.12, 0.12, len(values)), values, "k.", ms=3)
    ax.set_xticks(range(len(groups)), [g for g, _ in groups])


def plot_report_manoeuvres(table: pd.DataFrame, path: Path) -> Path:
    """Fig. 5.4–5.5: distance and turn per 100 iterations per manoeuvre (4 modules), median,
    interquartile range and every seed, with the thesis's values."""
    order = ["forward", "backward", "clockwise", "anticlockwise"]
    present = [b for b in order if b in set(table["behaviour"])]
    with plt.rc_context(PAPER):
        fig, (ax_d, ax_t) = plt.subplots(1, 2, figsize=(8, 3.4), constrained_layout=True)
        _median_iqr_bars(
            ax_d,
            [
                (b, table[table.behaviour == b]["progress_per_100_iterations_m"].to_numpy(float))
                for b in present
            ],
            "tab:blue",
        )
        _median_iqr_bars(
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
                [0.05, 0.05],
                **THESIS_STYLE,
                label="thesis",
            )
            ax_d.legend()
        if "anticlockwise" in present:
            k = present.index("anticlockwise")
            ax_t.plot([k - 0.4, k + 0.4], [30, 30], **THESIS_STYLE, label="thesis")
            ax_t.legend()
        ax_d.set_ylabel("progress along the start heading / 100 it (m)")
        ax_t.set_ylabel("heading change / 100 it (deg)")
        ax_d.set_title("distance (4 modules)")
        ax_t.set_title("turn (4 modules)")
        return _save(fig, path)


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
        ax.plot([4, 6], [0.05, 0.1], "kD", mfc="none", label="thesis (stage 2, stage 4)")
        ax.set_yscale("log")
        ax.set_xlabel("modules")
        ax.set_ylabel("forward distance / 100 it (m)")
        ax.set_title("fig. 5.6: distance against length")
        ax.legend()
        return _save(fig, path)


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
        return _save(fig, path)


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
        return _save(fig, path)
