"""The whole pipeline on one image, and a detector that decides from it (thesis §3.2).

grey → smoothed histogram → threshold → largest region → its nearest object → features,
bearing and apparent size → the Gaussian Bayes classifier's posterior. `train-vision` fits
the classifier on views made by `look`; `replicate`'s organisms see through a `Detector`
built on it, so a snapshot taken during a run is judged exactly as a training view was.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import dataclass, replace

import numpy as np

from selfrep_cli.body import ModuleGene
from selfrep_cli.errors import UserError
from selfrep_cli.vision.camera import CameraSpec, lens_height
from selfrep_cli.vision.classifier import GaussianBayes
from selfrep_cli.vision.features import EMPTY, region_features
from selfrep_cli.vision.lamp import LampSpec
from selfrep_cli.vision.segment import Threshold, greyscale, largest_regions, segment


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


def looks(rgb: np.ndarray, camera: CameraSpec, threshold: str, count: int) -> Iterator[View]:
    """Segment one image and describe the nearest object of each of its `count` largest
    regions, largest first, one at a time (the eye stops at the first it calls a module);
    one empty view when there is none."""
    grey = greyscale(rgb)
    regions = largest_regions(segment(grey, threshold), count)
    if not regions:
        yield View(EMPTY.copy(), None, None, 0.0)
    for region in regions:
        region = nearest_object(region, camera)
        feats = region_features(region, grey)
        bearing = camera.bearing_of_column(feats.centroid_column)
        yield View(feats.vector, region, bearing, feats.area_share)


def look(rgb: np.ndarray, camera: CameraSpec, threshold: str) -> View:
    """Segment one image and describe the nearest object of its largest region (what the
    classifier is trained on: a training view holds one object)."""
    return next(looks(rgb, camera, threshold, 1))


def floor_width(region: np.ndarray, camera: CameraSpec, lens_height: float) -> float | None:
    """How wide (m) a region is where it meets the floor, for a camera looking level from
    `lens_height`: a row `k` pixels below the horizon sees the floor at depth f·h/k, where
    a pixel spans h/k metres (f cancels). Across, it is read between the outermost pixels'
    centres, so a pixel's error never makes it wider than it is, however far; in depth, at
    the lowest pixel's lower edge. A region cut by the image's sides is at least this wide.
    None when the region is cut by the image's bottom (where it meets the floor is out of
    view, nearer) or does not reach below the horizon."""
    rows = np.flatnonzero(region.any(axis=1))
    cols = np.flatnonzero(region.any(axis=0))
    if rows[-1] >= camera.height - 1:
        return None
    below = rows_below_horizon(rows[-1], camera)
    if below <= 0:
        return None
    return float((cols[-1] - cols[0]) * lens_height / (below + 0.5))


def width_rules_out(
    region: np.ndarray, camera: CameraSpec, lens_height: float, max_width: float
) -> str | None:
    """Why a region cannot be a lying module by its width on the floor: "too wide" (wider
    than `max_width` m), "unmeasured" (`floor_width` cannot read it: it meets the floor
    below the picture's bottom row, nearer than the eye measures, where a module is docked
    blind), or None: it can be one."""
    width = floor_width(region, camera, lens_height)
    if width is None:
        return "unmeasured"
    return "too wide" if width > max_width else None


@dataclass(frozen=True)
class Detection:
    seen: bool  # the classifier says "module" with at least the detector's confidence
    posterior: dict[str, float]
    predicted: str
    bearing: float | None
    area_share: float
    region: np.ndarray | None = None  # the region judged (uint8 0/1 mask), if any
    too_wide: bool = False  # a module by its shape, but wider on the floor than one can be
    lit: int = 0  # regions judged that the lamp showed to be organisms (`lamp`)


def check_eye_settings(width_margin: float | None, regions: int) -> None:
    """Refuse a width margin under 1 (the width test would throw out modules lying side on)
    and fewer than one region judged."""
    if width_margin is not None and not width_margin >= 1:
        raise UserError(f"width_margin must be ≥ 1 or null, got {width_margin}")
    if not regions >= 1:
        raise UserError(f"eye_regions must be a whole number ≥ 1, got {regions}")


@dataclass(frozen=True)
class Detector:
    """What an organism's eye reports of a snapshot: is a spare module in view, and where."""

    classifier: GaussianBayes
    camera: CameraSpec
    threshold: str = Threshold.below_background
    confidence: float = 0.8  # posterior of "module" needed to call it seen
    # The region's shape moments are scale-invariant, so a chain of modules seen obliquely
    # can pass for one; its width where it meets the floor cannot. A region wider than
    # `max_width` (m) there, or meeting the floor out of view, is not called a module;
    # None: shape alone. `lens_height` (m) is the camera's height above the floor.
    max_width: float | None = None
    lens_height: float = 0.06
    # How many regions, largest first, are judged; the largest called a module is reported,
    # so a module beside a larger sibling the eye rejects is still seen. 1: the thesis's
    # largest region only.
    regions: int = 1
    # The sibling cue: a region lit in the lamp's colour is an organism, whatever its shape
    # (vision/lamp.py); None: the thesis's eye, which reads no lamp.
    lamp: LampSpec | None = None

    @classmethod
    def for_module(
        cls,
        classifier: GaussianBayes,
        camera: CameraSpec,
        module: ModuleGene,
        width_margin: float | None,
        threshold: str = Threshold.below_background,
        regions: int = 1,
        lamp: LampSpec | None = None,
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
            lens_height=lens_height(module),
            regions=regions,
            lamp=lamp,
        )

    def detect(self, rgb: np.ndarray) -> Detection:
        """The largest of the judged regions called a module, or else the largest. With a
        lamp, a region read as lit is an organism: it is passed over for the next."""
        largest, lit, passed = None, None, 0
        if self.lamp is not None:
            lit = self.lamp.lit_pixels(rgb)
        for view in looks(rgb, self.camera, self.threshold, self.regions):
            if self._lit(view, lit):
                passed += 1
                largest = largest or self._unseen(view)
                continue
            judged = self._judge(view)
            if judged.seen:
                return replace(judged, lit=passed)
            largest = largest or judged
        if largest is None:  # every region was lit
            largest = self._unseen(View(EMPTY.copy(), None, None, 0.0))
        return replace(largest, lit=passed)

    def _lit(self, view: View, lit: np.ndarray | None) -> bool:
        if lit is None or view.region is None or self.lamp is None:
            return False
        return self.lamp.reads_lit(view.region, lit, self.camera, self.lens_height)

    def _unseen(self, view: View) -> Detection:
        """A region the eye does not call a module without asking the classifier."""
        return Detection(False, {}, "organism", view.bearing, view.area_share, view.region)

    def _judge(self, view: View) -> Detection:
        posterior = self.classifier.posterior(view.features[None, :])[0]
        by_class = dict(zip(self.classifier.classes, posterior.tolist(), strict=True))
        predicted = self.classifier.classes[int(np.argmax(posterior))]
        seen = view.region is not None and by_class.get("module", 0.0) >= self.confidence
        too_wide = False
        if seen and self.max_width is not None:
            why_not = width_rules_out(view.region, self.camera, self.lens_height, self.max_width)
            too_wide, seen = why_not == "too wide", why_not is None
        return Detection(
            seen,
            by_class,
            predicted,
            view.bearing,
            view.area_share,
            view.region,
            too_wide,
        )
