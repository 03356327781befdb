"""Rendered training scenes: a spare module, distractors or nothing, seen by the head camera.

Rendered in a `World`, the same world (floor, light, module look) the organisms live in, so
that the classifier is trained on what a head camera will see there. Random distance (up
to 1.5 m), bearing inside the view, yaw and light direction.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from selfrep_cli.body import ModuleGene
from selfrep_cli.body.pybullet_quiet import pb
from selfrep_cli.vision.camera import CameraSpec, lens_height, render
from selfrep_cli.world import FrictionModel, PhysicsSettings, World

CLASSES = ("module", "box", "sphere", "pole", "nothing")
GROUPS = {
    "module": "module",
    "box": "other",
    "sphere": "other",
    "pole": "other",
    "nothing": "nothing",
}
_ALONG_X = pb.getQuaternionFromEuler([0.0, math.pi / 2, 0.0])


@dataclass(frozen=True)
class Scene:
    label: str
    rgb: np.ndarray
    truth: np.ndarray  # object mask from the renderer
    bearing: float | None  # rad, anticlockwise positive
    distance: float | None


class SceneMaker:
    """Scenes in a World of its own: its floor, with one visual-only object at a time."""

    def __init__(
        self,
        camera: CameraSpec,
        rng: np.random.Generator,
        min_distance: float = 0.3,
        max_distance: float = 1.5,
        module: ModuleGene | None = None,
        bearing_share: float = 0.8,
    ) -> None:
        camera.validate()
        self.camera = camera
        self.rng = rng
        self.min_distance, self.max_distance = min_distance, max_distance
        self.module = module or ModuleGene()
        # How far off the optical axis an object's centre may be, as a share of half the
        # field of view (above 1, objects are partly out of the picture).
        self.bearing_share = bearing_share
        self.world = World(PhysicsSettings(), FrictionModel())
        self.client = self.world.client

    def _object(self, label: str, x: float, y: float, yaw: float) -> int:
        c = self.client
        if label == "module":
            m = self.module
            shape = pb.createVisualShape(
                pb.GEOM_CYLINDER,
                radius=m.radius,
                length=m.length,
                rgbaColor=list(m.colour),
                visualFrameOrientation=_ALONG_X,
                physicsClientId=c,
            )
            z = m.radius
        elif label == "box":
            shape = pb.createVisualShape(
                pb.GEOM_BOX,
                halfExtents=[0.04] * 3,
                rgbaColor=[0.2, 0.35, 0.7, 1],
                physicsClientId=c,
            )
            z = 0.04
        elif label == "sphere":
            shape = pb.createVisualShape(
                pb.GEOM_SPHERE, radius=0.02, rgbaColor=[0.7, 0.2, 0.2, 1], physicsClientId=c
            )
            z = 0.02
        else:  # pole: an upright 20 cm cylinder
            shape = pb.createVisualShape(
                pb.GEOM_CYLINDER,
                radius=0.02,
                length=0.2,
                rgbaColor=[0.3, 0.6, 0.3, 1],
                physicsClientId=c,
            )
            z = 0.1
        return pb.createMultiBody(
            0, -1, shape, [x, y, z], pb.getQuaternionFromEuler([0, 0, yaw]), physicsClientId=c
        )

    def scene(self, label: str) -> Scene:
        rng, cam = self.rng, self.camera
        light = (float(rng.uniform(-1, 1)), float(rng.uniform(-1, 1)), float(rng.uniform(1, 3)))
        eye = (0.0, 0.0, lens_height(self.module))
        if label == "nothing":
            rgb, seg = render(self.client, cam, eye, 0.0, light)
            return Scene(label, rgb, np.zeros_like(seg, dtype=bool), None, None)
        half_fov = math.radians(cam.fov_deg) / 2 * cam.width / max(cam.width, cam.height)
        distance = float(rng.uniform(self.min_distance, self.max_distance))
        share = self.bearing_share
        bearing = float(rng.uniform(-share, share) * half_fov)
        body = self._object(
            label,
            distance * math.cos(bearing),
            distance * math.sin(bearing),
            float(rng.uniform(0, 2 * math.pi)),
        )
        rgb, seg = render(self.client, cam, eye, 0.0, light)
        pb.removeBody(body, physicsClientId=self.client)
        return Scene(label, rgb, seg == body, bearing, distance)

    def close(self) -> None:
        self.world.close()
