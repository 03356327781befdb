"""`colony_v0`: the replication Scene as a PettingZoo `ParallelEnv`.

Agents are organisms. Each step every live agent chooses a manoeuvre (`MANOEUVRES`), which
its brain runs for `look_s` of simulated time; its mind takes a snapshot at the end of the
step, and its observation is what it sensed then (`OutsidePolicy`, the same seam the
organisms' own policy uses): the eye's verdict (seen, bearing, apparent size, near), its
module count and its joint angles. The dock and the split are the world's doing: a
head that touches a presented module docks it (reward 1), a 6-module body splits at its
middle servo when that servo passes 0 rad (reward 1; the parent ends, `terminated`, and
its two copies appear as new agents in the same step). An organism that completes its
last generation rests (terminated). `possible_agents` is the whole lineage the
generations asked can make: o1, o1.1, o1.2, o1.1.1, …

The world is the one `selfrep replicate` lays out by rule for the generations asked (a ring
of dispensers with stock for the whole colony, placed from the reset's seed), or
`dispensers=` a list of yours. The eye is the organisms' own: the head camera with the
classifier `selfrep replicate` trains (`eye="camera"`, the default; trained once and kept
in the artefact cache, or `classifier=` one you have) reading the organisms' lamps (the
sibling cue; `lamp=False`: the thesis's eye alone), or the oracle (`eye="oracle"`: the
true positions within the camera's range and field of view, a named fast option).

    from selfrep_cli.envs import colony_v0
    env = colony_v0.parallel_env(generations=2)  # eye="oracle": the fast named option
    observations, infos = env.reset(seed=0)
    while env.agents:
        actions = {a: env.action_space(a).sample() for a in env.agents}
        observations, rewards, terminations, truncations, infos = env.step(actions)
"""

from __future__ import annotations

import functools
import math
import os
from collections.abc import Callable
from dataclasses import replace
from pathlib import Path
from typing import Any, ClassVar

import numpy as np
from gymnasium import spaces
from pettingzoo import ParallelEnv

from selfrep_cli.behaviour import lineage
from selfrep_cli.behaviour.controller import ControllerSettings
from selfrep_cli.behaviour.eyes import Eye, Sensing, build_eye, oracle_for
from selfrep_cli.behaviour.outside import OutsidePolicy
from selfrep_cli.behaviour.policy import ReplicationSettings, State
from selfrep_cli.behaviour.replication import ReplicationSetup, replication_scene
from selfrep_cli.behaviour.scene import Scene
from selfrep_cli.body import BodyGenotype, ModuleGene, ServoGene
from selfrep_cli.brain import GenomeLibrary
from selfrep_cli.brain.ideal import ideal_library
from selfrep_cli.record.history import ColonyHistory, Lifecycle, lifecycle_event
from selfrep_cli.vision.classifier import GaussianBayes
from selfrep_cli.vision.eye import EyeSettings
from selfrep_cli.vision.lamp import LampSpec
from selfrep_cli.vision.training import trained_eye
from selfrep_cli.world import FrictionModel, PhysicsSettings, World
from selfrep_cli.world.factory import DispenserSpec, Factory, FactorySettings
from selfrep_cli.world.layouts import Layout, LayoutRule

MANOEUVRES = ("hold", "forward", "backward", "anticlockwise", "clockwise")
MAX_SERVOS = 5
# seen, bearing (rad), apparent size (1/m, the oracle's), near, modules, then joint angles.
LOW = np.array([0.0, -math.pi, 0.0, 0.0, 0.0, *[-math.pi] * MAX_SERVOS], dtype=np.float32)
HIGH = np.array([1.0, math.pi, 100.0, 1.0, 6.0, *[math.pi] * MAX_SERVOS], dtype=np.float32)


def parallel_env(**kwargs: Any) -> ColonyEnv:
    return ColonyEnv(**kwargs)


class ColonyEnv(ParallelEnv):
    metadata: ClassVar[dict[str, Any]] = {"name": "selfrep_colony_v0", "render_modes": []}

    def __init__(
        self,
        generations: int = 1,
        library: GenomeLibrary | None = None,
        dispensers: tuple[DispenserSpec, ...] | None = None,
        look_s: float = 1.0,
        stage_budget_s: float = 900.0,
        max_steps: int = 2000,
        start_modules: int = 3,
        eye: str = "camera",
        classifier: GaussianBayes | None = None,
        lamp: bool = True,
    ) -> None:
        self.generations, self.look_s, self.max_steps = generations, look_s, max_steps
        self.possible_agents = lineage.names(generations)
        module, servo = ModuleGene(), ServoGene()
        settings = ReplicationSettings(
            stages=4, generations=generations, stage_budget_s=stage_budget_s
        )
        settings.validate()
        # A list of dispensers, or (None) the world `selfrep replicate` lays out by rule for
        # the generations asked, placed from the seed at each reset.
        ring = FactorySettings(rule=LayoutRule(kind=Layout.ring))
        self.factory = FactorySettings(dispensers) if dispensers else ring
        eye_settings = EyeSettings(lamp=LampSpec() if lamp else None)
        self.setup = ReplicationSetup(
            self.factory,
            module,
            BodyGenotype.chain(start_modules, module, servo),
            library or ideal_library(),
            settings,
            self._eye(Sensing(eye), classifier, eye_settings),
            policy=lambda s: OutsidePolicy(s, look_s),
            lamp=eye_settings.lamp,
        )
        self.world = World(PhysicsSettings(), FrictionModel())
        self.tick_steps = ControllerSettings().tick_steps(self.world.physics.dt)
        self.scene: Scene | None = None

    @staticmethod
    def _eye(
        sensing: Sensing, classifier: GaussianBayes | None, settings: EyeSettings
    ) -> Callable[[Factory], Eye]:
        """The head camera and its classifier (trained once, or read from the artefact
        cache, as `selfrep replicate` trains it), with the organisms' lamp (the sibling
        cue) unless `lamp=False`, or the oracle, a named fast option."""
        if sensing == Sensing.oracle:
            return oracle_for(settings)
        if classifier is None:
            cache = Path(os.environ.get("SELFREP_CACHE", "runs/cache"))
            classifier, _, _ = trained_eye(
                settings.camera, settings.training, settings.module, cache
            )
        return lambda factory: build_eye(settings, classifier, obstacle_cue=False)

    @functools.cache  # noqa: B019 (one space per agent name, as PettingZoo asks)
    def observation_space(self, agent: str) -> spaces.Space:
        return spaces.Box(LOW, HIGH, dtype=np.float32)

    @functools.cache  # noqa: B019
    def action_space(self, agent: str) -> spaces.Space:
        return spaces.Discrete(len(MANOEUVRES))

    def _observe(self, organism) -> np.ndarray:
        """What its mind sensed at its last snapshot, and the modules it has (its body
        knows them from birth: a half of a fission has not yet looked)."""
        policy = organism.mind.policy
        view, angles = policy.view, policy.joint_angles or ()
        angles = list(angles[:MAX_SERVOS])
        padded = [*angles, *[0.0] * (MAX_SERVOS - len(angles))]
        values = [
            float(view.seen) if view else 0.0,
            (view.bearing or 0.0) if view else 0.0,
            view.size if view else 0.0,
            float(view.near) if view else 0.0,
            float(organism.modules),
            *padded,
        ]
        return np.clip(np.array(values, dtype=np.float32), LOW, HIGH)

    def _live(self) -> dict[str, Any]:
        return {o.name: o for o in self.scene.organisms if o.intent != State.done}

    def history(self) -> ColonyHistory:
        """The episode so far as a colony's history (record/history.py): population,
        doublings, lineage, homing times, the stage table, as `selfrep replicate` reports."""
        return ColonyHistory.from_events(self._events, self.scene.time_s if self.scene else 0.0)

    def _note(self, message: dict[str, Any]) -> None:
        typed = lifecycle_event(message)
        if typed is not None:
            self._events.append(typed)

    def reset(self, seed: int | None = None, options: dict | None = None):
        self._events: list[Lifecycle] = []
        placed = self.factory.placed(seed or 0, self.generations)
        setup = replace(self.setup, factory=placed)
        self.scene = replication_scene(self.world, setup, self.tick_steps, self._note, seed or 0)
        self.scene.run(1)  # the first snapshot: the first observation
        self.steps = 0
        self._finished: set[str] = set()  # terminated or truncated: never an agent again
        live = self._live()
        self.agents = list(live)
        self._modules = {n: o.modules for n, o in live.items()}
        self._last = {n: self._observe(o) for n, o in live.items()}
        return dict(self._last), {n: {} for n in self.agents}

    def step(self, actions: dict[str, int]):
        scene = self.scene
        for name, organism in self._live().items():
            if name in actions:
                organism.mind.policy.choice = MANOEUVRES[int(actions[name])]
        before = set(self.agents)
        end = scene.now + scene.steps(self.look_s)
        scene.run(lambda: scene.now >= end or scene.done())
        self.steps += 1
        live = self._live()
        everyone = scene.everyone
        rewards, terminations, truncations, observations, infos = {}, {}, {}, {}, {}
        # Organisms a truncation ended stay unfinished in the scene; they are not agents.
        for name in before | (set(live) - self._finished):
            organism = everyone[name]
            gained = organism.modules - self._modules.get(name, organism.modules)
            split = name in before and name not in live and organism not in scene.organisms
            rewards[name] = float(max(gained, 0) + split)
            terminations[name] = name not in live
            truncations[name] = self.steps >= self.max_steps and name in live
            removed = organism not in scene.organisms  # split: its body is gone
            if not removed:
                self._last[name] = self._observe(organism)
            observations[name] = self._last[name]
            infos[name] = {"modules": organism.modules, "state": str(organism.intent)}
            self._modules[name] = organism.modules
        if scene.rules.failure:
            truncations = {n: True for n in observations}
        self.agents = [n for n in observations if not (terminations[n] or truncations[n])]
        self._finished |= set(observations) - set(self.agents)
        return observations, rewards, terminations, truncations, infos

    def close(self) -> None:
        self.world.close()
