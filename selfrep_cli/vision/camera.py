"""A camera on the head module: PyBullet's TinyRenderer, which works in DIRECT mode."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from selfrep_cli.body.kinematics import long_axis
from selfrep_cli.body.pybullet_quiet import pb
from selfrep_cli.errors import UserError


@dataclass(frozen=True)
class CameraSpec:
    # 128 px: at 64 px a module 1.5 m away spans 4 pixels, and the classifier stays under
    # its accuracy goal on some seeds (README, train-vision).
    width: int = 128
    height: int = 128
    fov_deg: float = 60.0
    near: float = 0.02
    far: float = 5.0

    def validate(self) -> None:
        if self.width < 8 or self.height < 8 or self.width > 1024 or self.height > 1024:
            raise UserError(
                f"camera resolution must be 8 to 1024 px, got {self.width}×{self.height}"
            )
        if not 0 < self.fov_deg < 180:
            raise UserError(f"camera fov must be in (0, 180) degrees, got {self.fov_deg}")
        if not 0 < self.near < self.far <= 100:
            raise UserError(
                f"camera planes must satisfy 0 < near < far ≤ 100 m, got {self.near}, {self.far}"
            )

    def bearing_of_column(self, column: float) -> float:
        """Angle (rad, anticlockwise positive: left of centre) of an image column."""
        half = self.width / 2
        return math.atan((half - column) / half * math.tan(math.radians(self.fov_deg) / 2))


def render(
    client: int,
    spec: CameraSpec,
    eye: tuple[float, float, float],
    yaw: float,
    light_direction: tuple[float, float, float] = (1.0, 1.0, 3.0),
) -> tuple[np.ndarray, np.ndarray]:
    """RGB image (H, W, 3) uint8 and the segmentation mask (body id per pixel, -1 = none)."""
    target = (eye[0] + math.cos(yaw), eye[1] + math.sin(yaw), eye[2])
    view = pb.computeViewMatrix(eye, target, [0, 0, 1], physicsClientId=client)
    proj = pb.computeProjectionMatrixFOV(
        spec.fov_deg, spec.width / spec.height, spec.near, spec.far, physicsClientId=client
    )
    _, _, rgba, _, seg = pb.getCameraImage(
        spec.width,
        spec.height,
        view,
        proj,
        renderer=pb.ER_TINY_RENDERER,
        lightDirection=list(light_direction),
        shadow=0,
        physicsClientId=client,
    )
    rgb = np.asarray(rgba, dtype=np.uint8).reshape(spec.height, spec.width, 4)[:, :, :3]
    return rgb, np.asarray(seg).reshape(spec.height, spec.width)


def lens_height(module) -> float:
    """How high the lens is above the floor: on top of a lying head module (`head_pose`
    puts it there), its diameter. The one source of it: the eye's training scenes are
    rendered from here, so it learns the shapes it will judge, and the width test reads
    depth from here (vision/pipeline.py)."""
    return 2 * module.radius


def head_pose(body) -> tuple[tuple[float, float, float], float]:
    """Eye position and yaw of a camera on a built body's head, looking along the chain.

    The lens sits on the head module's front end, at the top of the cylinder; the view
    points the way the head points.
    """
    positions, orientations = body.module_poses()
    ax, ay, _ = long_axis(orientations[0])
    yaw = math.atan2(ay, ax)
    head = body.genotype.modules[0]
    front = positions[0][:2] + (head.length / 2 + 0.005) * np.array([math.cos(yaw), math.sin(yaw)])
    return (float(front[0]), float(front[1]), float(positions[0][2] + head.radius)), yaw
