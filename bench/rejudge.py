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
                                          [--confidence P] [--lamp-range M]

`--eye-regions` and `--width-margin` default to the run's settings, `--confidence` to the
eye's (a run does not change it). With all three so, every verdict must come out as
logged: the tool says so, or exits 1 when this code's eye is not the run's. Bad input: one
line, exit 2.
"""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Iterator
from dataclasses import replace
from pathlib import Path

import cv2
import numpy as np
from omegaconf import DictConfig, OmegaConf

from selfrep_cli.analysis.replication import snapshot_agreement
from selfrep_cli.config.parse import parse_eye
from selfrep_cli.errors import UserError
from selfrep_cli.record import read_messages, topic_counts
from selfrep_cli.record.camera import TRUTH_LEVELS, camera_topics, truth_topic
from selfrep_cli.record.channels import VisionSnapshot, from_message
from selfrep_cli.record.replication import region_on_spares
from selfrep_cli.vision.classifier import load_module_classifier
from selfrep_cli.vision.pipeline import Detector

RUNS_OWN = object()  # an option left out: the run's own setting (not a string: argparse
# would pass a string default through the option's type)

Logged = tuple[VisionSnapshot, np.ndarray, np.ndarray]


def _decoded(data: bytes, flags: int) -> np.ndarray:
    return cv2.imdecode(np.frombuffer(data, np.uint8), flags)


def logged_snapshots(log: Path) -> Iterator[Logged]:
    """Each camera snapshot that kept its picture (RGB) and truth image, in log order (a
    large colony keeps one in several: `record.replication.pictures_for`). A snapshot
    marked as pictured without both is an error: the figures would no longer be the run's."""
    counts = topic_counts(log)
    names = sorted({t.split("/")[2] for t in counts if t.startswith("/camera/")})
    if not any(counts.get(truth_topic(n)) for n in names):
        raise UserError(f"{log} has no /camera/<organism>/truth images (logged before they were)")
    topics = [t for n in names for t in (camera_topics(n)[0], truth_topic(n))]
    pictures: dict[tuple[str, str, int], bytes] = {}
    snapshots = []
    for m in read_messages(log, [*topics, "/vision/snapshot"]):
        if m.topic == "/vision/snapshot":
            snapshots.append((from_message(VisionSnapshot, m.data), m.log_time_ns))
        else:
            _, _, name, kind = m.topic.split("/")
            pictures[(name, kind, m.log_time_ns)] = m.data.data
    for snapshot, time_ns in snapshots:
        if not snapshot.pictured:  # a large colony logs one picture in several (pictures_for)
            continue
        image = pictures.get((snapshot.organism, "image", time_ns))
        truth = pictures.get((snapshot.organism, "truth", time_ns))
        if image is None or truth is None:
            when = f"{snapshot.organism}'s snapshot at {snapshot.time_s:.2f} s"
            raise UserError(f"{log}: {when} has no picture")
        rgb = cv2.cvtColor(_decoded(image, cv2.IMREAD_COLOR), cv2.COLOR_BGR2RGB)
        yield snapshot, rgb, _decoded(truth, cv2.IMREAD_GRAYSCALE)


def judged_again(detector: Detector, snapshot: VisionSnapshot, rgb, truth) -> VisionSnapshot:
    """The snapshot as `detector` would have reported it, scored as the run's observer
    scores it (`record.replication.region_on_spares`)."""
    d = detector.detect(rgb)
    return replace(
        snapshot,
        seen=d.seen,
        posterior_module=d.posterior.get("module"),
        bearing_deg=None if not d.seen or d.bearing is None else float(np.degrees(d.bearing)),
        size=d.area_share,
        too_wide=d.too_wide,
        region_on_module=region_on_spares(truth == TRUTH_LEVELS["spare"], d.region),
    )


def same_verdict(a: VisionSnapshot, b: VisionSnapshot) -> bool:
    """The same call on the same region: seen, where it lies, and its size and posterior."""
    close = [
        (x is None and y is None) or (x is not None and y is not None and math.isclose(x, y))
        for x, y in ((a.size, b.size), (a.posterior_module, b.posterior_module))
    ]
    return (a.seen, a.region_on_module) == (b.seen, b.region_on_module) and all(close)


def _run_config(run: Path) -> DictConfig:
    try:
        cfg = OmegaConf.load(run / ".hydra" / "config.yaml")
        if not isinstance(cfg, DictConfig):
            raise ValueError("not a mapping")
        keys = ("camera", "vision", "eye_regions", "width_margin", "sensing", "classifier")
        missing = [key for key in keys if key not in cfg]
        if missing:
            raise ValueError(f"no {', '.join(missing)}")
    except Exception as exc:  # a hand-edited, truncated or older run's YAML
        raise UserError(f"{run}: unreadable .hydra/config.yaml ({exc})") from None
    if cfg.sensing != "camera":
        raise UserError(f"{run} is a sensing={cfg.sensing} run: it took no pictures")
    return cfg


def _eye(run: Path, args: argparse.Namespace) -> tuple[Detector, bool, float]:
    """The run's eye with the options' changes; whether there were any; the classifier's
    nearest training distance (the summary's in-range split)."""
    cfg = _run_config(run)
    try:
        eye = parse_eye(cfg)
    except UserError as exc:
        raise UserError(f"{run}: {exc}") from None
    except Exception as exc:
        raise UserError(f"{run}: unreadable .hydra/config.yaml ({exc})") from None
    regions = eye.regions if args.eye_regions is RUNS_OWN else args.eye_regions
    margin = eye.width_margin if args.width_margin is RUNS_OWN else args.width_margin
    judged = replace(eye, regions=regions, width_margin=margin)
    judged.validate()
    path = run / "classifier.json"
    if not path.is_file() and cfg.classifier is not None:
        path = Path(cfg.classifier)  # a run given --classifier keeps no copy
    if not path.is_file():
        raise UserError(f"{run}: no classifier.json, and the run named none that exists")
    detector = judged.detector(load_module_classifier(path, eye.made_with))
    changed = judged != eye
    if args.confidence is not RUNS_OWN and args.confidence != detector.confidence:
        detector, changed = replace(detector, confidence=args.confidence), True
    if args.lamp_range is not RUNS_OWN:
        if detector.lamp is None:
            raise UserError(f"{run} had the thesis's eye (eye=thesis): it read no lamp")
        lamp = replace(detector.lamp, range_m=args.lamp_range)
        changed |= lamp != detector.lamp
        detector = replace(detector, lamp=lamp)
    return detector, changed, eye.training.min_distance


def _regions(text: str) -> int:
    return int(text)


def _margin(text: str) -> float | None:
    return None if text.lower() in ("none", "null") else float(text)


def _range(text: str) -> float:
    metres = float(text)
    if not metres > 0:  # also NaN
        raise ValueError(text)
    return metres


def _confidence(text: str) -> float:
    p = float(text)
    if not 0 < p <= 1:  # also NaN
        raise ValueError(text)
    return p


def _figures(report: dict) -> str:
    def share(x: float | None) -> str:
        return "–" if x is None else f"{x:.3f}"

    r = report.get("in_trained_range", {})
    return (
        f"organism taken for a module {share(r.get('organism_taken_for_module'))} "
        f"(of {r.get('organism_in_view', 0)} views with one), module recognised "
        f"{share(r.get('detected_when_in_view'))} (of {r.get('module_in_view', 0)})"
    )


class OneLineParser(argparse.ArgumentParser):
    def error(self, message: str):
        print(f"error: {message}", file=sys.stderr)
        sys.exit(2)


def main(argv: list[str] | None = None) -> int:
    parser = OneLineParser(
        prog="python -m bench.rejudge",
        description=__doc__.split("\n\n")[0],
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("run", type=Path, help="a replicate run directory (camera sensing)")
    parser.add_argument(
        "--eye-regions", type=_regions, default=RUNS_OWN, help="regions judged (≥ 1)"
    )
    parser.add_argument(
        "--width-margin", type=_margin, default=RUNS_OWN, help="width test margin (≥ 1), or none"
    )
    parser.add_argument(
        "--confidence", type=_confidence, default=RUNS_OWN, help="posterior of 'module' needed"
    )
    parser.add_argument(
        "--lamp-range", type=_range, default=RUNS_OWN, help="how far a lamp is read (m)"
    )
    args = parser.parse_args(argv)
    try:
        for needed in (".hydra/config.yaml", "log.mcap"):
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
    differ = sum(not same_verdict(a, b) for a, b in zip(logged, again, strict=True))
    print(f"{args.run}: {len(logged)} snapshots judged again")
    print(f"  as logged:    {_figures(snapshot_agreement(logged, nearest))}")
    print(f"  judged again: {_figures(snapshot_agreement(again, nearest))}")
    print(f"  verdicts changed (seen, or the region reported): {differ} of {len(logged)}")
    if not changed:
        if differ:
            print("  with the run's own settings this code's eye differs: the run had another's")
            return 1
        print("  with the run's own settings: every verdict as logged")
    return 0


if __name__ == "__main__":
    sys.exit(main())
