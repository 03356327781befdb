"""Foxglove 3D messages of modular bodies: one cylinder per module and a frame per module.

A Foxglove cylinder lies along its local z axis; modules lie along their local x axis, so
each primitive is turned by 90° about y.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import foxglove.channels as fch
import foxglove.messages as fm

from selfrep_cli.record.writer import RunLog

SCENE_TOPIC = "/scene"
TF_TOPIC = "/tf"
_Z_TO_X = (0.0, math.sin(math.pi / 4), 0.0, math.cos(math.pi / 4))  # xyzw, 90° about y


def _mul(a: Sequence[float], b: Sequence[float]) -> tuple[float, float, float, float]:
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return (
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
        aw * bw - ax * bx - ay * by - az * bz,
    )


@dataclass(frozen=True)
class ModuleShape:
    radius: float
    length: float
    colour: tuple[float, float, float, float]


class SceneRecorder:
    """Writes `/scene` (foxglove.SceneUpdate) and `/tf` (foxglove.FrameTransforms)."""

    def __init__(self, log: RunLog, entity: str, shapes: Sequence[ModuleShape]) -> None:
        self.log = log
        self.entity = entity
        self.shapes = list(shapes)
        # What does not change between samples is built once.
        self._sizes = [fm.Vector3(x=2 * s.radius, y=2 * s.radius, z=s.length) for s in self.shapes]
        self._colours = [
            fm.Color(r=s.colour[0], g=s.colour[1], b=s.colour[2], a=s.colour[3])
            for s in self.shapes
        ]
        self._frames = [f"{entity}/module{i}" for i in range(len(self.shapes))]
        log.typed_channel(SCENE_TOPIC, fch.SceneUpdateChannel)
        log.typed_channel(TF_TOPIC, fch.FrameTransformsChannel)

    def record(
        self,
        time_s: float,
        positions: Sequence[Sequence[float]],
        orientations: Sequence[Sequence[float]],
    ) -> None:
        sec = int(time_s)
        stamp = fm.Timestamp(sec, round((time_s - sec) * 1e9))
        cylinders, transforms = [], []
        for pos, orn, size, colour, frame in zip(
            positions, orientations, self._sizes, self._colours, self._frames, strict=True
        ):
            x, y, z, w = _mul(orn, _Z_TO_X)
            translation = fm.Vector3(x=pos[0], y=pos[1], z=pos[2])
            cylinders.append(
                fm.CylinderPrimitive(
                    pose=fm.Pose(
                        position=translation, orientation=fm.Quaternion(x=x, y=y, z=z, w=w)
                    ),
                    size=size,
                    bottom_scale=1.0,
                    top_scale=1.0,
                    color=colour,
                )
            )
            transforms.append(
                fm.FrameTransform(
                    timestamp=stamp,
                    parent_frame_id="world",
                    child_frame_id=frame,
                    translation=translation,
                    rotation=fm.Quaternion(x=orn[0], y=orn[1], z=orn[2], w=orn[3]),
                )
            )
        entity = fm.SceneEntity(
            timestamp=stamp, frame_id="world", id=self.entity, cylinders=cylinders
        )
        self.log.log(SCENE_TOPIC, fm.SceneUpdate(entities=[entity]), time_s)
        self.log.log(TF_TOPIC, fm.FrameTransforms(transforms=transforms), time_s)
