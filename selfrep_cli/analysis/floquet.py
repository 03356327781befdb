"""Why a wave holds or not: the closed loop's limit cycle and fixed points as a linear
system (thesis §5.4 proposes viewing the controller as one, eq. 5.2).

The FTDNN run closed loop is a map on its delay line: s = (x_t, x_{t−1}, …) ↦ (f(s), x_t, …).
For a cycle of period P, the Floquet multipliers are the eigenvalues of the P-step return
map's Jacobian at a point of the cycle, by automatic differentiation (torch.func.jacrev
through P steps). A cycle the map rotates along has one multiplier along the cycle itself, the
phase (1 for an exact cycle; near 1 when the period is not a whole number of steps and the
cycle is an invariant circle); the cycle attracts when every other multiplier lies inside
the unit circle. At a fixed point the
eigenvalues of the one-step Jacobian say whether it attracts.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from selfrep_cli.brain import Genome
from selfrep_cli.brain.freerun import free_run
from selfrep_cli.signals.oscillation import measure_oscillation

# A state back within this share of the amplitude after one period closes the cycle.
CLOSURE_TOLERANCE = 0.1


@dataclass(frozen=True)
class Stability:
    kind: str  # "cycle", "no closed cycle", "fixed point" or "diverged"
    period_steps: int | None
    closure_error: float | None  # how far the state is from itself after one period (rad)
    multipliers: list[complex]  # largest modulus first
    phase: complex | None  # the multiplier along the cycle (None at a fixed point)

    @property
    def largest_other(self) -> float | None:
        rest = list(self.multipliers)
        if self.phase is not None:
            rest.remove(self.phase)
        return max((abs(m) for m in rest), default=None)

    @property
    def verdict(self) -> str:
        """attracting when every multiplier but the phase one is inside the unit circle."""
        if self.kind in ("no closed cycle", "diverged"):
            return self.kind
        other = self.largest_other
        if other is None or other < 1 - 1e-6:
            return "attracting"
        return "repelling" if other > 1 + 1e-6 else "neutral"

    def to_dict(self) -> dict[str, object]:
        return {
            "kind": self.kind,
            "period_steps": self.period_steps,
            "closure_error_rad": self.closure_error,
            "multiplier_moduli": [float(abs(m)) for m in self.multipliers],
            "phase_multiplier_modulus": None if self.phase is None else float(abs(self.phase)),
            "largest_other_modulus": self.largest_other,
            "verdict": self.verdict,
        }


def step_map(genome: Genome):
    """The closed loop as a torch function of the delay-line state (servos × taps, newest
    tap first per servo), in radians: what `free_run` iterates."""
    import torch

    if genome.kind == "lrn":
        raise ValueError("the layered recurrent network's state is its hidden layer, not taps")
    brain = genome.numpy_brain()
    w1, b1 = torch.as_tensor(brain._w1), torch.as_tensor(brain._b1)
    w2, b2 = torch.as_tensor(brain._w2), torch.as_tensor(brain._b2)
    servos, taps = genome.topology.servos, genome.topology.delays + 1

    def f(state: torch.Tensor) -> torch.Tensor:
        window = state.reshape(servos, taps)
        nxt = w2 @ torch.tanh(w1 @ window.reshape(-1) + b1) + b2
        return torch.cat([nxt[:, None], window[:, :-1]], dim=1).reshape(-1)

    return f


def return_map_jacobian(f: Callable, state: np.ndarray, period: int) -> np.ndarray:
    """The Jacobian of f applied `period` times, at `state`, by automatic differentiation."""
    import torch
    from torch.func import jacrev

    def composed(s):
        for _ in range(period):
            s = f(s)
        return s

    start = torch.as_tensor(np.ascontiguousarray(state), dtype=torch.float64)
    return jacrev(composed)(start).detach().numpy()


def return_map_multipliers(f: Callable, state: np.ndarray, period: int) -> np.ndarray:
    """Eigenvalues of the `period`-step return map's Jacobian at `state`."""
    return np.linalg.eigvals(return_map_jacobian(f, state, period))


def phase_multiplier(jacobian: np.ndarray, tangent: np.ndarray) -> tuple[complex, list[complex]]:
    """The multiplier whose eigenvector lies along the cycle (`tangent`, the direction the
    state moves in), and all multipliers, largest modulus first. For a cycle whose period
    is not a whole number of steps that multiplier is not exactly 1, so it is found by its
    direction, not its value."""
    values, vectors = np.linalg.eig(jacobian)
    unit = tangent / (np.linalg.norm(tangent) or 1.0)
    alignment = [abs(np.vdot(v / np.linalg.norm(v), unit)) for v in vectors.T]
    phase = complex(values[int(np.argmax(alignment))])
    return phase, sorted((complex(v) for v in values), key=abs, reverse=True)


def _state(window: np.ndarray) -> np.ndarray:
    """A free-run window (taps, servos), oldest first, as the map's state."""
    return np.ascontiguousarray(window[::-1].T).reshape(-1)


def cycle_stability(genome: Genome, seed_window: np.ndarray, steps: int = 3000) -> Stability:
    """The attractor the free run from `seed_window` ends on: its period, closure and
    Floquet multipliers (or, when it settles, its fixed point's eigenvalues). A run that
    does not come back to itself after its period (quasi-periodic or chaotic) is reported
    as such: its multipliers are not those of a return map."""
    taps = genome.topology.delays + 1
    run = free_run(genome.numpy_brain(), seed_window, steps)
    report = measure_oscillation(run[steps // 2 :], servo_limit=genome.servo_limit)
    if report.verdict == "diverged":
        return Stability("diverged", None, None, [], None)
    if report.period is None:  # settled: the fixed point it settled on
        return fixed_point_stability(genome, run[-taps:])
    amplitude = max(report.amplitude_late)

    def closure_at(p: int) -> float:
        return float(np.max(np.abs(run[-taps:] - run[-(p + taps) : -p])))

    # The dominant period, and the trained wave's own (the mixture's is 240 steps while its
    # spectrum peaks at the fast part): the shortest that closes, else the closest.
    candidates = sorted({round(genome.period_ticks()), max(1, round(report.period))})
    closing = [p for p in candidates if closure_at(p) <= CLOSURE_TOLERANCE * amplitude + 1e-9]
    period = closing[0] if closing else min(candidates, key=closure_at)
    start = run[-(period + taps) : -period]
    closure = closure_at(period)
    jacobian = return_map_jacobian(step_map(genome), _state(start), period)
    before = run[-(period + taps) - 1 : -period - 1]
    after = run[-(period + taps) + 1 : -period + 1]
    phase, multipliers = phase_multiplier(jacobian, _state(after) - _state(before))
    closed = closure <= CLOSURE_TOLERANCE * amplitude + 1e-9
    return Stability("cycle" if closed else "no closed cycle", period, closure, multipliers, phase)


def fixed_point_stability(genome: Genome, window: np.ndarray) -> Stability:
    """Eigenvalues of the one-step Jacobian at the fixed point near `window`."""
    import torch
    from torch.func import jacrev

    f = step_map(genome)
    state = torch.as_tensor(_state(window), dtype=torch.float64)
    for _ in range(50):  # the fixed point of the whole state map, by Newton's method
        residual = f(state) - state
        jac = jacrev(f)(state) - torch.eye(len(state), dtype=torch.float64)
        state = state - torch.linalg.lstsq(jac, residual[:, None]).solution[:, 0]
    eig = np.linalg.eigvals(jacrev(f)(state).detach().numpy())
    multipliers = sorted((complex(v) for v in eig), key=abs, reverse=True)
    return Stability("fixed point", None, None, multipliers, None)
