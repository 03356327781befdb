"""The genotype of a body (thesis §3.1, §4.1, fig. 3.1): a directed graph of modules.

Nodes are modules (a cylinder lying along the chain, with its physics; ground friction is
the world's friction model, because it decides locomotion), edges are servos
(one revolute joint about the vertical axis from a parent module to a child). Sensors: a
joint angle per servo, touch per module, a camera on the head. Any chain of N ≥ 2 modules;
the head is module 0.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from selfrep_cli.errors import UserError


@dataclass(frozen=True)
class ModuleGene:
    radius: float = 0.03
    length: float = 0.1
    mass: float = 0.2
    restitution: float = 0.0
    colour: tuple[float, float, float, float] = (0.85, 0.55, 0.15, 1.0)

    def validate(self, where: str = "body.module") -> None:
        if not self.radius > 0:
            raise UserError(f"{where}.radius must be positive metres, got {self.radius}")
        if not self.length > 0:
            raise UserError(f"{where}.length must be positive metres, got {self.length}")
        if not self.mass > 0:
            raise UserError(f"{where}.mass must be positive kilograms, got {self.mass}")
        if not 0 <= self.restitution <= 1:
            raise UserError(f"{where}.restitution must be in [0, 1], got {self.restitution}")
        if len(self.colour) != 4 or not all(0 <= c <= 1 for c in self.colour):
            raise UserError(f"{where}.colour must be four numbers in [0, 1] (RGBA)")


@dataclass(frozen=True)
class ServoGene:
    """A servo as Webots models it (thesis eqs. 4.4–4.9); angles in rad, SI units."""

    axis: tuple[float, float, float] = (0.0, 0.0, 1.0)
    lower: float = -0.5
    upper: float = 0.5
    max_velocity: float = 2.0
    max_force: float = 2.0
    p_gain: float = 10.0
    # rad/s²; a negative value means infinite, as Webots' -1.
    acceleration: float = -1.0

    def validate(self, where: str = "body.servo") -> None:
        if not -math.pi <= self.lower < self.upper <= math.pi:
            raise UserError(
                f"{where} limits must satisfy -π ≤ lower < upper ≤ π, "
                f"got [{self.lower}, {self.upper}]"
            )
        if not self.max_velocity > 0 or not self.max_force > 0 or not self.p_gain > 0:
            raise UserError(f"{where}.max_velocity, max_force and p_gain must be positive")
        if len(self.axis) != 3 or math.hypot(*self.axis) == 0:
            raise UserError(f"{where}.axis must be three numbers, not the zero vector")
        if self.acceleration == 0:
            raise UserError(f"{where}.acceleration must be positive, or negative for infinite")


@dataclass(frozen=True)
class Edge:
    parent: int
    child: int
    servo: ServoGene


@dataclass(frozen=True)
class BodyGenotype:
    modules: tuple[ModuleGene, ...]
    edges: tuple[Edge, ...]
    camera_on_head: bool = True
    gap: float = 0.004
    touch_sensors: bool = True
    name: str = field(default="chain")

    @classmethod
    def chain(
        cls, count: int, module: ModuleGene, servo: ServoGene, gap: float = 0.004
    ) -> BodyGenotype:
        """N identical modules in a row, each joined to the next by an identical servo."""
        if count < 2:
            raise UserError(f"a body needs at least 2 modules, got {count}")
        edges = tuple(Edge(i, i + 1, servo) for i in range(count - 1))
        return cls(modules=(module,) * count, edges=edges, gap=gap, name=f"chain{count}")

    @property
    def servo_count(self) -> int:
        return len(self.edges)

    def validate(self) -> None:
        n = len(self.modules)
        if n < 2:
            raise UserError(f"a body needs at least 2 modules, got {n}")
        for i, module in enumerate(self.modules):
            module.validate(f"body.modules[{i}]")
        for k, edge in enumerate(self.edges):
            edge.servo.validate(f"body.servos[{k}]")
            if edge.parent != k or edge.child != k + 1:
                raise UserError("only chains are built: servo k must join module k to k+1")
        if len(self.edges) != n - 1:
            raise UserError(f"a chain of {n} modules needs {n - 1} servos, got {len(self.edges)}")
        if self.gap < 0:
            raise UserError(f"body.gap must be ≥ 0 metres, got {self.gap}")


@dataclass(frozen=True)
class Chain:
    """How a chain is made, at any length: one module, one servo, one gap (`body.*`)."""

    module: ModuleGene
    servo: ServoGene
    gap: float = 0.004

    def of(self, count: int) -> BodyGenotype:
        genotype = BodyGenotype.chain(count, self.module, self.servo, self.gap)
        genotype.validate()
        return genotype
