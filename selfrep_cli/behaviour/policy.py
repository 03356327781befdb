"""Replication's decisions as a pure policy: `decide(memory, percept, t)` → a `Decision`.

Thesis §4.2, stages 1–4. The policy sees only a `Percept` (camera verdict and bearing,
joint angles, the flow cue, what the world did to its body) and its own `Memory`; it
imports no physics and changes nothing outside the decision it returns, so every rule is
tested on hand-made percepts (tests/test_policy.py). It knows nothing of the factory's
stock: a module is what the camera sees. The states:

    scan   turn in discrete turns (`scan_turn_s`), a snapshot after each, towards the side
           where a module was last seen (anticlockwise at first); a module seen → home;
           nothing seen for `wander_after_s`, it walks forward for `wander_s` (a
           snapshot every `look_s`) and scans again from there
    home   forward, a snapshot every `look_s`; steer towards the module when its bearing is
           off by more than `steer_deg` (a turn until the next snapshot); a module seen
           less than `farther_share` the size of the one homed on a moment ago (within
           `blind_s`) is another, farther one, and homing keeps to the nearer; near and
           more than 3 × `steer_deg` to the side (inside the arc the body turns on), it
           backs off with the backward gait until the module is within `steer_deg`; with
           no module in view: backing off, it goes on (for up to `lost_looks` looks); if
           one was near a moment ago it is right ahead, too close to see whole, and
           homing goes on blind for `blind_s`; else, with other organisms about, turn
           away from the side the optical-flow cue says is near; lost for `lost_looks`
           snapshots → scan
    split  at 6 modules the world lets go at the middle servo (behaviour/replication.py)
    depart the two halves walk apart, head first, for `depart_s`, then replicate again if
           generations remain, else rest
    done   resting (also when its stage's time runs out)
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from enum import StrEnum
from typing import Any

from selfrep_cli.behaviour.percept import Change, Happened, Percept
from selfrep_cli.behaviour.replication_settings import (
    FINAL_MODULES,
    MAX_GENERATIONS,
    SPLIT_SERVO,
    ReplicationSettings,
)

__all__ = [
    "FINAL_MODULES",
    "MAX_GENERATIONS",
    "SPLIT_SERVO",
    "Decision",
    "Memory",
    "ReplicationPolicy",
    "ReplicationSettings",
    "State",
]


class State(StrEnum):
    scan = "scan"
    home = "home"
    split = "split"
    depart = "depart"
    done = "done"


@dataclass
class Memory:
    """What an organism remembers between decisions."""

    state: State = State.scan
    generation: int = 1
    # Born of fission, it knows a sibling is about: the flow cue then means "organism",
    # while alone its near things are the spare modules it homes on.
    others_about: bool = False
    manoeuvre: str = "hold"  # the gait it is running
    misses: int = 0
    last_near_s: float = -1e9
    target_size: float = 0.0  # apparent size of the module homed on when last seen
    target_seen_s: float = -1e9
    target_off_deg: float = 0.0  # its bearing from the body's heading then
    target_near: bool = False
    last_side: str = "anticlockwise"  # where the module was last seen: scan that way
    home_since_s: float = 0.0  # when this homing began
    ignore_until_s: float = -1e9  # after giving up on a target: nothing is taken for one
    scan_since_s: float | None = None  # the first look of this scan (None: not looked yet)
    wander_until_s: float = -1e9  # walking on from a scan that saw nothing, until then
    depart_until_s: float = 0.0


Event = tuple[str, dict[str, Any]]


@dataclass
class Decision:
    """The new memory (its `manoeuvre` is the gait to run) and what else was decided."""

    memory: Memory
    look_in_s: float | None = None  # when to take the next snapshot; None: as planned
    events: list[Event] = field(default_factory=list)
    reason: str | None = None  # why its state changed, when it did
    looked: bool = False  # a snapshot was judged (the stage's counters)
    seen: bool = False
    scan_turns: int = 0
    began_stage: bool = False  # replicating again after departing

    def event(self, kind: str, **details: Any) -> None:
        self.events.append((kind, details))

    def run(self, manoeuvre: str) -> None:
        self.memory.manoeuvre = manoeuvre


def _off_heading_deg(percept: Percept) -> float:
    """The seen module's bearing from the body's heading: the camera swings with the head,
    and the organism knows the head's angle to its body from its own joint angles."""
    view = percept.view
    assert view is not None
    return math.degrees((view.bearing or 0.0) - (percept.body_heading or 0.0))


@dataclass(frozen=True)
class ReplicationPolicy:
    settings: ReplicationSettings

    def sees(self, memory: Memory) -> bool:
        return memory.state in (State.scan, State.home)

    def uses_flow(self, memory: Memory) -> bool:
        """The flow cue counts only while homing with others about (`decide`): only then
        is it worth the glance and the stereo frames."""
        return memory.state == State.home and memory.others_about

    def offspring(self) -> ReplicationPolicy:
        return self

    def decide(self, memory: Memory, percept: Percept, t: float) -> Decision | None:
        """The decision at time `t` (s), or None: nothing is due without a snapshot, a
        change of body, or the end of a departure."""
        if percept.happened:
            return self.felt(memory, percept.happened[0], t)
        if memory.state == State.depart:
            if t < memory.depart_until_s:
                return None
            d = Decision(replace(memory))
            self._after_depart(d)
            return d
        view = percept.view
        if view is None or memory.state not in (State.scan, State.home):
            return None
        d = Decision(replace(memory), looked=True, seen=view.seen)
        m, s = d.memory, self.settings
        if view.near:
            m.last_near_s = t
        if m.state == State.scan:
            if view.seen and t >= m.ignore_until_s:
                d.event(
                    "detected",
                    bearing_deg=math.degrees(view.bearing or 0.0),
                    posterior=view.posterior,
                    sensing=view.sensing,
                )
                self._home(d, percept, t)
            else:
                self._scan_on(d, t, len(percept.joint_angles))
            return d
        if s.home_give_up_s and t - m.home_since_s > s.home_give_up_s:
            d.event("gave up homing", after_s=t - m.home_since_s)
            m.last_side = "clockwise" if m.last_side == "anticlockwise" else "anticlockwise"
            m.ignore_until_s = t + s.give_up_s
            self._scan(d)
            return d
        if view.seen and (
            self._another_farther(m, view.size, t)
            or self._elsewhere(m, _off_heading_deg(percept), t)
        ):
            # Steer by where the target was a moment ago (what the body turned since is
            # within `jump_deg`).
            self._steer(d, m.target_off_deg, m.target_near, len(percept.joint_angles))
            return d
        if view.seen:
            m.misses = 0
            self._home(d, percept, t)
            return d
        m.misses += 1
        d.look_in_s = s.look_s
        if m.manoeuvre == "backward" and m.misses < s.lost_looks:
            pass  # backing off from a target to the side: it comes back into view
        elif t - m.last_near_s <= s.blind_s:
            d.run("forward")  # right ahead, too close to see whole: go on
        elif percept.flow is not None and percept.flow.avoid and m.others_about:
            # No module in view and something near on one side: turn away from it until
            # the next snapshot. Only with others about: the cue sees nearness, not what is
            # near, and a lone organism's near things are spare modules (docs/physics.md).
            side = "anticlockwise" if percept.flow.avoid > 0 else "clockwise"
            d.event("avoiding", turn=side, parallax=list(percept.flow.parallax))
            d.run(side)
            d.look_in_s = self._turn_look_s(len(percept.joint_angles))
        elif m.misses >= s.lost_looks:
            d.event("lost", after_looks=m.misses)
            self._scan(d)
        return d

    def felt(self, memory: Memory, happened: Happened, t: float) -> Decision:
        """The decision on what the world did to the body: a dock, a fission (this is one
        of the halves), its stage's time run out."""
        if happened.change == Change.docked:
            return self.docked(memory, happened.servos + 1)
        if happened.change == Change.latch_failed:
            d = Decision(replace(memory, manoeuvre="backward"), self.settings.retry_s)
            d.event("backs off to dock again")
            return d
        if happened.change == Change.out_of_time:
            d = Decision(replace(memory))
            self._rest(d, "its stage ran out of time")
            return d
        return Decision(self.newborn(memory, t))

    def docked(self, memory: Memory, modules: int) -> Decision:
        """The decision after the world docked a module: the body has `modules` now and
        runs the forward gait."""
        d = Decision(replace(memory, manoeuvre="forward", last_side="anticlockwise"))
        stage = modules - 2
        if stage > self.settings.stages:
            self._rest(d, f"completed stage {self.settings.stages}")
        elif modules >= FINAL_MODULES:
            d.memory.state = State.split
            d.reason = f"waits for servo {SPLIT_SERVO + 1} to pass 0 rad"
        else:
            self._scan(d)
        return d

    def newborn(self, parent: Memory, t: float) -> Memory:
        """A half after fission: it walks away head first for `depart_s`."""
        return Memory(
            state=State.depart,
            generation=parent.generation + 1,
            others_about=True,
            manoeuvre="forward",
            depart_until_s=t + self.settings.depart_s,
        )

    def _another_farther(self, m: Memory, size: float, t: float) -> bool:
        """A module much smaller than the target a moment ago: another, farther away."""
        return (
            t - m.target_seen_s <= self.settings.blind_s
            and size < self.settings.farther_share * m.target_size
        )

    def _elsewhere(self, m: Memory, off: float, t: float) -> bool:
        """A module further off the target's bearing of a moment ago than the body turns."""
        jump = self.settings.jump_deg
        return bool(jump) and (
            t - m.target_seen_s <= self.settings.blind_s and abs(off - m.target_off_deg) > jump
        )

    def _home(self, d: Decision, percept: Percept, t: float) -> None:
        m, view = d.memory, percept.view
        assert view is not None
        if m.state != State.home:
            m.state = State.home
            m.misses = 0
            m.home_since_s = t
        off = _off_heading_deg(percept)
        m.target_size, m.target_seen_s = view.size, t
        m.target_off_deg, m.target_near = off, view.near
        m.last_side = "anticlockwise" if off >= 0 else "clockwise"
        self._steer(d, off, view.near, len(percept.joint_angles))

    def _turn_rate(self, servos: int) -> float | None:
        """The measured turn (degrees a second) of a body of `servos` servos, if known."""
        return dict(self.settings.turn_rates_deg_s).get(servos + 1)

    def _turn_look_s(self, servos: int) -> float:
        """When to look again after a homing turn of a body of `servos` servos begins."""
        s = self.settings
        rate = self._turn_rate(servos)
        if not s.turn_step_deg or not rate:
            return s.look_s
        return min(s.look_s, max(s.look_s / 10, s.turn_step_deg / rate))

    def _steer(self, d: Decision, off: float, near: bool, servos: int) -> None:
        """Forward, or a turn until the next look, for a target `off` degrees from the
        body's heading. Near, a small sideways offset reads as a large bearing: go
        straight in unless it is well off to the side; well off to the side and near, it
        is inside the arc the body can turn on, so back off until it is ahead. A turn goes
        on until the bearing is within half the tolerance (hysteresis: every switch
        restarts a gait); backing off, until it is within the tolerance."""
        s, m = self.settings, d.memory
        turning = m.manoeuvre in ("anticlockwise", "clockwise")
        band = s.steer_deg / 2 if turning else s.steer_deg
        if m.manoeuvre == "backward" and abs(off) > s.steer_deg:
            pass  # keep backing off
        elif near and abs(off) > 3 * s.steer_deg and s.back_off:
            d.run("backward")
        elif abs(off) <= band or (near and abs(off) <= 3 * s.steer_deg):
            d.run("forward")
        else:
            d.run("anticlockwise" if off > 0 else "clockwise")
            d.look_in_s = self._turn_look_s(servos)
            return
        d.look_in_s = s.look_s

    def _scan_on(self, d: Decision, t: float, servos: int) -> None:
        """Nothing (new) seen while scanning: the next scan turn, or a walk on when the scan
        has seen nothing for `wander_after_s` and (where the body's turn rate is known) for
        a full turn, and a new scan from where the walk ends."""
        m, s = d.memory, self.settings
        rate = self._turn_rate(servos)
        wander_after_s = max(s.wander_after_s, 360.0 / rate if rate else 0.0)
        if m.scan_since_s is None:
            m.scan_since_s = t
        if t < m.wander_until_s:
            d.look_in_s = s.look_s  # walking on
            return
        if m.wander_until_s > -1e9:  # the walk is over: a new scan from here
            m.wander_until_s, m.scan_since_s = -1e9, t
        if s.wander_after_s and t - m.scan_since_s >= wander_after_s:
            d.event("wanders", after_s=t - m.scan_since_s, for_s=s.wander_s)
            m.wander_until_s = t + s.wander_s
            d.run("forward")
            d.look_in_s = s.look_s
            return
        d.scan_turns += 1
        d.run(m.last_side)
        d.look_in_s = s.scan_turn_s

    def _scan(self, d: Decision) -> None:
        m = d.memory
        m.state = State.scan
        m.misses = 0
        m.target_seen_s = -1e9  # a new search: whatever it sees first is the target
        m.scan_since_s, m.wander_until_s = None, -1e9
        d.run(m.last_side)
        d.scan_turns += 1
        d.look_in_s = self.settings.scan_turn_s

    def _rest(self, d: Decision, why: str) -> None:
        d.memory.state = State.done
        d.run("hold")
        d.reason = why

    def _after_depart(self, d: Decision) -> None:
        m = d.memory
        if m.generation <= self.settings.generations:
            d.began_stage = True
            self._scan(d)
        else:
            self._rest(d, f"generation {m.generation} is past --generations")
