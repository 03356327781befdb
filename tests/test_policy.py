"""Replication's decisions on hand-made percepts: no physics, no renderer, no world.

The policy sees a `Percept` and its own `Memory`; these tests give it the situations a
replicating organism meets (a module ahead, one near and to the side, a far one showing
behind a near one, nothing in view, a sibling in view) and read the decision.
"""

from __future__ import annotations

import ast
import dataclasses
import inspect
from pathlib import Path

import pytest

from selfrep_cli.behaviour import percept as percept_module
from selfrep_cli.behaviour import policy as policy_module
from selfrep_cli.behaviour.percept import Change, Flow, Happened, Percept, View
from selfrep_cli.behaviour.policy import Memory, ReplicationPolicy, ReplicationSettings, State

POLICY = ReplicationPolicy(ReplicationSettings())


def seen(bearing_deg: float, size: float = 0.01, near: bool = False) -> Percept:
    import math

    return Percept(
        joint_angles=(0.0, 0.0, 0.0),
        body_heading=0.0,
        view=View(True, math.radians(bearing_deg), size, near, posterior=0.99),
    )


NOTHING_IN_VIEW = Percept(
    joint_angles=(0.0, 0.0), body_heading=0.0, view=View(False, None, 0, False)
)


def test_a_module_ahead_is_homed_on_walking_forward():
    d = POLICY.decide(Memory(), seen(2.0), t=10.0)
    assert d.memory.state == State.home
    assert d.memory.manoeuvre == "forward"
    assert [kind for kind, _ in d.events] == ["detected"]
    assert d.look_in_s == POLICY.settings.look_s
    assert d.looked and d.seen


def test_a_module_well_to_one_side_is_turned_towards():
    d = POLICY.decide(Memory(), seen(20.0), t=10.0)
    assert d.memory.manoeuvre == "anticlockwise"
    d = POLICY.decide(Memory(), seen(-20.0), t=10.0)
    assert d.memory.manoeuvre == "clockwise"
    assert d.memory.last_side == "clockwise"


def test_a_fast_turning_body_looks_again_once_it_has_turned_a_step():
    """With `turn_step_deg`, a homing turn lasts as long as the body's measured turn takes
    to turn that far, never longer than `look_s` (a slow body keeps its look a second)."""
    step = 4.0
    fast = ReplicationPolicy(ReplicationSettings(turn_step_deg=step, turn_rates_deg_s=((4, 29.0),)))
    d = fast.decide(Memory(), seen(20.0), t=10.0)  # three servos: the 4-module body
    assert d.memory.manoeuvre == "anticlockwise"
    assert d.look_in_s == pytest.approx(step / 29.0)
    ahead = fast.decide(Memory(), seen(2.0), t=10.0)
    assert ahead.memory.manoeuvre == "forward" and ahead.look_in_s == fast.settings.look_s
    slow = ReplicationPolicy(ReplicationSettings(turn_step_deg=step, turn_rates_deg_s=((4, 2.0),)))
    assert slow.decide(Memory(), seen(20.0), t=10.0).look_in_s == slow.settings.look_s
    assert POLICY.decide(Memory(), seen(20.0), t=10.0).look_in_s == POLICY.settings.look_s


def test_a_module_near_and_inside_the_turning_arc_is_backed_off_from():
    d = POLICY.decide(Memory(), seen(28.0, size=0.06, near=True), t=10.0)
    assert d.memory.manoeuvre == "backward"
    off = ReplicationPolicy(ReplicationSettings(back_off=False))
    assert off.decide(Memory(), seen(28.0, size=0.06, near=True), t=10.0).memory.manoeuvre != (
        "backward"
    )


def test_a_far_module_showing_behind_the_near_one_does_not_steal_the_target():
    near = POLICY.decide(Memory(), seen(25.0, size=0.05), t=10.0).memory
    assert near.manoeuvre == "anticlockwise"
    # A second later the near one has swung out of view; a far, small one shows to the right.
    d = POLICY.decide(near, seen(-20.0, size=0.005), t=11.0)
    assert d.memory.manoeuvre == "anticlockwise"  # still steering by the near one
    assert d.memory.target_off_deg == pytest.approx(25.0)
    # Without the rules (this one and the jump) it turns to whatever it sees.
    rule_off = ReplicationPolicy(ReplicationSettings(farther_share=0.0, jump_deg=0.0))
    assert rule_off.decide(near, seen(-20.0, size=0.005), t=11.0).memory.manoeuvre == "clockwise"


def test_a_module_far_off_the_targets_bearing_is_another_thing_and_does_not_steal_it():
    target = POLICY.decide(Memory(), seen(25.0), t=10.0).memory
    assert target.manoeuvre == "anticlockwise"
    # A second later a thing as large shows 50° to the other side: no body turns that fast.
    d = POLICY.decide(target, seen(-25.0), t=11.0)
    assert d.memory.manoeuvre == "anticlockwise"
    assert d.memory.target_off_deg == pytest.approx(25.0)
    # Within the jump it is the target, moved: steer by it.
    d = POLICY.decide(target, seen(5.0), t=11.0)
    assert d.memory.target_off_deg == pytest.approx(5.0)
    # Long after the target was last seen, whatever is seen is the target.
    assert POLICY.decide(target, seen(-25.0), t=20.0).memory.manoeuvre == "clockwise"
    rule_off = ReplicationPolicy(ReplicationSettings(jump_deg=0.0))
    assert rule_off.decide(target, seen(-25.0), t=11.0).memory.manoeuvre == "clockwise"


def test_homing_that_never_docks_gives_up_turns_the_other_way_and_ignores_what_it_sees():
    give_up = POLICY.settings.home_give_up_s
    homing = POLICY.decide(Memory(), seen(20.0), t=10.0).memory
    assert homing.state == State.home and homing.last_side == "anticlockwise"
    still = POLICY.decide(homing, seen(20.0), t=10.0 + give_up - 1).memory
    assert still.state == State.home
    d = POLICY.decide(still, seen(20.0), t=10.0 + give_up + 1)
    assert "gave up homing" in [kind for kind, _ in d.events]
    assert d.memory.state == State.scan and d.memory.manoeuvre == "clockwise"
    # While it turns away, the same thing in view is not homed on again; later it is.
    t = 10.0 + give_up + 1
    assert POLICY.decide(d.memory, seen(20.0), t=t + 2).memory.state == State.scan
    assert POLICY.decide(
        d.memory, seen(20.0), t=t + POLICY.settings.give_up_s + 1
    ).memory.state == (State.home)
    never = ReplicationPolicy(ReplicationSettings(home_give_up_s=0.0))
    assert never.decide(still, seen(20.0), t=1e6).memory.state == State.home


def test_nothing_in_view_scans_in_discrete_turns_until_its_stage_runs_out_of_time():
    d = POLICY.decide(Memory(), NOTHING_IN_VIEW, t=5.0)
    assert d.memory.state == State.scan
    assert d.memory.manoeuvre == "anticlockwise"
    assert d.scan_turns == 1 and d.look_in_s == POLICY.settings.scan_turn_s
    # It cannot know the factory is empty; it scans (in place, with wandering off) until
    # the world says time is up.
    in_place = ReplicationPolicy(ReplicationSettings(wander_after_s=0.0))
    for t in (10.0, 500.0, 5000.0):
        later = in_place.decide(d.memory, NOTHING_IN_VIEW, t=t)
        assert later.memory.state == State.scan and later.scan_turns == 1
    out = dataclasses.replace(NOTHING_IN_VIEW, happened=(Happened(Change.out_of_time, 2),))
    d = POLICY.decide(d.memory, out, t=900.0)
    assert d.memory.state == State.done and d.memory.manoeuvre == "hold"


def test_a_scan_that_sees_nothing_walks_on_then_scans_from_there_and_homes_if_it_sees():
    s = POLICY.settings
    d = POLICY.decide(Memory(), NOTHING_IN_VIEW, t=5.0)  # the scan's first look
    t = 5.0 + s.wander_after_s - 1
    d = POLICY.decide(d.memory, NOTHING_IN_VIEW, t=t)
    assert d.memory.manoeuvre == "anticlockwise" and d.scan_turns == 1
    d = POLICY.decide(d.memory, NOTHING_IN_VIEW, t=t + 1)
    assert d.events[0][0] == "wanders" and d.events[0][1]["after_s"] == s.wander_after_s
    assert d.memory.state == State.scan and d.memory.manoeuvre == "forward"
    assert d.look_in_s == s.look_s and d.scan_turns == 0
    walking = POLICY.decide(d.memory, NOTHING_IN_VIEW, t=t + 1 + s.look_s)
    assert walking.memory.manoeuvre == "forward" and not walking.events
    # A module seen on the way is homed on; the walk over, it scans again from there, for
    # the whole of `wander_after_s` before it walks on again.
    assert POLICY.decide(walking.memory, seen(2.0), t=t + 3).memory.state == State.home
    end = t + 1 + s.wander_s
    again = POLICY.decide(walking.memory, NOTHING_IN_VIEW, t=end)
    assert again.memory.manoeuvre == "anticlockwise" and again.scan_turns == 1
    still = POLICY.decide(again.memory, NOTHING_IN_VIEW, t=end + s.wander_after_s - 1)
    assert still.memory.manoeuvre == "anticlockwise"
    assert POLICY.decide(still.memory, NOTHING_IN_VIEW, t=end + s.wander_after_s).events
    # A body whose turn takes longer than that (1° a second) first turns all the way round.
    slow = ReplicationPolicy(ReplicationSettings(turn_rates_deg_s=((3, 1.0),)))
    first = slow.decide(Memory(), NOTHING_IN_VIEW, t=0.0)
    assert not slow.decide(first.memory, NOTHING_IN_VIEW, t=s.wander_after_s).events
    assert slow.decide(first.memory, NOTHING_IN_VIEW, t=360.0).events[0][0] == "wanders"


def test_a_homing_organism_that_loses_its_module_scans_after_lost_looks():
    memory = POLICY.decide(Memory(), seen(20.0), t=1.0).memory
    t = 1.0 + POLICY.settings.blind_s + 1.0
    for _ in range(POLICY.settings.lost_looks - 1):
        memory = POLICY.decide(memory, NOTHING_IN_VIEW, t=t).memory
        assert memory.state == State.home
        t += 1.0
    d = POLICY.decide(memory, NOTHING_IN_VIEW, t=t)
    assert d.memory.state == State.scan
    assert ("lost", {"after_looks": POLICY.settings.lost_looks}) in d.events


def test_a_sibling_near_on_one_side_is_turned_away_from_only_with_others_about():
    memory = POLICY.decide(Memory(others_about=True), seen(0.0), t=1.0).memory
    sibling_left = dataclasses.replace(NOTHING_IN_VIEW, flow=Flow(-1, (40.0, 2.0), 0.01))
    d = POLICY.decide(memory, sibling_left, t=10.0)
    assert d.memory.manoeuvre == "clockwise"
    assert d.events[0][0] == "avoiding"
    alone = dataclasses.replace(memory, others_about=False)
    assert POLICY.decide(alone, sibling_left, t=10.0).memory.manoeuvre == "forward"


def test_nothing_is_decided_between_snapshots_and_the_memory_is_not_changed():
    memory = Memory()
    before = dataclasses.asdict(memory)
    assert POLICY.decide(memory, Percept(joint_angles=(0.1, 0.2)), t=3.0) is None
    POLICY.decide(memory, seen(30.0), t=3.0)  # decides on a copy
    assert dataclasses.asdict(memory) == before


def test_a_departing_half_starts_its_next_stage_or_rests_after_its_last_generation():
    born = POLICY.newborn(Memory(), t=100.0)
    assert born.state == State.depart and born.generation == 2 and born.others_about
    assert POLICY.decide(born, Percept(), t=101.0) is None
    two = ReplicationPolicy(ReplicationSettings(generations=2))
    d = two.decide(born, Percept(), t=100.0 + two.settings.depart_s)
    assert d.began_stage and d.memory.state == State.scan
    d = POLICY.decide(born, Percept(), t=100.0 + POLICY.settings.depart_s)
    assert d.memory.state == State.done
    assert d.reason == "generation 2 is past --generations"


def felt(change: Change, servos: int) -> Percept:
    return Percept(joint_angles=(0.0,) * servos, happened=(Happened(change, servos),))


def test_after_the_last_dock_it_waits_to_split():
    home = Memory(state=State.home)
    assert POLICY.decide(home, felt(Change.docked, 5), t=1.0).memory.state == State.split
    assert POLICY.decide(home, felt(Change.docked, 3), t=1.0).memory.state == State.scan
    two_stages = ReplicationPolicy(ReplicationSettings(stages=2))
    assert two_stages.decide(home, felt(Change.docked, 4), t=1.0).memory.state == State.done


def test_each_half_of_a_fission_departs_as_the_next_generation():
    parent = Memory(state=State.split, generation=1)
    for half in (Change.front_half, Change.rear_half):
        d = POLICY.decide(parent, felt(half, 2), t=50.0)
        assert d.memory.state == State.depart and d.memory.generation == 2
        assert d.memory.depart_until_s == 50.0 + POLICY.settings.depart_s


# -- the policy cannot see the truth ----------------------------------------------------

TRUTH_WORDS = ("truth", "mask", "segmentation", "position", "distance", "true_")


def test_a_percept_holds_only_what_the_organism_senses():
    names = {f.name for cls in (Percept, View, Flow) for f in dataclasses.fields(cls)}
    assert not [n for n in names if any(w in n for w in TRUTH_WORDS)], names


def test_the_policy_imports_no_physics_renderer_or_world():
    for module in (policy_module, percept_module):
        tree = ast.parse(Path(inspect.getfile(module)).read_text())
        imported = {
            node.module if isinstance(node, ast.ImportFrom) else alias.name
            for node in ast.walk(tree)
            if isinstance(node, (ast.Import, ast.ImportFrom))
            for alias in node.names
        }
        forbidden = ("pybullet", "selfrep_cli.world", "selfrep_cli.vision", "selfrep_cli.body")
        assert not [m for m in imported if m and m.startswith(forbidden)], imported


def test_decide_takes_only_memory_percept_and_time():
    parameters = list(inspect.signature(ReplicationPolicy.decide).parameters)
    assert parameters == ["self", "memory", "percept", "t"]
