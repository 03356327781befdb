"""The FTDNN as a torch module, for training (see ftdnn.py for the network itself)."""

from __future__ import annotations

import numpy as np
import torch
from torch import nn

from selfrep_cli.brain.ftdnn import FtdnnTopology


class FocusedTDNN(nn.Module):
    """tanh hidden layer, linear output; input is the flattened (servo, tap) window."""

    def __init__(self, topology: FtdnnTopology) -> None:
        super().__init__()
        self.topology = topology
        self.hidden = nn.Linear(topology.inputs, topology.hidden)
        self.output = nn.Linear(topology.hidden, topology.servos)

    def forward(self, taps: torch.Tensor) -> torch.Tensor:
        return self.output(torch.tanh(self.hidden(taps.flatten(start_dim=-2))))

    def weights(self) -> dict[str, np.ndarray]:
        return {
            "W1": self.hidden.weight.detach().cpu().numpy().astype(float),
            "b1": self.hidden.bias.detach().cpu().numpy().astype(float),
            "W2": self.output.weight.detach().cpu().numpy().astype(float),
            "b2": self.output.bias.detach().cpu().numpy().astype(float),
        }

    def load_weights(self, weights: dict[str, np.ndarray]) -> None:
        dtype = self.hidden.weight.dtype
        with torch.no_grad():
            self.hidden.weight.copy_(torch.as_tensor(weights["W1"], dtype=dtype))
            self.hidden.bias.copy_(torch.as_tensor(weights["b1"], dtype=dtype))
            self.output.weight.copy_(torch.as_tensor(weights["W2"], dtype=dtype))
            self.output.bias.copy_(torch.as_tensor(weights["b2"], dtype=dtype))
