"""The obstacle cue of §3.2: stereo optical flow, turn away from the side that moves more.

Two cameras on the head, a small baseline apart and splayed outwards, each compute dense
optical flow (OpenCV Farnebäck) between consecutive frames. Near things sweep across the
image faster than far ones, so the camera with more flow is the side with the nearer
obstacle, and the body should turn the other way.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np

from selfrep_cli.vision.camera import CameraSpec, render
from selfrep_cli.vision.segment import greyscale

LEFT, RIGHT = 1, -1  # turn senses: anticlockwise (left) positive


def flow_magnitude(previous: np.ndarray, current: np.ndarray) -> float:
    """Mean dense-flow magnitude (px per frame) between two greyscale frames."""
    flow = cv2.calcOpticalFlowFarneback(previous, current, None, 0.5, 3, 9, 3, 5, 1.1, 0)
    return float(np.mean(np.hypot(flow[..., 0], flow[..., 1])))


@dataclass(frozen=True)
class StereoRig:
    camera: CameraSpec
    baseline: float = 0.04
    splay_deg: float = 20.0

    def frames(self, client: int, x: float, y: float, heading: float) -> tuple[np.ndarray, ...]:
        """Greyscale views of the left and right cameras from a head at (x, y, heading)."""
        views = []
        for side in (LEFT, RIGHT):
            ox = -math.sin(heading) * side * self.baseline / 2
            oy = math.cos(heading) * side * self.baseline / 2
            yaw = heading + side * math.radians(self.splay_deg)
            rgb, _ = render(client, self.camera, (x + ox, y + oy, self.camera.mount_height), yaw)
            views.append(greyscale(rgb))
        return tuple(views)


def avoidance_turn(left_flow: float, right_flow: float, margin: float = 0.05) -> int:
    """+1 (turn left) when the right camera sees more flow, −1 (turn right) when the left
    does, 0 when they are within `margin` of each other."""
    total = left_flow + right_flow
    if total <= 0 or abs(left_flow - right_flow) <= margin * total:
        return 0
    return LEFT if right_flow > left_flow else RIGHT
