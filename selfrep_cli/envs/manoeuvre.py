"""`selfrep/Manoeuvre-v0`: one organism's rollout Scene as a Gymnasium environment.

The agent is the organism's brain: each `step` sets the servo targets of one control tick
(the controller ramps each servo to its new target over the tick, as the robot server
does). The observation is what the organism senses of itself (joint angles, its body's
heading; optionally the head camera's image), the reward the behaviour's progress in that
tick (forward/backward: along the start heading; turns: heading change in the turn's
sense), and `info["fitness"]` the episode so far scored as `selfrep evolve` scores it.
"""

from __future__ import annotations

import math
from typing import Any, ClassVar

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from selfrep_cli.behaviour import Behaviour, Scene
from selfrep_cli.behaviour.locomotion import locomotion_metrics
from selfrep_cli.behaviour.organism import Organism, servo_limits
from selfrep_cli.behaviour.outside import Puppet
from selfrep_cli.behaviour.rollout import default_spec, sample_of
from selfrep_cli.evolution.fitness import Fitness
from selfrep_cli.signals.waves import WaveSpec
from selfrep_cli.vision.camera import CameraSpec, head_pose, render
from selfrep_cli.world import World


class ManoeuvreEnv(gym.Env):
    metadata: ClassVar[dict[str, Any]] = {"render_modes": ["rgb_array"], "render_fps": 10}

    def __init__(
        self,
        modules: int = 4,
        behaviour: str = "forward",
        iterations: int = 100,
        camera: bool = False,
        camera_size: int = 64,
        render_mode: str | None = None,
    ) -> None:
        self.behaviour = Behaviour(behaviour)
        self.spec_ = default_spec("forward", modules, iterations)
        self.iterations, self.servos = iterations, modules - 1
        self.render_mode = render_mode
        self.fitness = Fitness.for_behaviour("auto", self.behaviour)
        self.sign = -1.0 if self.behaviour in ("backward", "clockwise") else 1.0
        self.camera = CameraSpec(width=camera_size, height=camera_size) if camera else None
        limit = float(self.spec_.genotype.edges[0].servo.upper)
        self.action_space = spaces.Box(-limit, limit, (self.servos,), np.float32)
        state = spaces.Box(-math.pi, math.pi, (self.servos + 1,), np.float32)
        if self.camera is None:
            self.observation_space: spaces.Space = state
        else:
            image = spaces.Box(0, 255, (camera_size, camera_size, 3), np.uint8)
            self.observation_space = spaces.Dict({"state": state, "image": image})
        self.world = World(self.spec_.physics, self.spec_.friction)
        self.scene = Scene(self.world, self.spec_.tick_steps, populate=self._populate)
        # The averaging window of the fitness: one period of the wave the networks learn.
        self.period_s = WaveSpec().period * self.spec_.tick_s

    def _populate(self, scene: Scene, seed: int) -> None:
        body = scene.world.add_body(self.spec_.genotype)
        self.puppet = Puppet(self.servos, self.spec_.tick_steps, servo_limits(body))
        scene.add(Organism("organism", body, self.puppet))

    @property
    def organism(self) -> Organism:
        return self.scene.organisms[0]

    def _observe(self) -> Any:
        sample = sample_of(self.organism, self.scene.time_s)
        state = np.array([*sample.angles, sample.heading], dtype=np.float32)
        state = np.clip(state, -math.pi, math.pi)
        if self.camera is None:
            return state
        return {"state": state, "image": self._image()}

    def _image(self) -> np.ndarray:
        lens, yaw = head_pose(self.organism.body)
        rgb, _ = render(self.world.client, self.camera or CameraSpec(), lens, yaw)
        return rgb.astype(np.uint8)

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        self.scene.reset(seed or 0)
        self.ticks = 0
        first = sample_of(self.organism, self.scene.time_s)
        self.samples = [first]
        self.start_heading = first.heading
        return self._observe(), {"fitness": 0.0}

    def step(self, action):
        self.puppet.command(np.asarray(action, dtype=float).tolist(), self.scene.now)
        before = self.samples[-1]
        self.scene.step()
        self.ticks += 1
        after = sample_of(self.organism, self.scene.time_s)
        self.samples.append(after)
        if self.behaviour in ("forward", "backward"):
            along = np.array([math.cos(self.start_heading), math.sin(self.start_heading)])
            progress = float((after.com[:2] - before.com[:2]) @ along)
        else:
            turn = after.heading - before.heading
            progress = math.atan2(math.sin(turn), math.cos(turn))
        truncated = self.ticks >= self.iterations
        info = {"fitness": self._fitness()}
        return self._observe(), self.sign * progress, False, truncated, info

    def _fitness(self) -> float:
        time = np.array([s.time for s in self.samples])
        com = np.array([s.com[:2] for s in self.samples])
        heading = np.array([s.heading for s in self.samples])
        metrics = locomotion_metrics(time, com, heading, max(self.ticks, 1), self.period_s)
        return float(self.fitness.score(metrics))

    def render(self):
        if self.render_mode == "rgb_array":
            return self._image()
        return None

    def close(self) -> None:
        self.world.close()
