"""The whole pipeline on one image, and a detector that decides from it (thesis §3.2).

grey → smoothed histogram → threshold → largest region → its nearest object → features,
bearing and apparent size → the Gaussian Bayes classifier's posterior. `train-vision` fits
the classifier on views made by `look`; `replicate`'s organisms see through a `Detector`
built on it, so a snapshot taken during a run is judged exactly as a training view was.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from selfrep_cli.body import ModuleGene
from selfrep_cli.vision.camera import CameraSpec
from selfrep_cli.vision.classifier import GaussianBayes
from selfrep_cli.vision.features import EMPTY, region_features
from selfrep_cli.vision.segment import Threshold, greyscale, largest_region, segment


@dataclass(frozen=True)
class View:
    features: np.ndarray
    region: np.ndarray | None  # uint8 0/1 mask of the largest region, None if nothing
    bearing: float | None  # rad, anticlockwise positive (left of centre)
    area_share: float  # of the image: an apparent-size cue, larger when nearer


# Which region the eye describes, for the classifiers that record what they were made with.
REGION_RULE = "largest region, its nearest object"


def rows_below_horizon(row, camera: CameraSpec):
    """How far below a level camera's horizon an image row (or rows) lies, in pixels: the
    floor seen there is at depth f·h / this (`floor_width`)."""
    return row + 0.5 - camera.height / 2


def nearest_object(region: np.ndarray, camera: CameraSpec, depth_ratio: float = 2.0) -> np.ndarray:
    """The columns of a region that belong to its nearest object on the floor.

    Every module and organism is as tall as the lens is high, so all of them reach the
    horizon, and in a colony a near module and the far organisms behind it touch there or
    overlap: one region, too wide on the floor for a module and of no module's shape. A
    column's lowest pixel is where that column's object meets the floor, `k` pixels below
    the horizon at depth ∝ 1/k (`floor_width`). The nearest object is the run of columns
    round the lowest one whose depth stays within `depth_ratio` of the nearest; the other
    columns are farther things."""
    present = region.any(axis=0)
    cols = np.flatnonzero(present)
    if len(cols) < 2:
        return region
    lowest = region.shape[0] - 1 - np.argmax(region[::-1, :], axis=0)  # empty columns: unused
    below = rows_below_horizon(lowest, camera)
    nearest = int(cols[np.argmax(below[cols])])
    if below[nearest] <= 0:
        return region
    keep = present & (below >= below[nearest] / depth_ratio)
    left = nearest
    while left > 0 and keep[left - 1]:
        left -= 1
    right = nearest
    while right < region.shape[1] - 1 and keep[right + 1]:
        right += 1
    if left == cols[0] and right == cols[-1]:
        return region
    trimmed = np.zeros_like(region)
    trimmed[:, left : right + 1] = region[:, left : right + 1]
    return trimmed


def look(rgb: np.ndarray, camera: CameraSpec, threshold: str) -> View:
    """Segment one image and describe the nearest object of its largest region."""
    grey = greyscale(rgb)
    region = largest_region(segment(grey, threshold))
    if region is None:
        return View(EMPTY.copy(), None, None, 0.0)
    region = nearest_object(region, camera)
    feats = region_features(region, grey)
    return View(
        feats.vector, region, camera.bearing_of_column(feats.centroid_column), feats.area_share
    )


def floor_width(
    region: np.ndarray, camera: CameraSpec, lens_height: float, min_rows: float = 4.0
) -> float | None:
    """How wide (m) a region is, its column span scaled at the depth of its lowest row
    (where it meets the floor), for a camera looking level from `lens_height`: a row `k`
    pixels below the horizon sees the floor at depth f·h/k, where a pixel spans h/k metres
    (f cancels); an oblique object's far end is wider than that, so this errs high. None
    when the region is cut by the image's bottom or sides, or meets the floor under
    `min_rows` below the horizon, where one pixel's error is a quarter of the estimate or
    more."""
    rows = np.flatnonzero(region.any(axis=1))
    cols = np.flatnonzero(region.any(axis=0))
    if rows[-1] >= camera.height - 1 or cols[0] == 0 or cols[-1] >= camera.width - 1:
        return None
    below = rows_below_horizon(rows[-1], camera)
    if below < min_rows:
        return None
    return float((cols[-1] - cols[0] + 1) * lens_height / below)


@dataclass(frozen=True)
class Detection:
    seen: bool  # the classifier says "module" with at least the detector's confidence
    posterior: dict[str, float]
    predicted: str
    bearing: float | None
    area_share: float
    region: np.ndarray | None = None  # the region judged (uint8 0/1 mask), if any
    too_wide: bool = False  # a module by its shape, but wider on the floor than one can be


@dataclass(frozen=True)
class Detector:
    """What an organism's eye reports of a snapshot: is a spare module in view, and where."""

    classifier: GaussianBayes
    camera: CameraSpec
    threshold: str = Threshold.below_background
    confidence: float = 0.8  # posterior of "module" needed to call it seen
    # The region's shape moments are scale-invariant, so a chain of modules seen obliquely
    # can pass for one; its width where it meets the floor cannot. A region wider than
    # `max_width` (m) there is not called a module; None: shape alone. `lens_height` (m)
    # is the camera's height above the floor.
    max_width: float | None = None
    lens_height: float = 0.06

    @classmethod
    def for_module(
        cls,
        classifier: GaussianBayes,
        camera: CameraSpec,
        module: ModuleGene,
        width_margin: float | None,
        threshold: str = Threshold.below_background,
    ) -> Detector:
        """The eye of an organism made of `module`s, with the width test sized to that
        module: the widest a lying module can look is its side's diagonal; the lens sits on
        the head's top."""
        widest = math.hypot(module.length, 2 * module.radius)
        return cls(
            classifier,
            camera,
            threshold,
            max_width=None if width_margin is None else width_margin * widest,
            lens_height=2 * module.radius,
        )

    def detect(self, rgb: np.ndarray) -> Detection:
        view = look(rgb, self.camera, self.threshold)
        posterior = self.classifier.posterior(view.features[None, :])[0]
        by_class = dict(zip(self.classifier.classes, posterior.tolist(), strict=True))
        predicted = self.classifier.classes[int(np.argmax(posterior))]
        seen = view.region is not None and by_class.get("module", 0.0) >= self.confidence
        too_wide = False
        if seen and self.max_width is not None:
            width = floor_width(view.region, self.camera, self.lens_height)
            too_wide = width is not None and width > self.max_width
        return Detection(
            seen and not too_wide,
            by_class,
            predicted,
            view.bearing,
            view.area_share,
            view.region,
            too_wide,
        )
