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


def stamp_of(time_s: float) -> fm.Timestamp:
    sec = int(time_s)
    return fm.Timestamp(sec, round((time_s - sec) * 1e9))


def _cylinder(pos, orn, size: fm.Vector3, colour: fm.Color) -> fm.CylinderPrimitive:
    x, y, z, w = _mul(orn, _Z_TO_X)
    return fm.CylinderPrimitive(
        pose=fm.Pose(
            position=fm.Vector3(x=pos[0], y=pos[1], z=pos[2]),
            orientation=fm.Quaternion(x=x, y=y, z=z, w=w),
        ),
        size=size,
        bottom_scale=1.0,
        top_scale=1.0,
        color=colour,
    )


def _frame(stamp: fm.Timestamp, child: str, pos, orn) -> fm.FrameTransform:
    return fm.FrameTransform(
        timestamp=stamp,
        parent_frame_id="world",
        child_frame_id=child,
        translation=fm.Vector3(x=pos[0], y=pos[1], z=pos[2]),
        rotation=fm.Quaternion(x=orn[0], y=orn[1], z=orn[2], w=orn[3]),
    )


def _shape_parts(shapes: Sequence[ModuleShape]) -> tuple[list[fm.Vector3], list[fm.Color]]:
    sizes = [fm.Vector3(x=2 * s.radius, y=2 * s.radius, z=s.length) for s in shapes]
    colours = [fm.Color(r=s.colour[0], g=s.colour[1], b=s.colour[2], a=s.colour[3]) for s in shapes]
    return sizes, colours


@dataclass(frozen=True)
class EntityPose:
    """One entity of a population scene: a body (or a lone module) and where its parts are."""

    entity: str
    shapes: Sequence[ModuleShape]
    positions: Sequence[Sequence[float]]
    orientations: Sequence[Sequence[float]]
    colour: tuple[float, float, float, float] | None = None  # overrides the shapes' colours


class PopulationScene:
    """`/scene` and `/tf` for many entities at once, each sample one SceneUpdate with every
    entity, and deletions for entities that are gone (a module taken, a body split)."""

    def __init__(self, log: RunLog) -> None:
        self.log = log
        log.typed_channel(SCENE_TOPIC, fch.SceneUpdateChannel)
        log.typed_channel(TF_TOPIC, fch.FrameTransformsChannel)

    def record(self, time_s: float, entities: Sequence[EntityPose], deleted: Sequence[str]) -> None:
        stamp = stamp_of(time_s)
        scene, frames = [], []
        for e in entities:
            sizes, colours = _shape_parts(e.shapes)
            if e.colour is not None:
                colours = [
                    fm.Color(r=e.colour[0], g=e.colour[1], b=e.colour[2], a=e.colour[3])
                ] * len(sizes)
            cylinders = [
                _cylinder(p, o, size, colour)
                for p, o, size, colour in zip(
                    e.positions, e.orientations, sizes, colours, strict=True
                )
            ]
            scene.append(
                fm.SceneEntity(timestamp=stamp, frame_id="world", id=e.entity, cylinders=cylinders)
            )
            frames += [
                _frame(stamp, f"{e.entity}/module{i}", p, o)
                for i, (p, o) in enumerate(zip(e.positions, e.orientations, strict=True))
            ]
        deletions = [
            fm.SceneEntityDeletion(
                timestamp=stamp, type=fm.SceneEntityDeletionType.MatchingId, id=d
            )
            for d in deleted
        ]
        self.log.log(SCENE_TOPIC, fm.SceneUpdate(deletions=deletions, entities=scene), time_s)
        self.log.log(TF_TOPIC, fm.FrameTransforms(transforms=frames), time_s)


class SceneRecorder:
    """Writes `/scene` (foxglove.SceneUpdate) and `/tf` (foxglove.FrameTransforms) of one
    body whose shapes never change (a manoeuvre)."""

    def __init__(self, log: RunLog, entity: str, shapes: Sequence[ModuleShape]) -> None:
        self.log = log
        self.entity = entity
        self.shapes = list(shapes)
        # What does not change between samples is built once.
        self._sizes, self._colours = _shape_parts(self.shapes)
        self._frames = [f"{entity}/module{i}" for i in range(len(self.shapes))]
        log.typed_channel(SCENE_TOPIC, fch.SceneUpdateChannel)
        log.typed_channel(TF_TOPIC, fch.FrameTransformsChannel)

    def record(
        self,
        time_s: float,
        positions: Sequence[Sequence[float]],
        orientations: Sequence[Sequence[float]],
    ) -> None:
        stamp = stamp_of(time_s)
        parts = list(
            zip(positions, orientations, self._sizes, self._colours, self._frames, strict=True)
        )
        cylinders = [_cylinder(p, o, size, colour) for p, o, size, colour, _ in parts]
        transforms = [_frame(stamp, frame, p, o) for p, o, _, _, frame in parts]
        entity = fm.SceneEntity(
            timestamp=stamp, frame_id="world", id=self.entity, cylinders=cylinders
        )
        self.log.log(SCENE_TOPIC, fm.SceneUpdate(entities=[entity]), time_s)
        self.log.log(TF_TOPIC, fm.FrameTransforms(transforms=transforms), time_s)
