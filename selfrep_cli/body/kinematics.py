"""Where a chain's parts are, from its own joint angles: what proprioception knows.

The camera sits on the head, and the head swings with every wave; the body as a whole
points along the line from its tail to its head, which swings much less. An organism
knows its joint angles and its own geometry, so it can turn what its camera sees into a
bearing from the body's heading without knowing where it is in the world.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from selfrep_cli.body.genotype import BodyGenotype


def long_axis(orientation: Sequence[float]) -> np.ndarray:
    """A module's long axis (its local x) in the world, from its xyzw orientation."""
    x, y, z, w = orientation
    return np.array([1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y)])


def body_heading_in_head_frame(genotype: BodyGenotype, angles: Sequence[float]) -> float:
    """The tail → head direction, in rad from the head's own axis (anticlockwise positive).

    Each module's yaw is the head's plus the sum of the joint angles before it (a child
    frame turns by its joint angle); centres follow from the lengths and the gap.
    """
    mods, gap = genotype.modules, genotype.gap
    yaw = 0.0
    x, y = -(mods[0].length + gap) / 2, 0.0  # joint 0, mid-gap behind the head
    tail = (0.0, 0.0)
    for k in range(1, len(mods)):
        yaw += angles[k - 1]
        half = (mods[k].length + gap) / 2
        tail = (x - half * math.cos(yaw), y - half * math.sin(yaw))
        x -= (mods[k].length + gap) * math.cos(yaw)
        y -= (mods[k].length + gap) * math.sin(yaw)
    return math.atan2(-tail[1], -tail[0])


def heading_of(positions: np.ndarray) -> float:
    """The body's heading (rad, anticlockwise from +x): from the tail module to the head."""
    d = positions[0] - positions[-1]
    return math.atan2(d[1], d[0])


def centre_of_mass(masses: np.ndarray, positions: np.ndarray) -> np.ndarray:
    """The mass-weighted mean of the module centres (N, 3)."""
    return (masses[:, None] * positions).sum(axis=0) / masses.sum()
