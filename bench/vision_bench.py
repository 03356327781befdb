"""Images per second: render + segmentation + features + classification against render alone."""

from __future__ import annotations

import time
from typing import Any

import numpy as np

from selfrep_cli.vision.camera import CameraSpec
from selfrep_cli.vision.classifier import GaussianBayes
from selfrep_cli.vision.features import EMPTY, region_features
from selfrep_cli.vision.scenes import CLASSES, SceneMaker
from selfrep_cli.vision.segment import greyscale, largest_region, segment

IMAGES = 200


def _features(rgb: np.ndarray) -> np.ndarray:
    region = largest_region(segment(greyscale(rgb)))
    return EMPTY if region is None else region_features(region).vector


def run() -> list[dict[str, Any]]:
    results = []
    for size in (64, 128):
        maker = SceneMaker(CameraSpec(width=size, height=size), np.random.default_rng(0))
        try:
            scenes = [maker.scene(CLASSES[i % len(CLASSES)]) for i in range(50)]
            model = GaussianBayes.fit(
                np.array([_features(s.rgb) for s in scenes]), [s.label for s in scenes]
            )
            start = time.perf_counter()
            for i in range(IMAGES):
                maker.scene(CLASSES[i % len(CLASSES)])
            render_only = IMAGES / (time.perf_counter() - start)
            start = time.perf_counter()
            for i in range(IMAGES):
                model.posterior(_features(maker.scene(CLASSES[i % len(CLASSES)]).rgb))
            pipeline = IMAGES / (time.perf_counter() - start)
        finally:
            maker.close()
        results.append(
            {
                "name": f"vision_pipeline_{size}px",
                "figures": {"pipeline_images_per_s": pipeline, "render_images_per_s": render_only},
                "ratio_name": "render+segment+features+classify / render alone, images per second",
                "ratio": pipeline / render_only,
            }
        )
    return results
