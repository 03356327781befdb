"""The layered recurrent network as a torch module, for training (see lrn.py)."""

from __future__ import annotations

import numpy as np
import torch
from torch import nn

from selfrep_cli.brain.lrn import LrnTopology


class LayeredRecurrent(nn.Module):
    """Maps a whole sequence (T, servos) of inputs to the sequence of next-step outputs."""

    def __init__(self, topology: LrnTopology) -> None:
        super().__init__()
        self.topology = topology
        self.input = nn.Linear(topology.servos, topology.hidden)
        self.recurrent = nn.Linear(topology.hidden, topology.hidden, bias=False)
        self.output = nn.Linear(topology.hidden, topology.servos)

    def forward(self, sequence: torch.Tensor) -> torch.Tensor:
        drive = self.input(sequence)
        w_rec_t = self.recurrent.weight.T
        h = torch.zeros(self.topology.hidden, dtype=sequence.dtype)
        states = []
        for t in range(sequence.shape[0]):
            h = torch.tanh(drive[t] + h @ w_rec_t)
            states.append(h)
        return self.output(torch.stack(states))

    def jacobian(self, theta: torch.Tensor, sequence: torch.Tensor) -> torch.Tensor:
        """d(outputs)/d(parameters), (T·servos, P), by forward sensitivities (RTRL).

        torch.func.jacfwd gives the same matrix (the tests check it) but pushes every
        parameter's tangent through a Python loop over the sequence: about 20× slower,
        which made trainbr on the LRN the slowest part of compare-lrn-mlp. `theta` is the
        flat parameter vector in `named_parameters()` order.
        """
        n, hid = self.topology.servos, self.topology.hidden
        sizes = [hid * n, hid, hid * hid, n * hid, n]
        w_in, b_in, w_rec, w_out, _b_out = torch.split(theta, sizes)
        w_in, w_rec, w_out = w_in.view(hid, n), w_rec.view(hid, hid), w_out.view(n, hid)
        p = theta.numel()
        o_in, o_b, o_rec, o_out, o_c = np.cumsum([0, *sizes])[:-1].tolist()
        steps, dtype = sequence.shape[0], theta.dtype
        # Forward pass first, then the sensitivities, as batched as the recursion allows.
        drive = sequence @ w_in.T + b_in
        hs = torch.zeros(steps + 1, hid, dtype=dtype)
        for t in range(steps):
            hs[t + 1] = torch.tanh(drive[t] + w_rec @ hs[t])
        eye_h, eye_n = torch.eye(hid, dtype=dtype), torch.eye(n, dtype=dtype)
        direct = torch.zeros(steps, hid, p, dtype=dtype)
        direct[:, :, o_in : o_in + hid * n] = torch.einsum("ij,tk->tijk", eye_h, sequence).reshape(
            steps, hid, hid * n
        )
        direct[:, :, o_b : o_b + hid] = eye_h
        direct[:, :, o_rec : o_rec + hid * hid] = torch.einsum(
            "ij,tk->tijk", eye_h, hs[:-1]
        ).reshape(steps, hid, hid * hid)
        gain = 1 - hs[1:] ** 2
        sens = torch.zeros(steps, hid, p, dtype=dtype)
        previous = torch.zeros(hid, p, dtype=dtype)
        for t in range(steps):
            previous = gain[t][:, None] * (direct[t] + w_rec @ previous)
            sens[t] = previous
        out = torch.einsum("ij,tjp->tip", w_out, sens)
        out[:, :, o_out : o_out + n * hid] += torch.einsum("ij,tk->tijk", eye_n, hs[1:]).reshape(
            steps, n, n * hid
        )
        out[:, :, o_c : o_c + n] += eye_n
        return out.reshape(steps * n, p)

    def weights(self) -> dict[str, np.ndarray]:
        return {
            "W_in": self.input.weight.detach().numpy().astype(float),
            "b_in": self.input.bias.detach().numpy().astype(float),
            "W_rec": self.recurrent.weight.detach().numpy().astype(float),
            "W_out": self.output.weight.detach().numpy().astype(float),
            "b_out": self.output.bias.detach().numpy().astype(float),
        }

    def load_weights(self, weights: dict[str, np.ndarray]) -> None:
        dtype = self.input.weight.dtype
        with torch.no_grad():
            self.input.weight.copy_(torch.as_tensor(weights["W_in"], dtype=dtype))
            self.input.bias.copy_(torch.as_tensor(weights["b_in"], dtype=dtype))
            self.recurrent.weight.copy_(torch.as_tensor(weights["W_rec"], dtype=dtype))
            self.output.weight.copy_(torch.as_tensor(weights["W_out"], dtype=dtype))
            self.output.bias.copy_(torch.as_tensor(weights["b_out"], dtype=dtype))
