"""The manoeuvres' mechanism in physics, with an ideal CPG in place of a trained network.

A sine obeys x[t+1] = 2·cos(ω)·x[t] − x[t−1] exactly, so this brain holds its wave forever;
what is left to test is the dispatch, the pulse and the body.
"""

from __future__ import annotations

import math

import numpy as np

from selfrep_cli.behaviour import CpgController, DispatchPlan, manoeuvre_plan
from selfrep_cli.behaviour.loop import run_controller
from selfrep_cli.body import BodyGenotype, ModuleGene, ServoGene
from selfrep_cli.world import FrictionModel, PhysicsSettings, World

PERIOD = 24  # ticks
TICK = 24  # physics steps per tick (0.1 s)


def drive(behaviour: str, level: float = 0.3, ticks: int = 100) -> tuple[float, float]:
    """Heading change (degrees) and progress along the start heading (m) of the 4-module
    body after `ticks` iterations, the turn's pulse on the default servo."""
    plan = manoeuvre_plan(behaviour, 3)
    held = np.zeros(3, dtype=bool)
    held[list(plan.pulse_servos)] = True
    pulse = level * plan.pulse_sign
    omega = 2 * math.pi / PERIOD

    def ideal_cpg(window: np.ndarray) -> np.ndarray:
        return np.where(held, pulse, 2 * math.cos(omega) * window[:, 0] - window[:, 1])

    seed = np.array([[pulse if h else 0.4 * math.sin(omega * t) for h in held] for t in range(3)])
    controller = CpgController(ideal_cpg, seed, DispatchPlan(plan.order, PERIOD / 3), TICK)
    with World(PhysicsSettings(), FrictionModel()) as world:
        body = world.add_body(BodyGenotype.chain(4, ModuleGene(), ServoGene()))
        trace = run_controller(world, body, controller, ticks * TICK, TICK)
    heading = np.unwrap(trace.array("heading"))
    moved = (trace.array("com")[-1] - trace.array("com")[0])[:2]
    progress = moved @ np.array([math.cos(heading[0]), math.sin(heading[0])])
    return math.degrees(heading[-1] - heading[0]), float(progress)


def test_forward_goes_head_first_and_backward_tail_first():
    assert drive("forward")[1] > 0.1
    assert drive("backward")[1] < -0.1


def test_the_two_turns_turn_in_opposite_senses():
    anticlockwise, _ = drive("anticlockwise")
    clockwise, _ = drive("clockwise")
    assert anticlockwise > 3.0 and clockwise < -3.0


def test_the_more_the_head_joint_is_bent_the_sharper_the_turn():
    assert manoeuvre_plan("anticlockwise", 3).pulse_servos == (0,)  # thesis servo 3: the head
    turns = [drive("anticlockwise", level)[0] for level in (0.15, 0.3, 0.45)]
    assert 0 < turns[0] < turns[1] < turns[2]
