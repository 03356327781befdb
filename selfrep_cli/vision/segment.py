"""Greyscale → histogram → Gaussian-smoothed histogram → threshold → largest region (§3.2).

The default threshold rule follows the measured note (docs/physics.md): from a camera 5 cm
above the floor the two big histogram modes are sky and floor, so a valley or Otsu
threshold splits sky from floor. Objects are darker than both, so the threshold sits just
below the darker of the sky's and the floor's modes (found from the top and bottom rows).
Otsu and adaptive thresholding are there to show the difference.
"""

from __future__ import annotations

from enum import StrEnum

import cv2
import numpy as np

from selfrep_cli.errors import UserError


class Threshold(StrEnum):
    """How a snapshot's grey levels are split into objects and background."""

    below_background = "below_background"
    otsu = "otsu"
    adaptive = "adaptive"


THRESHOLDS = tuple(t.value for t in Threshold)


def smoothed_histogram(grey: np.ndarray, sigma: float = 3.0) -> np.ndarray:
    hist = np.bincount(grey.reshape(-1), minlength=256).astype(float)
    radius = max(1, int(3 * sigma))
    kernel = np.exp(-0.5 * (np.arange(-radius, radius + 1) / sigma) ** 2)
    return np.convolve(hist, kernel / kernel.sum(), mode="same")


def below_background_threshold(grey: np.ndarray, sigma: float = 3.0, share: float = 0.1) -> int:
    """Just below the darker of the two background modes, sky and floor.

    The background modes are the big modes (at least `share` of the pixels) nearest the
    median grey of the top row (sky) and of the bottom row (floor). Taking the darkest big
    mode instead (the earlier rule) fails when a module is near: it fills a tenth of the
    view or more, is the darkest big mode itself, and the threshold went below it; in
    replication runs nearly every view of a module under 0.2 m was missed that way
    (docs/physics.md).
    """
    hist = smoothed_histogram(grey, sigma)
    total = hist.sum()
    peaks = [i for i in range(1, 255) if hist[i] >= hist[i - 1] and hist[i] >= hist[i + 1]]
    big = [p for p in peaks if hist[max(0, p - 8) : p + 9].sum() >= share * total]
    if big:
        rows = (float(np.median(grey[0])), float(np.median(grey[-1])))
        mode = min(min(big, key=lambda p, r=r: abs(p - r)) for r in rows)
    else:
        mode = int(np.argmax(hist))
    # Walk down the mode's dark flank to where it falls below 5 % of its height.
    level = mode
    while level > 0 and hist[level] > 0.05 * hist[mode]:
        level -= 1
    return max(level - 1, 0)


def segment(grey: np.ndarray, method: str = Threshold.below_background) -> np.ndarray:
    """Binary mask (uint8 0/1) of pixels taken as object."""
    if method == Threshold.below_background:
        return (grey <= below_background_threshold(grey)).astype(np.uint8)
    if method == "otsu":
        _, mask = cv2.threshold(grey, 0, 1, cv2.THRESH_BINARY_INV + cv2.THRESH_OTSU)
        return mask
    if method == "adaptive":
        return cv2.adaptiveThreshold(
            grey, 1, cv2.ADAPTIVE_THRESH_GAUSSIAN_C, cv2.THRESH_BINARY_INV, 11, 5
        )
    raise UserError(f"vision.threshold must be one of {', '.join(THRESHOLDS)}, got {method!r}")


def largest_regions(mask: np.ndarray, count: int) -> list[np.ndarray]:
    """The `count` largest 8-connected regions of a binary mask (uint8 0/1), largest
    first; fewer when the mask holds fewer."""
    _, labels, stats, _ = cv2.connectedComponentsWithStats(mask, connectivity=8)
    order = 1 + np.argsort(-stats[1:, cv2.CC_STAT_AREA], kind="stable")
    return [(labels == k).astype(np.uint8) for k in order[:count]]


def largest_region(mask: np.ndarray) -> np.ndarray | None:
    """The largest 8-connected region of a binary mask, or None if the mask is empty."""
    regions = largest_regions(mask, 1)
    return regions[0] if regions else None


def greyscale(rgb: np.ndarray) -> np.ndarray:
    return cv2.cvtColor(rgb, cv2.COLOR_RGB2GRAY)
