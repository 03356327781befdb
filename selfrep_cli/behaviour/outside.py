"""Minds an outside agent drives through the same seam as the organisms' own.

`Puppet` is a mind whose servo targets an agent sets once a control tick (the Gymnasium
env): each servo ramps from its last target to the new one over the tick, as the thesis's
robot server interpolates a command. `OutsidePolicy` is a replication policy whose
manoeuvre an agent chooses (the PettingZoo env): the world's side (docking, fission, the
stage's time) reaches the mind as percepts, the choice runs as the organism's gait, and
each snapshot's view is kept as the agent's observation. Both act only through
`act(step, percept) -> Action`; the envs read nothing else of the organism.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import ClassVar

from selfrep_cli.behaviour.gait import HOLD
from selfrep_cli.behaviour.mind import ROLLOUT
from selfrep_cli.behaviour.percept import NOTHING, Action, Change, Happened, Percept, View, Wants
from selfrep_cli.behaviour.policy import (
    Decision,
    Memory,
    ReplicationPolicy,
    ReplicationSettings,
    State,
)


@dataclass
class Puppet:
    """A mind whose targets an agent sets once a tick (`command`)."""

    servos: int
    tick_steps: int
    limits: tuple[float, float] = (-0.5, 0.5)
    goal: list[float] = field(default_factory=list)
    start: list[float] = field(default_factory=list)
    began: int = 0

    def __post_init__(self) -> None:
        self.goal = self.goal or [0.0] * self.servos
        self.start = self.start or list(self.goal)

    def command(self, targets: list[float], now: int) -> None:
        """The agent's targets for the tick that starts at world step `now`."""
        self.start, self.began = self._ramp(now), now
        lo, hi = self.limits
        self.goal = [lo if t < lo else hi if t > hi else float(t) for t in targets]

    def _ramp(self, step: int) -> list[float]:
        u = min(1.0, (step - self.began) / self.tick_steps)
        return [a + (b - a) * u for a, b in zip(self.start, self.goal, strict=True)]

    def wants(self, step: int, happened: tuple[Happened, ...] = ()) -> Wants:
        return NOTHING

    def act(self, step: int, percept: Percept) -> Action:
        return Action(self._ramp(step), ROLLOUT)


@dataclass
class OutsidePolicy:
    """The replication policy's answers to the world (a dock, a fission, time run out),
    with the manoeuvre an agent chose; a snapshot every `look_s` of simulated time, on the
    multiples of `look_s` (where the env's steps end), its view kept for the agent."""

    settings: ReplicationSettings
    look_s: float
    choice: str | None = None  # the agent's manoeuvre; None: go on as it is
    view: View | None = None  # the last snapshot's verdict
    joint_angles: tuple[float, ...] | None = None  # read with it
    lifecycle: ReplicationPolicy = field(init=False)
    STATES: ClassVar[tuple[State, ...]] = (State.scan, State.home, State.split)

    def __post_init__(self) -> None:
        self.lifecycle = ReplicationPolicy(self.settings)

    def sees(self, memory: Memory) -> bool:
        return memory.state in self.STATES

    def uses_flow(self, memory: Memory) -> bool:
        return False

    def offspring(self) -> OutsidePolicy:
        return OutsidePolicy(self.settings, self.look_s)

    def _next_look_in(self, t: float) -> float:
        k = math.floor(t / self.look_s + 1e-9) + 1
        return k * self.look_s - t

    def decide(self, memory: Memory, percept: Percept, t: float) -> Decision | None:
        if percept.happened:
            happened = percept.happened[0]
            d = self.lifecycle.felt(memory, happened, t)
            if happened.change in (Change.front_half, Change.rear_half):
                # No departure to sit out: the agent moves it from now on.
                last = d.memory.generation > self.settings.generations
                d.memory = replace(d.memory, state=State.done if last else State.scan)
            if d.memory.state != State.done:  # the agent, not the policy, picks the gait
                d.run(self.choice or "forward")
                d.look_in_s = self._next_look_in(t)
            return d
        if percept.view is not None:
            self.view, self.joint_angles = percept.view, percept.joint_angles
            d = Decision(
                replace(memory), self._next_look_in(t), looked=True, seen=percept.view.seen
            )
            if self.choice is not None:
                d.run(self.choice)
            return d
        if self.choice is not None and self.choice != memory.manoeuvre:
            return Decision(replace(memory, manoeuvre=self.choice))
        return None


__all__ = ["HOLD", "OutsidePolicy", "Puppet"]
