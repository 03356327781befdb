"""Per-servo scaling to [-1, 1], as MATLAB's `mapminmax` does for inputs and targets."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class MinMaxScaling:
    """Maps each servo's [lo, hi] onto [-1, 1].

    Every tap of a servo shares that servo's range, so the same map serves inputs and
    targets and a closed loop can feed outputs straight back. A servo whose training
    signal is constant (a pulse) has lo == hi; as in `mapminmax`, it keeps unit gain.
    """

    lo: np.ndarray
    hi: np.ndarray

    @classmethod
    def fit(cls, trajectory: np.ndarray) -> MinMaxScaling:
        return cls(lo=trajectory.min(axis=0).astype(float), hi=trajectory.max(axis=0).astype(float))

    @property
    def gain(self) -> np.ndarray:
        span = self.hi - self.lo
        return np.where(span > 0, 2.0 / np.where(span > 0, span, 1.0), 1.0)

    @property
    def offset(self) -> np.ndarray:
        """x maps to gain·(x − offset) − 1; for a constant servo that is x − lo."""
        span = self.hi - self.lo
        return np.where(span > 0, self.lo, self.lo - 1.0)

    def scale(self, x: np.ndarray, servo_axis: int = -1) -> np.ndarray:
        shape = [1] * x.ndim
        shape[servo_axis] = -1
        return self.gain.reshape(shape) * (x - self.offset.reshape(shape)) - 1.0

    def unscale(self, s: np.ndarray) -> np.ndarray:
        return (s + 1.0) / self.gain + self.offset
