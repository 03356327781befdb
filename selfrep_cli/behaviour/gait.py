"""The gait: which brain runs each manoeuvre, in which dispatch order, and the one running.

A `Repertoire` says, per manoeuvre, which brain runs in which order: a rollout's organism
knows one manoeuvre, a replicating one all four, built from its genome for its current body
(`repertoire`). The `Gait` runs one of them through a `CpgController` (a travelling wave
from the dispatch order, each servo a lag after the one before) and is where the running
controller lives; the name of the manoeuvre lives in the organism's memory, nowhere else.

When the gait changes (a new manoeuvre, or a new brain after a dock or a split) the
targets blend from the last ones commanded to the new controller's over `blend_steps`
(smoothstep): a new joint ramps in from its docking angle, and no joint's target jumps by
the phase difference between the old dispatch and the new one.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from selfrep_cli.behaviour.controller import CpgController, Feedback, gait_controller
from selfrep_cli.behaviour.manoeuvres import manoeuvre_plan, mirror_lag_periods, turn_plan
from selfrep_cli.brain import Brain, GenomeLibrary

HOLD = "hold"  # no manoeuvre: the servos keep their last targets
WALKS = ("forward", "backward")  # gaits whose delay line carries over a change of body


@dataclass(frozen=True)
class Move:
    """How one manoeuvre runs: its brain, its dispatch order, the lag between servos."""

    brain: Brain
    order: tuple[int, ...]
    lag_periods: float


Repertoire = dict[str, Move]


def repertoire(library: GenomeLibrary, servos: int, lag_periods: float | None) -> Repertoire:
    """Forward, backward and both turns of a body of `servos` servos, from a genome.

    Backward runs the forward brain with the backward order. Turns use the order their
    network was evolved under (`turn_plan`: forward's, or the thesis's 2 → 1 → 3 on 3
    servos); their brain's head sub-network holds the bend.
    """
    brains = library.brains(servos)
    lag = mirror_lag_periods(servos, lag_periods)
    forward = manoeuvre_plan("forward", servos).order
    turn = turn_plan(servos, library.turn_order(servos)).order
    return {
        "forward": Move(brains["forward"], forward, lag),
        "backward": Move(brains["forward"], manoeuvre_plan("backward", servos).order, lag),
        "anticlockwise": Move(brains["anticlockwise"], turn, lag),
        "clockwise": Move(brains["clockwise"], turn, lag),
    }


def _smoothstep(u: float) -> float:
    u = 0.0 if u < 0 else 1.0 if u > 1 else u
    return u * u * (3 - 2 * u)


# How a change of body places the old servos' values on the new body's servos.
ServoMap = Callable[[list[float]], list[float]]


@dataclass
class Gait:
    """The running controller of one organism, and the targets it last commanded."""

    moves: Repertoire
    servos: int
    tick_steps: int = 24
    blend_steps: int = 0
    feedback: Feedback = Feedback.commanded
    limits: tuple[float, float] = (-0.5, 0.5)  # the servos' range (rad)
    move: Move | None = None  # the one running; None: holding
    controller: CpgController | None = None
    started: int = 0  # world step at which the controller started
    last_targets: list[float] = field(default_factory=list)
    blend_from: list[float] = field(default_factory=list)
    blend_start: int = -(10**9)

    def __post_init__(self) -> None:
        if not self.last_targets:
            self.last_targets = [0.0] * self.servos

    def follow(self, manoeuvre: str, now: int) -> None:
        """Run `manoeuvre` from world step `now` (a no-op if it is the one running)."""
        move = None if manoeuvre == HOLD else self.moves[manoeuvre]
        if move is self.move and (move is None or self.controller is not None):
            return
        self._start(move, now)

    def _start(self, move: Move | None, now: int, seed: np.ndarray | None = None) -> None:
        self.move = move
        self.blend_from, self.blend_start = list(self.last_targets), now
        if move is None:
            self.controller = None
            return
        self.controller = gait_controller(
            move.brain, move.order, move.lag_periods, self.tick_steps, self.feedback, seed
        )
        self.started = now

    def history(self) -> np.ndarray | None:
        """The brain's delay line (taps, servos), oldest first, if a gait is running."""
        if self.controller is None:
            return None
        return np.array(self.controller.history[-self.controller.taps :])

    def regrow(
        self,
        moves: Repertoire,
        servos: int,
        now: int,
        maps: tuple[ServoMap, ServoMap],
        walking: bool,
        manoeuvre: str,
    ) -> None:
        """A new body (docked or split) and its moves. A walking gait's delay line carries
        on: each existing servo keeps its history (`maps[1]` places the old servos' values
        on the new body's servos), and the targets blend from the old ones (`maps[0]`: a new
        joint starts at its docking angle). After a turn, the walk starts from its own
        seed, since a turn's held servo has no walking history."""
        targets_map, history_map = maps
        carried = self.history() if walking else None
        self.moves, self.servos = moves, servos
        self.last_targets = targets_map(list(self.last_targets))
        seed = None if carried is None else np.array([history_map(list(r)) for r in carried])
        self._start(None if manoeuvre == HOLD else moves[manoeuvre], now, seed)

    def wants_joints(self, step: int) -> bool:
        """Measured feedback reads the joints on each of the controller's ticks."""
        return (
            self.feedback == Feedback.measured
            and self.controller is not None
            and (step - self.started) % self.tick_steps == 0
        )

    def targets(self, step: int, joint_angles: Sequence[float] | None) -> list[float]:
        """This step's servo targets, clipped to the servos' range, and kept as the last."""
        if self.controller is None:
            new = self.blend_from or self.last_targets
        else:
            new = list(self.controller.control(step - self.started, lambda: joint_angles))
        u = (step - self.blend_start) / self.blend_steps if self.blend_steps else 1.0
        if u < 1.0 and len(self.blend_from) == len(new):
            w = _smoothstep(u)
            new = [a + (b - a) * w for a, b in zip(self.blend_from, new, strict=True)]
        lo, hi = self.limits
        self.last_targets = [lo if t < lo else hi if t > hi else t for t in new]
        return self.last_targets
