"""What an organism senses, and nothing else.

A `Percept` is everything an organism may decide from at one physics step: its joint
angles (proprioception), what its camera made of the last snapshot (`View`), the stereo
optical-flow cue with its head's gyro, and the factory's beacon (whether any module is
left to be had). Ground truth (where the modules really are, what the renderer's mask
says) never enters it: the recorder's observer gets that beside the percept, from the same
render, and only for the reports (tests/test_policy.py checks the fields).

Reading a sensor costs time (a camera render costs more than a physics step), so an
organism says with `Wants` what it needs at a step and the scene reads only that.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Wants:
    """What an organism asks its senses for at one physics step."""

    joints: bool = False
    look: bool = False  # a camera snapshot, judged by its eye
    glance: bool = False  # the stereo frames the flow cue compares the next look with

    @property
    def anything(self) -> bool:
        return self.joints or self.look or self.glance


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


@dataclass(frozen=True)
class Flow:
    """The stereo optical-flow obstacle cue between the glance and the look."""

    avoid: int  # +1 turn left, −1 turn right (something near on the other side), 0 none
    parallax: tuple[float, float]  # left, right (px)
    gyro_turn: float  # the head's turn since the glance (rad), as its gyro read it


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
    # The factory's beacon: a module is still presented or in stock somewhere.
    stock_left: bool = True


EMPTY = Percept()
