"""What a manoeuvre run prints: the measured metres and degrees beside the thesis's."""

from __future__ import annotations

from typing import Any

from rich.table import Table

from selfrep_cli.terminal import console


def print_manoeuvre_report(summary: dict[str, Any]) -> None:
    m = summary["metrics"]
    table = Table(
        title=f"{summary['behaviour']}, {summary['modules']} modules, "
        f"{m['iterations']} iterations ({m['seconds']:.1f} s simulated)"
    )
    table.add_column("measure")
    table.add_column("ours", justify="right")
    table.add_column("thesis", justify="right")
    ref = summary["thesis"] or {}
    rows = [
        ("displacement / 100 it (m)", "displacement_per_100_iterations_m"),
        ("progress along heading / 100 it (m)", "progress_per_100_iterations_m"),
        ("heading change / 100 it (deg)", "heading_change_per_100_iterations_deg"),
        ("lateral drift (m)", "lateral_drift_m"),
        ("straightness (net / path)", "straightness"),
    ]
    for label, key in rows:
        thesis = f"{ref['value']:g}" if ref.get("metric") == key else ""
        table.add_row(label, f"{m[key]:+.3f}", thesis)
    console.print(table)
    if ref:
        console.print(f"thesis: {ref['source']}")
    alone = summary["dispatch"]["genome_free_run"]
    tries = summary["genome"]["attempts"]
    console.print(
        f"genome alone, closed loop {alone['periods']:.0f} periods: {alone['verdict']}, "
        f"{'holds' if alone['holds_the_trained_wave'] else 'does not hold'} its trained wave"
        + (f" (seed {tries[-1]['seed']}, attempt {len(tries)})" if tries else "")
    )
    console.print(
        f"dispatch order (thesis numbering, 1 = tail-end servo): "
        f"{summary['dispatch']['thesis_order']}"
    )
    t = summary.get("timing")
    if t and t["real_time_factor"]:
        console.print(
            f"{t['simulated_s']:.1f} s simulated in {t['simulation_s']:.2f} s "
            f"({t['real_time_factor']:.0f}× real time)"
        )
    console.print(f"run directory: {summary['run_directory']}")
