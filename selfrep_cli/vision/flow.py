"""The obstacle cue of §3.2: stereo optical flow, turn away from the side that moves more.

Two cameras on the head, a small baseline apart and splayed outwards, each compute dense
optical flow (OpenCV Farnebäck) between two frames a control tick apart. Near things
sweep across the image faster than far ones as the head moves through the scene, so the
camera with more flow is the side with the nearer obstacle, and the body should turn the
other way.

Two things would drown that out, and are taken away first:

- **The head's own turning.** An undulating chain swings its head by up to 3.4° in 0.1 s
  (4 modules walking), which moves everything in view, near or far, by the same angle;
  the flow a turn makes is known from the turn alone (`rotation_flow`), and the head's
  yaw change between the two frames is what a gyro on the head reads. What is left
  (`parallax`) comes from the head moving *through* the scene: larger for nearer things.
- **Flow that cannot be seen.** The floor is uniform and the horizon is a horizontal
  edge; neither shows horizontal motion (the aperture problem), and Farnebäck reports
  about zero there, which is not "it stood still". Only pixels on vertical edges count.

Measured (4 modules walking, 64 px cameras, frames 0.1 s apart, one look a second, 30 s;
docs/physics.md): another organism 0.6 m ahead and 0.25 m to one side gives 8 to 73
(left) and 14 to 103 (right) on its side and 0 on the other; the same organism 2.2 m away
1 to 15; nothing in view 0. Without the turn taken away, the far one gave 30 to 70.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np

from selfrep_cli.vision.camera import CameraSpec, render
from selfrep_cli.vision.segment import greyscale

LEFT, RIGHT = 1, -1  # turn senses: anticlockwise (left) positive


def rotation_flow(camera: CameraSpec, yaw_change: float) -> np.ndarray:
    """Horizontal image motion (px, per column, rightwards positive) that turning the
    camera by `yaw_change` (rad, anticlockwise) makes of anything in view, at any depth."""
    half = camera.width / 2
    focal = half / math.tan(math.radians(camera.fov_deg) / 2)
    columns = np.arange(camera.width) + 0.5
    bearing = np.arctan((half - columns) / focal)
    return focal * (np.tan(bearing) - np.tan(bearing - yaw_change))


def derotate(frame: np.ndarray, camera: CameraSpec, yaw_change: float) -> np.ndarray:
    """The frame as the camera would have seen it after turning by `yaw_change`: each
    column moved by the rotation flow, so that only parallax is left to measure."""
    shift = rotation_flow(camera, yaw_change)
    columns = np.arange(frame.shape[1], dtype=np.float32) - shift.astype(np.float32)
    map_x = np.broadcast_to(columns[None, :], frame.shape).astype(np.float32)
    map_y = np.broadcast_to(
        np.arange(frame.shape[0], dtype=np.float32)[:, None], frame.shape
    ).astype(np.float32)
    return cv2.remap(frame, map_x, map_y, cv2.INTER_LINEAR, borderMode=cv2.BORDER_REPLICATE)


def parallax(
    previous: np.ndarray,
    current: np.ndarray,
    camera: CameraSpec,
    yaw_change: float,
    edge: float = 20.0,
) -> float:
    """Summed horizontal flow (px) on vertical edges once the head's turn is taken out of
    the earlier frame: the motion parallax of things in view, larger the nearer and
    bigger they are. Derotating first leaves the flow small, where Farnebäck is exact."""
    before = derotate(previous, camera, yaw_change)
    flow = cv2.calcOpticalFlowFarneback(before, current, None, 0.5, 3, 9, 3, 5, 1.1, 0)
    vertical_edges = np.abs(cv2.Sobel(before, cv2.CV_32F, 1, 0)) > edge
    return float(np.abs(flow[..., 0])[vertical_edges].sum())


@dataclass(frozen=True)
class StereoRig:
    camera: CameraSpec
    baseline: float = 0.04
    splay_deg: float = 20.0
    # Seconds between the two frames of a flow measurement: one control tick.
    pair_s: float = 0.1
    # Parallax (px) on the nearer side that calls for a turn, and how many times the other
    # side's it must be: above the far organism's 15, below most of the near one's looks
    # (module doc).
    near_parallax: float = 20.0
    side_ratio: float = 2.0
    # Height (m) of the two cameras, on the head's front face below the eye's lens (6 cm):
    # the thresholds above were measured here. From 6 cm a camera that saw only floor and
    # sky once gave 58 as the head rolled (the floor's far edge at the far clipping plane
    # is a horizontal edge whose staircase reads as flow; docs/physics.md, "The obstacle cue").
    mount_height: float = 0.05

    def frames(self, client: int, x: float, y: float, heading: float) -> tuple[np.ndarray, ...]:
        """Greyscale views of the left and right cameras from a head at (x, y, heading)."""
        views = []
        for side in (LEFT, RIGHT):
            ox = -math.sin(heading) * side * self.baseline / 2
            oy = math.cos(heading) * side * self.baseline / 2
            yaw = heading + side * math.radians(self.splay_deg)
            rgb, _ = render(client, self.camera, (x + ox, y + oy, self.mount_height), yaw)
            views.append(greyscale(rgb))
        return tuple(views)

    def parallaxes(
        self, previous: tuple[np.ndarray, ...], current: tuple[np.ndarray, ...], yaw_change: float
    ) -> tuple[float, float]:
        """Left and right cameras' parallax between two frame pairs."""
        left, right = (
            parallax(p, c, self.camera, yaw_change) for p, c in zip(previous, current, strict=True)
        )
        return left, right

    def turn(self, left: float, right: float) -> int:
        """+1 (turn left) when something near is on the right, −1 when it is on the left,
        0 when nothing is near or both sides are alike (straight ahead: no side is better)."""
        near, far = max(left, right), min(left, right)
        if near < self.near_parallax or near < self.side_ratio * far:
            return 0
        return LEFT if right > left else RIGHT
