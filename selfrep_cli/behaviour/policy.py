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
from selfrep_cli.errors import UserError

FINAL_MODULES = 6  # stage 4: binary fission
MAX_GENERATIONS = 7  # 128 organisms
SPLIT_SERVO = 2  # the middle servo of five: two 3-module halves


class State(StrEnum):
    scan = "scan"
    home = "home"
    split = "split"
    depart = "depart"
    done = "done"


@dataclass(frozen=True)
class ReplicationSettings:
    """The stage machine's knobs (`replication.*`); `stages` and `generations` come from
    the command's options."""

    stages: int = 4
    generations: int = 1
    # A full scan of the slowest-turning body (4 modules: 67° per 120 s, so 360° in about
    # 640 s) and a walk home across the camera's range; 400 s failed generation 2.
    stage_budget_s: float = 900.0
    look_s: float = 1.0
    scan_turn_s: float = 2.0
    # A scan that has seen nothing for this long, and for a full turn of its body (at the
    # turn's measured rate, where known: a trained turn takes minutes), has nothing in the
    # eye's reach: turning on the spot never brings a module into view, so the organism
    # walks on for `wander_s` and scans from there (docs/colonies-previous.md,
    # "Wandering"). 0: it scans in place until its stage's time runs out.
    wander_after_s: float = 180.0
    wander_s: float = 30.0
    steer_deg: float = 8.0
    # A homing turn (steering, avoiding) that lasts until the next look, `look_s`, swings a
    # fast-turning body past its target (the shipped library's 4-module body turns about
    # 29° a second): colonies of 8 took longer, up to several times (docs/colonies.md, "The
    # per-body library"). So it looks again once its body has turned about this many degrees (half
    # the steering band, `steer_deg`) at its turn's measured rate (`turn_rates_deg_s`,
    # from the job's stage rollouts), never later than `look_s`. 0: until the next look.
    turn_step_deg: float = 4.0
    # (modules, degrees a second) of each stage body's turn: set by the job, not the config.
    turn_rates_deg_s: tuple[tuple[int, float], ...] = ()
    lost_looks: int = 4
    blind_s: float = 3.0
    # The head swings with the gait, so a module near and to one side drops out of view
    # at every other look; the far module then in view is not the target. Sizes are the
    # eye's: area share for the camera (0.5: about 1.4 times as far), 1 / distance for the
    # oracle (0.5: twice as far). 0: off (docs/physics.md, "Homing").
    farther_share: float = 0.5
    # A target cannot jump: a module seen more than this many degrees (from the body's
    # heading) off where the target was a moment ago (within `blind_s`) is another thing,
    # and homing keeps to the target. More than any body turns between two looks; with a
    # sibling and a module either side it stops the organism swinging between them for
    # the rest of its stage budget (docs/physics.md, "Homing"). 0: off.
    jump_deg: float = 30.0
    # Homing that has not docked after this long (longer than any homing that docked in
    # the colony runs: docs/physics.md, "Homing") is on something it cannot dock, a
    # sibling taken for a module mostly: it gives up, turns the other way and takes
    # nothing for a module for `give_up_s` while it turns. 0: it never gives up.
    home_give_up_s: float = 240.0
    give_up_s: float = 30.0
    # 4- and 5-module chains turn on arcs of metres: a module near and well to one side
    # is inside the arc, and only backing off brings it ahead. It ends when the module is
    # ahead or lost, with no time limit (docs/physics.md, "Homing").
    back_off: bool = True
    # After a latch that did not hold (faults.dock_failure), back off this long and come in
    # again: the latch tries again only on a new touch.
    retry_s: float = 1.5
    depart_s: float = 4.0
    split_tolerance: float = 0.03
    blend_s: float = 0.5

    def validate(self) -> None:
        if not 1 <= self.stages <= 4:
            raise UserError(
                f"--stages must be 1 to 4 (stage 4 ends with fission), got {self.stages}"
            )
        if not 1 <= self.generations <= MAX_GENERATIONS:
            raise UserError(f"--generations must be 1 to {MAX_GENERATIONS}, got {self.generations}")
        if self.generations > 1 and self.stages < 4:
            raise UserError(
                "--generations > 1 needs --stages 4: only fission makes a new generation"
            )
        for key in ("stage_budget_s", "look_s", "scan_turn_s", "depart_s", "retry_s"):
            if not getattr(self, key) > 0:
                raise UserError(f"replication.{key} must be positive seconds")
        if self.wander_after_s < 0 or (self.wander_after_s and not self.wander_s > 0):
            raise UserError(
                "replication.wander_after_s must be ≥ 0 seconds (0: off) and wander_s positive"
            )
        if not 0 < self.split_tolerance <= 0.5:
            raise UserError(
                f"replication.split_tolerance must be in (0, 0.5] rad, got {self.split_tolerance}"
            )
        if self.turn_step_deg < 0:
            raise UserError(f"replication.turn_step_deg must be ≥ 0, got {self.turn_step_deg}")
        if not self.steer_deg > 0 or self.lost_looks < 1 or self.blend_s < 0:
            raise UserError(
                "replication.steer_deg must be positive, lost_looks ≥ 1 and blend_s ≥ 0"
            )
        if self.blind_s < 0:
            raise UserError(f"replication.blind_s must be ≥ 0, got {self.blind_s}")
        if self.home_give_up_s < 0 or self.give_up_s < 0:
            raise UserError("replication.home_give_up_s and give_up_s must be ≥ 0 seconds")
        if not 0 <= self.jump_deg <= 180:
            raise UserError(f"replication.jump_deg must be in [0, 180], got {self.jump_deg}")
        if not 0 <= self.farther_share <= 1:
            raise UserError(
                f"replication.farther_share must be in [0, 1], got {self.farther_share}"
            )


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

    def _turn_look_s(self, servos: int) -> float:
        """When to look again after a homing turn of a body of `servos` servos begins."""
        s = self.settings
        rate = dict(s.turn_rates_deg_s).get(servos + 1)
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
        rate = dict(s.turn_rates_deg_s).get(servos + 1)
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
