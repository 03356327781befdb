"""Camera frames as Foxglove CompressedImage messages (PNG), for an Image panel."""

from __future__ import annotations

import cv2
import foxglove.messages as fm
import numpy as np


def compressed_png(
    rgb: np.ndarray, frame_id: str, timestamp: fm.Timestamp | None = None
) -> fm.CompressedImage:
    """An RGB frame (H, W, 3), or a grey one (H, W), as PNG."""
    pixels = rgb if rgb.ndim == 2 else cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR)
    ok, data = cv2.imencode(".png", pixels)
    if not ok:
        raise ValueError("OpenCV could not encode the frame as PNG")
    return fm.CompressedImage(
        timestamp=timestamp, frame_id=frame_id, data=data.tobytes(), format="png"
    )
