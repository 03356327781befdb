"""An organism's mind: one brain instance, acting only through `act(step, percept)`.

One way in: everything the mind learns arrives in a `Percept` (its senses, and what the
world did to its body: a dock closed, a fission, its stage's time run out). One way out:
the `Action` it returns (servo targets, what it intends, what it wants logged). Nothing
else writes its memory or calls into it; the scene reads what it asks for (`wants`) and
applies the targets it returns, so the same mind runs in any world, or against hand-made
percepts in a test.

The mind owns its genome (the library its moves are built from, copied to each half at
fission), the gait it runs (`Gait`), and, when it replicates, a policy and its memory:
when a snapshot comes in the policy decides, and the mind runs the gait the decision names
(the name lives in the memory). A rollout's mind has no policy and runs one manoeuvre.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass, field, replace
from typing import Protocol

from selfrep_cli.behaviour.gait import WALKS, Gait, ServoMap, repertoire
from selfrep_cli.behaviour.percept import (
    NOTHING,
    Action,
    Change,
    Happened,
    Percept,
    Tally,
    Wants,
)
from selfrep_cli.behaviour.policy import SPLIT_SERVO, Decision, Memory
from selfrep_cli.brain import GenomeLibrary

ROLLOUT = "run"  # the intent of a mind without a policy


class Policy(Protocol):
    """What decides for a replicating mind: the replication policy, or an outside agent."""

    def decide(self, memory: Memory, percept: Percept, t: float) -> Decision | None:
        """The decision at time `t` (s), or None when nothing is due."""
        ...

    def sees(self, memory: Memory) -> bool:
        """Whether it takes snapshots in this memory's state."""
        ...

    def uses_flow(self, memory: Memory) -> bool:
        """Whether the obstacle cue could change its next decision (then it glances)."""
        ...

    def offspring(self) -> Policy:
        """The policy a half takes after fission."""
        ...


def _dock_targets(old: list[float]) -> list[float]:
    return [0.0, *old]  # the new joint docks straight


def _dock_history(old: list[float]) -> list[float]:
    return [old[0], *old]  # in phase with its neighbour, as trained


def _front(old: list[float]) -> list[float]:
    return old[:SPLIT_SERVO]


def _rear(old: list[float]) -> list[float]:
    # The rear half is turned round (its head is the old tail): its servos are the last
    # ones, in reverse, with their angles' signs flipped.
    return [-v for v in old[SPLIT_SERVO + 1 :][::-1]]


# How each change of body places the old servos' targets and delay line on the new body.
BODY_MAPS: dict[Change, tuple[ServoMap, ServoMap]] = {
    Change.docked: (_dock_targets, _dock_history),
    Change.front_half: (_front, _front),
    Change.rear_half: (_rear, _rear),
}


@dataclass
class Mind:
    gait: Gait
    dt: float = 1.0 / 240.0
    # Its genome: the networks its moves are built from (None: a rollout's fixed moves).
    library: GenomeLibrary | None = None
    lag_periods: float | None = None
    policy: Policy | None = None
    memory: Memory = field(default_factory=Memory)
    # Physics steps before each snapshot at which the eye wants a glance (0: none).
    glance_lead: int = 0
    next_look: int = 0  # world step of the next snapshot

    @property
    def intent(self) -> str:
        return ROLLOUT if self.policy is None else str(self.memory.state)

    def wants(self, step: int, happened: tuple[Happened, ...] = ()) -> Wants:
        """What this mind needs its senses to read at physics step `step`. On a step its
        body changed it looks at nothing: the decision on the change schedules the look."""
        joints = self.gait.wants_joints(step)
        if self.policy is None or happened or not self.policy.sees(self.memory):
            return Wants(joints=True) if joints else NOTHING
        look = step >= self.next_look
        lead = self.glance_lead if self.policy.uses_flow(self.memory) else 0
        glance = bool(lead) and step == self.next_look - lead
        gyro = bool(lead) and self.next_look - lead < step <= self.next_look
        if not (look or glance or joints or gyro):
            return NOTHING
        return Wants(joints=joints or look, look=look, glance=glance, gyro=gyro)

    def act(self, step: int, percept: Percept) -> Action:
        """Feel what happened (each change in turn), decide on what was sensed (if
        anything is due), then this step's servo targets."""
        t = step * self.dt
        decisions: list[Decision] = []
        if percept.happened:
            for happened in percept.happened:
                self._body_changed(happened, step)
                if self.policy is not None:
                    felt = replace(percept, happened=(happened,))
                    decisions.append(self.policy.decide(self.memory, felt, t))
                    self._apply(decisions[-1], step)
        elif self.policy is not None:
            decision = self.policy.decide(self.memory, percept, t)
            if decision is not None:
                self._apply(decision, step)
                decisions.append(decision)
        targets = self.gait.targets(step, percept.joint_angles)
        if not decisions:
            return Action(targets, self.intent)
        events = tuple(e for d in decisions for e in d.events)
        reason = next((d.reason for d in reversed(decisions) if d.reason), None)
        tally = Tally(
            sum(d.looked for d in decisions),
            sum(d.seen for d in decisions),
            sum(d.scan_turns for d in decisions),
            any(d.began_stage for d in decisions),
        )
        return Action(targets, self.intent, events, reason, tally)

    def _body_changed(self, happened: Happened, step: int) -> None:
        """A dock or a fission: its brain grown or kept for the new body, walking on."""
        maps = BODY_MAPS.get(happened.change)
        if maps is None or self.library is None:
            return
        walking = self.memory.manoeuvre in WALKS
        moves = repertoire(self.library, happened.servos, self.lag_periods)
        self.gait.regrow(moves, happened.servos, step, maps, walking, "forward")
        self.memory = replace(self.memory, manoeuvre="forward")
        if happened.change != Change.docked:
            self.next_look = step  # a half looks as soon as it replicates

    def _apply(self, decision: Decision, step: int) -> None:
        """Take on a decision's memory and gait, and schedule its next snapshot."""
        self.memory = decision.memory
        if decision.look_in_s is not None:
            self.next_look = step + max(1, round(decision.look_in_s / self.dt))
        self.gait.follow(self.memory.manoeuvre, step)


def offspring(mind: Mind) -> Mind:
    """A half's mind after fission: a copy of the parent's, genome included (thesis §4.2:
    each copy carries the controller). It learns which half it is from its next percept."""
    child = copy.copy(mind)
    child.gait = copy.deepcopy(mind.gait)
    child.library = copy.deepcopy(mind.library)
    child.memory = copy.copy(mind.memory)
    child.policy = None if mind.policy is None else mind.policy.offspring()
    return child
