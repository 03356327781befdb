"""The controller loop of the thesis's "robot server" (§4.2), as a brain instance.

Every control tick the brain (numpy forward pass) computes the next target of every
servo from its tapped delay line. The targets are then dispatched to the servos one at a
time in a chosen order, with a lag between consecutive servos, and each servo's target is
interpolated per physics step from its previous value to the new one over one tick.
Holding targets instead makes the joints move in bursts (docs/physics.md).

The controller never touches the simulator: `control(step, sense)` calls `sense()` for
what the sensors read, when it needs it, and returns the targets, so the same brain runs
in any world.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from enum import StrEnum

import numpy as np

from selfrep_cli.brain import Brain
from selfrep_cli.errors import UserError


class Feedback(StrEnum):
    """What the brain's delay line is fed: its own outputs, or the joint angles read."""

    commanded = "commanded"
    measured = "measured"


@dataclass(frozen=True)
class ControllerSettings:
    """The robot server's loop (`controller.*`): every job that drives a body reads it."""

    # Seconds per iteration (one control tick of the robot server).
    tick: float = 0.1
    feedback: Feedback = Feedback.commanded
    # Dispatch lag between consecutive servos, as a fraction of the wave's period;
    # null = 1 / servos, the lag that makes forward and backward mirror images (for two
    # servos, which are mirror images at any lag, the thesis's quarter period).
    lag_periods: float | None = None

    def tick_steps(self, dt: float) -> int:
        return round(self.tick / dt)

    def validate(self, dt: float) -> None:
        if self.tick_steps(dt) < 1:
            raise UserError(f"controller.tick must be at least one physics step ({dt:.4g} s)")
        if self.lag_periods is not None and not 0 <= self.lag_periods <= 1:
            raise UserError(f"controller.lag_periods must be in [0, 1], got {self.lag_periods}")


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
        feedback: Feedback = Feedback.commanded,
    ) -> None:
        if tick_steps < 1:
            raise UserError("a control tick must last at least one physics step")
        self.brain = brain
        self.taps = seed_window.shape[0]
        self.servos = seed_window.shape[1]
        self.delay_steps = plan.delays(self.servos) * tick_steps
        self.tick_steps = tick_steps
        self.feedback = Feedback(feedback)
        # history[m] is the brain's output for tick m − (taps − 1); the seed fills ticks ≤ 0.
        self.history: list[list[float]] = [row.tolist() for row in seed_window]
        self.measured: list[list[float]] = [row.tolist() for row in seed_window]
        self.ticks = 0
        self._delay_steps = self.delay_steps.tolist()

    def _tick(self, joint_angles: Sequence[float]) -> None:
        source = self.history
        if self.feedback == Feedback.measured:
            if self.ticks > 0:
                self.measured.append(list(joint_angles))
            source = self.measured
        window = np.array(source[-self.taps :])[::-1].T
        self.history.append(self.brain(window).tolist())
        self.ticks += 1

    def targets(self, step: int) -> list[float]:
        """Interpolated target of every servo at physics step `step` (plain floats: this
        runs every physics step)."""
        history, offset, last = self.history, self.taps - 1, len(self.history) - 1
        tick = self.tick_steps
        out = []
        for servo, delay in enumerate(self._delay_steps):
            u = (step - delay) / tick
            j = math.floor(u)
            k = j + offset
            if k < 0:  # not yet dispatched: hold the first value, no ramp
                out.append(history[0][servo])
            elif k >= last:  # the newest value, until the next tick's arrives
                out.append(history[last][servo])
            else:
                a = history[k][servo]
                out.append(a + (history[k + 1][servo] - a) * (u - j))
        return out

    def control(self, step: int, sense: Callable[[], Sequence[float]]) -> list[float]:
        """Sense → brain (on tick boundaries) → the servo targets for this physics step.

        `sense()` reads the joint angles; it is called only when the brain uses them (on a
        tick, with measured feedback), so commanded feedback costs no sensor read.
        """
        if step % self.tick_steps == 0:
            self._tick(sense() if self.feedback == Feedback.measured else ())
        return self.targets(step)


def gait_controller(
    brain: Brain,
    order: tuple[int, ...],
    lag_periods: float,
    tick_steps: int,
    feedback: Feedback = Feedback.commanded,
    seed: np.ndarray | None = None,
) -> CpgController:
    """The one way a brain becomes a running gait: dispatched in `order`, each servo
    `lag_periods` of the brain's wave period after the one before, its delay line seeded
    with `seed` (the first samples of its noise-free training wave if none fits)."""
    dispatch = DispatchPlan(order, lag_periods * brain.period_ticks())
    window = brain.seed_window()
    if seed is not None and seed.shape == window.shape:
        window = seed
    return CpgController(brain.numpy_brain(), window, dispatch, tick_steps, feedback)
