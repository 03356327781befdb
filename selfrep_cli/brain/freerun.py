"""Closed-loop free run: the network's outputs become its next inputs (thesis §3.3, §5.2)."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np


def free_run(
    brain: Callable[[np.ndarray], np.ndarray], seed_window: np.ndarray, steps: int
) -> np.ndarray:
    """Run `brain` closed loop for `steps` steps from the first `delays + 1` samples.

    `seed_window` is (delays+1, servos) in time order; `brain` maps taps (servos,
    delays+1), newest first, to the next angles. Returns (steps, servos), seed included.
    Nothing is clipped: whether the run stays inside the servo range is for the caller
    to measure.
    """
    taps_len, servos = seed_window.shape
    if steps < taps_len:
        raise ValueError(f"{steps} steps cannot hold a seed window of {taps_len}")
    out = np.empty((steps, servos))
    out[:taps_len] = seed_window
    for t in range(taps_len - 1, steps - 1):
        out[t + 1] = brain(out[t - taps_len + 1 : t + 1][::-1].T)
    return out
