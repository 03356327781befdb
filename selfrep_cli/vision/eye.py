"""Everything the organisms' camera eye is made of, in one record: the camera, how its
classifier is trained (scenes, threshold, its own seed), the module it learns to see, and
how its detector judges a picture (the width test's margin, the regions judged).

One record serves every place that builds the eye: `replicate` (which trains or loads the
classifier and makes the eye), `bench.rejudge` (which rebuilds a run's eye to judge its
pictures again) and the PettingZoo colony. Its `made_with` is what a classifier records
and the artefact cache is keyed by (vision/training.py).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from selfrep_cli.body import ModuleGene
from selfrep_cli.vision.camera import CameraSpec
from selfrep_cli.vision.classifier import GaussianBayes
from selfrep_cli.vision.lamp import LampSpec
from selfrep_cli.vision.pipeline import Detector, check_eye_settings
from selfrep_cli.vision.training import VisionTraining, made_with


@dataclass(frozen=True)
class EyeSettings:
    camera: CameraSpec = field(default_factory=CameraSpec)
    training: VisionTraining = field(default_factory=VisionTraining)
    module: ModuleGene = field(default_factory=ModuleGene)
    # No region is called a module that is wider, where it meets the floor, than this
    # many times the widest a lying module looks; None: shape alone.
    width_margin: float | None = 1.4
    # How many of a snapshot's regions, largest first, are judged; 1: the thesis's rule.
    regions: int = 3
    # The sibling cue read before the grey pipeline (vision/lamp.py); None: the thesis's eye.
    lamp: LampSpec | None = None

    def validate(self) -> None:
        self.camera.validate()
        self.training.validate(self.camera)
        check_eye_settings(self.width_margin, self.regions)
        if self.lamp is not None:
            self.lamp.validate()

    @property
    def made_with(self) -> dict[str, Any]:
        return made_with(self.camera, self.training, self.module)

    def detector(self, classifier: GaussianBayes) -> Detector:
        """The detector of this eye with `classifier` (one made with `made_with`)."""
        return Detector.for_module(
            classifier,
            self.camera,
            self.module,
            self.width_margin,
            self.training.threshold,
            self.regions,
            self.lamp,
        )
