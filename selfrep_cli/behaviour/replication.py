"""The world's side of replication (thesis §4.2, stages 1–4), as a scene's rules.

The organisms decide (behaviour/policy.py); the world does the rest: the factory presents
modules, a head that touches one docks it (the supervisor rebuilds the body with one more
module, and the brain is recomposed from the organism's own genome for one more servo),
a 6-module body lets go at its middle servo when that servo passes 0 rad (binary fission
into two copies carrying the genome, each walking away head first), and a stage that runs
past `stage_budget_s` of simulated time ends the run as failed. The ledger keeps each
organism's stage, and every finished stage for the report. Nothing here touches files:
events go out through the scene.
"""

from __future__ import annotations

import copy
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from selfrep_cli.behaviour.eyes import Eye
from selfrep_cli.behaviour.organism import Organism, repertoire
from selfrep_cli.behaviour.policy import (
    FINAL_MODULES,
    SPLIT_SERVO,
    Decision,
    ReplicationPolicy,
    ReplicationSettings,
    State,
)
from selfrep_cli.behaviour.scene import Scene
from selfrep_cli.body import BodyGenotype, ModuleGene
from selfrep_cli.brain import GenomeLibrary
from selfrep_cli.world import World
from selfrep_cli.world.factory import Factory, FactorySettings, Presented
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
        lag_periods: float | None = None,
        autonomous: bool = True,
    ) -> None:
        self.factory, self.settings = factory, settings
        self.policy = ReplicationPolicy(settings)
        # False: the organisms' manoeuvres come from outside (the PettingZoo env's agents);
        # the world still docks, splits and keeps the ledger.
        self.autonomous = autonomous
        self.lag_periods = lag_periods
        self.stages: dict[str, StageEntry] = {}
        self.finished: list[dict[str, Any]] = []  # every completed stage, all organisms
        self.failure: str | None = None
        self.fissions = 0
        self.parent_of: dict[str, str] = {}

    def start(self, scene: Scene, organism: Organism) -> None:
        """The first organism: it scans for its first module."""
        organism.policy = self.policy if self.autonomous else None
        scene.add(organism)
        self.stages[organism.name] = StageEntry(organism.modules - 2, scene.time_s)

    # -- the scene's calls ----------------------------------------------------------------
    def stock_left(self) -> bool:
        return self.factory.remaining > 0

    def done(self, scene: Scene) -> bool:
        return self.failure is not None or all(
            o.memory.state == State.done for o in scene.organisms
        )

    def on_tick(self, scene: Scene) -> None:
        self.factory.restock([o.body for o in scene.organisms])
        for organism in list(scene.organisms):
            entry = self.stages[organism.name]
            com = organism.body.centre_of_mass()[:2]
            if entry.last_com is not None:
                entry.walked_m += float(np.linalg.norm(com - entry.last_com))
            entry.last_com = com
            if organism.memory.state not in (State.scan, State.home):
                continue
            spare = self.factory.touched_by(organism.body)
            if spare is not None:
                self._dock(scene, organism, spare)

    def watch(self, scene: Scene, organism: Organism) -> None:
        state = organism.memory.state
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
        if state == State.split:
            angle = organism.body.joint_angles()[SPLIT_SERVO]
            if abs(angle) < self.settings.split_tolerance:
                self._split(scene, organism)

    def note(self, scene: Scene, organism: Organism, decision: Decision) -> None:
        entry = self.stages[organism.name]
        if decision.began_stage:
            entry.stage, entry.started_s = 1, scene.time_s
        entry.counters["snapshots"] += decision.looked
        entry.counters["seen"] += decision.seen
        entry.counters["scan_turns"] += decision.scan_turns

    # -- the supervisor's work ------------------------------------------------------------
    def _finish_stage(self, scene: Scene, organism: Organism, ended_by: str) -> None:
        entry = self.stages[organism.name]
        self.finished.append(
            {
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
        )
        entry.counters = {"scan_turns": 0, "snapshots": 0, "seen": 0}
        entry.walked_m = 0.0
        entry.started_s = scene.time_s

    def _dock(self, scene: Scene, organism: Organism, spare: Presented) -> None:
        scene.emit(organism.name, "touched", spare=spare.name)
        self.factory.take(spare)
        body = dock_at_head(scene.world, organism.body, self.factory.module)
        assert organism.library is not None
        organism.regrow(
            body,
            repertoire(organism.library, body.genotype.servo_count, self.lag_periods),
            scene.now,
            targets_map=lambda old: [0.0, *old],  # the new joint docks straight
            history_map=lambda old: [old[0], *old],  # in phase with its neighbour, as trained
            manoeuvre="forward",
        )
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
        decision = self.policy.docked(organism.memory, body.module_count)
        organism.apply(decision, scene.now)
        scene.publish(organism, decision)

    def _split(self, scene: Scene, parent: Organism) -> None:
        front_body, rear_body = split(scene.world, parent.body, SPLIT_SERVO)
        self.fissions += 1
        self._finish_stage(scene, parent, "fission")
        scene.remove(parent)
        scene.emit(parent.name, "split", into=[f"{parent.name}.1", f"{parent.name}.2"])
        born = self.policy.newborn(parent.memory, scene.time_s)
        if not self.autonomous:  # no departure to sit out: the agent moves it from now on
            last = born.generation > self.settings.generations
            born = replace(born, state=State.done if last else State.scan)
        parent.memory.state = State.done

        # The rear half is turned round (its head is the parent's tail): its servos are the
        # parent's last ones, in reverse, with their angles' signs flipped.
        def rear(old: list[float]) -> list[float]:
            return [-v for v in old[SPLIT_SERVO + 1 :][::-1]]

        def front(old: list[float]) -> list[float]:
            return old[:SPLIT_SERVO]

        for k, (body, keep) in enumerate(((front_body, front), (rear_body, rear)), start=1):
            # A copy of the parent: its genome copied, its gait carried on.
            library = copy.deepcopy(parent.library)
            assert library is not None
            child = Organism(
                f"{parent.name}.{k}",
                parent.body,
                parent.moves,
                tick_steps=parent.tick_steps,
                blend_steps=parent.blend_steps,
                library=library,
                policy=self.policy if self.autonomous else None,
                memory=copy.copy(born),
                manoeuvre=parent.manoeuvre,
                controller=parent.controller,
                last_targets=list(parent.last_targets),
            )
            child.regrow(
                body,
                repertoire(library, body.genotype.servo_count, self.lag_periods),
                scene.now,
                targets_map=keep,
                history_map=keep,
                manoeuvre="forward",  # both walk away head first
            )
            scene.add(child)
            self.stages[child.name] = StageEntry(child.modules - 2, scene.time_s)
            self.parent_of[child.name] = parent.name


@dataclass(frozen=True)
class ReplicationSetup:
    """Everything a replication scene is made of: the factory's layout, the first
    organism's body and genome, its eye (made once the factory exists: the oracle reads
    it), and the stage machine's settings."""

    factory: FactorySettings
    module: ModuleGene
    start: BodyGenotype
    library: GenomeLibrary
    settings: ReplicationSettings
    eye: Callable[[Factory], Eye]
    lag_periods: float | None = None
    blend_s: float = 0.5
    autonomous: bool = True

    def populate(self, scene: Scene, seed: int) -> None:
        """The factory, the rules, the eye and the first organism, in an empty world."""
        factory = Factory(scene.world, self.factory, self.module)
        rules = Replication(factory, self.settings, self.lag_periods, self.autonomous)
        scene.rules, scene.eye = rules, self.eye(factory)
        body = scene.world.add_body(self.start)
        blend = max(1, round(self.blend_s / scene.world.physics.dt))
        moves = repertoire(self.library, body.genotype.servo_count, self.lag_periods)
        first = Organism(
            "o1", body, moves, scene.tick_steps, blend_steps=blend, library=self.library
        )
        rules.start(scene, first)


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
