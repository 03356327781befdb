"""Judge a replication run's logged snapshots again with another eye, exactly.

A camera run logs every snapshot: the picture (`/camera/<organism>/image`), what the
renderer says each pixel shows (`/camera/<organism>/truth`) and the verdict beside its
truth (`/vision/snapshot`). An eye that differs only in how it judges a picture (how many
regions, the width test, the confidence it needs) is scored here on the same pictures as
the run's observer scored the run: does the region it reports lie on a spare. What this
cannot say is where the organisms would have gone with that eye; a colony's paths part at
the first changed verdict, so a rule that looks better here still has to be run
(docs/physics.md, "The eye among siblings").

    .venv/bin/python -m bench.rejudge RUN [--eye-regions N] [--width-margin M|none]
                                          [--confidence P]

Each option defaults to the run's own setting; with all of them so, every verdict must
come out as logged, and the tool says whether it did.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Iterator
from dataclasses import replace
from pathlib import Path

import cv2
import numpy as np
from omegaconf import OmegaConf

from selfrep_cli.analysis.replication import snapshot_agreement
from selfrep_cli.config.parse import chain_genotype
from selfrep_cli.config.values import from_config
from selfrep_cli.errors import UserError
from selfrep_cli.record import read_messages, topic_counts
from selfrep_cli.record.camera import TRUTH_LEVELS, camera_topics, truth_topic
from selfrep_cli.record.channels import VisionSnapshot, from_message
from selfrep_cli.vision.camera import CameraSpec
from selfrep_cli.vision.classifier import load_classifier
from selfrep_cli.vision.pipeline import Detector, check_eye_settings
from selfrep_cli.vision.training import VisionTraining

Logged = tuple[VisionSnapshot, np.ndarray, np.ndarray]


def _decoded(data: bytes, flags: int) -> np.ndarray:
    return cv2.imdecode(np.frombuffer(data, np.uint8), flags)


def logged_snapshots(log: Path) -> Iterator[Logged]:
    """Each camera snapshot with its picture (RGB) and truth image, in log order."""
    counts = topic_counts(log)
    names = sorted({t.split("/")[2] for t in counts if t.startswith("/camera/")})
    if not any(counts.get(truth_topic(n)) for n in names):
        raise UserError(f"{log} has no /camera/<organism>/truth images (logged before they were)")
    topics = [t for n in names for t in (camera_topics(n)[0], truth_topic(n))]
    pictures: dict[tuple[str, str, int], bytes] = {}
    for m in read_messages(log, topics):
        _, _, name, kind = m.topic.split("/")
        pictures[(name, kind, m.log_time_ns)] = m.data.data
    for m in read_messages(log, ["/vision/snapshot"]):
        snapshot = from_message(VisionSnapshot, m.data)
        image = pictures.get((snapshot.organism, "image", m.log_time_ns))
        truth = pictures.get((snapshot.organism, "truth", m.log_time_ns))
        if image is None or truth is None:
            continue  # the oracle's snapshots, or a log cut short
        rgb = cv2.cvtColor(_decoded(image, cv2.IMREAD_COLOR), cv2.COLOR_BGR2RGB)
        yield snapshot, rgb, _decoded(truth, cv2.IMREAD_GRAYSCALE)


def judged_again(detector: Detector, snapshot: VisionSnapshot, rgb, truth) -> VisionSnapshot:
    """The snapshot as `detector` would have reported it; the truth as the observer scores
    it (`record.replication.observe`: the region lies on a spare if half its pixels do)."""
    d = detector.detect(rgb)
    spares = truth == TRUTH_LEVELS["spare"]
    on_module = None if d.region is None else bool(spares[d.region.astype(bool)].mean() >= 0.5)
    return replace(
        snapshot,
        seen=d.seen,
        posterior_module=d.posterior.get("module"),
        bearing_deg=None if not d.seen or d.bearing is None else float(np.degrees(d.bearing)),
        size=d.area_share,
        too_wide=d.too_wide,
        region_on_module=on_module,
    )


def _eye(run: Path, args: argparse.Namespace) -> tuple[Detector, bool, float]:
    """The run's eye with the options' changes; whether there were any; the classifier's
    nearest training distance (the summary's in-range split)."""
    cfg = OmegaConf.load(run / ".hydra" / "config.yaml")
    camera = from_config(CameraSpec, cfg.camera)
    vision = from_config(VisionTraining, cfg.vision)
    module = chain_genotype(cfg, 3).modules[0]
    regions = cfg.eye_regions if args.eye_regions is None else args.eye_regions
    margin = cfg.width_margin if args.width_margin is None else args.width_margin
    check_eye_settings(margin, regions)
    classifier = load_classifier(run / "classifier.json")
    detector = Detector.for_module(classifier, camera, module, margin, vision.threshold, regions)
    changed = (regions, margin) != (cfg.eye_regions, cfg.width_margin)
    if args.confidence is not None and args.confidence != detector.confidence:
        detector, changed = replace(detector, confidence=args.confidence), True
    return detector, changed, vision.min_distance


def _margin(text: str) -> float | None:
    return None if text.lower() in ("none", "null") else float(text)


def _figures(report: dict) -> str:
    def share(x: float | None) -> str:
        return "–" if x is None else f"{x:.3f}"

    r = report.get("in_trained_range", {})
    return (
        f"organism taken for a module {share(r.get('organism_taken_for_module'))} "
        f"(of {r.get('organism_in_view', 0)} views with one), module recognised "
        f"{share(r.get('detected_when_in_view'))} (of {r.get('module_in_view', 0)})"
    )


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m bench.rejudge", description=__doc__)
    parser.add_argument("run", type=Path, help="a replicate run directory (camera sensing)")
    parser.add_argument("--eye-regions", type=int, help="regions judged (the run's eye_regions)")
    parser.add_argument("--width-margin", type=_margin, help="width test margin, or none")
    parser.add_argument("--confidence", type=float, help="posterior of 'module' needed")
    args = parser.parse_args(argv)
    try:
        for needed in (".hydra/config.yaml", "classifier.json", "log.mcap"):
            if not (args.run / needed).is_file():
                raise UserError(f"{args.run} is not a replicate run directory (no {needed})")
        detector, changed, nearest = _eye(args.run, args)
        logged, again = [], []
        for snapshot, rgb, truth in logged_snapshots(args.run / "log.mcap"):
            logged.append(snapshot)
            again.append(judged_again(detector, snapshot, rgb, truth))
    except UserError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    differ = sum(
        (a.seen, a.region_on_module) != (b.seen, b.region_on_module)
        for a, b in zip(logged, again, strict=True)
    )
    print(f"{args.run}: {len(logged)} snapshots judged again")
    print(f"  as logged:   {_figures(snapshot_agreement(logged, nearest))}")
    print(f"  judged again: {_figures(snapshot_agreement(again, nearest))}")
    print(f"  verdicts changed (seen, or the region reported): {differ} of {len(logged)}")
    if not changed and differ:
        print("  with the run's own settings this code's eye differs: the run had another's")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
