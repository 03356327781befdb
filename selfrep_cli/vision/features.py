"""The feature vector of §3.2: X = (compactness, central, scale- and rotation-invariant moments).

Plus two cues for steering: the bearing of the region's centroid from the optical axis
and its apparent size (share of the image), a distance cue.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np

CENTRAL = ("mu20", "mu11", "mu02", "mu30", "mu21", "mu12", "mu03")
NORMALISED = ("nu20", "nu11", "nu02", "nu30", "nu21", "nu12", "nu03")
FEATURE_NAMES = (
    "compactness",
    *(f"log_{m}" for m in CENTRAL),
    *NORMALISED,
    *(f"hu{i}" for i in range(1, 8)),
    "area_share",
    "relative_grey",
    "relative_grey_spread",
)
EMPTY = np.zeros(len(FEATURE_NAMES))


@dataclass(frozen=True)
class RegionFeatures:
    vector: np.ndarray
    centroid_column: float
    area_share: float


def _brightness(region: np.ndarray, grey: np.ndarray | None) -> list[float]:
    if grey is None:
        return [0.0, 0.0]
    inside = grey[region.astype(bool)].astype(float)
    outside = grey[~region.astype(bool)].astype(float)
    reference = float(np.median(outside)) if outside.size else 255.0
    reference = max(reference, 1.0)
    return [float(inside.mean()) / reference, float(inside.std()) / reference]


def _signed_log(x: float) -> float:
    return math.copysign(math.log10(abs(x) + 1e-12) + 12.0, x) if x else 0.0


def region_features(region: np.ndarray, grey: np.ndarray | None = None) -> RegionFeatures:
    """Features of one binary region (uint8 0/1); with the greyscale image it came from,
    also the region's brightness against the rest of the image (mean and spread, as ratios
    to the rest's median, so that the light's strength cancels out)."""
    m = cv2.moments(region, binaryImage=True)
    area = m["m00"]
    contours, _ = cv2.findContours(region, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_NONE)
    perimeter = max(sum(cv2.arcLength(c, True) for c in contours), 1.0)
    compactness = 4 * math.pi * area / perimeter**2
    hu = cv2.HuMoments(m).reshape(-1)
    share = area / region.size
    vector = np.array(
        [compactness]
        + [_signed_log(m[k]) for k in CENTRAL]
        + [m[k] for k in NORMALISED]
        + [_signed_log(h) for h in hu]
        + [share]
        + _brightness(region, grey)
    )
    return RegionFeatures(vector, m["m10"] / area if area else region.shape[1] / 2, share)
