"""An organism: one brain instance, acting only through `control(step, percept)`.

It drives its servos every physics step from a `CpgController` running the brain of its
current manoeuvre, dispatched as `manoeuvre` dispatches (a travelling wave from the
dispatch order, each servo a lag after the one before). Its `Repertoire` says, per
manoeuvre, which brain runs in which order: a rollout's organism knows one manoeuvre,
a replicating one all four, built from its genome for its current body (`repertoire`).

A replicating organism also carries a pure policy and its memory: when a snapshot comes
in (it asks for one with `wants`), the policy decides, and the organism runs the gait the
decision names. It never touches the simulator: the scene reads what it asks for and
applies the targets it returns, so the same organism runs in any world.

When the gait changes (a new manoeuvre, or a new brain after a dock or a split) the
targets blend from the last ones commanded to the new controller's over `blend_steps`
(smoothstep): a new joint ramps in from its docking angle, and no joint's target jumps
by the phase difference between the old dispatch and the new one.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from selfrep_cli.behaviour.controller import CpgController, Feedback, gait_controller
from selfrep_cli.behaviour.manoeuvres import manoeuvre_plan, mirror_lag_periods
from selfrep_cli.behaviour.percept import NOTHING, Percept, Wants
from selfrep_cli.behaviour.policy import Decision, Memory, ReplicationPolicy, State
from selfrep_cli.body import BuiltBody
from selfrep_cli.brain import Brain, GenomeLibrary


@dataclass(frozen=True)
class Move:
    """How one manoeuvre runs: its brain, its dispatch order, the lag between servos."""

    brain: Brain
    order: tuple[int, ...]
    lag_periods: float


Repertoire = dict[str, Move]


def repertoire(library: GenomeLibrary, servos: int, lag_periods: float | None) -> Repertoire:
    """Forward, backward and both turns of a body of `servos` servos, from a genome.

    Backward runs the forward brain with the backward order. Turns at any length use the
    forward order (for 3 servos the thesis's turn order 2 → 1 → 3 gives the unpulsed
    servos the same phases as forward's 1 → 3 → 2); their brain's head sub-network holds
    the bend.
    """
    brains = library.brains(servos)
    lag = mirror_lag_periods(servos, lag_periods)
    forward = manoeuvre_plan("forward", servos).order
    return {
        "forward": Move(brains["forward"], forward, lag),
        "backward": Move(brains["forward"], manoeuvre_plan("backward", servos).order, lag),
        "anticlockwise": Move(brains["anticlockwise"], forward, lag),
        "clockwise": Move(brains["clockwise"], forward, lag),
    }


def _smoothstep(u: float) -> float:
    u = 0.0 if u < 0 else 1.0 if u > 1 else u
    return u * u * (3 - 2 * u)


@dataclass
class Organism:
    name: str
    body: BuiltBody
    moves: Repertoire
    tick_steps: int = 24
    blend_steps: int = 0
    feedback: Feedback = Feedback.commanded
    # Its genome: the networks its moves are built from (copied to each half at fission).
    library: GenomeLibrary | None = None
    policy: ReplicationPolicy | None = None
    memory: Memory = field(default_factory=Memory)
    dt: float = 1.0 / 240.0
    # Physics steps before each snapshot at which the eye wants a glance (0: none).
    glance_lead: int = 0
    manoeuvre: str = "hold"
    controller: CpgController | None = None
    started: int = 0  # world step at which the controller started
    next_look: int = 0
    last_targets: list[float] = field(default_factory=list)
    blend_from: list[float] = field(default_factory=list)
    blend_start: int = -(10**9)
    # What the last `control` decided (for the scene's events and the stage's counters).
    decided: Decision | None = None

    def __post_init__(self) -> None:
        if not self.last_targets:
            self.last_targets = [0.0] * self.body.genotype.servo_count

    @property
    def servos(self) -> int:
        return self.body.genotype.servo_count

    @property
    def modules(self) -> int:
        return self.body.module_count

    @property
    def generation(self) -> int:
        return self.memory.generation

    # -- the gait ---------------------------------------------------------------------
    def run(self, manoeuvre: str, now: int) -> None:
        """Start a manoeuvre at world step `now` (a no-op if it is the one running)."""
        if manoeuvre == self.manoeuvre and self.controller is not None:
            return
        self._start(manoeuvre, now)

    def _start(self, manoeuvre: str, now: int, seed: np.ndarray | None = None) -> None:
        self.manoeuvre = manoeuvre
        self.memory.manoeuvre = manoeuvre
        self.blend_from, self.blend_start = list(self.last_targets), now
        if manoeuvre == "hold":
            self.controller = None
            return
        move = self.moves[manoeuvre]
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
        body: BuiltBody,
        moves: Repertoire,
        now: int,
        targets_map: Callable[[list[float]], list[float]],
        history_map: Callable[[list[float]], list[float]],
        manoeuvre: str,
    ) -> None:
        """A rebuilt body (docked or split) and its moves. A walking gait's delay line
        carries on: each existing servo keeps its history (`history_map` places the old
        servos' values on the new body's servos), and the targets blend from the old ones
        (`targets_map`: a new joint starts at its docking angle). After a turn, the walk
        starts from its own seed, since a turn's held servo has no walking history."""
        carried = self.history() if self.manoeuvre in ("forward", "backward") else None
        self.body, self.moves = body, moves
        self.last_targets = targets_map(list(self.last_targets))
        seed = None if carried is None else np.array([history_map(list(r)) for r in carried])
        self._start(manoeuvre, now, seed)

    # -- the brain instance -----------------------------------------------------------
    def wants(self, step: int) -> Wants:
        """What this organism needs its senses to read at physics step `step`."""
        joints = (
            self.feedback == Feedback.measured
            and self.controller is not None
            and (step - self.started) % self.tick_steps == 0
        )
        if self.policy is None or self.memory.state not in (State.scan, State.home):
            return Wants(joints=True) if joints else NOTHING
        look = step >= self.next_look
        glance = bool(self.glance_lead) and step == self.next_look - self.glance_lead
        if not (look or glance or joints):
            return NOTHING
        return Wants(joints=joints or look, look=look, glance=glance)

    def control(self, step: int, percept: Percept) -> list[float]:
        """Decide on what was sensed (if anything is due), then this step's targets."""
        self.decided = None
        if self.policy is not None:
            decision = self.policy.decide(self.memory, percept, step * self.dt)
            if decision.memory is not self.memory:
                self.apply(decision, step)
        return self._targets(step, percept)

    def apply(self, decision: Decision, step: int) -> None:
        """Take on a decision's memory and gait, and schedule its next snapshot."""
        self.decided = decision
        self.memory = decision.memory
        if decision.look_in_s is not None:
            self.next_look = step + max(1, round(decision.look_in_s / self.dt))
        wanted = self.memory.manoeuvre
        self.memory.manoeuvre = self.manoeuvre
        self.run(wanted, step)

    def _targets(self, step: int, percept: Percept) -> list[float]:
        if self.controller is None:
            new = self.blend_from or self.last_targets
        else:
            new = list(self.controller.control(step - self.started, lambda: percept.joint_angles))
        u = (step - self.blend_start) / self.blend_steps if self.blend_steps else 1.0
        if u < 1.0 and len(self.blend_from) == len(new):
            w = _smoothstep(u)
            new = [a + (b - a) * w for a, b in zip(self.blend_from, new, strict=True)]
        return new
