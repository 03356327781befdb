"""The library's goal follows from its stage table: every body must scan within the scan
goal on the spot and walk no shorter than trained; one body short of any fails it."""

from __future__ import annotations

import pytest

from selfrep_cli import reference
from selfrep_cli.evolution.goals import library_goal


def _stage(scan_s: float | None, travel_m: float, walk_m: float) -> dict:
    trained = {"forward_per_100_iterations_m": 0.2}
    evolved = {
        "scan_360_s": scan_s,
        "turn_com_travel_per_100_iterations_m": travel_m,
        "forward_per_100_iterations_m": walk_m,
    }
    return {"trained": trained, "evolved": evolved}


GOOD = _stage(reference.LIBRARY_SCAN_S, 0.01, 0.2)


@pytest.mark.parametrize(
    "short, met",
    [
        (GOOD, True),
        (_stage(reference.LIBRARY_SCAN_S + 1, 0.01, 0.2), False),  # too slow a scan
        (_stage(None, 0.01, 0.2), False),  # turns the wrong way, or not at all
        (_stage(30.0, reference.EVOLVED_TURN_TRAVEL_M, 0.2), False),  # an arc, not the spot
        (_stage(30.0, 0.01, 0.19), False),  # walks shorter than trained
    ],
)
def test_one_body_short_of_the_goal_fails_the_library(short, met):
    goal = library_goal([GOOD, GOOD, GOOD, short])
    assert goal["met"] is met
    assert f"≤ {reference.LIBRARY_SCAN_S:g} s" in goal["goal"]
