"""What a replication's events and snapshots say: each organism's states over time, and how
often its eye was right."""

from __future__ import annotations

from typing import Any

import numpy as np


def state_intervals(events: list[dict], end: float) -> tuple[dict, list]:
    """States over time per organism, from the events; and the docks and splits."""
    starts = {
        "born": None,
        "scan started": "scan",
        "homing": "home",
        "waiting to split": "split",
        "rests": "done",
        "split": "done",
    }
    current: dict[str, tuple[float, str]] = {}
    intervals: dict[str, list[tuple[float, float, str]]] = {}
    marks = []
    for e in events:
        name, kind, t = e["organism"], e["event"], e["time_s"]
        if kind in ("docked", "split"):
            marks.append((name, t, kind))
        if kind not in starts:
            continue
        state = starts[kind] or ("depart" if "." in (name or "") else "scan")
        if name in current:
            t0, s0 = current[name]
            intervals.setdefault(name, []).append((t0, t, s0))
        current[name] = (t, state)
    for name, (t0, s0) in current.items():
        intervals.setdefault(name, []).append((t0, end, s0))
    return intervals, marks


def _agreement(snapshots: list[dict]) -> dict[str, Any]:
    """A "seen" agrees when the region judged lay on a spare module; a "not seen" when no
    spare was in view. (Logs from before `region_on_module` was recorded count a "seen"
    right whenever a spare was anywhere in view.)"""
    seen = np.array([s["seen"] for s in snapshots], dtype=bool)
    truth = np.array([s["truth_in_view"] for s in snapshots], dtype=bool)
    on_module = np.array(
        [s.get("region_on_module", s["truth_in_view"]) or False for s in snapshots], dtype=bool
    )
    right = np.where(seen, on_module, ~truth)
    return {
        "count": len(snapshots),
        "accuracy": float(np.mean(right)),
        "module_in_view": int(truth.sum()),
        "detected_when_in_view": float((seen & on_module)[truth].mean()) if truth.any() else None,
        "other_thing_taken_for_module": int((seen & ~on_module).sum()),
        "false_detections_when_none_in_view": float(seen[~truth].mean())
        if (~truth).any()
        else None,
    }


def snapshot_agreement(snapshots: list[dict], trained_from_m: float | None = None) -> dict:
    """How often the eye's verdict agreed with what the renderer says was in view; with
    `trained_from_m` (the classifier's nearest training distance) also apart for the views
    taken with a spare module nearer than that (the last moments before a dock) and the
    rest."""
    if not snapshots:
        return {"count": 0}
    report = _agreement(snapshots)
    if trained_from_m is not None:
        near, rest = [], []
        for s in snapshots:
            d = s.get("truth_distance_m")
            (near if d is not None and d < trained_from_m else rest).append(s)
        report["nearer_than_trained"] = (
            {"from_m": trained_from_m, **_agreement(near)} if near else {"count": 0}
        )
        report["in_trained_range"] = _agreement(rest) if rest else {"count": 0}
    return report
