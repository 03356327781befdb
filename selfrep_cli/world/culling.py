"""Render only what a camera can see: everything else is hidden while it renders.

PyBullet's TinyRenderer draws every visual shape in the world for every picture, seen or
not, so a camera's cost grows with the colony (measured: 64 six-module organisms took a
128 px render from 6.1 to 18.9 ms; hidden, 6.8). A body that lies wholly outside the
camera's horizontal field of view, or farther than its far plane, adds no pixel to the
picture; hiding it (alpha 0) for the render changes neither the image nor the mask, and
the render costs what the bodies in view cost. The test is conservative: a body is kept
when any part of the circle that bounds it (its centre, the chain's half-length plus a
module's radius) could reach into the view.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass

from selfrep_cli.body.pybullet_quiet import pb


@dataclass
class Prop:
    """A visual the world keeps besides its bodies (a presented spare): where it is, how
    far it reaches from there, its links and colours."""

    body_id: int
    x: float
    y: float
    reach: float
    colours: tuple[tuple[int, tuple[float, float, float, float]], ...]


def in_view(
    x: float, y: float, reach: float, eye: tuple[float, float, float], yaw: float,
    half_fov: float, far: float,
) -> bool:  # fmt: skip
    """Whether a circle of radius `reach` round (x, y) can reach into a camera's view."""
    dx, dy = x - eye[0], y - eye[1]
    distance = math.hypot(dx, dy)
    if distance <= reach:
        return True
    bearing = math.atan2(dy, dx) - yaw
    off = abs(math.atan2(math.sin(bearing), math.cos(bearing)))
    margin = math.asin(min(1.0, reach / distance))
    if off > half_fov + margin:
        return False
    # The far plane cuts at a depth along the view, not a distance: at the view's side a
    # point as far as far / cos(half the view) is still within it.
    edge = min(half_fov, math.radians(85.0))
    return distance - reach <= far / math.cos(edge)


@contextmanager
def only_in_view(
    client: int, props: list[Prop], eye: tuple[float, float, float], yaw: float,
    fov_deg: float, far: float,
) -> Iterator[None]:  # fmt: skip
    """Hide every prop the camera cannot see while the block renders; show them again."""
    half = math.radians(fov_deg) / 2
    hidden = [p for p in props if not in_view(p.x, p.y, p.reach, eye, yaw, half, far)]
    for prop in hidden:
        for link, rgba in prop.colours:
            pb.changeVisualShape(
                prop.body_id, link, rgbaColor=(*rgba[:3], 0.0), physicsClientId=client
            )
    try:
        yield
    finally:
        for prop in hidden:
            for link, rgba in prop.colours:
                pb.changeVisualShape(prop.body_id, link, rgbaColor=rgba, physicsClientId=client)
