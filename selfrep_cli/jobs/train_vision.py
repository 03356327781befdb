"""`selfrep train-vision`: render scenes, segment, describe, fit the Gaussian Bayes classifier.

The classes are the spare module, three distractors (an 8 cm box, a 4 cm sphere, an upright
20 cm pole) and nothing; they are also reported grouped as module / other / nothing, and as
module against the rest (the issue's goal: 95 %). Bearings of the modules detected as
modules are compared with the true bearings.
"""

from __future__ import annotations

from typing import Any

import foxglove.channels as fch
from omegaconf import DictConfig

from selfrep_cli.analysis.figures import plot_confusion, plot_vision_samples
from selfrep_cli.config.values import from_config, require_valid_numbers
from selfrep_cli.jobs.run import start_run
from selfrep_cli.record import RunLog
from selfrep_cli.record.channels import VisionSample
from selfrep_cli.record.files import write_summary
from selfrep_cli.record.images import compressed_png
from selfrep_cli.record.metadata import run_metadata
from selfrep_cli.terminal import console, progress_bar
from selfrep_cli.vision.camera import CameraSpec
from selfrep_cli.vision.scenes import CLASSES
from selfrep_cli.vision.training import TrainedVision, VisionTraining, train_vision

COMMAND = "train-vision"


def parse(cfg: DictConfig) -> tuple[CameraSpec, VisionTraining]:
    require_valid_numbers(cfg)
    camera = from_config(CameraSpec, cfg.camera)
    camera.validate()
    settings = from_config(VisionTraining, cfg.vision)
    settings.validate(camera)
    return camera, settings


def log_samples(log: RunLog, trained: TrainedVision, images: int = 40) -> None:
    """Every held-out scene on /vision/sample, the first `images` views on /camera/image."""
    log.json_channel("/vision/sample", VisionSample)
    log.typed_channel("/camera/image", fch.CompressedImageChannel)
    classes = trained.model.classes
    for k, (s, pred, post) in enumerate(
        zip(trained.test, trained.predicted, trained.posterior, strict=True)
    ):
        posterior = dict(zip(classes, post.tolist(), strict=True))
        sample = VisionSample(
            s.scene.label,
            pred,
            posterior,
            s.scene.bearing,
            s.bearing_estimate,
            s.scene.distance,
            s.iou,
        )
        log.log("/vision/sample", sample, float(k))
        if k < images:
            log.log("/camera/image", compressed_png(s.scene.rgb, "training_scene"), float(k))


def main(cfg: DictConfig) -> dict[str, Any]:
    """The Hydra task of `selfrep train-vision`."""
    run_dir, (camera, v) = start_run(parse, cfg)
    with RunLog(run_dir / "log.mcap", run_metadata(COMMAND, cfg, cfg.seed)) as log:
        with progress_bar("render", v.scenes_per_class * len(CLASSES)) as advance:
            trained = train_vision(camera, v, v.seed, advance=advance)
        log_samples(log, trained)
        trained.model.save(run_dir / "classifier.json")

    truth = [s.scene.label for s in trained.test]
    plot_confusion(truth, trained.predicted, list(CLASSES), run_dir / "figures" / "confusion.png")
    picks = [next(s for s in trained.test if s.scene.label == c) for c in CLASSES if c in truth]
    plot_vision_samples(picks, run_dir / "figures" / "samples.png")
    metrics = trained.metrics()
    summary = {
        "command": COMMAND,
        "camera": {"width": camera.width, "height": camera.height, "fov_deg": camera.fov_deg},
        "threshold": v.threshold,
        **metrics,
        "files": {
            "classifier": "classifier.json",
            "log": "log.mcap",
            "figures": ["figures/confusion.png", "figures/samples.png"],
        },
    }
    write_summary(run_dir, summary)
    print_accuracy(metrics)
    console.print(f"run directory: {run_dir}")
    return summary


def print_accuracy(m: dict[str, Any]) -> None:
    console.print(
        f"held-out accuracy: {m['accuracy_5_classes']:.3f} (5 classes), "
        f"{m['accuracy_module_other_nothing']:.3f} (module / other / nothing), "
        f"{m['accuracy_module_vs_rest']:.3f} (module against the rest; goal 0.95)"
    )
    b = m["bearing_error_deg"]
    console.print(
        f"bearing error of detected modules: median {b['median']:.2f}°, "
        f"90th percentile {b['p90']:.2f}° (goal under 3°)"
        if b["count"]
        else "bearing error: no module detected"
    )
