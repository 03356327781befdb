"""Figures of a replication: states per organism, paths, distance per stage, the
population against 2^g, and the lineage tree."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from selfrep_cli.analysis.figures.style import (
    STATE_COLOURS,
    plt,
    save,
    save_ground_plan,
)

if TYPE_CHECKING:  # tables come in as DataFrames; drawing one needs no pandas import
    import pandas as pd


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
    return save(fig, path)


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
    return save_ground_plan(fig, ax, title, path)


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
    # Symmetric log: the stages span decades, and a stage that went backwards (a negative
    # distance) must still show rather than drop off a plain log axis.
    ax.set_yscale("symlog", linthresh=1e-3)
    ax.set_title(title)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize="small")
    return save(fig, path)


def plot_population(
    times: np.ndarray, counts: np.ndarray, generations: int, title: str, path: Path
) -> Path:
    """Organisms alive over simulated time, against the 2^g of each generation g, on a
    base-2 axis: every doubling gets the same height, so the 2^0 … 2^2 lines of a
    six-generation colony do not crowd into its bottom tenth."""
    fig, ax = plt.subplots(figsize=(6.4, 3.6), constrained_layout=True)
    for g in range(generations + 1):
        ax.axhline(2**g, color="0.6", lw=0.8, ls=":")
    ax.step(times, counts, where="post", color="tab:blue", label="organisms")
    ax.set_yscale("log", base=2)
    ax.set_yticks(
        [2**g for g in range(generations + 1)], [str(2**g) for g in range(generations + 1)]
    )
    ax.set_ylim(0.8, 2 ** (generations + 0.3))
    ax.set_xlabel("simulated time (s)")
    ax.set_ylabel("organisms (base-2 axis)")
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    return save(fig, path)


LABELLED_UP_TO = 16  # organisms; past that the names would overlap, and the tree says it


def plot_lineage(tree: dict[str, dict[str, Any]], title: str, path: Path) -> Path:
    """The tree o1 → o1.1, o1.2 → …: each organism at its birth time (x), between its two
    halves (y: one row per organism of the last generation, in lineage order), coloured by
    generation, joined to its parent by an elbow. The same size at any colony; names are
    written while there are at most `LABELLED_UP_TO`."""
    rows: dict[str, float] = {}
    leaves = [0]

    def place(name: str) -> float:
        children = sorted(tree[name]["children"], key=_lineage_key)
        if children:
            rows[name] = sum(place(c) for c in children) / len(children)
        else:
            rows[name] = float(leaves[0])
            leaves[0] += 1
        return rows[name]

    for root in sorted((n for n, v in tree.items() if v["parent"] is None), key=_lineage_key):
        place(root)
    generation = {name: name.count(".") + 1 for name in tree}
    colours = plt.get_cmap("viridis", max(generation.values(), default=1) + 1)
    fig, ax = plt.subplots(figsize=(9, 4.8), constrained_layout=True)
    for name, node in tree.items():
        parent = tree.get(node["parent"]) if node["parent"] else None
        if parent is not None:
            y0 = rows[node["parent"]]
            ax.plot([parent["born_s"], node["born_s"], node["born_s"]], [y0, y0, rows[name]],
                    color="0.65", lw=0.8)  # fmt: skip
    dot = max(4.0, 40.0 / max(1, len(tree)) ** 0.5)
    for g in sorted(set(generation.values())):
        members = [n for n in tree if generation[n] == g]
        xs, ys = [tree[n]["born_s"] for n in members], [rows[n] for n in members]
        ax.scatter(xs, ys, s=dot, color=colours(g - 1), zorder=3, label=f"generation {g}")
    if len(tree) <= LABELLED_UP_TO:
        for name, node in tree.items():
            ax.annotate(
                name, (node["born_s"], rows[name]), xytext=(4, 3), textcoords="offset points"
            )
    ax.set_xlabel("born at (simulated s)")
    ax.set_yticks([])
    ax.set_title(f"{title} ({len(tree)} organisms)")
    ax.grid(True, axis="x", alpha=0.3)
    ax.legend(fontsize="small", loc="lower left")
    return save(fig, path)


def _lineage_key(name: str) -> tuple[int, ...]:
    return tuple(int(part) for part in name[1:].split("."))
