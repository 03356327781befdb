"""The controller loop of the thesis's "robot server" (§4.2), as a brain instance.

Every control tick the brain (numpy forward pass) computes the next target of every
servo from its tapped delay line. The targets are then dispatched to the servos one at a
time in a chosen order, with a lag between consecutive servos, and each servo's target is
interpolated per physics step from its previous value to the new one over one tick.
Holding targets instead makes the joints move in bursts (DESIGN.md).

The controller never touches the simulator: `control(step, joint_angles)` takes what the
sensors read and returns the targets, so the same brain runs in any world.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from selfrep_cli.errors import UserError

FEEDBACK = ("commanded", "measured")


@dataclass(frozen=True)
class DispatchPlan:
    """Servo `order[r]` receives each new target r·lag ticks after the first one."""

    order: tuple[int, ...]
    lag_ticks: float

    def delays(self, servos: int) -> np.ndarray:
        """Delay of each servo's dispatch, in ticks."""
        if sorted(self.order) != list(range(servos)):
            raise UserError(f"dispatch order {list(self.order)} must list servos 0..{servos - 1}")
        delays = np.empty(servos)
        for rank, servo in enumerate(self.order):
            delays[servo] = rank * self.lag_ticks
        return delays


class CpgController:
    """A trained brain run closed loop, its outputs dispatched to the servos.

    `feedback="commanded"` feeds the brain its own previous outputs (its delay line is its
    state, as in the training free run); `"measured"` feeds it the joint angles read at
    each tick, so the body's tracking error enters the loop.
    """

    def __init__(
        self,
        brain: Callable[[np.ndarray], np.ndarray],
        seed_window: np.ndarray,
        plan: DispatchPlan,
        tick_steps: int,
        feedback: str = "commanded",
    ) -> None:
        if feedback not in FEEDBACK:
            raise UserError(f"controller.feedback must be one of {', '.join(FEEDBACK)}")
        if tick_steps < 1:
            raise UserError("a control tick must last at least one physics step")
        self.brain = brain
        self.taps = seed_window.shape[0]
        self.servos = seed_window.shape[1]
        self.delay_steps = plan.delays(self.servos) * tick_steps
        self.tick_steps = tick_steps
        self.feedback = feedback
        # history[m] is the brain's output for tick m − (taps − 1); the seed fills ticks ≤ 0.
        self.history: list[np.ndarray] = [row.copy() for row in seed_window]
        self.measured: list[np.ndarray] = [row.copy() for row in seed_window]
        self.ticks = 0
        self._columns = np.arange(self.servos)

    def _tick(self, joint_angles: np.ndarray) -> None:
        source = self.history
        if self.feedback == "measured":
            if self.ticks > 0:
                self.measured.append(np.asarray(joint_angles, dtype=float).copy())
            source = self.measured
        window = np.stack(source[-self.taps :])[::-1].T
        self.history.append(self.brain(window))
        self.ticks += 1

    def targets(self, step: int) -> np.ndarray:
        """Interpolated target of every servo at physics step `step`."""
        u = (step - self.delay_steps) / self.tick_steps
        j = np.floor(u)
        frac = u - j
        offset = self.taps - 1
        last = len(self.history) - 1
        a_idx = np.clip(j.astype(int) + offset, 0, last)
        b_idx = np.clip(a_idx + 1, 0, last)
        a = np.array([self.history[i][s] for i, s in zip(a_idx, self._columns, strict=True)])
        b = np.array([self.history[i][s] for i, s in zip(b_idx, self._columns, strict=True)])
        return a + (b - a) * frac

    def control(self, step: int, joint_angles: np.ndarray) -> np.ndarray:
        """Sense → brain (on tick boundaries) → the servo targets for this physics step."""
        if step % self.tick_steps == 0:
            self._tick(joint_angles)
        return self.targets(step)
