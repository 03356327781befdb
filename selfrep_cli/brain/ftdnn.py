"""The focused time-delay neural network (thesis §3.3, fig. 3.11).

A two-layer feedforward network with a tapped delay line on its input: per servo the
current angle and `delays` past angles go in, the next target angle of every servo comes
out. With `delays = 0` it is the plain MLP the thesis compares against.

Two forms of one network: `FocusedTDNN` (torch, for training, in ftdnn_torch.py) works
on scaled values; `NumpyFtdnn` here (for control loops, called every control step) takes
and returns radians with the scaling folded into its weights, because a tiny torch call
costs more than a physics step. Running a genome never imports torch.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from selfrep_cli.brain.scaling import MinMaxScaling
from selfrep_cli.errors import UserError

MAX_SERVOS, MAX_DELAYS, MAX_HIDDEN = 64, 1000, 10_000


@dataclass(frozen=True)
class FtdnnTopology:
    servos: int
    delays: int = 2
    hidden: int = 5

    def validate(self) -> None:
        # The upper bounds keep a typo from asking for gigabytes of weights; the thesis's
        # network is 2 delays and 5 hidden units per servo.
        if not 1 <= self.servos <= MAX_SERVOS:
            raise UserError(f"brain servos must be 1 to {MAX_SERVOS}, got {self.servos}")
        if not 0 <= self.delays <= MAX_DELAYS:
            raise UserError(f"brain.delays must be 0 to {MAX_DELAYS}, got {self.delays}")
        if not 1 <= self.hidden <= MAX_HIDDEN:
            raise UserError(f"brain.hidden must be 1 to {MAX_HIDDEN}, got {self.hidden}")

    @property
    def inputs(self) -> int:
        return self.servos * (self.delays + 1)

    @property
    def weight_count(self) -> int:
        """W1, b1, W2, b2: what Levenberg–Marquardt's weights × weights matrix is built on."""
        return self.hidden * (self.inputs + 1) + self.servos * (self.hidden + 1)

    def as_dict(self) -> dict[str, int]:
        return asdict(self)


class NumpyFtdnn:
    """The same network in numpy, in radians: taps (servos, delays+1) → next angles."""

    def __init__(
        self, topology: FtdnnTopology, weights: dict[str, np.ndarray], scaling: MinMaxScaling
    ) -> None:
        self.topology = topology
        taps = topology.delays + 1
        gain_in = np.repeat(scaling.gain, taps)
        offset_in = np.repeat(scaling.offset, taps)
        w1 = np.asarray(weights["W1"], dtype=float)
        w2 = np.asarray(weights["W2"], dtype=float)
        # Fold s = gain·(x − offset) − 1 into layer 1 and its inverse into layer 2.
        self._w1 = w1 * gain_in
        self._b1 = np.asarray(weights["b1"], dtype=float) - w1 @ (gain_in * offset_in + 1.0)
        self._w2 = w2 / scaling.gain[:, None]
        self._b2 = (np.asarray(weights["b2"], dtype=float) + 1.0) / scaling.gain + scaling.offset

    def __call__(self, taps: np.ndarray) -> np.ndarray:
        return self._w2 @ np.tanh(self._w1 @ taps.reshape(-1) + self._b1) + self._b2
