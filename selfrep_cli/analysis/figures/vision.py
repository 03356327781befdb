"""Figures of the eye: the confusion matrix and held-out samples with their verdicts."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from selfrep_cli.analysis.figures.style import (
    plt,
    save,
)

if TYPE_CHECKING:  # tables come in as DataFrames; drawing one needs no pandas import
    pass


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
    return save(fig, path)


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
    return save(fig, path)
