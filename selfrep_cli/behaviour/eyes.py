"""What an organism's eye reports: is a spare module in view, where, and how near.

`CameraEye` (the default) renders the head camera and runs the classifier of train-vision
on the image, and (with its stereo rig) the optical-flow obstacle cue between a glance a
control tick before the snapshot and the snapshot itself, less the head's turn in between
as a gyro on the head reads it: that is all the organism knows. The renderer's
segmentation mask says what was really in view; it is kept beside the verdict for the
run's accuracy report and never reaches a decision. `OracleEye` reads the spare modules'
true positions (`sensing=oracle`, for tests and debugging only).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from selfrep_cli.body import BuiltBody
from selfrep_cli.vision.camera import CameraSpec, head_pose, render
from selfrep_cli.vision.flow import StereoRig
from selfrep_cli.vision.pipeline import Detector
from selfrep_cli.world import World
from selfrep_cli.world.factory import Factory

# A spare module counts as in view when it covers at least this many pixels.
MIN_TRUE_PIXELS = 4


@dataclass(frozen=True)
class Sighting:
    seen: bool
    bearing: float | None  # rad, anticlockwise positive
    near: bool  # close enough that losing it from view means it is right ahead
    posterior: float | None  # the classifier's p(module | image); None for the oracle
    size: float  # area share of the image (camera) or 1 / distance in m (oracle)
    truth_in_view: bool  # a spare module was in the field of view (bookkeeping only)
    truth_bearing: float | None
    image: np.ndarray | None = None
    # The stereo optical-flow cue (vision/flow.py) between the glance and this snapshot:
    # +1 turn left, −1 turn right (something near on the other side), 0 nothing to avoid.
    avoid: int = 0
    parallax: tuple[float, float] | None = None  # left, right (px); None: no cue
    # Bookkeeping only (the population fills it in): how far the nearest other organism's
    # nearest module was from this head, for the report on the obstacle cue.
    truth_other_m: float | None = None
    truth_pixels: int = 0  # of presented modules in the image (the renderer's mask)
    # From the lens to the nearest presented module, in any direction.
    truth_distance_m: float | None = None
    # The region the eye judged lies mostly on a presented module (the renderer's mask);
    # None when no region was judged. A "seen" is right only when this holds: a spare in
    # view somewhere else does not make a sibling taken for one right.
    truth_region_on_module: bool | None = None
    # The classifier said module, but the region was wider on the floor than one can be.
    too_wide: bool = False


class Eye(Protocol):
    sensing: str

    @property
    def lead_s(self) -> float:
        """How long before each look the eye wants a `glance` (0: it needs none)."""
        ...

    def glance(self, world: World, body: BuiltBody, who: str) -> None: ...

    def look(self, world: World, body: BuiltBody, who: str) -> Sighting: ...


def _truth(factory: Factory, eye: tuple[float, float, float], yaw: float, fov: float):
    """Nearest presented spare inside the horizontal field of view: (bearing, distance)."""
    best = None
    for spare in factory.presented.values():
        dx, dy = spare.position[0] - eye[0], spare.position[1] - eye[1]
        bearing = math.atan2(dy, dx) - yaw
        bearing = math.atan2(math.sin(bearing), math.cos(bearing))
        distance = math.hypot(dx, dy)
        if abs(bearing) <= fov / 2 and (best is None or distance < best[1]):
            best = (bearing, distance)
    return best


def _nearest(factory: Factory, eye: tuple[float, float, float]) -> float | None:
    """Distance from the lens to the nearest presented spare module, if any."""
    distances = [
        math.hypot(spare.position[0] - eye[0], spare.position[1] - eye[1])
        for spare in factory.presented.values()
    ]
    return min(distances) if distances else None


@dataclass
class CameraEye:
    detector: Detector
    factory: Factory
    near_share: float = 0.04  # area share above which a module is taken to be close
    sensing: str = "camera"
    # The obstacle cue's two small cameras, or None for no cue.
    rig: StereoRig | None = None
    _glances: dict[str, tuple[float, float, tuple[np.ndarray, ...]]] = field(default_factory=dict)

    @property
    def lead_s(self) -> float:
        return self.rig.pair_s if self.rig is not None else 0.0

    def glance(self, world: World, body: BuiltBody, who: str) -> None:
        """The stereo frames a control tick before a look, and the head's yaw then."""
        if self.rig is None:
            return
        eye, yaw = head_pose(body)
        self._glances[who] = (world.time, yaw, self.rig.frames(world.client, eye[0], eye[1], yaw))

    def _avoid(
        self, world: World, who: str, eye: tuple[float, float, float], yaw: float
    ) -> tuple[int, tuple[float, float] | None]:
        """Turn away from the side whose camera sees more parallax since the glance."""
        glance = self._glances.pop(who, None)
        if self.rig is None or glance is None or world.time - glance[0] > 2 * self.rig.pair_s:
            return 0, None
        _, yaw_then, previous = glance
        turned = math.atan2(math.sin(yaw - yaw_then), math.cos(yaw - yaw_then))
        frames = self.rig.frames(world.client, eye[0], eye[1], yaw)
        left, right = self.rig.parallaxes(previous, frames, turned)
        return self.rig.turn(left, right), (left, right)

    def look(self, world: World, body: BuiltBody, who: str) -> Sighting:
        camera: CameraSpec = self.detector.camera
        eye, yaw = head_pose(body)
        avoid, parallaxes = self._avoid(world, who, eye, yaw)
        rgb, seg = render(world.client, camera, eye, yaw)
        d = self.detector.detect(rgb)
        spares = np.isin(seg, [s.body_id for s in self.factory.presented.values()])
        counts = int(spares.sum())
        truth = _truth(self.factory, eye, yaw, math.radians(camera.fov_deg))
        on_module = None if d.region is None else bool(spares[d.region.astype(bool)].mean() >= 0.5)
        return Sighting(
            d.seen,
            d.bearing if d.seen else None,
            d.seen and d.area_share >= self.near_share,
            d.posterior.get("module"),
            d.area_share,
            bool(counts >= MIN_TRUE_PIXELS),
            truth[0] if truth else None,
            rgb,
            avoid,
            parallaxes,
            truth_pixels=counts,
            truth_distance_m=_nearest(self.factory, eye),
            truth_region_on_module=on_module,
            too_wide=d.too_wide,
        )


@dataclass
class OracleEye:
    factory: Factory
    fov_deg: float = 60.0
    range_m: float = 1.5
    near_m: float = 0.3
    sensing: str = "oracle"
    lead_s: float = 0.0  # no obstacle cue

    def glance(self, world: World, body: BuiltBody, who: str) -> None:
        return None

    def look(self, world: World, body: BuiltBody, who: str) -> Sighting:
        eye, yaw = head_pose(body)
        truth = _truth(self.factory, eye, yaw, math.radians(self.fov_deg))
        seen = truth is not None and truth[1] <= self.range_m
        return Sighting(
            seen,
            truth[0] if seen else None,
            seen and truth[1] <= self.near_m,
            None,
            1.0 / truth[1] if seen else 0.0,
            truth is not None,
            truth[0] if truth else None,
            truth_region_on_module=seen or None,
        )
