"""`selfrep train-vision`: render scenes, segment, describe, fit the Gaussian Bayes classifier.

The classes are the spare module, three distractors (an 8 cm box, a 4 cm sphere, an upright
20 cm pole) and nothing; they are also reported grouped as module / other / nothing, and as
module against the rest (the issue's goal: 95 %). Bearings of the modules detected as
modules are compared with the true bearings.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import foxglove.channels as fch
import numpy as np
from omegaconf import DictConfig

from selfrep_cli.analysis.figures import plot_confusion, plot_vision_samples
from selfrep_cli.errors import UserError
from selfrep_cli.jobs.common import (
    console,
    from_config,
    progress_bar,
    require_finite,
    run_metadata,
    start_run,
    write_json,
)
from selfrep_cli.record import RunLog
from selfrep_cli.record.images import compressed_png
from selfrep_cli.record.schemas import VISION_SAMPLE
from selfrep_cli.vision.camera import CameraSpec
from selfrep_cli.vision.classifier import GaussianBayes
from selfrep_cli.vision.pipeline import look
from selfrep_cli.vision.scenes import CLASSES, GROUPS, Scene, SceneMaker
from selfrep_cli.vision.segment import THRESHOLDS

COMMAND = "train-vision"


@dataclass
class Seen:
    scene: Scene
    features: np.ndarray
    region: np.ndarray | None
    bearing_estimate: float | None
    iou: float | None


def see(scene: Scene, camera: CameraSpec, threshold: str) -> Seen:
    """The pipeline on one rendered scene, with the segmentation scored against the
    renderer's own object mask."""
    view = look(scene.rgb, camera, threshold)
    iou = None
    if scene.truth.any():
        got = view.region.astype(bool) if view.region is not None else np.zeros_like(scene.truth)
        iou = float((got & scene.truth).sum() / (got | scene.truth).sum())
    return Seen(scene, view.features, view.region, view.bearing, iou)


def parse(cfg: DictConfig) -> tuple[CameraSpec, DictConfig]:
    require_finite(cfg)
    c, v = cfg.camera, cfg.vision
    camera = from_config(CameraSpec, c)
    camera.validate()
    if v.threshold not in THRESHOLDS:
        raise UserError(f"vision.threshold must be one of {', '.join(THRESHOLDS)}")
    if not 4 <= v.scenes_per_class <= 100_000:
        raise UserError(f"vision.scenes_per_class must be 4 to 100000, got {v.scenes_per_class}")
    if not 0.05 <= v.held_out <= 0.9:
        raise UserError(f"vision.held_out must be in [0.05, 0.9], got {v.held_out}")
    if not 0 < v.min_distance < v.max_distance <= camera.far:
        raise UserError("vision distances must satisfy 0 < min_distance < max_distance ≤ far")
    if v.ridge <= 0:
        raise UserError(f"vision.ridge must be positive, got {v.ridge}")
    return camera, v


def main(cfg: DictConfig) -> dict[str, Any]:
    """The Hydra task of `selfrep train-vision`."""
    run_dir, (camera, v) = start_run(parse, cfg)
    rng = np.random.default_rng(cfg.seed)
    labels = [c for c in CLASSES for _ in range(v.scenes_per_class)]
    order = rng.permutation(len(labels))
    seen: list[Seen] = []
    with RunLog(run_dir / "log.mcap", run_metadata(COMMAND, cfg, cfg.seed)) as log:
        log.json_channel("/vision/sample", VISION_SAMPLE)
        log.typed_channel("/camera/image", fch.CompressedImageChannel)
        maker = SceneMaker(camera, rng, v.min_distance, v.max_distance)
        try:
            with progress_bar("render", len(labels)) as advance:
                for i in order:
                    seen.append(see(maker.scene(labels[i]), camera, v.threshold))
                    advance(1)
        finally:
            maker.close()
        n_test = max(len(CLASSES), round(len(seen) * v.held_out))
        train, test = seen[n_test:], seen[:n_test]
        model = GaussianBayes.fit(
            np.array([s.features for s in train]), [s.scene.label for s in train], ridge=v.ridge
        )
        posterior = model.posterior(np.array([s.features for s in test]))
        predicted = [model.classes[k] for k in np.argmax(posterior, axis=1)]
        for k, (s, pred, post) in enumerate(zip(test, predicted, posterior, strict=True)):
            log.log(
                "/vision/sample",
                {
                    "label": s.scene.label,
                    "predicted": pred,
                    "posterior": dict(zip(model.classes, post.tolist(), strict=True)),
                    "bearing": s.scene.bearing,
                    "bearing_estimate": s.bearing_estimate,
                    "distance": s.scene.distance,
                    "iou": s.iou,
                },
                float(k),
            )
            if k < 40:
                log.log("/camera/image", compressed_png(s.scene.rgb), float(k))
        model.save(run_dir / "classifier.json")

    truth = [s.scene.label for s in test]
    accuracy = float(np.mean([a == b for a, b in zip(truth, predicted, strict=True)]))
    grouped = float(
        np.mean([GROUPS[a] == GROUPS[b] for a, b in zip(truth, predicted, strict=True)])
    )
    binary = float(
        np.mean([(a == "module") == (b == "module") for a, b in zip(truth, predicted, strict=True)])
    )
    errors = [
        abs(math.degrees(s.bearing_estimate - s.scene.bearing))
        for s, p in zip(test, predicted, strict=True)
        if s.scene.label == "module" and p == "module" and s.bearing_estimate is not None
    ]
    ious = {c: [s.iou for s in seen if s.scene.label == c and s.iou is not None] for c in CLASSES}
    plot_confusion(truth, predicted, list(CLASSES), run_dir / "figures" / "confusion.png")
    picks = [next(s for s in test if s.scene.label == c) for c in CLASSES if c in truth]
    plot_vision_samples(picks, run_dir / "figures" / "samples.png")
    summary = {
        "command": COMMAND,
        "camera": {"width": camera.width, "height": camera.height, "fov_deg": camera.fov_deg},
        "threshold": v.threshold,
        "scenes": len(seen),
        "train": len(train),
        "held_out": len(test),
        "accuracy_5_classes": accuracy,
        "accuracy_module_other_nothing": grouped,
        "accuracy_module_vs_rest": binary,
        "goal_module_vs_rest": 0.95,
        "bearing_error_deg": {
            "median": float(np.median(errors)) if errors else None,
            "p90": float(np.percentile(errors, 90)) if errors else None,
            "count": len(errors),
            "goal": 3.0,
        },
        "segmentation_iou_median": {
            c: float(np.median(v_)) if v_ else None for c, v_ in ious.items()
        },
        "files": {
            "classifier": "classifier.json",
            "log": "log.mcap",
            "figures": ["figures/confusion.png", "figures/samples.png"],
        },
    }
    write_json(run_dir / "summary.json", summary)
    console.print(
        f"held-out accuracy: {accuracy:.3f} (5 classes), {grouped:.3f} (module / other / "
        f"nothing), {binary:.3f} (module against the rest; goal 0.95)"
    )
    b = summary["bearing_error_deg"]
    console.print(
        f"bearing error of detected modules: median {b['median']:.2f}°, "
        f"90th percentile {b['p90']:.2f}° (goal under 3°)"
        if errors
        else "bearing error: no module detected"
    )
    console.print(f"run directory: {run_dir}")
    return summary
