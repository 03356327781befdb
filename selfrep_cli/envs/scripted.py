"""Scripted policies for the colony env: what an agent can do with its camera alone.

They are the baselines an outside policy (a learner's) has to beat, and the check that
the env's observations carry what homing needs. Docking and fission are the world's doing.

- `camera_homing`: turn on the spot until the eye reports a module, then steer at its
  bearing and walk in, looking every step. The simplest rule, without any of the ones
  below (docs/colonies.md: it stalls at the first generations).
- `ReplicationAgent`: the organisms' own scan-and-home rules (behaviour/policy.py) run
  from outside on each agent's observation: discrete scan turns with a look after each,
  the bearing taken from the body's heading (the agent's own joint angles and geometry),
  backing off a module to the side, blind homing on a module too near to see whole, a
  farther module or a jump of bearing not taken for the target, giving up a target that
  never docks. The env's observation carries everything these rules read but the optical-
  flow cue (the env's eye has none), so a half never turns away from a sibling it is near.
  Its `settings.look_s` must be the env's (both 1 s by default).
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from selfrep_cli.behaviour.percept import Percept, View
from selfrep_cli.behaviour.policy import (
    MAX_GENERATIONS,
    Memory,
    ReplicationPolicy,
    ReplicationSettings,
    State,
)
from selfrep_cli.body import BodyGenotype, ModuleGene, ServoGene
from selfrep_cli.body.kinematics import body_heading_in_head_frame
from selfrep_cli.envs.colony_v0 import MANOEUVRES

# The observation's entries (colony_v0.LOW): seen, bearing, size, near, modules, angles.
SEEN, BEARING, SIZE, NEAR, MODULES, ANGLES = 0, 1, 2, 3, 4, 5
STEER_RAD = 0.1  # camera_homing: a module off the heading by more than this is turned to

FORWARD, LEFT, RIGHT = (MANOEUVRES.index(m) for m in ("forward", "anticlockwise", "clockwise"))


def camera_homing(observation: np.ndarray) -> int:
    """The manoeuvre for one agent's observation: scan left while nothing is seen."""
    if not observation[SEEN]:
        return LEFT
    bearing = float(observation[BEARING])
    if bearing > STEER_RAD:
        return LEFT
    if bearing < -STEER_RAD:
        return RIGHT
    return FORWARD


def _generation(agent: str) -> int:
    """o1 is generation 1, o1.2 generation 2, … (colony_v0's names)."""
    return agent.count(".") + 1


@dataclass
class ReplicationAgent:
    """One memory per agent, the replication policy's decision on each of its looks.

    `actions(observations, t)` takes the env's observations at time `t` (s since the
    reset: the env's steps end on multiples of its `look_s`) and returns every agent's
    manoeuvre. An agent looks when its last decision asked to (a scan turn lasts
    `scan_turn_s`, two env steps at the defaults), and keeps its manoeuvre between."""

    settings: ReplicationSettings = field(default_factory=ReplicationSettings)
    module: ModuleGene = field(default_factory=ModuleGene)
    servo: ServoGene = field(default_factory=ServoGene)
    memories: dict[str, Memory] = field(default_factory=dict)
    next_look_s: dict[str, float] = field(default_factory=dict)
    modules: dict[str, int] = field(default_factory=dict)
    looks: int = 0  # decisions taken on a snapshot, over all agents

    def __post_init__(self) -> None:
        # The env ends an agent that has replicated its last generation; until then the
        # agent replicates (its settings' `generations` is not its to judge).
        self.policy = ReplicationPolicy(replace(self.settings, generations=MAX_GENERATIONS))
        self._bodies: dict[int, BodyGenotype] = {}

    def actions(self, observations: dict[str, np.ndarray], t: float) -> dict[str, int]:
        return {a: self.act(a, o, t) for a, o in observations.items()}

    def act(self, agent: str, observation: np.ndarray, t: float) -> int:
        modules = round(float(observation[MODULES]))
        if agent not in self.memories:
            self._born(agent, t)
        elif modules > self.modules[agent]:  # the world docked a module at its head
            docked = self.policy.docked(self.memories[agent], modules)
            self.memories[agent] = docked.memory
            # As the organisms' own mind: the scan turn first, then a look (this step's view
            # may be the snapshot before the dock, when the dock fell on a snapshot's step).
            self.next_look_s[agent] = t + (docked.look_in_s or 0.0)
        self.modules[agent] = modules
        if t + 1e-9 >= self.next_look_s[agent]:
            self._look(agent, observation, modules, t)
        return MANOEUVRES.index(self.memories[agent].manoeuvre)

    def _born(self, agent: str, t: float) -> None:
        """The first organism scans; a half of a fission first walks away head first."""
        if _generation(agent) == 1:
            self.memories[agent] = Memory()
        else:
            parent = Memory(generation=_generation(agent) - 1)
            self.memories[agent] = self.policy.newborn(parent, t)
        self.next_look_s[agent] = t

    def _look(self, agent: str, observation: np.ndarray, modules: int, t: float) -> None:
        memory = self.memories[agent]
        if memory.state == State.depart and t < memory.depart_until_s:
            self.next_look_s[agent] = memory.depart_until_s  # walking away: nothing is due
            return
        if memory.state not in (State.scan, State.home, State.depart):
            return  # waiting to split: the world lets go at the middle servo
        angles = tuple(float(a) for a in observation[ANGLES : ANGLES + modules - 1])
        view = View(
            seen=bool(observation[SEEN]),
            bearing=float(observation[BEARING]),
            size=float(observation[SIZE]),
            near=bool(observation[NEAR]),
        )
        heading = body_heading_in_head_frame(self._body(modules), angles)
        decision = self.policy.decide(memory, Percept(angles, heading, view), t)
        if decision is None:
            return
        self.looks += decision.looked
        self.memories[agent] = decision.memory  # the policy's own copy
        self.next_look_s[agent] = t + (decision.look_in_s or self.settings.look_s)

    def _body(self, modules: int) -> BodyGenotype:
        if modules not in self._bodies:
            self._bodies[modules] = BodyGenotype.chain(modules, self.module, self.servo)
        return self._bodies[modules]
