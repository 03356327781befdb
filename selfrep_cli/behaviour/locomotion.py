"""How far and which way a body went: metrics of a centre-of-mass path and heading."""

from __future__ import annotations

import math

import numpy as np


def _circular_mean(angles: np.ndarray) -> float:
    return math.atan2(float(np.mean(np.sin(angles))), float(np.mean(np.cos(angles))))


def locomotion_metrics(
    time: np.ndarray,
    com_xy: np.ndarray,
    heading: np.ndarray,
    iterations: int,
    averaging_window_s: float,
) -> dict[str, float]:
    """Displacement, signed progress, drift, straightness and turn of one run.

    The heading swings with every wave, so the start and end headings are means of the
    unwrapped heading over `averaging_window_s` (one wave period, at most half the run) at
    each end; progress and drift are measured
    along and across that start heading. Per-100-iteration figures scale the totals.
    """
    window = max(1, int(np.searchsorted(time, time[0] + averaging_window_s)))
    window = min(window, max(1, len(time) // 2))
    unwrapped = np.unwrap(heading)  # keeps whole turns: 270° is not −90°
    h0 = _circular_mean(heading[:window])
    turn = math.degrees(float(np.mean(unwrapped[-window:]) - np.mean(unwrapped[:window])))
    delta = com_xy[-1] - com_xy[0]
    along = np.array([math.cos(h0), math.sin(h0)])
    across = np.array([-along[1], along[0]])
    path = float(np.sum(np.linalg.norm(np.diff(com_xy, axis=0), axis=1)))
    net = float(np.linalg.norm(delta))
    per100 = 100.0 / iterations
    return {
        "iterations": iterations,
        "seconds": float(time[-1] - time[0]),
        "x_start_m": float(com_xy[0, 0]),
        "y_start_m": float(com_xy[0, 1]),
        "x_end_m": float(com_xy[-1, 0]),
        "y_end_m": float(com_xy[-1, 1]),
        "displacement_m": net,
        "displacement_per_100_iterations_m": net * per100,
        "progress_along_heading_m": float(delta @ along),
        "progress_per_100_iterations_m": float(delta @ along) * per100,
        "lateral_drift_m": float(delta @ across),
        "path_length_m": path,
        "straightness": net / path if path > 0 else 0.0,
        "heading_change_deg": turn,
        "heading_change_per_100_iterations_deg": turn * per100,
        "speed_m_per_s": net / float(time[-1] - time[0]) if time[-1] > time[0] else 0.0,
    }
