"""What a replication's events and snapshots say: each organism's states over time, and how
often its eye was right."""

from __future__ import annotations

import statistics
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from selfrep_cli import reference
from selfrep_cli.record.channels import VisionSnapshot
from selfrep_cli.record.history import ColonyHistory


def is_right(s: VisionSnapshot) -> bool:
    """A "seen" agrees with the truth when the region judged lay on a spare module (a spare
    in view elsewhere does not make a sibling taken for one right); a "not seen" when no
    spare was in view."""
    return bool(s.region_on_module) if s.seen else not s.truth_in_view


def _agreement(snapshots: list[VisionSnapshot]) -> dict[str, Any]:
    seen = np.array([s.seen for s in snapshots], dtype=bool)
    truth = np.array([s.truth_in_view for s in snapshots], dtype=bool)
    on_module = np.array([bool(s.region_on_module) for s in snapshots], dtype=bool)
    right = np.array([is_right(s) for s in snapshots], dtype=bool)
    sibling = np.array([s.truth_organism_in_view for s in snapshots], dtype=bool)
    return {
        "count": len(snapshots),
        "accuracy": float(np.mean(right)),
        "module_in_view": int(truth.sum()),
        "detected_when_in_view": float((seen & on_module)[truth].mean()) if truth.any() else None,
        "other_thing_taken_for_module": int((seen & ~on_module).sum()),
        "organism_in_view": int(sibling.sum()),
        # Of the views with another organism in them, the share where the eye's "module" lay
        # on something that was not one (the sibling, mostly).
        "organism_taken_for_module": float((seen & ~on_module)[sibling].mean())
        if sibling.any()
        else None,
        "false_detections_when_none_in_view": float(seen[~truth].mean())
        if (~truth).any()
        else None,
        # Of the looks taken while homing (one a second: a share of the homing time), those
        # whose "module" lay on another organism: homing time spent on siblings.
        "homing_on_siblings": _homing_on_siblings(snapshots),
    }


def _homing_on_siblings(snapshots: list[VisionSnapshot]) -> float | None:
    homing = [s for s in snapshots if s.state == "home"]
    if not homing:
        return None
    on = [s.seen and not s.region_on_module and s.truth_organism_in_view for s in homing]
    return float(np.mean(on))


def snapshot_agreement(
    snapshots: list[VisionSnapshot], trained_from_m: float | None = None
) -> dict:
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
            d = s.truth_distance_m
            (near if d is not None and d < trained_from_m else rest).append(s)
        report["nearer_than_trained"] = (
            {"from_m": trained_from_m, **_agreement(near)} if near else {"count": 0}
        )
        report["in_trained_range"] = _agreement(rest) if rest else {"count": 0}
    return report


def print_replication_report(summary: dict[str, Any]) -> None:
    from rich.table import Table

    from selfrep_cli.terminal import console

    table = Table(title=f"replication: {summary['outcome']}")
    columns = ("who", "stage", "modules", "end", "sim s", "walked m", "scans", "looks", "seen")
    for col in columns:
        table.add_column(col, justify="right")
    for r in summary["stages_table"]:
        table.add_row(
            r["organism"],
            str(r["stage"]),
            str(r["modules"]),
            r["ended_by"],
            f"{r['simulated_s']:.1f}",
            f"{r['walked_m']:.2f}",
            str(r["scan_turns"]),
            str(r["snapshots"]),
            str(r["seen"]),
        )
    console.print(table)
    o = summary["organisms"]
    console.print(
        f"organisms at the end: {', '.join(f'{n} ({m} modules)' for n, m in o['final'].items())}; "
        f"genomes {'identical' if o['identical_genomes'] else 'differ'}"
    )
    if summary.get("scans"):
        scans = ", ".join(
            f"{m} modules {v['median_scan_s']:g} s" for m, v in summary["scans"].items()
        )
        console.print(f"median seconds of scan turns a stage, by body: {scans}")
    s = summary["snapshots"]
    if s["count"]:
        console.print(
            f"snapshots: {s['count']}, classifier agrees with what was in view in "
            f"{s['accuracy']:.0%} ({summary['detections']['count']} detections by "
            f"{summary['detections']['by']}); something else taken for a module in "
            f"{s['other_thing_taken_for_module']}"
        )
        if s.get("organism_taken_for_module") is not None:
            console.print(
                f"  another organism in view in {s['organism_in_view']} snapshots: taken for "
                f"a module in {s['organism_taken_for_module']:.1%} of them"
            )
        near, rest = s.get("nearer_than_trained", {}), s.get("in_trained_range", {})
        if near.get("count") and rest.get("count"):
            console.print(
                f"  {rest['accuracy']:.0%} of {rest['count']} with no module nearer than "
                f"{near['from_m']:g} m (the classifier's nearest training view), "
                f"{near['accuracy']:.0%} of the {near['count']} just before a dock"
            )
    h = summary.get("homing_to_dock")
    if h and h["count"]:
        console.print(
            f"homing → dock: {h['count']} docks, median {h['median_s']:.0f} s, longest "
            f"{h['longest_s']:.0f} s; gave up on a target {h['gave_up']} times"
        )
    for growth in dict.fromkeys(r["growth"] for r in summary["stage_rollouts"]):
        rows = [r for r in summary["stage_rollouts"] if r["growth"] == growth]
        thesis = summary["thesis_forward_per_100_iterations_m"]
        console.print(
            f"forward per 100 iterations by stage ({growth}): "
            + ", ".join(f"{r['stage']}: {r['distance_per_100_iterations_m']:.3f} m" for r in rows)
            + " (thesis: "
            + ", ".join(f"stage {k} {v:g}" for k, v in thesis.items())
            + ")"
        )
        console.print(
            f"a full scan (360°) by stage ({growth}): "
            + ", ".join(
                f"{r['stage']}: "
                + ("no turn" if r.get("scan_360_s") is None else f"{r['scan_360_s']:.0f} s")
                for r in rows
            )
        )
    t = summary["timing"]
    console.print(
        f"{t['simulated_s']:.0f} s simulated in {t['simulation_s']:.1f} s "
        f"({t['real_time_factor']:.0f}× real time, camera {'on' if t['camera'] else 'off'})"
    )
    if summary["failure"]:
        console.print(f"[bold red]failed[/bold red]: {summary['failure']}")
    console.print(f"run directory: {summary['run_directory']}")


def replication_figures(
    figures: Path,
    recorder: Any,
    history: ColonyHistory,
    summary: dict[str, Any],
    rollouts: pd.DataFrame,
) -> dict[str, Any]:
    """The timeline, the paths, distance per stage, the population against 2^g, the
    lineage, and the whole run from above as a video drawn from the finished log."""
    from selfrep_cli.analysis.colony import colony_video
    from selfrep_cli.analysis.figures import (
        plot_lineage,
        plot_population,
        plot_replication_paths,
        plot_stage_distance,
        plot_timeline,
    )

    stages, sensing = summary["stages"], summary["sensing"]
    dispensers = [(d["x"], d["y"]) for d in summary["factory"]["dispensers"]]
    title = f"replication, {stages} stages: states per organism"
    plot_timeline(history.states, history.marks(), title, figures / "timeline.png")
    plot_replication_paths(
        {n: np.array(p) for n, p in recorder.paths.items()},
        recorder.colours,
        dispensers,
        [(d.head_x, d.head_y) for d in history.docks],
        f"centre-of-mass paths ({sensing} sensing)",
        figures / "paths.png",
    )
    plot_stage_distance(
        rollouts,
        {s: v for s, v in reference.FORWARD_BY_STAGE.items() if s <= stages},
        "forward distance per stage (fig. 5.6 analogue)",
        figures / "stage_distance.png",
    )
    times, counts = history.population()
    generations = summary["generations"]
    title = f"organisms over time ({generations} generation{'s' * (generations > 1)})"
    plot_population(times, counts, generations, title, figures / "population.png")
    tree = history.lineage()
    plot_lineage(tree, "lineage: who split into whom, and when", figures / "lineage.png")
    frames = colony_video(Path(summary["run_directory"]) / "log.mcap", figures / "colony.mp4")
    return {"lineage": tree, "video_frames": frames}


def colony_outcome(history: ColonyHistory, digests: dict[str, str]) -> dict[str, Any]:
    """What a colony came to, from its history and its organisms' genome files: the
    organisms alive at the end, their modules, whether their genomes are one."""
    alive = history.modules
    return {
        "final": dict(alive),
        "count": len(alive),
        "genome_sha256": {n: digests[n] for n in alive if n in digests},
        "identical_genomes": len({digests.get(n) for n in alive}) <= 1
        and all(n in digests for n in alive),
        "parents": {n: b.parent for n, b in history.born.items() if b.parent},
    }


def scans_by_stage(stages: list[dict[str, Any]], scan_turn_s: float) -> dict[str, Any]:
    """Per stage body (its modules): how long its stages spent in scan turns (the turns
    times `replication.scan_turn_s`; median and mean) and how long they lasted (median):
    what a library's faster turn buys a colony, compared run against run on one seed."""
    by_modules: dict[int, list[dict[str, Any]]] = {}
    for row in stages:
        by_modules.setdefault(row["modules"], []).append(row)
    return {
        str(modules): {
            "stages": len(rows),
            "median_scan_s": statistics.median(r["scan_turns"] * scan_turn_s for r in rows),
            "mean_scan_s": statistics.mean(r["scan_turns"] * scan_turn_s for r in rows),
            "median_stage_s": statistics.median(r["simulated_s"] for r in rows),
        }
        for modules, rows in sorted(by_modules.items())
    }


def replication_outcome(
    history: ColonyHistory,
    digests: dict[str, str],
    factory: dict[str, Any],
    snapshots: list[VisionSnapshot],
    sensing: str,
    trained_from_m: float | None,
    failure: str | None,
) -> dict[str, Any]:
    """What the run came to: outcome, organisms and their genomes, modules, eye."""
    return {
        "outcome": "failed" if failure else "completed",
        "failure": failure,
        "organisms": colony_outcome(history, digests),
        "factory": {**factory, "modules_taken": len(history.docks)},
        "detections": {"by": sensing, "count": history.entered_home},
        "homing_to_dock": history.homing_times(),
        "doublings_s": history.doubling_times(),
        "snapshots": snapshot_agreement(snapshots, trained_from_m),
        "stages_table": history.stage_table(),
        "thesis_forward_per_100_iterations_m": reference.FORWARD_BY_STAGE,
    }
