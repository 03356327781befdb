"""Fitting the recognition of self: render labelled scenes, run the pipeline, fit the
Gaussian Bayes classifier and measure it on held-out scenes.

`train-vision` runs this and reports it; `replicate` runs it at the start of a run when
no `--classifier` is given, so the organisms' eye is trained in the world they live in.
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from selfrep_cli import reference
from selfrep_cli.artefacts import cached
from selfrep_cli.body import ModuleGene
from selfrep_cli.errors import UserError
from selfrep_cli.terminal import progress_bar
from selfrep_cli.vision.camera import CameraSpec, lens_height
from selfrep_cli.vision.classifier import GaussianBayes, load_classifier
from selfrep_cli.vision.features import FEATURE_NAMES
from selfrep_cli.vision.pipeline import REGION_RULE, look
from selfrep_cli.vision.scenes import CLASSES, GROUPS, Scene, SceneMaker
from selfrep_cli.vision.segment import THRESHOLDS, Threshold


@dataclass(frozen=True)
class VisionTraining:
    threshold: Threshold = Threshold.below_background
    scenes_per_class: int = 400
    held_out: float = 0.3
    ridge: float = 1e-3
    # As near and as far as an organism sees a spare module, and partly out of the picture
    # at the edges: trained on 0.3–1.5 m and centred views only, the eye agreed with what
    # was in view on 78 % of a replication's snapshots; from 0.2 m, 84–89 %; from 0.1 m
    # (the last moments before a dock) with the sky/floor threshold, 94–97 % (README).
    min_distance: float = 0.1
    max_distance: float = 3.0
    bearing_share: float = 1.1
    # The scenes' random seed: the eye's own, not the world's, so colonies in many worlds
    # share one eye (its cache key holds what it is made from, and only that).
    seed: int = 0

    def validate(self, camera: CameraSpec) -> None:
        if self.seed < 0:
            raise UserError(f"vision.seed must be ≥ 0, got {self.seed}")
        if self.threshold not in THRESHOLDS:
            raise UserError(f"vision.threshold must be one of {', '.join(THRESHOLDS)}")
        if not 4 <= self.scenes_per_class <= 100_000:
            raise UserError(
                f"vision.scenes_per_class must be 4 to 100000, got {self.scenes_per_class}"
            )
        if not 0.05 <= self.held_out <= 0.9:
            raise UserError(f"vision.held_out must be in [0.05, 0.9], got {self.held_out}")
        if not 0 < self.min_distance < self.max_distance <= camera.far:
            raise UserError("vision distances must satisfy 0 < min_distance < max_distance ≤ far")
        if not 0 < self.bearing_share <= 1.5:
            raise UserError(f"vision.bearing_share must be in (0, 1.5], got {self.bearing_share}")
        if self.ridge <= 0:
            raise UserError(f"vision.ridge must be positive, got {self.ridge}")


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


@dataclass
class TrainedVision:
    model: GaussianBayes
    seen: list[Seen]
    test: list[Seen]
    predicted: list[str]
    posterior: np.ndarray

    def metrics(self) -> dict[str, Any]:
        truth = [s.scene.label for s in self.test]
        pairs = list(zip(truth, self.predicted, strict=True))
        errors = [
            abs(math.degrees(s.bearing_estimate - s.scene.bearing))
            for s, p in zip(self.test, self.predicted, strict=True)
            if s.scene.label == "module" and p == "module" and s.bearing_estimate is not None
        ]
        ious = {
            c: [s.iou for s in self.seen if s.scene.label == c and s.iou is not None]
            for c in CLASSES
        }
        return {
            "scenes": len(self.seen),
            "train": len(self.seen) - len(self.test),
            "held_out": len(self.test),
            "accuracy_5_classes": float(np.mean([a == b for a, b in pairs])),
            "accuracy_module_other_nothing": float(
                np.mean([GROUPS[a] == GROUPS[b] for a, b in pairs])
            ),
            "accuracy_module_vs_rest": float(
                np.mean([(a == "module") == (b == "module") for a, b in pairs])
            ),
            "goal_module_vs_rest": reference.VISION_GOAL,
            "bearing_error_deg": {
                "median": float(np.median(errors)) if errors else None,
                "p90": float(np.percentile(errors, 90)) if errors else None,
                "count": len(errors),
                "goal": 3.0,
            },
            "segmentation_iou_median": {
                c: float(np.median(v)) if v else None for c, v in ious.items()
            },
        }


def made_with(
    camera: CameraSpec, settings: VisionTraining, module: ModuleGene | None
) -> dict[str, Any]:
    """What a classifier depends on: the image (the camera, with the height its training
    scenes are rendered from, the module's lens height, and its clipping planes), the
    segmentation (threshold and which region is described), the feature vector, and the
    module it learnt to see."""
    module = module or ModuleGene()
    return {
        "camera": {
            "width": camera.width,
            "height": camera.height,
            "fov_deg": camera.fov_deg,
            "near": camera.near,
            "far": camera.far,
            "lens_height": lens_height(module),
        },
        "threshold": str(settings.threshold),
        "region": REGION_RULE,
        "features": list(FEATURE_NAMES),
        "module": {"radius": module.radius, "length": module.length},
    }


def train_vision(
    camera: CameraSpec,
    settings: VisionTraining,
    seed: int,
    module: ModuleGene | None = None,
    advance: Callable[[int], None] | None = None,
) -> TrainedVision:
    """Render `scenes_per_class` scenes of each class, hold out a share, fit, predict."""
    if advance is None:  # a progress bar of its own
        with progress_bar(
            "train the eye (render scenes)", settings.scenes_per_class * len(CLASSES)
        ) as bar:
            return train_vision(camera, settings, seed, module, bar)
    rng = np.random.default_rng(seed)
    labels = [c for c in CLASSES for _ in range(settings.scenes_per_class)]
    order = rng.permutation(len(labels))
    seen: list[Seen] = []
    maker = SceneMaker(
        camera, rng, settings.min_distance, settings.max_distance, module, settings.bearing_share
    )
    try:
        for i in order:
            seen.append(see(maker.scene(labels[i]), camera, settings.threshold))
            advance(1)
    finally:
        maker.close()
    n_test = max(len(CLASSES), round(len(seen) * settings.held_out))
    train, test = seen[n_test:], seen[:n_test]
    model = GaussianBayes.fit(
        np.array([s.features for s in train]), [s.scene.label for s in train], ridge=settings.ridge
    )
    model.made_with = made_with(camera, settings, module)
    posterior = model.posterior(np.array([s.features for s in test]))
    predicted = [model.classes[k] for k in np.argmax(posterior, axis=1)]
    return TrainedVision(model, seen, test, predicted, posterior)


def trained_eye(
    camera: CameraSpec, settings: VisionTraining, module: ModuleGene, cache: Path | None
) -> tuple[GaussianBayes, dict[str, Any], dict[str, str]]:
    """The organisms' classifier, trained in their world (from `settings.seed`), or the one
    trained before under the same settings (artefacts.py): the model, its held-out
    metrics, where it came from."""

    def make() -> tuple[GaussianBayes, dict[str, Any]]:
        trained = train_vision(camera, settings, settings.seed, module)
        return trained.model, trained.metrics()

    def save(made: tuple[GaussianBayes, dict[str, Any]], folder: Path) -> None:
        made[0].save(folder / "classifier.json")
        (folder / "metrics.json").write_text(json.dumps(made[1], default=float))

    def load(folder: Path) -> tuple[GaussianBayes, dict[str, Any]]:
        metrics = json.loads((folder / "metrics.json").read_text())
        return load_classifier(folder / "classifier.json"), metrics

    inputs = {"made_with": made_with(camera, settings, module), "training": settings}
    makers = ("pybullet", "opencv-python-headless", "numpy")
    (model, metrics), source = cached(cache, "eye", inputs, make, save, load, makers)
    return model, metrics, source
