"""What an organism senses, and what it does: the two sides of the one seam.

A `Percept` is everything an organism may decide from at one physics step: its joint
angles (proprioception), what its camera made of the last snapshot (`View`), the stereo
optical-flow cue with the turn its head's gyro integrated (`Flow`), and what the world did
to its body since its last step, as touch and its own joints feel it (`happened`: a module
docked at its head, the body let go at its middle servo and it is one of the halves, its
stage's time ran out). Ground truth (where the modules really are, how many a dispenser
still holds, what the renderer's mask says) never enters it: the recorder's observer gets
that beside the percept, from the same render, and only for the reports
(tests/test_policy.py checks the fields, tests/test_replicate.py that hidden truth leaves
the percepts alone).

An `Action` is everything it does at that step: the servo targets, what it intends (the
state a dock latch and the stage ledger read), and what it wants logged.

Reading a sensor costs time (a camera render costs more than a physics step), so an
organism says with `Wants` what it needs at a step and the scene reads only that.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import StrEnum
from typing import Any


@dataclass(frozen=True, slots=True)
class Wants:
    """What an organism asks its senses for at one physics step."""

    joints: bool = False
    look: bool = False  # a camera snapshot, judged by its eye
    glance: bool = False  # the stereo frames the flow cue compares the next look with
    gyro: bool = False  # a reading of the head's yaw-rate gyro (between glance and look)

    @property
    def anything(self) -> bool:
        return self.joints or self.look or self.glance or self.gyro


NOTHING = Wants()


@dataclass(frozen=True)
class View:
    """The eye's verdict on one snapshot."""

    seen: bool  # a spare module, by the classifier (or the oracle)
    bearing: float | None  # rad from the head's axis, anticlockwise positive
    size: float  # area share of the image (camera) or 1 / distance in m (oracle)
    near: bool  # close enough that losing it from view means it is right ahead
    posterior: float | None = None  # p(module | image); None for the oracle
    sensing: str = "camera"
    # The classifier said module, but the region was wider on the floor than one can be.
    too_wide: bool = False
    lit: int = 0  # regions the lamp showed to be organisms (the sibling cue)


@dataclass(frozen=True)
class Flow:
    """The stereo optical-flow obstacle cue between the glance and the look."""

    avoid: int  # +1 turn left, −1 turn right (something near on the other side), 0 none
    parallax: tuple[float, float]  # left, right (px)
    gyro_turn: float  # the head's turn since the glance (rad), as its gyro integrated it


class Change(StrEnum):
    """What the world did to an organism's body, as the organism feels it."""

    docked = "docked"  # a module latched on at its head: one servo more, at the head
    front_half = "front half"  # fission: it is the half that kept the head
    rear_half = "rear half"  # fission: it is the other half, its head the old tail
    out_of_time = "out of time"  # its stage's time budget ran out
    latch_failed = "latch failed"  # its head touched a spare and the latch did not hold


@dataclass(frozen=True)
class Happened:
    """One change to an organism's body, delivered on its next step."""

    change: Change
    servos: int  # servos the body has now


@dataclass(frozen=True)
class Percept:
    """What one organism senses at one physics step; a field is None when it was not
    asked for (`Wants`)."""

    joint_angles: tuple[float, ...] | None = None
    # The tail → head direction in rad from the head's axis, from the joint angles and the
    # organism's own geometry: how a camera bearing becomes a bearing from the body.
    body_heading: float | None = None
    view: View | None = None
    flow: Flow | None = None
    happened: tuple[Happened, ...] = ()


EMPTY = Percept()

Event = tuple[str, dict[str, Any]]


@dataclass(frozen=True, slots=True)
class Tally:
    """What one step adds to the stage's counters (the ledger's columns)."""

    snapshots: int = 0  # snapshots judged
    seen: int = 0  # of them, a module seen
    scan_turns: int = 0
    began_stage: bool = False  # replicating again after departing


NO_TALLY = Tally()


@dataclass(frozen=True, slots=True)
class Action:
    """What an organism does at one physics step."""

    targets: list[float]  # rad, one per servo, within the servo's range
    intent: str  # its state: scan, home, split, depart, done, or run (a rollout)
    events: tuple[Event, ...] = ()  # what it wants logged: (kind, details)
    reason: str | None = None  # why its intent changed, when it did
    tally: Tally = field(default=NO_TALLY)
