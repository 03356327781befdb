"""What an evolved library shows: each stage body's walk and turn with the trained networks
and with the evolved ones, as a Markdown table (`stages.md` beside the run's summary, so
that prose can quote the numbers a run wrote) and as the run's terminal report."""

from __future__ import annotations

from typing import Any


def _scan(seconds: float | None) -> str:
    return "never" if seconds is None else f"{seconds:.0f} s"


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
        t, e = stage["trained"], stage["evolved"]
        walk = "forward_per_100_iterations_m"
        lines.append(
            f"| {stage['modules']} "
            f"| {t[walk]:.3f} → {e[walk]:.3f} m "
            f"| {t['turn_per_100_iterations_deg']:.0f} → {e['turn_per_100_iterations_deg']:.0f}° "
            f"| {100 * t['turn_com_travel_per_100_iterations_m']:.1f} → "
            f"{100 * e['turn_com_travel_per_100_iterations_m']:.1f} cm "
            f"| {_scan(t['scan_360_s'])} → {_scan(e['scan_360_s'])} |"
        )
    goal = summary["goal"]
    lines += ["", f"Goal: {goal['goal']}: {'met' if goal['met'] else 'not met'}.", ""]
    return "\n".join(lines)


def print_library_report(summary: dict[str, Any]) -> None:
    from selfrep_cli.terminal import console

    for s in summary["stages"]:
        t, e = s["trained"], s["evolved"]
        console.print(
            f"{s['modules']} modules: forward {t['forward_per_100_iterations_m']:.3f} → "
            f"{e['forward_per_100_iterations_m']:.3f} m, turn "
            f"{t['turn_per_100_iterations_deg']:.0f} → {e['turn_per_100_iterations_deg']:.0f}° "
            "per 100 iterations "
            f"(travel {e['turn_com_travel_per_100_iterations_m']:.3f} m)"
        )
    console.print(
        f"goal: {summary['goal']['goal']}: {'met' if summary['goal']['met'] else 'not met'}"
    )
    console.print(
        f"library: {summary['library']} (selfrep replicate --genomes {summary['library']} "
        f"brain.growth={summary['growth']})"
    )
