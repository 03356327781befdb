"""Where the factory's dispensers stand, by a rule that scales with the generations asked
(`factory=ring`, `grid` or `scatter`; `factory=thesis` is the hand-placed list of the
thesis's two-generation figure).

A colony of G generations takes 3·(2^G − 1) modules (every replication docks three), so a
rule places enough dispensers for that times `spare`, `spacing` apart, none within
`clear_radius` of the start (the first organism's room), the arena growing with G. The seed
turns and jitters the pattern; no coordinate is tuned to any run's paths.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import StrEnum

import numpy as np

from selfrep_cli.errors import UserError


class Layout(StrEnum):
    list = "list"  # the dispensers as given (factory.dispensers)
    ring = "ring"  # concentric rings around the start
    grid = "grid"  # a square lattice around the start, nearest points first
    scatter = "scatter"  # random, at least `spacing` apart, in a disc that grows with G


@dataclass(frozen=True)
class Spot:
    x: float
    y: float
    yaw: float


def modules_needed(generations: int) -> int:
    """Every replication docks three modules; generation g has 2^(g−1) organisms."""
    return 3 * (2**generations - 1)


@dataclass(frozen=True)
class LayoutRule:
    kind: Layout = Layout.list
    # Stock enough that the dispenser an organism splits beside seldom runs dry: scans
    # walk arcs a metre wide, out of sight of the next one (docs/physics.md, "Where the
    # modules are").
    stock: int = 4  # modules per dispenser
    spacing: float = 1.2  # m between neighbouring dispensers
    clear_radius: float = 0.5  # m around the start with no dispenser
    spare: float = 3.0  # dispensers' stock, as a multiple of what the colony needs

    def validate(self) -> None:
        if self.stock < 1:
            raise UserError(f"factory.rule.stock must be at least 1, got {self.stock}")
        if not 0.3 <= self.spacing <= 20:
            raise UserError(f"factory.rule.spacing must be 0.3 to 20 m, got {self.spacing}")
        if not 0.3 <= self.clear_radius <= 20:
            raise UserError(
                f"factory.rule.clear_radius must be 0.3 to 20 m, got {self.clear_radius}"
            )
        if not 1 <= self.spare <= 10:
            raise UserError(f"factory.rule.spare must be 1 to 10, got {self.spare}")

    def count(self, generations: int) -> int:
        return math.ceil(self.spare * modules_needed(generations) / self.stock)

    def place(self, seed: int, generations: int) -> list[Spot]:
        """The dispensers of a colony of `generations` generations."""
        rng = np.random.default_rng(seed)
        n = self.count(generations)
        if self.kind == Layout.ring:
            spots = self._ring(rng, n)
        elif self.kind == Layout.grid:
            spots = self._grid(rng, n)
        elif self.kind == Layout.scatter:
            spots = self._scatter(rng, n)
        else:
            raise UserError("factory.rule.kind=list takes factory.dispensers as they are")
        return spots

    def _yaw(self, rng: np.random.Generator) -> float:
        return float(rng.uniform(-math.pi, math.pi))

    def _ring(self, rng: np.random.Generator, n: int) -> list[Spot]:
        spots: list[Spot] = []
        ring = 0
        while len(spots) < n:
            radius = self.clear_radius + ring * self.spacing
            # Neighbours on a ring are a chord apart: 2r·sin(π/room) ≥ spacing.
            chord = self.spacing / (2 * radius)
            room = 1 if chord >= 1 else max(1, int(math.pi / math.asin(chord) + 1e-9))
            offset = rng.uniform(0, 2 * math.pi)
            for k in range(min(room, n - len(spots))):
                angle = offset + 2 * math.pi * k / room
                spots.append(
                    Spot(radius * math.cos(angle), radius * math.sin(angle), self._yaw(rng))
                )
            ring += 1
        return spots

    def _grid(self, rng: np.random.Generator, n: int) -> list[Spot]:
        turn = rng.uniform(0, math.pi / 2)
        c, s = math.cos(turn), math.sin(turn)
        half = math.ceil(math.sqrt(n) + self.clear_radius / self.spacing) + 1
        points = []
        for i in range(-half, half + 1):
            for j in range(-half, half + 1):
                x, y = (i + 0.5) * self.spacing, (j + 0.5) * self.spacing
                x, y = c * x - s * y, s * x + c * y
                if math.hypot(x, y) >= self.clear_radius:
                    points.append((math.hypot(x, y), x, y))
        points.sort()
        return [Spot(x, y, self._yaw(rng)) for _, x, y in points[:n]]

    def _scatter(self, rng: np.random.Generator, n: int) -> list[Spot]:
        # A disc with room for n dispensers a spacing apart (hexagonal packing density, halved).
        radius = self.clear_radius + self.spacing * math.sqrt(2 * n / math.pi) * 1.2
        spots: list[Spot] = []
        tries = 0
        while len(spots) < n:
            tries += 1
            if tries > 200 * n:  # no room left: widen the disc
                radius += self.spacing
                tries = 0
            r = math.sqrt(rng.uniform(self.clear_radius**2, radius**2))
            a = rng.uniform(0, 2 * math.pi)
            x, y = r * math.cos(a), r * math.sin(a)
            if all(math.hypot(x - p.x, y - p.y) >= self.spacing for p in spots):
                spots.append(Spot(x, y, self._yaw(rng)))
        return spots
