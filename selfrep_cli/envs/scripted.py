"""A scripted policy for the colony env: what an agent can do with its camera alone.

It is the baseline an outside policy (a learner's) has to beat, and the check that the
env's observations carry what homing needs: turn on the spot until the eye reports a
module, then steer at its bearing and walk in. Docking and fission are the world's doing.
"""

from __future__ import annotations

import numpy as np

from selfrep_cli.envs.colony_v0 import MANOEUVRES

SEEN, BEARING = 0, 1  # the observation's first two entries (colony_v0.LOW)
STEER_RAD = 0.1  # a module off the heading by more than this is turned to first

FORWARD, LEFT, RIGHT = (MANOEUVRES.index(m) for m in ("forward", "anticlockwise", "clockwise"))


def camera_homing(observation: np.ndarray) -> int:
    """The manoeuvre for one agent's observation: scan left while nothing is seen."""
    if not observation[SEEN]:
        return LEFT
    bearing = float(observation[BEARING])
    if bearing > STEER_RAD:
        return LEFT
    if bearing < -STEER_RAD:
        return RIGHT
    return FORWARD
