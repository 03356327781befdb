"""What an evolve run shows: its figures (fitness per generation, the two genomes' paths,
the evolved genome's free run) and its terminal report."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path
from typing import Any

import pandas as pd

from selfrep_cli.analysis.figures import plot_fitness_curve, plot_free_run, plot_paths
from selfrep_cli.evolution.goals import UNITS
from selfrep_cli.signals import wave_from_dict
from selfrep_cli.terminal import console


def evolve_figures(
    figures: Path,
    table: pd.DataFrame,
    summary: dict[str, Any],
    replays: dict[str, Any],
    best_signal: dict[str, Any],
    judged: Any,
) -> None:
    behaviour, fitness = summary["behaviour"], summary["fitness"]
    plot_fitness_curve(
        table,
        summary["start"]["explore_fitness"],
        [UNITS[p["kind"]] for p in fitness["phases"]],
        f"CMA-ES, {behaviour}",
        figures / "fitness.png",
    )
    plot_paths(
        [
            (f"{name} genome", r.trace.array("com")[:, :2], r.trace.samples[-1].positions)
            for name, r in replays.items()
        ],
        f"{behaviour}, {summary['modules']} modules, {summary['iterations']} iterations",
        figures / "paths.png",
    )
    wave = replace(wave_from_dict(best_signal), noise=0.0)
    plot_free_run(
        judged.target,
        judged.generated,
        best_signal.get("dt", 0.1),
        judged.period,
        wave.servo_limit,
        "Evolved genome, closed loop, against its training wave: "
        f"{summary['evolved_free_run']['in_words']}",
        figures / "freerun.png",
    )


def print_evolve_report(summary: dict[str, Any]) -> None:
    from rich.table import Table

    s, e = summary["start"], summary["evolved"]
    table = Table(
        title=f"evolve {summary['behaviour']}, {summary['modules']} modules: "
        f"{summary['strategy']['generations']} generations × {summary['strategy']['population']}"
    )
    for col in ("measure", "starting genome", "evolved"):
        table.add_column(col, justify="right")
    units = summary["fitness"]["units"]
    table.add_row(f"fitness ({units})", f"{s['fitness']:+.4f}", f"{e['fitness']:+.4f}")
    for label, key in (
        ("progress / 100 it (m)", "progress_per_100_iterations_m"),
        ("lateral drift (m)", "lateral_drift_m"),
        ("heading change / 100 it (deg)", "heading_change_per_100_iterations_deg"),
        ("centre-of-mass travel (m)", "displacement_m"),
    ):
        table.add_row(label, f"{s[key]:+.3f}", f"{e[key]:+.3f}")
    console.print(table)
    g = summary["goal"]
    console.print(f"goal: {g['goal']}: {'met' if g['met'] else 'not met'}")
    console.print(f"evolved genome alone, closed loop: {summary['evolved_free_run']['in_words']}")
    t = summary["timing"]
    console.print(
        f"{t['evaluations']} rollouts in {t['evolution_s']:.1f} s on "
        f"{summary['backend']['workers']} × {summary['backend']['name']} "
        f"({t['evaluations_per_s']:.1f}/s, {t['real_time_factor']:.0f}× real time)"
    )
    console.print(f"run directory: {summary['run_directory']}")
