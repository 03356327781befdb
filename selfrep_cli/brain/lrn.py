"""The layered recurrent network the thesis compares against (§5.2, fig. 5.3).

MATLAB's `layrecnet` with one hidden layer of tanh units whose outputs come back to it one
step later (Elman context): h(t) = tanh(W_in·x(t) + W_rec·h(t−1) + b), y(t) = W_out·h(t) + c.
The input is the current angle of every servo (no tapped delays); its memory is h.
As with the FTDNN, the torch form (lrn_torch.py) trains on scaled values and the numpy form
here runs in radians, one step per call, keeping its hidden state.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from selfrep_cli.brain.scaling import MinMaxScaling
from selfrep_cli.errors import UserError


@dataclass(frozen=True)
class LrnTopology:
    servos: int
    hidden: int = 8
    # For the common free-run and controller code: the brain sees one sample (no taps).
    delays: int = 0

    def validate(self) -> None:
        if self.servos < 1:
            raise UserError(f"brain servos must be at least 1, got {self.servos}")
        if self.hidden < 1:
            raise UserError(f"lrn hidden must be at least 1, got {self.hidden}")
        if self.delays != 0:
            raise UserError("the layered recurrent network takes no tapped delays")

    def as_dict(self) -> dict[str, int]:
        return asdict(self)


def lrn_weight_shapes(topology: LrnTopology) -> dict[str, tuple[int, ...]]:
    n, h = topology.servos, topology.hidden
    return {"W_in": (h, n), "b_in": (h,), "W_rec": (h, h), "W_out": (n, h), "b_out": (n,)}


class NumpyLrn:
    """One step per call, in radians: taps (servos, 1) → next angles; keeps h between calls."""

    def __init__(
        self, topology: LrnTopology, weights: dict[str, np.ndarray], scaling: MinMaxScaling
    ) -> None:
        self.topology = topology
        self.scaling = scaling
        self._w_in = np.asarray(weights["W_in"], dtype=float)
        self._b_in = np.asarray(weights["b_in"], dtype=float)
        self._w_rec = np.asarray(weights["W_rec"], dtype=float)
        self._w_out = np.asarray(weights["W_out"], dtype=float)
        self._b_out = np.asarray(weights["b_out"], dtype=float)
        self.state = np.zeros(topology.hidden)

    def reset(self) -> None:
        self.state = np.zeros(self.topology.hidden)

    def __call__(self, taps: np.ndarray) -> np.ndarray:
        x = self.scaling.scale(
            np.asarray(taps, dtype=float).reshape(self.topology.servos, -1)[:, 0]
        )
        self.state = np.tanh(self._w_in @ x + self._b_in + self._w_rec @ self.state)
        return self.scaling.unscale(self._w_out @ self.state + self._b_out)
