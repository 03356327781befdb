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


def test_a_turn_is_dispatched_in_the_order_its_network_was_evolved_under():
    """`evolve --library turn_order=thesis` records the thesis's 2 → 1 → 3 in its turn
    networks; replication's repertoire and the stage rollouts then turn the 4-module body
    in it (and forward's order elsewhere), and the same network turns otherwise in it."""
    from dataclasses import replace
    from pathlib import Path

    from selfrep_cli.behaviour import stage_spec, turn_spec
    from selfrep_cli.behaviour.gait import repertoire
    from selfrep_cli.brain import GenomeLibrary, load_genome
    from selfrep_cli.brain.library import SHIPPED_LIBRARY

    shipped = {p.stem: load_genome(p) for p in Path(SHIPPED_LIBRARY).glob("*-*.json")}
    genomes = {  # as a network evolved before turn orders were recorded
        name: replace(g, training={k: v for k, v in g.training.items() if k != "turn_order"})
        for name, g in shipped.items()
    }
    forward_order, thesis_order = (manoeuvre_plan(b, 3).order for b in ("forward", "clockwise"))
    assert forward_order != thesis_order
    unrecorded = GenomeLibrary("retrain", genomes)
    assert unrecorded.turn_order(3) == "forward", "a network that records none: forward's"
    moves = repertoire(unrecorded, 3, None)
    assert moves["anticlockwise"].order == moves["clockwise"].order == forward_order

    def recording(name: str) -> GenomeLibrary:
        turn = genomes[name]
        training = {**turn.training, "turn_order": "thesis"}
        return GenomeLibrary("retrain", {**genomes, name: replace(turn, training=training)})

    moves = repertoire(recording("anticlockwise-3"), 3, None)
    assert moves["anticlockwise"].order == moves["clockwise"].order == thesis_order
    assert moves["forward"].order == forward_order
    five = repertoire(recording("anticlockwise-4"), 4, None)
    assert five["anticlockwise"].order == manoeuvre_plan("forward", 4).order, "none defined"

    chain = lambda n: BodyGenotype.chain(n, ModuleGene(), ServoGene())  # noqa: E731
    spec = stage_spec(chain, 4, PhysicsSettings(), FrictionModel(), None, 24, 100)
    library = GenomeLibrary("retrain", shipped)
    own = library.turn_order(3)  # the shipped 4-module turn was evolved in the thesis's order
    turned = {
        order: rollout(turn_spec(spec, order), library.brains(3)["anticlockwise"]).metrics[
            "heading_change_deg"
        ]
        for order in ("forward", "thesis")
    }
    other = "forward" if own == "thesis" else "thesis"
    assert turned[own] > turned[other] + 10.0, f"evolved in {own}: {turned}"
