"""Figures of every job, split by topic beside one plotting style (`style.py`)."""

from __future__ import annotations

from selfrep_cli.analysis.figures.colony import (
    plot_lineage,
    plot_population,
    plot_replication_paths,
    plot_stage_distance,
    plot_timeline,
)
from selfrep_cli.analysis.figures.motion import (
    plot_fitness_curve,
    plot_path,
    plot_paths,
    plot_sweep,
)
from selfrep_cli.analysis.figures.report import (
    plot_report_evolution,
    plot_report_length,
    plot_report_manoeuvres,
    plot_report_mse,
    plot_report_networks,
)
from selfrep_cli.analysis.figures.style import save
from selfrep_cli.analysis.figures.training import (
    plot_compare_traces,
    plot_free_run,
    plot_mse_curve,
    plot_sustained_rates,
)
from selfrep_cli.analysis.figures.vision import plot_confusion, plot_vision_samples

__all__ = [
    "plot_compare_traces",
    "plot_confusion",
    "plot_fitness_curve",
    "plot_free_run",
    "plot_lineage",
    "plot_mse_curve",
    "plot_path",
    "plot_paths",
    "plot_population",
    "plot_replication_paths",
    "plot_report_evolution",
    "plot_report_length",
    "plot_report_manoeuvres",
    "plot_report_mse",
    "plot_report_networks",
    "plot_stage_distance",
    "plot_sustained_rates",
    "plot_sweep",
    "plot_timeline",
    "plot_vision_samples",
    "save",
]
