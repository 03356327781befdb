"""A table of replicate runs, one row each, from their summaries: what each colony came to.

    .venv/bin/python -m bench.colony_table [--by-name | --scans] RUN [RUN ...]

Each RUN is a replicate run directory (or a folder of them). A row: the seed and the
generations asked, the organisms at the end and whether their genomes are one, the
simulated and wall seconds and the real-time factor of the simulation, the eye among
siblings in the trained range (the share of the views with another organism in them where it
took that for a module, the share of those with a module in view where it saw it), the
share of homing looks spent on a sibling, how many homings were given up, the latches that
failed (`faults=dock`) and the log's size. Printed as a Markdown table: what
docs/experiments.md quotes, with the command that made it. With --by-name, one row per
group of runs named alike (`dock-s0`, `dock-s1`, … are group `dock`): how many runs, how
many reached 2^G organisms of identical genome, and the median simulated seconds (what a
fault costs, beside the group without one). With --scans, one row per group and stage
body: how long its organisms scanned in a stage (the scan's turns times
`replication.scan_turn_s`; median and mean) and how long the stage lasted (median).
"""

from __future__ import annotations

import json
import statistics
import sys
from pathlib import Path

from omegaconf import OmegaConf

from selfrep_cli.analysis.replication import scans_by_stage

COLUMNS = (
    "run",
    "seed",
    "generations",
    "organisms",
    "identical",
    "simulated_s",
    "wall_s",
    "real_time",
    "sibling_taken",
    "recognised",
    "homing_on_siblings",
    "gave_up",
    "latch_failures",
    "log_mb",
)


def _share(value: float | None) -> str:
    return "–" if value is None else f"{value:.3f}"


def row(run: Path) -> dict[str, str]:
    summary = json.loads((run / "summary.json").read_text())
    cfg = OmegaConf.load(run / ".hydra" / "config.yaml")
    eye = summary["snapshots"].get("in_trained_range", {})
    timing = summary["timing"]
    wall = sum(v for k, v in timing.items() if k.endswith("_s") and k != "simulated_s")
    return {
        "run": run.name,
        "seed": str(cfg.seed),
        "generations": str(summary["generations"]),
        "organisms": str(summary["organisms"]["count"]),
        "identical": "yes" if summary["organisms"]["identical_genomes"] else "no",
        "simulated_s": f"{timing['simulated_s']:.0f}",
        "wall_s": f"{wall:.0f}",
        "real_time": _share(timing.get("real_time_factor")),
        "sibling_taken": _share(eye.get("organism_taken_for_module")),
        "recognised": _share(eye.get("detected_when_in_view")),
        "homing_on_siblings": _share(eye.get("homing_on_siblings")),
        "gave_up": str(summary.get("homing_to_dock", {}).get("gave_up", "–")),
        "latch_failures": str(summary.get("faults", {}).get("latch_failures", "–")),
        "log_mb": f"{(run / 'log.mcap').stat().st_size / 1e6:.0f}"
        if (run / "log.mcap").is_file()
        else "–",
    }


def _sweep_order(run: Path) -> tuple[bool, int, str]:
    """A sweep's job directories 0, 1, …, 10 in number order, named ones after."""
    return (not run.name.isdigit(), int(run.name) if run.name.isdigit() else 0, run.name)


def runs_in(paths: list[Path]) -> list[Path]:
    """Each path that is a run (has summary.json), or the runs of a folder of them."""
    found = []
    for path in paths:
        if (path / "summary.json").is_file():
            found.append(path)
        else:
            found += sorted((p.parent for p in path.glob("*/summary.json")), key=_sweep_order)
    return found


def table(runs: list[Path]) -> str:
    lines = ["| " + " | ".join(COLUMNS) + " |", "|" + "---|" * len(COLUMNS)]
    for run in runs:
        r = row(run)
        lines.append("| " + " | ".join(r[c] for c in COLUMNS) + " |")
    return "\n".join(lines)


def by_name(runs: list[Path]) -> str:
    """One row per name group: runs, those at 2^G of one genome, median simulated s."""
    groups = {
        name: [json.loads((run / "summary.json").read_text()) for run in members]
        for name, members in _groups(runs).items()
    }
    lines = ["| group | runs | reached 2^G, one genome | median simulated_s |", "|---|---|---|---|"]
    for name, summaries in groups.items():
        reached = sum(
            s["organisms"]["count"] == 2 ** s["generations"] and s["organisms"]["identical_genomes"]
            for s in summaries
        )
        median = statistics.median(s["timing"]["simulated_s"] for s in summaries)
        lines.append(f"| {name} | {len(summaries)} | {reached} | {median:.0f} |")
    return "\n".join(lines)


def _groups(runs: list[Path]) -> dict[str, list[Path]]:
    """Runs named alike (`dock-s0`, `dock-s1`, … are group `dock`)."""
    groups: dict[str, list[Path]] = {}
    for run in runs:
        groups.setdefault(run.name.rsplit("-s", 1)[0], []).append(run)
    return groups


def scans(runs: list[Path]) -> str:
    """Per group and stage body: the median scan and stage seconds over its stage rows
    (`scans_by_stage`, what a replicate summary's `scans` holds, over the group's runs)."""
    lines = [
        "| group | modules | stage rows | median scan s | mean scan s | median stage s |",
        "|---|---|---|---|---|---|",
    ]
    for name, members in _groups(runs).items():
        rows, turn_s = [], set()
        for run in members:
            rows += json.loads((run / "summary.json").read_text())["stages_table"]
            turn_s.add(OmegaConf.load(run / ".hydra" / "config.yaml").replication.scan_turn_s)
        if len(turn_s) > 1:
            raise SystemExit(f"error: group {name} mixes replication.scan_turn_s {turn_s}")
        for modules, s in scans_by_stage(rows, turn_s.pop()).items():
            lines.append(
                f"| {name} | {modules} | {s['stages']} | {s['median_scan_s']:.0f} "
                f"| {s['mean_scan_s']:.1f} | {s['median_stage_s']:.1f} |"
            )
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    flags = {"--by-name", "--scans"}
    if flags <= set(argv):
        print("error: give --by-name or --scans, not both", file=sys.stderr)
        return 2
    runs = runs_in([Path(a) for a in argv if a not in flags])
    if not runs:
        print("error: no replicate run (a directory with summary.json) given", file=sys.stderr)
        return 2
    print(
        by_name(runs) if "--by-name" in argv else scans(runs) if "--scans" in argv else table(runs)
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
