"""A colony seen whole: a top-down video drawn from the log's `/scene` (not simulated
again), and the lineage tree with birth times."""

from __future__ import annotations

import colorsys
import hashlib
from pathlib import Path

import cv2
import numpy as np

from selfrep_cli.record import read_messages

SIZE = 720  # px, square
MARGIN = 0.5  # m around everything that was ever in the scene
LABELLED_UP_TO = 16  # organisms in a frame whose names are written beside their heads


def _colour(name: str) -> tuple[int, int, int]:
    if name.startswith("spare"):
        return (60, 60, 60)
    hue = int(hashlib.md5(name.encode()).hexdigest()[:6], 16) / 0xFFFFFF
    r, g, b = colorsys.hsv_to_rgb(hue, 0.75, 0.85)
    return (int(b * 255), int(g * 255), int(r * 255))  # OpenCV's BGR


def _frames(log: Path, fps: float) -> list[tuple[float, dict[str, np.ndarray]]]:
    """The scene every 1/fps simulated seconds: entity → module centres (x, y)."""
    frames, next_t, alive = [], 0.0, {}
    for message in read_messages(log, ["/scene"]):
        t = message.log_time_ns / 1e9
        update = message.data
        for deleted in update.deletions:
            alive.pop(deleted.id, None)
        for entity in update.entities:
            alive[entity.id] = np.array(
                [[c.pose.position.x, c.pose.position.y] for c in entity.cylinders]
            )
        if t >= next_t:
            frames.append((t, dict(alive)))
            next_t = t + 1.0 / fps
    return frames


def colony_video(log: Path, path: Path, fps: float = 2.0, playback: float = 10.0) -> int:
    """Write an MP4 of the scene from above, `fps` frames per simulated second, played at
    `playback` frames per second; returns the number of frames."""
    frames = _frames(log, fps)
    if not frames:
        return 0
    points = np.concatenate([p for _, scene in frames for p in scene.values()])
    low, high = points.min(axis=0) - MARGIN, points.max(axis=0) + MARGIN
    scale = (SIZE - 40) / float(max(high - low))

    def px(xy: np.ndarray) -> np.ndarray:
        return ((xy - low) * scale + 20).astype(int) * np.array([1, -1]) + np.array([0, SIZE])

    writer = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*"mp4v"), playback, (SIZE, SIZE))
    try:
        for t, scene in frames:
            image = np.full((SIZE, SIZE, 3), 235, dtype=np.uint8)
            for name, centres in scene.items():
                pts = px(centres)
                colour = _colour(name)
                if len(pts) > 1:
                    cv2.polylines(image, [pts.reshape(-1, 1, 2)], False, colour, 6)
                for p in pts:
                    cv2.circle(image, tuple(int(v) for v in p), 5, colour, -1)
            organisms = sum(not n.startswith("spare") for n in scene)
            if organisms <= LABELLED_UP_TO:  # past that the names overlap: colours tell them
                for name, centres in scene.items():
                    if not name.startswith("spare"):
                        head = tuple(int(v) for v in px(centres)[0])
                        font = cv2.FONT_HERSHEY_SIMPLEX
                        cv2.putText(image, name, head, font, 0.45, _colour(name), 1)
            label = f"t = {t:6.1f} s   organisms {organisms}"
            cv2.putText(image, label, (12, 24), cv2.FONT_HERSHEY_SIMPLEX, 0.6, (20, 20, 20), 1)
            writer.write(image)
    finally:
        writer.release()
    return len(frames)
