"""Driving one body with one controller in a world, sampling what happened.

Per physics step: ask the controller for targets, run the servo law, step the world. At
the sampling rate: the centre of mass, the heading (the direction from the tail module to
the head module) and the joints, handed to `on_sample` as well so that a job can log them
without this room knowing about files.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from selfrep_cli.body import BuiltBody
from selfrep_cli.world import World


@dataclass
class Sample:
    time: float
    com: np.ndarray  # (3,)
    heading: float
    angles: np.ndarray
    targets: np.ndarray
    positions: np.ndarray  # (N, 3) module centres
    orientations: np.ndarray  # (N, 4) xyzw


@dataclass
class Trace:
    samples: list[Sample] = field(default_factory=list)

    def array(self, name: str) -> np.ndarray:
        return np.array([getattr(s, name) for s in self.samples])


class Controller:
    """What the loop needs of a brain instance (see behaviour.controller)."""

    def control(self, step: int, sense: Callable[[], Sequence[float]]) -> Sequence[float]:
        """The servo targets of physics step `step`; `sense()` reads the joint angles."""
        ...


def heading_of(positions: np.ndarray) -> float:
    d = positions[0] - positions[-1]
    return math.atan2(d[1], d[0])


def run_controller(
    world: World,
    body: BuiltBody,
    controller: Controller,
    steps: int,
    sample_every: int,
    on_sample: Callable[[Sample], None] | None = None,
    on_progress: Callable[[int], None] | None = None,
    sensor_every: int = 0,
    on_sensor: Callable[[int], None] | None = None,
) -> Trace:
    """Run `steps` physics steps. `on_sample` gets the body's state every `sample_every`
    steps; `on_sensor` (a slower sensor such as the camera) every `sensor_every` steps.

    Nothing is read from the simulator on a step that does not need it: the joints only
    when sampling, or when the controller or a Python servo law asks.
    """
    trace = Trace()
    targets = [0.0] * len(body.joints)
    for step in range(steps + 1):
        if step % sample_every == 0 or step == steps:
            angles = body.joint_angles()
            positions, orientations = body.module_poses()
            com = (body.masses[:, None] * positions).sum(axis=0) / body.masses.sum()
            sample = Sample(
                world.time,
                com,
                heading_of(positions),
                np.array(angles),
                np.array(targets),
                positions,
                orientations,
            )
            trace.samples.append(sample)
            if on_sample is not None:
                on_sample(sample)
        if step == steps:
            break
        if on_sensor is not None and sensor_every and step % sensor_every == 0:
            on_sensor(step)
        targets = body.drive(controller.control(step, body.joint_angles))
        world.step()
        if on_progress is not None and step % 240 == 0:
            on_progress(min(240, steps - step))
    return trace
