"""Manoeuvres by the order in which the wave is dispatched through the servos (§5.3).

The thesis's orders for the 4-module, 3-servo body:

    forward        1 → 3 → 2
    backward       3 → 1 → 2
    clockwise      2 → 1 → 3
    anticlockwise  2 → 1 → 3, with a constant pulse on servo 1

Reading of the thesis used here (§4.2: the robot server's 0.1 s command latency "implicitly
takes care of" the travelling wave): the brain is trained on in-phase CPG waves and the
travelling wave comes from the dispatch alone, each servo in the order one lag after the
one before. With a
lag of 1/N period (N ≥ 3 servos), forward and backward are exact mirror images: phase
steps of equal size and opposite sign along the body (for three servos, ∓120°). Two servos
are mirror images at any lag; they take the thesis's own travelling-wave lag, a quarter
period (its signal: lag 6 of period 24), which walks a 3-module chain twice as far as a
third of a period (0.241 against 0.127 m per 100 iterations, ideal CPG, docs/physics.md).

Which end is servo 1? A chain driven by lateral undulation moves against its travelling
wave, in any friction model that moves it at all. The thesis's forward order sends the wave
from servo 1's end to the other, so for "forward" to mean "towards the head" (the camera
end), the thesis must count servos from the tail. We do the same in thesis orders; inside
the code servo 0 is the head joint, so thesis servo k is index N − k.

Turning needs a bent body: anticlockwise holds servo 1 at a constant pulse (§5.3). No
one numbering reproduces both forward and the turn. Counted from the tail, as above, servo 1
is the tail joint, and a bent tail does not steer a chain that undulates ahead of it:
driven by an ideal CPG (tests/test_turns.py), 4 modules, 100 iterations, pulses of 0.15,
0.3 and 0.45 rad turn it −3.4°, −0.2°, +1.8° (anticlockwise) and +1.9°, −1.7°, −4.5°
(clockwise), no consistent sense. A bent head joint steers, more the more it is bent:
+7.9°, +13.3°, +16.7° and −12.8° clockwise at 0.3 rad; the body follows its head. That
joint is servo 1 counted from the head, the numbering in which forward would go tail
first. So turns default to the pulse on servo 3 here (the head joint); `pulse_servo=1`
runs the literal reading.

The thesis's clockwise genome came from an under-trained network whose weights the text
does not give, so clockwise here is the mirror of anticlockwise: the pulse of opposite sign.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import StrEnum

from selfrep_cli.brain import Genome
from selfrep_cli.errors import UserError
from selfrep_cli.signals import wave_from_dict


class Behaviour(StrEnum):
    forward = "forward"
    backward = "backward"
    clockwise = "clockwise"
    anticlockwise = "anticlockwise"


BEHAVIOURS = tuple(b.value for b in Behaviour)
QUARTER_PERIOD = 0.25  # the thesis's travelling wave: lag 6 of period 24


@dataclass(frozen=True)
class ManoeuvrePlan:
    behaviour: str
    order: tuple[int, ...]  # servo indices (0 = head joint), first dispatched first
    pulse_servos: tuple[int, ...]  # servo indices held at a constant pulse
    pulse_sign: float  # sign of the pulse level, for turns
    thesis_order: str  # the order as the thesis writes it (1 = tail-end servo)


def mirror_lag_periods(servos: int, lag_periods: float | None = None) -> float:
    """The dispatch lag between consecutive servos (in wave periods): `lag_periods` if
    given, else 1/N for N ≥ 3 servos, which makes forward and backward exact mirror
    images, and the thesis's quarter period for two (mirror images at any lag)."""
    if lag_periods is not None:
        return lag_periods
    return 1.0 / servos if servos >= 3 else QUARTER_PERIOD


def manoeuvre_plan(behaviour: str, servos: int, pulse_servo: int = 3) -> ManoeuvrePlan:
    """The dispatch order (thesis numbering, 1 = tail-end servo) of a behaviour.

    `pulse_servo` (thesis numbering) is the servo a turn holds at its pulse: 3, the head
    joint, which steers; 1 as §5.3 reads in this numbering; or 2, to ask which bend steers.
    """
    if behaviour not in BEHAVIOURS:
        raise UserError(f"behaviour must be one of {', '.join(BEHAVIOURS)}, got {behaviour!r}")
    if servos < 2:
        raise UserError(f"manoeuvres need at least 2 servos (3 modules), got {servos}")
    n = servos
    if behaviour in ("forward", "backward"):
        if n == 2:  # the phase step of forward (−lag per servo headwards) needs 2 → 1
            thesis = (2, 1) if behaviour == "forward" else (1, 2)
        elif behaviour == "forward":
            thesis = (1, *range(n, 1, -1))
        else:
            thesis = (n, *range(1, n))
        return ManoeuvrePlan(str(behaviour), _internal(thesis, n), (), 1.0, _written(thesis))
    if n != 3:
        raise UserError(
            f"{behaviour} turns are defined for the 4-module (3-servo) body, got {n + 1} modules"
        )
    if not 1 <= pulse_servo <= n:
        raise UserError(f"pulse_servo must be a servo 1..{n} (1 = tail end), got {pulse_servo}")
    thesis = (2, 1, 3)
    # A positive joint angle turns the tail side anticlockwise against the head side, so
    # the front points clockwise: an anticlockwise turn holds a negative pulse.
    sign = -1.0 if behaviour == "anticlockwise" else 1.0
    return ManoeuvrePlan(
        str(behaviour), _internal(thesis, n), _internal((pulse_servo,), n), sign, _written(thesis)
    )


class TurnOrder(StrEnum):
    """How a replicating organism dispatches its turns (a turn network records the order it
    was evolved under: `GenomeLibrary.turn_order`). forward: forward's order on every
    body, which gives a trained turn's unpulsed servos the phases of the thesis's; thesis:
    the thesis's 2 → 1 → 3 on the 3-servo body, where it defines one (forward's elsewhere).
    An evolved turn runs its servos at other phases under the two (docs/evolution.md)."""

    forward = "forward"
    thesis = "thesis"


def turn_plan(servos: int, order: str) -> ManoeuvrePlan:
    """The plan whose dispatch a replicating organism's turns take on a body of `servos`."""
    if order == TurnOrder.thesis and servos == 3:
        return manoeuvre_plan("anticlockwise", servos)
    return manoeuvre_plan("forward", servos)


def _internal(thesis: tuple[int, ...], servos: int) -> tuple[int, ...]:
    """Thesis servo k (1 = tail end) is index N − k here (0 = head joint)."""
    return tuple(servos - k for k in thesis)


def _written(thesis: tuple[int, ...]) -> str:
    return " → ".join(str(k) for k in thesis)


def check_genome_fits(
    genome: Genome, plan: ManoeuvrePlan, path: str, trained_lag: float = 0.0
) -> None:
    """Refuse a genome whose training wave contradicts the manoeuvre's dispatch.

    The dispatch makes the travelling wave, so a genome trained with its own lag would get
    the lag twice (forward then ran backwards, silently); and a turn needs the pulse it
    was trained with, or it is just the forward gait.
    """
    try:
        wave = wave_from_dict(genome.signal)
        wave.validate()
    except (TypeError, ValueError, UserError) as exc:
        raise UserError(f"genome {path} has no usable training signal: {exc}") from None
    if wave.servos != genome.topology.servos:
        raise UserError(
            f"genome {path}: its signal has {wave.servos} servos, its network "
            f"{genome.topology.servos}"
        )
    if wave.lag != trained_lag:
        raise UserError(
            f"genome {path} was trained on a wave with lag {wave.lag:g}; manoeuvres dispatch "
            f"the lag themselves, so train one with signal.lag=0 (as manoeuvre does), or say "
            f"trained_lag={wave.lag:g} (the thesis's reading of the turn)"
        )
    if tuple(sorted(wave.pulse_servos)) != tuple(sorted(plan.pulse_servos)) or (
        plan.pulse_servos and math.copysign(1.0, wave.held_level) != plan.pulse_sign
    ):
        servos = genome.topology.servos
        held = [servos - i for i in wave.pulse_servos]  # thesis numbering, 1 = tail end
        needed = [servos - i for i in plan.pulse_servos]
        hint = f"; it fits pulse_servo={held[0]}" if len(held) == 1 and plan.pulse_servos else ""
        raise UserError(
            f"genome {path} holds a pulse on servo {held or 'none'} (thesis numbering, "
            f"level {wave.held_level:+g}); {plan.behaviour} needs "
            f"{needed or 'none'}"
            + (f" with a {'+' if plan.pulse_sign > 0 else '-'} level" if plan.pulse_servos else "")
            + hint
        )
