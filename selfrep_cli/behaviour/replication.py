"""The world's side of replication (thesis §4.2, stages 1–4), as a scene's rules.

The organisms decide (behaviour/policy.py, in their minds); the world does the rest: the
factory presents modules, a head that touches one while its organism scans or homes docks
it (the supervisor rebuilds the body with one more module), a 6-module body (stage 4) lets go
at its middle servo when that servo passes 0 rad (binary fission
into two bodies, each with a copy of the mind, genome included), and a stage that runs past
`stage_budget_s` of simulated time ends the run as failed. Each change of body reaches the
organism as a percept on its next step (`Scene.deliver`): it grows its own brain for the
new body. The rules never write a mind or call into it. The ledger keeps each organism's
stage, and every finished stage for the report. Nothing here touches files: events go out
through the scene.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from selfrep_cli.behaviour import lineage
from selfrep_cli.behaviour.eyes import Eye
from selfrep_cli.behaviour.gait import Gait, repertoire
from selfrep_cli.behaviour.mind import Mind, Policy, offspring
from selfrep_cli.behaviour.organism import Organism, servo_limits
from selfrep_cli.behaviour.percept import Action, Change, Happened
from selfrep_cli.behaviour.policy import (
    FINAL_MODULES,
    SPLIT_SERVO,
    ReplicationPolicy,
    ReplicationSettings,
    State,
)
from selfrep_cli.behaviour.scene import Scene
from selfrep_cli.body import BodyGenotype, BuiltBody, ModuleGene
from selfrep_cli.brain import GenomeLibrary
from selfrep_cli.vision.lamp import LampSpec
from selfrep_cli.world import World
from selfrep_cli.world.factory import Factory, FactorySettings, Presented
from selfrep_cli.world.faults import Faults, ServoNoise, fault_rng
from selfrep_cli.world.supervisor import dock_at_head, split

__all__ = ["FINAL_MODULES", "Replication", "ReplicationSettings", "ReplicationSetup"]


@dataclass
class StageEntry:
    """One organism's current stage, as the ledger counts it."""

    stage: int
    started_s: float
    counters: dict[str, int] = field(
        default_factory=lambda: {"scan_turns": 0, "snapshots": 0, "seen": 0}
    )
    walked_m: float = 0.0
    last_com: np.ndarray | None = None


class Replication:
    """The rules of a replication scene: factory, supervisor, stage budget and ledger."""

    def __init__(
        self,
        factory: Factory,
        settings: ReplicationSettings,
        docks: ModuleGene | None = None,
        dock_failure: float = 0.0,
        seed: int = 0,
    ) -> None:
        self.factory, self.settings = factory, settings
        # A touch that fails to latch (faults.dock_failure): the latch is tried again only
        # once the head has lost contact and touches anew.
        self.dock_failure, self._latch_rng = dock_failure, fault_rng(seed, 1)
        self.unlatched: set[str] = set()
        self.latch_failures = 0
        # The module a dock adds to an organism: the spare as the organism carries it (lit,
        # with the sibling cue's lamp), or the factory's own.
        self.docks = docks or factory.module
        self.stages: dict[str, StageEntry] = {}
        self.finished: list[dict[str, Any]] = []  # every completed stage, all organisms
        self.failure: str | None = None
        self.fissions = 0
        self.parent_of: dict[str, str] = {}

    def start(self, scene: Scene, organism: Organism) -> None:
        """The first organism: it scans for its first module."""
        scene.add(organism)
        self.stages[organism.name] = StageEntry(organism.modules - 2, scene.time_s)

    # -- the scene's calls ----------------------------------------------------------------
    def done(self, scene: Scene) -> bool:
        return self.failure is not None or all(o.intent == State.done for o in scene.organisms)

    def on_tick(self, scene: Scene) -> None:
        self.factory.restock([o.body for o in scene.organisms])
        for organism in list(scene.organisms):
            entry = self.stages[organism.name]
            com = organism.body.centre_of_mass()[:2]
            if entry.last_com is not None:
                entry.walked_m += float(np.linalg.norm(com - entry.last_com))
            entry.last_com = com
            if organism.intent not in (State.scan, State.home):
                continue
            spare = self.factory.touched_by(organism.body)
            if spare is None:
                self.unlatched.discard(organism.name)
            elif organism.name not in self.unlatched:
                if self.dock_failure and self._latch_rng.random() < self.dock_failure:
                    self._latch_fails(scene, organism, spare)
                else:
                    self._dock(scene, organism, spare)

    def watch(self, scene: Scene, organism: Organism) -> None:
        state = organism.intent
        entry = self.stages[organism.name]
        if state in (State.scan, State.home, State.split) and (
            scene.time_s - entry.started_s > self.settings.stage_budget_s
        ):
            self.failure = (
                f"{organism.name} ran out of its stage budget "
                f"({self.settings.stage_budget_s:g} s simulated) in stage {entry.stage} "
                f"while in {state}"
            )
            scene.emit(organism.name, "budget exhausted", stage=entry.stage, state=str(state))
            scene.deliver(organism, Happened(Change.out_of_time, organism.servos))
        if self.settings.stages == FINAL_MODULES - 2 and organism.modules == FINAL_MODULES:
            # Stage 4 ends in fission, from the step the last module docks: the world's
            # mechanism, not the organism's decision (it learns of it as it happens).
            angle = organism.body.joint_angles()[SPLIT_SERVO]
            if abs(angle) < self.settings.split_tolerance:
                self._split(scene, organism)

    def note(self, scene: Scene, organism: Organism, action: Action) -> None:
        entry, tally = self.stages[organism.name], action.tally
        if tally.began_stage:
            entry.stage, entry.started_s = 1, scene.time_s
        entry.counters["snapshots"] += tally.snapshots
        entry.counters["seen"] += tally.seen
        entry.counters["scan_turns"] += tally.scan_turns

    # -- the supervisor's work ------------------------------------------------------------
    def _finish_stage(self, scene: Scene, organism: Organism, ended_by: str) -> None:
        entry = self.stages[organism.name]
        row = {
            "organism": organism.name,
            "generation": organism.generation,
            "stage": entry.stage,
            "modules": entry.stage + 2,
            "ended_by": ended_by,
            "started_s": entry.started_s,
            "simulated_s": scene.time_s - entry.started_s,
            "walked_m": entry.walked_m,
            **entry.counters,
        }
        self.finished.append(row)
        scene.emit(
            organism.name, "stage ended", **{k: v for k, v in row.items() if k != "organism"}
        )
        entry.counters = {"scan_turns": 0, "snapshots": 0, "seen": 0}
        entry.walked_m = 0.0
        entry.started_s = scene.time_s

    def _latch_fails(self, scene: Scene, organism: Organism, spare: Presented) -> None:
        self.latch_failures += 1
        self.unlatched.add(organism.name)
        scene.emit(organism.name, "latch failed", spare=spare.name)
        scene.deliver(organism, Happened(Change.latch_failed, organism.servos))

    def _dock(self, scene: Scene, organism: Organism, spare: Presented) -> None:
        scene.emit(organism.name, "touched", spare=spare.name)
        self.factory.take(spare)
        body = dock_at_head(scene.world, organism.body, self.docks)
        organism.body = body
        scene.deliver(organism, Happened(Change.docked, body.genotype.servo_count))
        head = body.module_poses()[0][0]
        scene.emit(
            organism.name,
            "docked",
            spare=spare.name,
            modules=body.module_count,
            head_xy=[float(head[0]), float(head[1])],
        )
        scene.emit(organism.name, "grown", modules=body.module_count, servos=organism.servos)
        self._finish_stage(scene, organism, "dock")
        self.stages[organism.name].stage += 1

    def _split(self, scene: Scene, parent: Organism) -> None:
        front_body, rear_body = split(scene.world, parent.body, SPLIT_SERVO)
        self.fissions += 1
        self._finish_stage(scene, parent, "fission")
        # A dock the parent has not felt yet (it split on the step it docked): each half
        # feels it first, then which half it is.
        unfelt = scene.remove(parent)
        names = [lineage.child(parent.name, k) for k in lineage.HALVES]
        scene.emit(parent.name, "split", into=names)
        halves = ((front_body, Change.front_half), (rear_body, Change.rear_half))
        for name, (body, half) in zip(names, halves, strict=True):
            child = Organism(name, body, offspring(parent.mind), parent.generation + 1)
            scene.add(child)
            for happened in (*unfelt, Happened(half, body.genotype.servo_count)):
                scene.deliver(child, happened)
            self.stages[child.name] = StageEntry(child.modules - 2, scene.time_s)
            self.parent_of[child.name] = parent.name


def replicating_mind(
    scene: Scene,
    body: BuiltBody,
    library: GenomeLibrary,
    policy: Policy,
    lag_periods: float | None = None,
    blend_s: float = 0.0,
) -> Mind:
    """A first organism's mind in `scene`: its genome's moves for `body`, the scene's
    control tick, and a glance ahead of each look if the scene's eye wants one."""
    dt = scene.world.physics.dt
    servos = body.genotype.servo_count
    blend_steps = max(1, round(blend_s / dt)) if blend_s else 0
    gait = Gait(
        repertoire(library, servos, lag_periods),
        servos,
        scene.tick_steps,
        blend_steps=blend_steps,
        limits=servo_limits(body),
    )
    lead = scene.eye.lead_s if scene.eye is not None else 0.0
    glance = round(lead / dt) if lead else 0
    return Mind(gait, dt, library, lag_periods, policy, glance_lead=glance)


@dataclass(frozen=True)
class ReplicationSetup:
    """Everything a replication scene is made of: the factory's layout, the first
    organism's body and genome, its eye (made once the factory exists: the oracle reads
    it), the stage machine's settings, and what decides for the organisms (the
    replication policy, or an outside agent's: `policy`)."""

    factory: FactorySettings
    module: ModuleGene
    start: BodyGenotype
    library: GenomeLibrary
    settings: ReplicationSettings
    eye: Callable[[Factory], Eye]
    lag_periods: float | None = None
    blend_s: float = 0.5
    policy: Callable[[ReplicationSettings], Policy] = ReplicationPolicy
    # Every module of an organism carries this lamp (the sibling cue); None: no lamp.
    lamp: LampSpec | None = None
    faults: Faults = field(default_factory=Faults)

    def populate(self, scene: Scene, seed: int) -> None:
        """The factory, the rules, the eye and the first organism, in an empty world."""
        factory = Factory(scene.world, self.factory, self.module)
        lit = self.lamp.lit(self.module) if self.lamp is not None else None
        dock_failure = self.faults.dock_failure
        rules = Replication(factory, self.settings, lit, dock_failure, seed)
        scene.rules, scene.eye = rules, self.eye(factory)
        if self.faults.servo_noise_rad:
            noise = ServoNoise(self.faults.servo_noise_rad, scene.tick_steps, fault_rng(seed, 2))
            scene.actuate = noise.apply
        start = self.start
        if lit is not None:
            start = replace(start, modules=tuple(lit for _ in start.modules))
        body = scene.world.add_body(start)
        policy = self.policy(self.settings)
        mind = replicating_mind(scene, body, self.library, policy, self.lag_periods, self.blend_s)
        rules.start(scene, Organism(lineage.FIRST, body, mind))


def replication_scene(
    world: World,
    setup: ReplicationSetup,
    tick_steps: int,
    on_event: Callable[[dict[str, Any]], None] | None = None,
    seed: int = 0,
) -> Scene:
    """A replication, ready to run: `scene.run(scene.done)`; `scene.rules` is its
    `Replication` (the ledger, the factory)."""
    scene = Scene(world, tick_steps, populate=setup.populate, on_event=on_event)
    scene.reset(seed)
    return scene
