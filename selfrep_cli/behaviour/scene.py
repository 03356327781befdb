"""The one loop: a world, its organisms, and the rules of the run, stepped together.

A `Scene` owns a World, the bodies in it, the organisms they belong to, an eye (if they
see) and `rules`: the world's side of an experiment (replication's factory, docking,
fission and stage budget) or none (a rollout). Every physics job steps a Scene: a rollout
is a Scene with one organism (`manoeuvre` logs one, `evolve` scores thousands, the
Gymnasium env steps one), replication a Scene with many (the PettingZoo env steps that).
Nothing else in the package steps the world.

One physics step (`_advance`), in this order:
1. on a control tick, the rules' turn (`on_tick`: present modules, dock what touches);
2. the rules watch each organism (`watch`: a stage out of time, fission at the middle
   servo), which may replace organisms;
3. each organism's mind gets its percept: what it asks for (`Mind.wants`) and what the
   world did to its body since its last step (`deliver`); it returns an `Action`, whose
   targets its body takes, whose events go out, and whose tally the rules' ledger counts.
   A snapshot's `Frame` (the renderer's truth) goes to `on_look`, never to the mind;
4. the world steps.
`step()` runs one control tick of these; `run(until, watchers)` runs them until a step
count or a condition, calling each watcher at its own rate (a sampler, a camera log,
progress) and the final samplers once at the end.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any, Protocol

from selfrep_cli.behaviour.eyes import Eye, Frame
from selfrep_cli.behaviour.organism import Organism
from selfrep_cli.behaviour.percept import EMPTY, NO_TALLY, Action, Happened, Percept
from selfrep_cli.body.kinematics import body_heading_in_head_frame
from selfrep_cli.world import World

Event = dict[str, Any]
REST = "done"  # the intent of an organism that has finished (the policy's State.done)


class Rules(Protocol):
    """The world's side of an experiment, as the scene calls it."""

    def on_tick(self, scene: Scene) -> None: ...

    def watch(self, scene: Scene, organism: Organism) -> None: ...

    def note(self, scene: Scene, organism: Organism, action: Action) -> None: ...

    def done(self, scene: Scene) -> bool: ...


@dataclass(frozen=True)
class Watcher:
    """A callback every `every` physics steps (and once more at the end, if `final`)."""

    every: int
    call: Callable[[Scene], None]
    final: bool = False


class Scene:
    def __init__(
        self,
        world: World,
        tick_steps: int,
        eye: Eye | None = None,
        rules: Rules | None = None,
        populate: Callable[[Scene, int], None] | None = None,
        on_event: Callable[[Event], None] | None = None,
        on_look: Callable[[Organism, Percept, Frame], None] | None = None,
    ) -> None:
        self.world, self.tick_steps = world, tick_steps
        self.eye, self.rules = eye, rules
        self.populate = populate
        self.on_event, self.on_look = on_event, on_look
        self.organisms: list[Organism] = []
        self.everyone: dict[str, Organism] = {}  # every organism that lived, by name
        # What the servos make of the targets (faults.servo_noise_rad); None: exactly them.
        self.actuate: Callable[[str, list[float], int], list[float]] | None = None
        self._pending: dict[str, list[Happened]] = {}

    # -- the scene's contents ---------------------------------------------------------
    @property
    def now(self) -> int:
        return self.world.steps

    @property
    def time_s(self) -> float:
        return self.world.time

    def steps(self, seconds: float) -> int:
        return max(1, round(seconds / self.world.physics.dt))

    def emit(self, organism: str | None, kind: str, **details: Any) -> None:
        if self.on_event is not None:
            self.on_event({"time_s": self.time_s, "organism": organism, "event": kind, **details})

    def add(self, organism: Organism) -> Organism:
        self.organisms.append(organism)
        self.everyone[organism.name] = organism
        self.emit(organism.name, "born", modules=organism.modules, generation=organism.generation)
        return organism

    def remove(self, organism: Organism) -> tuple[Happened, ...]:
        """Take an organism out; returns the changes to its body it has not felt yet."""
        self.organisms.remove(organism)
        return tuple(self._pending.pop(organism.name, ()))

    def deliver(self, organism: Organism, happened: Happened) -> None:
        """What the world did to an organism's body: it feels it on its next step."""
        self._pending.setdefault(organism.name, []).append(happened)

    def reset(self, seed: int = 0) -> None:
        """An empty world with its clock at zero, then `populate(scene, seed)`: the same
        numbers as a new world (tests/test_scene.py). A world never used is new already."""
        if self.world.steps or self.world.bodies:
            self.world.reset()
        self.organisms, self.everyone, self._pending = [], {}, {}
        self.actuate = None
        if self.populate is not None:
            self.populate(self, seed)

    def done(self) -> bool:
        return self.rules is not None and self.rules.done(self)

    # -- the loop -----------------------------------------------------------------------
    def sense(self, organism: Organism, step: int, happened: tuple[Happened, ...] = ()) -> Percept:
        """Read what the organism asked for, and nothing else."""
        wants = organism.mind.wants(step, happened)
        if not wants.anything:
            return Percept(happened=happened) if happened else EMPTY
        body = organism.body
        joints = tuple(body.joint_angles()) if wants.joints else None
        eye = self.eye
        if eye is not None:
            if wants.gyro:
                eye.gyro(self.world, body, organism.name)
            if wants.glance:
                eye.glance(self.world, body, organism.name)
        if not (wants.look and eye is not None):
            return Percept(joints, happened=happened)
        view, flow, frame = eye.look(self.world, body, organism.name)
        heading = body_heading_in_head_frame(body.genotype, joints)
        percept = Percept(joints, heading, view, flow, happened)
        if self.on_look is not None:
            self.on_look(organism, percept, frame)
        return percept

    def _advance(self) -> None:
        now = self.now
        rules = self.rules
        if rules is not None:
            if now % self.tick_steps == 0:
                rules.on_tick(self)
            for organism in list(self.organisms):
                rules.watch(self, organism)
        pending = self._pending
        for organism in self.organisms:
            if organism.resting and organism.name not in pending:
                continue  # at rest: its targets hold in the servos, it has nothing to decide
            happened = tuple(pending.pop(organism.name)) if organism.name in pending else ()
            action = organism.mind.act(now, self.sense(organism, now, happened))
            intent, previous, organism.action = organism.intent, organism.action, action
            organism.resting = (
                action.intent == REST
                and previous is not None
                and previous.targets == action.targets
                and organism.body.holds_targets
            )
            if organism.resting:
                organism.body.rest()
            if action.events or action.tally is not NO_TALLY:
                self.publish(organism, action)
            if action.intent != intent:
                self.emit(organism.name, "state", state=action.intent, reason=action.reason or "")
            targets = action.targets
            if self.actuate is not None:
                targets = self.actuate(organism.name, targets, now)
            organism.body.drive(targets)
        self.world.step()

    def publish(self, organism: Organism, action: Action) -> None:
        """An action's events, and its tally for the rules' ledger."""
        for kind, details in action.events:
            self.emit(organism.name, kind, **details)
        if self.rules is not None:
            self.rules.note(self, organism, action)

    def step(self) -> None:
        """One control tick."""
        for _ in range(self.tick_steps):
            self._advance()

    def run(self, until: int | Callable[[], bool], watchers: Sequence[Watcher] = ()) -> None:
        """Physics steps until the world's step count reaches `until`, or `until()` holds."""
        stop = until if callable(until) else (lambda: self.world.steps >= until)
        while not stop():
            now = self.world.steps
            for w in watchers:
                if now % w.every == 0:
                    w.call(self)
            self._advance()
        for w in watchers:
            if w.final:
                w.call(self)
