"""A brain for N servos composed of 2- and 3-servo sub-networks (thesis eq. 4.2).

    New nervous system = α·(2-servo topology) + β·(3-servo topology)

Each sub-network drives its own run of consecutive servos from its own delay line, so the
composed brain's outputs are its parts' outputs side by side (tested: the same numbers as
the parts run apart). `plan_parts` picks α and β: as many 3-servo parts as leave an even
remainder, the rest 2-servo (4 servos: α = 2, β = 0, as the thesis says; 5: one of each),
3-servo parts at the head end, where a turn's pulse sits.

Anything that runs a brain needs three things of it: `numpy_brain()` (taps → next
targets), `seed_window()` (how its delay line starts) and `period_ticks()` (its wave's
period); a Genome and a ComposedBrain both have them (the `Brain` protocol).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from enum import StrEnum
from typing import Any, Protocol

import numpy as np

from selfrep_cli.brain.genome import Genome
from selfrep_cli.errors import UserError


class Brain(Protocol):
    def numpy_brain(self) -> Callable[[np.ndarray], np.ndarray]: ...

    def seed_window(self) -> np.ndarray: ...

    def period_ticks(self) -> float: ...


def plan_parts(servos: int) -> tuple[int, ...]:
    """Sub-network sizes from the head: β 3-servo parts, then α 2-servo parts."""
    if servos < 2:
        raise UserError(f"a composed brain needs at least 2 servos, got {servos}")
    threes = max(b for b in range(servos // 3 + 1) if (servos - 3 * b) % 2 == 0)
    return (3,) * threes + (2,) * ((servos - 3 * threes) // 2)


@dataclass(frozen=True)
class Part:
    name: str  # the sub-network's name, e.g. "forward-3"
    genome: Genome
    first: int  # its first servo in the composed body (0 = head joint)

    @property
    def servos(self) -> slice:
        return slice(self.first, self.first + self.genome.topology.servos)


class _ComposedForward:
    """The parts' numpy forward passes, each on its own servos' taps."""

    def __init__(self, parts: tuple[Part, ...]) -> None:
        self.runs = [(p.servos, p.genome.numpy_brain()) for p in parts]

    def __call__(self, taps: np.ndarray) -> np.ndarray:
        return np.concatenate([brain(taps[servos]) for servos, brain in self.runs])


@dataclass(frozen=True)
class ComposedBrain:
    behaviour: str
    parts: tuple[Part, ...]

    def __post_init__(self) -> None:
        at, taps, periods = 0, set(), set()
        for part in self.parts:
            if part.first != at:
                raise ValueError("composed parts must cover consecutive servos from 0")
            at += part.genome.topology.servos
            taps.add(part.genome.topology.delays)
            periods.add(part.genome.period_ticks())
        if len(taps) > 1 or len(periods) > 1:
            raise ValueError("composed parts must share their delays and their wave period")

    @classmethod
    def compose(cls, behaviour: str, named: list[tuple[str, Genome]]) -> ComposedBrain:
        parts, at = [], 0
        for name, genome in named:
            parts.append(Part(name, genome, at))
            at += genome.topology.servos
        return cls(behaviour, tuple(parts))

    @property
    def servos(self) -> int:
        return sum(p.genome.topology.servos for p in self.parts)

    def numpy_brain(self) -> _ComposedForward:
        return _ComposedForward(self.parts)

    def seed_window(self) -> np.ndarray:
        return np.concatenate([p.genome.seed_window() for p in self.parts], axis=1)

    def period_ticks(self) -> float:
        return self.parts[0].genome.period_ticks()


class Growth(StrEnum):
    """compose: eq. 4.2 from 2- and 3-servo sub-networks; retrain: a whole network per stage."""

    compose = "compose"
    retrain = "retrain"


GROWTH = tuple(g.value for g in Growth)


@dataclass(frozen=True)
class GenomeLibrary:
    """An organism's whole genome: the trained networks it builds its brains from.

    `compose` (eq. 4.2): sub-networks `forward-2`, `forward-3`, `anticlockwise-2`,
    `anticlockwise-3`; the brain for N servos is `plan_parts(N)` of them, a turn's
    sub-network at the head (where its bend sits) and forward ones behind it.
    `retrain`: one whole network per servo count, `forward-N` and `anticlockwise-N`.
    Clockwise is always the mirror of the whole anticlockwise brain (`Genome.mirrored` of
    every part). A copy made at
    fission is this library, unchanged: both halves carry identical genomes.
    """

    growth: str
    genomes: dict[str, Genome]

    def needs(self, servos: int) -> list[str]:
        if self.growth == "retrain":
            return [f"forward-{servos}", f"anticlockwise-{servos}"]
        sizes = plan_parts(servos)
        return sorted({f"forward-{k}" for k in sizes} | {f"anticlockwise-{sizes[0]}"})

    def turn_order(self, servos: int) -> str:
        """The dispatch order the turn of a body of `servos` was evolved under (a turn
        network's `training.turn_order`; `forward` for one that records none)."""
        size = servos if self.growth == "retrain" else plan_parts(servos)[0]
        turn = self.genomes.get(f"anticlockwise-{size}")
        return str(getattr(turn, "training", {}).get("turn_order", "forward"))

    def brains(self, servos: int) -> dict[str, Brain]:
        """forward, anticlockwise and clockwise brains for a body of `servos` servos."""
        missing = [n for n in self.needs(servos) if n not in self.genomes]
        if missing:
            raise UserError(f"the genome library lacks {', '.join(missing)} for {servos} servos")
        g = self.genomes
        if self.growth == "retrain":
            turn = g[f"anticlockwise-{servos}"]
            parts = {
                "forward": [(f"forward-{servos}", g[f"forward-{servos}"])],
                "anticlockwise": [(f"anticlockwise-{servos}", turn)],
                "clockwise": [(f"mirror of anticlockwise-{servos}", turn.mirrored())],
            }
        else:
            sizes = plan_parts(servos)
            rest = [(f"forward-{k}", g[f"forward-{k}"]) for k in sizes[1:]]
            head = f"anticlockwise-{sizes[0]}"
            turn = [(head, g[head]), *rest]
            parts = {
                "forward": [(f"forward-{k}", g[f"forward-{k}"]) for k in sizes],
                "anticlockwise": turn,
                # The whole turn mirrored, so that clockwise is its exact mirror image.
                "clockwise": [(f"mirror of {name}", genome.mirrored()) for name, genome in turn],
            }
        return {b: ComposedBrain.compose(b, named) for b, named in parts.items()}

    def to_dict(self) -> dict[str, Any]:
        return {
            "format": "selfrep-genome-library",
            "version": 1,
            "growth": self.growth,
            "genomes": {name: genome.to_dict() for name, genome in sorted(self.genomes.items())},
        }
