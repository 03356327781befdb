"""Windowing a trajectory into tapped-delay samples, as MATLAB's `preparets` does.

Each sample holds, per servo, the current angle and `delays` past angles (newest first);
its target is the next angle of every servo (thesis §4.2, "Network Training").
"""

from __future__ import annotations

import numpy as np


def tapped_delay_samples(trajectory: np.ndarray, delays: int) -> tuple[np.ndarray, np.ndarray]:
    """Return inputs (samples, servos, delays+1) and targets (samples, servos).

    Sample i looks at steps t = delays + i: taps θ(t), θ(t-1), ..., θ(t-delays) in, θ(t+1) out.
    """
    steps, _ = trajectory.shape
    count = steps - delays - 1
    if count < 1:
        raise ValueError(f"a trajectory of {steps} steps is too short for {delays} delays")
    taps = np.stack(
        [trajectory[delays - k : delays - k + count] for k in range(delays + 1)], axis=-1
    )
    targets = trajectory[delays + 1 : delays + 1 + count]
    return taps, targets
