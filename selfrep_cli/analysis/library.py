"""What an evolved library shows: each stage body's walk and turn with the trained networks
and with the evolved ones, as a Markdown table (`stages.md` beside the run's summary, so
that prose can quote the numbers a run wrote) and as the run's terminal report."""

from __future__ import annotations

from typing import Any


def _scan(seconds: float | None) -> str:
    return "never" if seconds is None else f"{seconds:.0f} s"


def _cells(stage: dict[str, Any]) -> tuple[str, str, str, str]:
    """A stage body's forward, turn, travel while turning and scan, trained → evolved."""
    t, e = stage["trained"], stage["evolved"]
    walk, turn = "forward_per_100_iterations_m", "turn_per_100_iterations_deg"
    travel = "turn_com_travel_per_100_iterations_m"
    return (
        f"{t[walk]:.3f} → {e[walk]:.3f} m",
        f"{t[turn]:.0f} → {e[turn]:.0f}°",
        f"{100 * t[travel]:.1f} → {100 * e[travel]:.1f} cm",
        f"{_scan(t['scan_360_s'])} → {_scan(e['scan_360_s'])}",
    )


def library_table(summary: dict[str, Any]) -> str:
    """Per stage body: forward per 100 iterations, turn per 100 iterations, the centre of
    mass's travel while turning, and the time a full 360° scan takes, trained → evolved."""
    lines = [
        f"# The {summary['growth']} library: trained → evolved",
        "",
        "Written by `selfrep evolve --library` beside its summary.json; each stage body "
        "on its own gait, per 100 iterations.",
        "",
        "| modules | forward | turn | travel while turning | 360° scan |",
        "|---|---|---|---|---|",
    ]
    for stage in summary["stages"]:
        lines.append(f"| {stage['modules']} | " + " | ".join(_cells(stage)) + " |")
    goal = summary["goal"]
    lines += ["", f"Goal: {goal['goal']}: {'met' if goal['met'] else 'not met'}.", ""]
    return "\n".join(lines)


def print_library_report(summary: dict[str, Any]) -> None:
    from selfrep_cli.terminal import console

    for stage in summary["stages"]:
        walk, turn, travel, scan = _cells(stage)
        console.print(
            f"{stage['modules']} modules: forward {walk}, turn {turn} per 100 iterations "
            f"(travel {travel}), 360° scan {scan}"
        )
    console.print(
        f"goal: {summary['goal']['goal']}: {'met' if summary['goal']['met'] else 'not met'}"
    )
    console.print(
        f"library: {summary['library']} (selfrep replicate --genomes {summary['library']} "
        f"brain.growth={summary['growth']})"
    )
