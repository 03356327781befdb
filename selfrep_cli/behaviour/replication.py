"""The replication stage machine (thesis §4.2, stages 1–4) and the population loop.

Each organism runs a small explicit state machine, chosen from what its own eye reports:

    scan   turn in discrete turns (`scan_turn_s`), a snapshot after each, towards the side
           where a module was last seen (anticlockwise at first); a module seen → home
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
    dock   the supervisor: the head touches a presented spare → the body grows by one
           module at the head and the brain is recomposed for one more servo
    split  at 6 modules: walk on until the middle servo is near 0 rad, then binary fission
    depart the two halves walk apart, head first (the rear half is turned round at the
           split, so its camera looks away from its sibling), for `depart_s`, then
           replicate again if generations and stock remain, else rest (done)

All organisms step together in one world and collide with each other. A stage that runs
past `stage_budget_s` of simulated time ends the run as failed, with what each organism
reached. Nothing here touches files: events, samples and snapshots go to callbacks.
"""

from __future__ import annotations

import copy
import math
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from selfrep_cli.behaviour.eyes import Eye, Sighting
from selfrep_cli.behaviour.organism import Organism
from selfrep_cli.body.kinematics import body_heading_in_head_frame
from selfrep_cli.world import World
from selfrep_cli.world.factory import Factory
from selfrep_cli.world.supervisor import dock_at_head, split

FINAL_MODULES = 6  # stage 4: binary fission
SPLIT_SERVO = 2  # the middle servo of five: two 3-module halves


@dataclass(frozen=True)
class ReplicationSettings:
    stages: int = 4
    generations: int = 1
    # A full scan of the slowest-turning body (4 modules: 67° per 120 s, so 360° in about
    # 640 s) and a walk home across the camera's range; 400 s failed generation 2.
    stage_budget_s: float = 900.0
    look_s: float = 1.0
    scan_turn_s: float = 2.0
    steer_deg: float = 8.0
    lost_looks: int = 4
    blind_s: float = 3.0
    # The head swings with the gait, so a module near and to one side drops out of view
    # at every other look; the far module then in view is not the target (steering to it
    # and back left a 5-module organism turning on the spot for 700 s, seed 2). Sizes are
    # the eye's: area share for the camera (0.5: about 1.4 times as far), 1 / distance for
    # the oracle (0.5: twice as far). 0: off.
    farther_share: float = 0.5
    # 4- and 5-module chains turn on arcs of metres: a module near and well to one side
    # is inside the arc, and only backing off brings it ahead (tests/test_replicate.py).
    # It ends when the module is ahead or lost, with no time limit: capped at 15 s, four
    # of seeds 0–9 of two generations ran differently and seed 7 failed (docs/physics.md).
    back_off: bool = True
    depart_s: float = 4.0
    split_tolerance: float = 0.03
    blend_s: float = 0.5


@dataclass
class Mind:
    """The behaviour state of one organism, and what it has done so far."""

    state: str = "scan"
    stage: int = 1
    stage_started_s: float = 0.0
    next_look: int = 0
    misses: int = 0
    last_near_s: float = -1e9
    target_size: float = 0.0  # apparent size of the module homed on when last seen
    target_seen_s: float = -1e9
    target_off_deg: float = 0.0  # its bearing from the body's heading then
    target_near: bool = False
    last_side: str = "anticlockwise"  # where the module was last seen: scan that way
    depart_until_s: float = 0.0
    stage_log: list[dict[str, Any]] = field(default_factory=list)
    counters: dict[str, float] = field(
        default_factory=lambda: {"scan_turns": 0, "snapshots": 0, "seen": 0}
    )
    walked_m: float = 0.0
    last_com: np.ndarray | None = None


Event = dict[str, Any]


class Population:
    """Every organism in one world, stepped together; the supervisor docks and splits."""

    def __init__(
        self,
        world: World,
        factory: Factory,
        eye: Eye,
        settings: ReplicationSettings,
        tick_steps: int,
        on_event: Callable[[Event], None],
        on_snapshot: Callable[[Organism, Sighting], None] | None = None,
    ) -> None:
        self.world, self.factory, self.eye = world, factory, eye
        self.settings = settings
        self.tick_steps = tick_steps
        self.on_event, self.on_snapshot = on_event, on_snapshot
        self.lead_steps = round(eye.lead_s / world.physics.dt)  # 0: the eye needs no glance
        self.organisms: list[Organism] = []
        self.everyone: dict[str, Organism] = {}  # every organism that lived, by name
        self.minds: dict[str, Mind] = {}
        self.finished: list[dict[str, Any]] = []  # every completed stage, all organisms
        self.failure: str | None = None
        self.fissions = 0
        self.parent_of: dict[str, str] = {}

    # -- bookkeeping -----------------------------------------------------------------
    @property
    def now(self) -> int:
        return self.world.steps

    @property
    def time_s(self) -> float:
        return self.world.time

    def _steps(self, seconds: float) -> int:
        return max(1, round(seconds / self.world.physics.dt))

    def event(self, organism: Organism | None, kind: str, **details: Any) -> None:
        self.on_event(
            {
                "time_s": self.time_s,
                "organism": organism.name if organism else None,
                "event": kind,
                **details,
            }
        )

    def add(self, organism: Organism, state: str = "scan", generation: int = 1) -> None:
        organism.generation = generation
        self.organisms.append(organism)
        self.everyone[organism.name] = organism
        self.minds[organism.name] = Mind(
            state=state,
            stage=organism.modules - 2,
            stage_started_s=self.time_s,
            next_look=self.now,
        )
        self.event(organism, "born", modules=organism.modules, generation=generation)

    # -- the loop ----------------------------------------------------------------------
    def done(self) -> bool:
        return self.failure is not None or all(
            self.minds[o.name].state == "done" for o in self.organisms
        )

    def step(self) -> None:
        """One physics step for the whole population."""
        now = self.now
        if now % self.tick_steps == 0:
            self.factory.restock([o.body for o in self.organisms])
            for organism in list(self.organisms):
                self._supervise(organism)
        for organism in list(self.organisms):
            mind = self.minds[organism.name]
            if mind.state in ("scan", "home"):
                if self.lead_steps and now == mind.next_look - self.lead_steps:
                    self.eye.glance(self.world, organism.body, organism.name)
                if now >= mind.next_look:
                    self._look(organism, mind)
            self._timers(organism, mind)
        for organism in self.organisms:
            organism.drive(now)
        self.world.step()

    def _timers(self, organism: Organism, mind: Mind) -> None:
        t = self.time_s
        if mind.state in ("scan", "home", "split") and (
            t - mind.stage_started_s > self.settings.stage_budget_s
        ):
            self.failure = (
                f"{organism.name} ran out of its stage budget ({self.settings.stage_budget_s:g} s "
                f"simulated) in stage {mind.stage} while in {mind.state}"
            )
            self.event(organism, "budget exhausted", stage=mind.stage, state=mind.state)
        if mind.state == "split":
            angle = organism.body.joint_angles()[SPLIT_SERVO]
            if abs(angle) < self.settings.split_tolerance:
                self._split(organism, mind)
        elif mind.state == "depart" and t >= mind.depart_until_s:
            self._after_depart(organism, mind)

    def _look(self, organism: Organism, mind: Mind) -> None:
        s = self.settings
        sighting = self.eye.look(self.world, organism.body, organism.name)
        if len(self.organisms) > 1:
            sighting = replace(sighting, truth_other_m=self._nearest_other(organism))
        mind.counters["snapshots"] += 1
        mind.counters["seen"] += sighting.seen
        if self.on_snapshot is not None:
            self.on_snapshot(organism, sighting)
        now, t = self.now, self.time_s
        if sighting.near:
            mind.last_near_s = t
        if mind.state == "scan":
            if sighting.seen:
                self.event(
                    organism,
                    "detected",
                    bearing_deg=math.degrees(sighting.bearing),
                    posterior=sighting.posterior,
                    sensing=self.eye.sensing,
                )
                self._home(organism, mind, sighting)
            else:
                if self.factory.remaining == 0 and not self.factory.presented:
                    self._rest(organism, mind, "no stock left")
                    return
                mind.counters["scan_turns"] += 1
                organism.run(mind.last_side, now)
                mind.next_look = now + self._steps(s.scan_turn_s)
            return
        # home
        if sighting.seen and self._another_farther(mind, sighting, t):
            # Steer by where the target was a moment ago (the body turns a few degrees a
            # second at most).
            self._steer(organism, mind, mind.target_off_deg, mind.target_near)
            return
        if sighting.seen:
            mind.misses = 0
            self._home(organism, mind, sighting)
            return
        mind.misses += 1
        mind.next_look = now + self._steps(s.look_s)
        if organism.manoeuvre == "backward" and mind.misses < s.lost_looks:
            pass  # backing off from a target to the side: it comes back into view
        elif t - mind.last_near_s <= s.blind_s:
            organism.run("forward", now)  # right ahead, too close to see whole: go on
        elif sighting.avoid and len(self.organisms) > 1:
            # No module in view and something near on one side: turn away from it until
            # the next snapshot. Only with others about: the cue sees nearness, not what is
            # near, and a lone organism's near things are spare modules, the very thing it
            # homes on (alone, the cue fired on 90 to 124 of 290 snapshots, all modules).
            side = "anticlockwise" if sighting.avoid > 0 else "clockwise"
            self.event(organism, "avoiding", turn=side, parallax=sighting.parallax)
            organism.run(side, now)
        elif mind.misses >= s.lost_looks:
            self.event(organism, "lost", after_looks=mind.misses)
            self._scan(organism, mind)

    def _nearest_other(self, organism: Organism) -> float:
        """Distance (m) from this head to the nearest module of another organism: the
        truth beside the obstacle cue's verdict, never used to decide."""
        head = organism.body.module_poses()[0][0, :2]
        return min(
            float(np.min(np.linalg.norm(o.body.module_poses()[0][:, :2] - head, axis=1)))
            for o in self.organisms
            if o is not organism
        )

    def _another_farther(self, mind: Mind, sighting: Sighting, t: float) -> bool:
        """A module much smaller than the target a moment ago: another, farther away."""
        return (
            t - mind.target_seen_s <= self.settings.blind_s
            and sighting.size < self.settings.farther_share * mind.target_size
        )

    def _home(self, organism: Organism, mind: Mind, sighting: Sighting) -> None:
        if mind.state != "home":
            mind.state = "home"
            mind.misses = 0
            self.event(organism, "homing")
        # The camera swings with the head; steer by the bearing from the body's heading,
        # which the organism knows from its own joint angles.
        heading = body_heading_in_head_frame(organism.body.genotype, organism.body.joint_angles())
        off = math.degrees((sighting.bearing or 0.0) - heading)
        mind.target_size, mind.target_seen_s = sighting.size, self.time_s
        mind.target_off_deg, mind.target_near = off, sighting.near
        mind.last_side = "anticlockwise" if off >= 0 else "clockwise"
        self._steer(organism, mind, off, sighting.near)

    def _steer(self, organism: Organism, mind: Mind, off: float, near: bool) -> None:
        """Forward, or a turn until the next look, for a target `off` degrees from the
        body's heading. Near, a small sideways offset reads as a large bearing: go
        straight in unless it is well off to the side; well off to the side and near, it
        is inside the arc the body can turn on (4 and 5 modules turn on arcs of metres),
        so back off until it is ahead. A turn goes on until the bearing is within half
        the tolerance (hysteresis: every switch restarts a gait, and switching at every
        look would leave no gait at all); backing off, until it is within the tolerance."""
        s, now = self.settings, self.now
        turning = organism.manoeuvre in ("anticlockwise", "clockwise")
        band = s.steer_deg / 2 if turning else s.steer_deg
        if organism.manoeuvre == "backward" and abs(off) > s.steer_deg:
            pass  # keep backing off
        elif near and abs(off) > 3 * s.steer_deg and s.back_off:
            organism.run("backward", now)
        elif abs(off) <= band or (near and abs(off) <= 3 * s.steer_deg):
            organism.run("forward", now)
        else:
            organism.run("anticlockwise" if off > 0 else "clockwise", now)
        mind.next_look = now + self._steps(s.look_s)

    def _scan(self, organism: Organism, mind: Mind) -> None:
        mind.state = "scan"
        mind.misses = 0
        mind.target_seen_s = -1e9  # a new search: whatever it sees first is the target
        self.event(organism, "scan started")
        organism.run(mind.last_side, self.now)
        mind.counters["scan_turns"] += 1
        mind.next_look = self.now + self._steps(self.settings.scan_turn_s)

    def _rest(self, organism: Organism, mind: Mind, why: str) -> None:
        mind.state = "done"
        organism.run("hold", self.now)
        self.event(organism, "rests", reason=why)

    # -- the supervisor's work ------------------------------------------------------------
    def _supervise(self, organism: Organism) -> None:
        mind = self.minds[organism.name]
        com = organism.body.centre_of_mass()[:2]
        if mind.last_com is not None:
            mind.walked_m += float(np.linalg.norm(com - mind.last_com))
        mind.last_com = com
        if mind.state not in ("scan", "home"):
            return
        spare = self.factory.touched_by(organism.body)
        if spare is not None:
            self._dock(organism, mind, spare)

    def _finish_stage(self, organism: Organism, mind: Mind, ended_by: str) -> None:
        self.finished.append(
            {
                "organism": organism.name,
                "generation": organism.generation,
                "stage": mind.stage,
                "modules": mind.stage + 2,
                "ended_by": ended_by,
                "started_s": mind.stage_started_s,
                "simulated_s": self.time_s - mind.stage_started_s,
                "walked_m": mind.walked_m,
                **{k: int(v) for k, v in mind.counters.items()},
            }
        )
        mind.counters = {"scan_turns": 0, "snapshots": 0, "seen": 0}
        mind.walked_m = 0.0
        mind.stage_started_s = self.time_s

    def _dock(self, organism: Organism, mind: Mind, spare) -> None:
        self.event(organism, "touched", spare=spare.name)
        self.factory.take(spare)
        body = dock_at_head(self.world, organism.body, self.factory.module)
        brains = organism.library.brains(body.genotype.servo_count)
        organism.regrow(
            body,
            brains,
            self.now,
            targets_map=lambda old: [0.0, *old],  # the new joint docks straight
            history_map=lambda old: [old[0], *old],  # in phase with its neighbour, as trained
            manoeuvre="forward",
        )
        head = body.module_poses()[0][0]
        self.event(
            organism,
            "docked",
            spare=spare.name,
            modules=body.module_count,
            head_xy=[float(head[0]), float(head[1])],
        )
        self.event(organism, "grown", modules=body.module_count, servos=organism.servos)
        self._finish_stage(organism, mind, "dock")
        mind.stage += 1
        mind.last_side = "anticlockwise"  # a new stage scans as the thesis's stage 2 does
        if mind.stage > self.settings.stages:
            self._rest(organism, mind, f"completed stage {self.settings.stages}")
        elif organism.modules >= FINAL_MODULES:
            mind.state = "split"
            self.event(organism, "waiting to split", servo=SPLIT_SERVO + 1)
        else:
            self._scan(organism, mind)

    def _split(self, parent: Organism, mind: Mind) -> None:
        front_body, rear_body = split(self.world, parent.body, SPLIT_SERVO)
        self.fissions += 1
        self._finish_stage(parent, mind, "fission")
        self.organisms.remove(parent)
        self.event(parent, "split", into=[f"{parent.name}.1", f"{parent.name}.2"])
        mind.state = "done"

        # The rear half is turned round (its head is the parent's tail): its servos are the
        # parent's last ones, in reverse, with their angles' signs flipped.
        def rear(old: list[float]) -> list[float]:
            return [-v for v in old[SPLIT_SERVO + 1 :][::-1]]

        def front(old: list[float]) -> list[float]:
            return old[:SPLIT_SERVO]

        halves = ((front_body, front), (rear_body, rear))
        for k, (body, keep) in enumerate(halves, start=1):
            # A copy of the parent: its genome copied, its gait carried on.
            child = Organism(
                f"{parent.name}.{k}",
                parent.body,
                parent.brains,
                library=copy.deepcopy(parent.library),
                tick_steps=parent.tick_steps,
                lag_periods=parent.lag_periods,
                blend_steps=parent.blend_steps,
                manoeuvre=parent.manoeuvre,
                controller=parent.controller,
                last_targets=list(parent.last_targets),
            )
            child.regrow(
                body,
                child.library.brains(body.genotype.servo_count),
                self.now,
                targets_map=keep,
                history_map=keep,
                manoeuvre="forward",  # both walk away head first
            )
            self.add(child, state="depart", generation=parent.generation + 1)
            self.minds[child.name].depart_until_s = self.time_s + self.settings.depart_s
            self.parent_of[child.name] = parent.name

    def _after_depart(self, organism: Organism, mind: Mind) -> None:
        if organism.generation <= self.settings.generations and self.factory.remaining > 0:
            mind.stage = 1
            mind.stage_started_s = self.time_s
            self._scan(organism, mind)
        else:
            why = (
                "no stock left"
                if self.factory.remaining == 0
                else f"generation {organism.generation} is past --generations"
            )
            self._rest(organism, mind, why)
