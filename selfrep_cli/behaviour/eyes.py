"""An organism's eye: a snapshot in, a `View` (and the flow cue) out.

`CameraEye` (the default) renders the head camera and runs the classifier of train-vision
on the image, and (with its stereo rig) the optical-flow obstacle cue between a glance a
control tick before the snapshot and the snapshot itself, less the head's turn in between
as the head's gyro integrated it (`behaviour/gyro.py`): that is all the organism knows.
What the renderer knows besides (its segmentation mask, the region judged) goes out in a
`Frame`, which the scene hands to the recorder's observer and never to the organism.
`OracleEye` reads the spare modules' true positions (`sensing=oracle`: a named fast
option for tests and debugging, not a sense).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from enum import StrEnum
from typing import Protocol

import numpy as np

from selfrep_cli.behaviour.gyro import Gyro, GyroSpec
from selfrep_cli.behaviour.percept import Flow, View
from selfrep_cli.body import BuiltBody
from selfrep_cli.vision.camera import CameraSpec, head_pose, render
from selfrep_cli.vision.classifier import GaussianBayes
from selfrep_cli.vision.eye import EyeSettings
from selfrep_cli.vision.flow import StereoRig
from selfrep_cli.vision.pipeline import Detector
from selfrep_cli.world import World
from selfrep_cli.world.culling import only_in_view
from selfrep_cli.world.factory import Factory
from selfrep_cli.world.faults import fault_rng, noisy_picture


class Sensing(StrEnum):
    """camera: the head camera and the classifier decide; oracle: true positions (tests)."""

    camera = "camera"
    oracle = "oracle"


@dataclass(frozen=True)
class Frame:
    """One snapshot as the renderer saw it: for the observer's report, never a decision."""

    sensing: str
    lens: tuple[float, float, float]
    yaw: float
    fov_deg: float
    image: np.ndarray | None = None
    mask: np.ndarray | None = None  # body id per pixel (camera)
    region: np.ndarray | None = None  # the region the eye judged (camera)


class Eye(Protocol):
    sensing: str

    @property
    def lead_s(self) -> float:
        """How long before each look the eye wants a `glance` (0: it needs none)."""
        ...

    def glance(self, world: World, body: BuiltBody, who: str) -> None: ...

    def gyro(self, world: World, body: BuiltBody, who: str) -> None:
        """One reading of the head's yaw-rate gyro, between a glance and its look."""
        ...

    def look(self, world: World, body: BuiltBody, who: str) -> tuple[View, Flow | None, Frame]: ...


def nearest_in_view(
    factory: Factory, lens: tuple[float, float, float], yaw: float, fov: float
) -> tuple[float, float] | None:
    """Nearest presented spare inside the horizontal field of view: (bearing, distance)."""
    best = None
    for spare in factory.presented.values():
        dx, dy = spare.position[0] - lens[0], spare.position[1] - lens[1]
        bearing = math.atan2(dy, dx) - yaw
        bearing = math.atan2(math.sin(bearing), math.cos(bearing))
        distance = math.hypot(dx, dy)
        if abs(bearing) <= fov / 2 and (best is None or distance < best[1]):
            best = (bearing, distance)
    return best


@dataclass
class CameraEye:
    detector: Detector
    near_share: float = 0.04  # area share above which a module is taken to be close
    sensing: str = "camera"
    # The obstacle cue's two small cameras and the head's gyro, or None for no cue.
    rig: StereoRig | None = None
    head_gyro: Gyro | None = None
    # Pixel noise (σ, grey levels) on every picture before it is judged (faults.camera_noise).
    noise: float = 0.0
    noise_rng: np.random.Generator | None = None
    _glances: dict[str, tuple[float, tuple[np.ndarray, ...]]] = field(default_factory=dict)

    @property
    def lead_s(self) -> float:
        return self.rig.pair_s if self.rig is not None else 0.0

    def gyro(self, world: World, body: BuiltBody, who: str) -> None:
        if self.head_gyro is not None:
            self.head_gyro.read(body, who)

    def glance(self, world: World, body: BuiltBody, who: str) -> None:
        """The stereo frames a control tick before a look; the gyro starts counting."""
        if self.rig is None:
            return
        lens, yaw = head_pose(body)
        self._glances[who] = (world.time, self._stereo(world, lens, yaw))
        if self.head_gyro is not None:
            self.head_gyro.start(who)

    def _stereo(self, world: World, lens: tuple[float, float, float], yaw: float):
        """The rig's two frames, with what neither camera can see hidden while they render
        (the two views together: splayed either side, a few degrees to spare)."""
        rig = self.rig
        assert rig is not None
        fov = rig.camera.fov_deg + 2 * rig.splay_deg + 5.0
        with only_in_view(world.client, world.visuals(), lens, yaw, fov, rig.camera.far):
            return rig.frames(world.client, lens[0], lens[1], yaw)

    def _flow(
        self, world: World, who: str, lens: tuple[float, float, float], yaw: float
    ) -> Flow | None:
        """Turn away from the side whose camera sees more parallax since the glance."""
        glance = self._glances.pop(who, None)
        turned = self.head_gyro.turned(who) if self.head_gyro is not None else None
        if self.rig is None or glance is None or world.time - glance[0] > 2 * self.rig.pair_s:
            return None
        if turned is None:
            return None
        previous = glance[1]
        frames = self._stereo(world, lens, yaw)
        left, right = self.rig.parallaxes(previous, frames, turned)
        return Flow(self.rig.turn(left, right), (left, right), turned)

    def look(self, world: World, body: BuiltBody, who: str) -> tuple[View, Flow | None, Frame]:
        camera: CameraSpec = self.detector.camera
        lens, yaw = head_pose(body)
        with only_in_view(world.client, world.visuals(), lens, yaw, camera.fov_deg, camera.far):
            rgb, mask = render(world.client, camera, lens, yaw)
        if self.noise and self.noise_rng is not None:
            rgb = noisy_picture(rgb, self.noise, self.noise_rng)
        d = self.detector.detect(rgb)
        # A module in view is steered to whatever is near: the cue is rendered only when no
        # module is seen (the policy reads it only then, `decide`).
        flow = None if d.seen else self._flow(world, who, lens, yaw)
        self._glances.pop(who, None)
        if self.head_gyro is not None:
            self.head_gyro.turned(who)
        view = View(
            d.seen,
            d.bearing if d.seen else None,
            d.area_share,
            d.seen and d.area_share >= self.near_share,
            d.posterior.get("module"),
            self.sensing,
            d.too_wide,
            d.lit,
        )
        return view, flow, Frame(self.sensing, lens, yaw, camera.fov_deg, rgb, mask, d.region)


def build_eye(
    settings: EyeSettings,
    classifier: GaussianBayes,
    obstacle_cue: bool = True,
    gyro: GyroSpec | None = None,
    dt: float = 1 / 240,
    seed: int = 0,
    camera_noise: float = 0.0,
) -> CameraEye:
    """The organisms' camera eye: the detector `settings` make with `classifier`, the
    stereo obstacle cue (two 64 px cameras, the head's gyro seeded by `seed`) if asked, and
    pixel noise of σ `camera_noise` grey levels on its pictures (a fault; 0: none)."""
    rig = StereoRig(replace(settings.camera, width=64, height=64)) if obstacle_cue else None
    head_gyro = Gyro(gyro or GyroSpec(), dt, seed) if rig is not None else None
    rng = fault_rng(seed, 3) if camera_noise else None
    detector = settings.detector(classifier)
    return CameraEye(detector, rig=rig, head_gyro=head_gyro, noise=camera_noise, noise_rng=rng)


def oracle_for(settings: EyeSettings) -> Callable[[Factory], OracleEye]:
    """The oracle as far and as wide as the camera eye is trained to see (a fast named
    option for tests, not a sense)."""
    camera, training = settings.camera, settings.training
    return lambda factory: OracleEye(factory, camera.fov_deg, training.max_distance)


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

    def gyro(self, world: World, body: BuiltBody, who: str) -> None:
        return None

    def look(self, world: World, body: BuiltBody, who: str) -> tuple[View, Flow | None, Frame]:
        lens, yaw = head_pose(body)
        truth = nearest_in_view(self.factory, lens, yaw, math.radians(self.fov_deg))
        seen = truth is not None and truth[1] <= self.range_m
        view = View(
            seen,
            truth[0] if seen else None,
            1.0 / truth[1] if seen else 0.0,
            seen and truth[1] <= self.near_m,
            None,
            self.sensing,
        )
        return view, None, Frame(self.sensing, lens, yaw, self.fov_deg)
