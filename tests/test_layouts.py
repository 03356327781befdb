"""Dispensers placed by rule: enough stock for the colony asked, spaced, clear of the start,
the arena growing with the generations; the same seed places the same."""

from __future__ import annotations

import itertools
import math

import pytest

from selfrep_cli.world.layouts import Layout, LayoutRule, modules_needed


@pytest.mark.parametrize("kind", [Layout.ring, Layout.grid, Layout.scatter])
@pytest.mark.parametrize("generations", [1, 2, 3, 4, 5, 6, 7])
def test_a_rule_places_what_it_promises(kind, generations):
    rule = LayoutRule(kind=kind)
    spots = rule.place(seed=7, generations=generations)
    assert len(spots) * rule.stock >= rule.spare * modules_needed(generations)
    assert all(math.hypot(s.x, s.y) >= rule.clear_radius - 1e-9 for s in spots)
    closest = min(math.hypot(a.x - b.x, a.y - b.y) for a, b in itertools.combinations(spots, 2))
    assert closest >= rule.spacing - 1e-9
    assert rule.place(seed=7, generations=generations) == spots
    assert rule.place(seed=8, generations=generations) != spots


@pytest.mark.parametrize("kind", [Layout.ring, Layout.grid, Layout.scatter])
def test_the_arena_grows_with_the_generations(kind):
    rule = LayoutRule(kind=kind)
    reach = [max(math.hypot(s.x, s.y) for s in rule.place(0, g)) for g in range(1, 6)]
    assert reach == sorted(reach) and reach[-1] > 2 * reach[0]


def test_replicate_places_the_rule_and_refuses_a_rule_with_a_list(selfrep, tmp_path):
    code, _, err = selfrep(
        "replicate",
        "factory=ring",
        "factory.dispensers=[{x:1,y:0,yaw:0,stock:1}]",
        "--out",
        str(tmp_path / "r"),
    )
    assert code == 2 and "places the dispensers itself" in err
