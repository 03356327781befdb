"""The sibling cue: a lamp on every module of an assembled organism, read from the picture
before the thesis's grey pipeline judges it.

Real modular and swarm robots tell a teammate from a part by something the teammate
carries (s-bots light their LEDs once they are part of a structure; the thesis's own §4.2
proposes transmitters on the modules). Here a module that belongs to an organism is lit in
the lamp's colour and a spare is not (it has no power until docked). The lamp's colour has
the module's own grey (the same luma), so the grey pipeline, and the classifier trained on
it, sees the same picture lit or not: only hue and saturation tell. The eye reads the lamp
as a camera would, with its limits:

- **range**: past `range_m` (the region's distance from where it meets the floor) a lamp
  is too faint to read, and a lit region counts as unlit (at 3 m, the classifier's own
  range, organisms 4 m off were taken for modules: docs/experiments.md, 2026-12-21);
- **size**: a region is lit when at least `min_share` of its pixels are the lamp's hue
  (within `hue_tolerance_deg`) and saturated (at least `min_saturation`); a sibling seen
  by a few pixels at the picture's edge may not be;
- **line of sight**: what the render hides, the eye cannot read (a lamp behind a spare).

`eye=thesis` is the thesis's eye, which reads no lamp (and organisms carry none).
"""

from __future__ import annotations

import colorsys
import math
from dataclasses import dataclass, replace

import cv2
import numpy as np

from selfrep_cli.body import ModuleGene
from selfrep_cli.errors import UserError
from selfrep_cli.vision.camera import CameraSpec

# Luma weights of the grey pipeline (OpenCV's RGB → grey, BT.601).
LUMA = (0.299, 0.587, 0.114)


def luma(rgb: tuple[float, ...]) -> float:
    return sum(w * c for w, c in zip(LUMA, rgb[:3], strict=True))


@dataclass(frozen=True)
class LampSpec:
    """The lamp an organism's modules carry and how the eye reads it (`lamp.*`)."""

    colour: tuple[float, float, float] = (0.30, 0.76, 0.50)  # green: no spare's hue
    hue_tolerance_deg: float = 20.0
    min_saturation: float = 0.3
    min_share: float = 0.2  # of a region's pixels
    # An LED is read across a room: past the camera's far plane (5 m), where a region met
    # one row below the horizon reads 6.65 m away from the lens's height. Nearer than this,
    # the range limits nothing the camera sees; a longer-sighted camera would meet it.
    range_m: float = 8.0

    def validate(self) -> None:
        if len(self.colour) != 3 or not all(0 <= c <= 1 for c in self.colour):
            raise UserError("lamp.colour must be three numbers in [0, 1] (RGB)")
        if not 0 < self.hue_tolerance_deg <= 90:
            raise UserError(
                f"lamp.hue_tolerance_deg must be in (0, 90], got {self.hue_tolerance_deg}"
            )
        if not 0 < self.min_saturation < 1 or not 0 < self.min_share <= 1:
            raise UserError("lamp.min_saturation must be in (0, 1) and lamp.min_share in (0, 1]")
        if not self.range_m > 0:
            raise UserError(f"lamp.range_m must be positive, got {self.range_m}")

    @property
    def hue_deg(self) -> float:
        return colorsys.rgb_to_hsv(*self.colour)[0] * 360.0

    def lit(self, module: ModuleGene) -> ModuleGene:
        """`module` as an organism carries it: in the lamp's colour, at the module's luma."""
        scale = luma(module.colour) / luma(self.colour)
        r, g, b = (min(1.0, c * scale) for c in self.colour)
        return replace(module, colour=(r, g, b, module.colour[3]))

    def lit_pixels(self, rgb: np.ndarray) -> np.ndarray:
        """Which pixels show the lamp: its hue, saturated, not dark."""
        hsv = cv2.cvtColor(np.ascontiguousarray(rgb, dtype=np.uint8), cv2.COLOR_RGB2HSV)
        hue = hsv[:, :, 0].astype(float) * 2.0  # OpenCV's hue is degrees / 2
        off = np.abs((hue - self.hue_deg + 180.0) % 360.0 - 180.0)
        saturated = hsv[:, :, 1] >= self.min_saturation * 255
        return (off <= self.hue_tolerance_deg) & saturated & (hsv[:, :, 2] >= 24)

    def reads_lit(
        self, region: np.ndarray, lit: np.ndarray, camera: CameraSpec, lens_height: float
    ) -> bool:
        """Whether the eye reads `region` as lit: enough of it in the lamp's colour, near
        enough for the lamp to be read (its floor contact within `range_m`)."""
        inside = region.astype(bool)
        if not inside.any() or lit[inside].mean() < self.min_share:
            return False
        distance = floor_distance(inside, camera, lens_height)
        return distance is None or distance <= self.range_m


def floor_distance(region: np.ndarray, camera: CameraSpec, lens_height: float) -> float | None:
    """How far (m) a region meets the floor, from its lowest row: the floor k pixels below a
    level camera's horizon lies at f·h/k. None when it meets the floor below the picture
    (nearer than the camera sees the floor)."""
    rows = np.flatnonzero(region.any(axis=1))
    if rows[-1] >= camera.height - 1:
        return None
    below = rows[-1] + 1.0 - camera.height / 2  # the lowest pixel's lower edge
    if below <= 0:
        return math.inf
    focal = (camera.height / 2) / math.tan(math.radians(camera.fov_deg) / 2)  # vertical fov
    return float(focal * lens_height / below)
