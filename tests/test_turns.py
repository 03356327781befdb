"""The manoeuvres' mechanism in physics, with an ideal CPG in place of a trained network:
what is left to test is the dispatch, the pulse and the body."""

from __future__ import annotations

from selfrep_cli.behaviour import RolloutSpec, manoeuvre_plan, rollout
from selfrep_cli.body import BodyGenotype, ModuleGene, ServoGene
from selfrep_cli.brain.ideal import IdealCpg
from selfrep_cli.world import FrictionModel, PhysicsSettings


def drive(behaviour: str, level: float = 0.3, ticks: int = 100) -> tuple[float, float]:
    """Heading change (degrees) and progress along the start heading (m) of the 4-module
    body after `ticks` iterations, the turn's pulse on the default servo."""
    plan = manoeuvre_plan(behaviour, 3)
    brain = IdealCpg(3, held={s: level * plan.pulse_sign for s in plan.pulse_servos})
    spec = RolloutSpec(
        BodyGenotype.chain(4, ModuleGene(), ServoGene()),
        PhysicsSettings(),
        FrictionModel(),
        plan,
        1 / 3,
        24,
        ticks,
        sample_every=24,
    )
    m = rollout(spec, brain).metrics
    return m["heading_change_deg"], m["progress_along_heading_m"]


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
