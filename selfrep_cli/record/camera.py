"""An organism's head camera in the log, as Foxglove wants it: `/camera/<name>/image`
(CompressedImage), `/camera/<name>/calibration` (CameraCalibration, pinhole from the
field of view) and, on `/tf`, the frame `<name>/head_camera` under the head module's frame
`<name>/module0` (an optical frame: z along the view, x to the right, y down). Beside each
image, `/camera/<name>/truth`: what the renderer says each pixel shows (`TRUTH_LEVELS`), so
an eye can be judged again on the same pictures, exactly, without the world.

The image panel then projects the 3D scene onto the picture, and the 3D panel shows the
camera's frustum where the organism's head is.
"""

from __future__ import annotations

import math

import foxglove.channels as fch
import foxglove.messages as fm
import numpy as np

from selfrep_cli.body import ModuleGene
from selfrep_cli.record.images import compressed_png
from selfrep_cli.record.scene import TF_TOPIC, stamp_of
from selfrep_cli.record.writer import RunLog
from selfrep_cli.vision.camera import CameraSpec

# The optical frame in the module's frame: z_optical = x_module (the view), x_optical =
# −y_module (right), y_optical = −z_module (down).
_OPTICAL = (-0.5, 0.5, -0.5, 0.5)  # xyzw

# The grey level of each kind of thing in a truth image: far apart, to be seen in Foxglove.
TRUTH_LEVELS = {"nothing": 0, "self": 85, "organism": 170, "spare": 255}


def camera_topics(name: str) -> tuple[str, str]:
    return f"/camera/{name}/image", f"/camera/{name}/calibration"


def truth_topic(name: str) -> str:
    return f"/camera/{name}/truth"


def truth_image(mask: np.ndarray, own: int, others: list[int], spares: list[int]) -> np.ndarray:
    """The renderer's mask (body id per pixel) as `TRUTH_LEVELS` grey levels."""
    truth = np.zeros(mask.shape, dtype=np.uint8)
    for ids, kind in ((others, "organism"), (spares, "spare"), ([own], "self")):
        truth[np.isin(mask, ids)] = TRUTH_LEVELS[kind]
    return truth


def calibration(spec: CameraSpec, frame_id: str, time_s: float) -> fm.CameraCalibration:
    """A pinhole model of the renderer's camera (square pixels; PyBullet's field of view is
    the vertical one, equal to the horizontal for a square image)."""
    f = (spec.height / 2) / math.tan(math.radians(spec.fov_deg) / 2)
    cx, cy = spec.width / 2, spec.height / 2
    return fm.CameraCalibration(
        timestamp=stamp_of(time_s),
        frame_id=frame_id,
        width=spec.width,
        height=spec.height,
        distortion_model="plumb_bob",
        D=[0.0] * 5,
        K=[f, 0.0, cx, 0.0, f, cy, 0.0, 0.0, 1.0],
        R=[1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
        P=[f, 0.0, cx, 0.0, 0.0, f, cy, 0.0, 0.0, 0.0, 1.0, 0.0],
    )


class CameraLog:
    """One organism's camera channels; `log_frame` writes an image with its calibration
    and the camera's transform at the same time (and, made with `truth`, its truth image)."""

    def __init__(
        self, log: RunLog, name: str, spec: CameraSpec, head: ModuleGene, truth: bool = False
    ) -> None:
        self.log, self.spec = log, spec
        self.name = name
        self.image_topic, self.calibration_topic = camera_topics(name)
        self.frame_id = f"{name}/head_camera"
        self.parent = f"{name}/module0"
        # The lens, as vision.camera.head_pose places it: the head's front end, on its top.
        self.offset = (head.length / 2 + 0.005, 0.0, head.radius)
        log.typed_channel(self.image_topic, fch.CompressedImageChannel)
        log.typed_channel(self.calibration_topic, fch.CameraCalibrationChannel)
        if truth:
            log.typed_channel(truth_topic(name), fch.CompressedImageChannel)
        log.typed_channel(TF_TOPIC, fch.FrameTransformsChannel)

    def log_frame(self, rgb: np.ndarray, time_s: float, truth: np.ndarray | None = None) -> None:
        stamp = stamp_of(time_s)
        x, y, z = self.offset
        transform = fm.FrameTransform(
            timestamp=stamp,
            parent_frame_id=self.parent,
            child_frame_id=self.frame_id,
            translation=fm.Vector3(x=x, y=y, z=z),
            rotation=fm.Quaternion(x=_OPTICAL[0], y=_OPTICAL[1], z=_OPTICAL[2], w=_OPTICAL[3]),
        )
        self.log.log(TF_TOPIC, fm.FrameTransforms(transforms=[transform]), time_s)
        self.log.log(self.calibration_topic, calibration(self.spec, self.frame_id, time_s), time_s)
        self.log.log(self.image_topic, compressed_png(rgb, self.frame_id, stamp), time_s)
        if truth is not None:
            image = compressed_png(truth, self.frame_id, stamp)
            self.log.log(truth_topic(self.name), image, time_s)
