"""The factory: dispensers that present spare modules, one at a time, while stock lasts
(thesis §4.2, fig. 4.8–4.9: "a factory which manufactures the detached constituent copies").

A presented module is **held by its dispenser**: a static body (no mass) of the organism's
own module shape and colour, lying on the floor along the dispenser's yaw, until the
supervisor docks it. Loose, it would not stay put: a free cylinder lying on Bullet's
ground plane starts to roll by itself within seconds; tests/test_supervisor.py shows a
held one does not move). A dispenser presents its next
module once the taken one's spot is clear of every organism (`clearance`), while its stock
lasts.

Touch is the docking sensor: the organism's head module within `tolerance` of a presented
module, on its front half (the end the camera looks out of).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from selfrep_cli.body import BuiltBody, ModuleGene
from selfrep_cli.body.kinematics import long_axis
from selfrep_cli.body.pybullet_quiet import pb
from selfrep_cli.errors import UserError
from selfrep_cli.world.culling import Prop
from selfrep_cli.world.layouts import Layout, LayoutRule
from selfrep_cli.world.world import World

_ALONG_X = pb.getQuaternionFromEuler([0.0, math.pi / 2, 0.0])


@dataclass(frozen=True)
class DispenserSpec:
    x: float
    y: float
    yaw: float = 0.0  # rad: the presented module's long axis
    stock: int = 1

    def validate(self, index: int) -> None:
        if self.stock < 0:
            raise UserError(f"factory.dispensers[{index}].stock must be ≥ 0, got {self.stock}")
        if not all(math.isfinite(v) for v in (self.x, self.y, self.yaw)):
            raise UserError(f"factory.dispensers[{index}] needs finite x, y and yaw")


@dataclass
class Presented:
    """A module a dispenser holds out: `name` is its entity in the logs."""

    dispenser: int
    serial: int
    body_id: int
    position: tuple[float, float, float]
    yaw: float

    @property
    def name(self) -> str:
        return f"spare-{self.dispenser}-{self.serial}"


@dataclass(frozen=True)
class FactorySettings:
    """Where modules are presented and when (`factory=` layouts in conf/factory/)."""

    dispensers: tuple[DispenserSpec, ...] = ()
    # A dispenser presents its next module once no organism is this close to its spot (m).
    clearance: float = 0.3
    # Docking: the head's front half this close to a presented module (m).
    touch_tolerance: float = 0.005
    # How the dispensers are placed: as listed, or by a rule from the seed and the
    # generations asked (world/layouts.py).
    rule: LayoutRule = field(default_factory=LayoutRule)

    def __post_init__(self) -> None:
        specs = tuple(
            d if isinstance(d, DispenserSpec) else DispenserSpec(**d) for d in self.dispensers
        )
        object.__setattr__(self, "dispensers", specs)
        if isinstance(self.rule, dict):
            object.__setattr__(self, "rule", LayoutRule(**self.rule))

    def placed(self, seed: int, generations: int) -> FactorySettings:
        """The settings with the dispensers a rule places (as they are for a list)."""
        if self.rule.kind == Layout.list:
            return self
        spots = self.rule.place(seed, generations)
        specs = tuple(DispenserSpec(s.x, s.y, s.yaw, self.rule.stock) for s in spots)
        return replace(self, dispensers=specs)

    def validate(self) -> None:
        """Check the settings; a rule's dispensers are checked once placed (`placed`)."""
        self.rule.validate()
        if self.rule.kind != Layout.list and self.dispensers:
            raise UserError(
                f"factory.rule.kind={self.rule.kind} places the dispensers itself; "
                "drop factory.dispensers (for a list of your own: factory=thesis, or "
                "factory.rule.kind=list)"
            )
        if self.rule.kind == Layout.list:
            self.validate_dispensers()
        if not 0 < self.touch_tolerance <= 0.05:
            raise UserError(
                f"factory.touch_tolerance must be in (0, 0.05] m, got {self.touch_tolerance}"
            )
        if self.clearance < 0:
            raise UserError(f"factory.clearance must be ≥ 0 m, got {self.clearance}")

    def validate_dispensers(self) -> None:
        """Check the dispensers as listed or as a rule placed them."""
        if not self.dispensers:
            raise UserError("factory.dispensers lists no dispenser")
        for i, d in enumerate(self.dispensers):
            d.validate(i)
        if sum(d.stock for d in self.dispensers) == 0:
            raise UserError("the factory has no stock: every dispenser's stock is 0")


class Factory:
    def __init__(self, world: World, settings: FactorySettings, module: ModuleGene) -> None:
        settings.validate_dispensers()
        dispensers = list(settings.dispensers)
        clearance, tolerance = settings.clearance, settings.touch_tolerance
        self.world = world
        self.specs = list(dispensers)
        self.module = module
        self.clearance = clearance
        self.tolerance = tolerance
        self.stock = [d.stock for d in dispensers]
        self.handed_out = [0] * len(dispensers)
        self.presented: dict[int, Presented] = {}  # by dispenser
        c = world.client
        self._collision = pb.createCollisionShape(
            pb.GEOM_CYLINDER,
            radius=module.radius,
            height=module.length,
            collisionFrameOrientation=_ALONG_X,
            physicsClientId=c,
        )
        self._visual = pb.createVisualShape(
            pb.GEOM_CYLINDER,
            radius=module.radius,
            length=module.length,
            rgbaColor=list(module.colour),
            visualFrameOrientation=_ALONG_X,
            physicsClientId=c,
        )

    @property
    def remaining(self) -> int:
        """Modules still to be handed out, presented ones included."""
        return sum(self.stock) + len(self.presented)

    def _clear(self, spec: DispenserSpec, modules: np.ndarray) -> bool:
        """No module of any organism (`modules`: every module's x, y) near the spot."""
        if not len(modules):
            return True
        spot = np.array([spec.x, spec.y])
        return bool(np.min(np.linalg.norm(modules - spot, axis=1)) >= self.clearance)

    def restock(self, bodies: list[BuiltBody]) -> list[Presented]:
        """Present a module at every empty dispenser whose spot is clear; returns them."""
        new, modules = [], None
        for i, spec in enumerate(self.specs):
            if i in self.presented or self.stock[i] == 0:
                continue
            if modules is None:  # every body's modules, read once for every dispenser
                poses = [body.module_poses()[0][:, :2] for body in bodies]
                modules = np.concatenate(poses) if poses else np.zeros((0, 2))
            if not self._clear(spec, modules):
                continue
            position = (spec.x, spec.y, self.module.radius)
            body_id = pb.createMultiBody(
                0,
                self._collision,
                self._visual,
                position,
                pb.getQuaternionFromEuler([0.0, 0.0, spec.yaw]),
                physicsClientId=self.world.client,
            )
            pb.changeDynamics(body_id, -1, lateralFriction=0.5, physicsClientId=self.world.client)
            self.stock[i] -= 1
            self.handed_out[i] += 1
            self.presented[i] = Presented(i, self.handed_out[i], body_id, position, spec.yaw)
            reach = math.hypot(self.module.length / 2, self.module.radius)
            colours = ((-1, tuple(self.module.colour)),)
            self.world.props[body_id] = Prop(body_id, spec.x, spec.y, reach, colours)
            new.append(self.presented[i])
        return new

    def touched_by(self, body: BuiltBody) -> Presented | None:
        """The presented module the body's head touches on its front half, if any."""
        c = self.world.client
        head_pos, head_orn = pb.getBasePositionAndOrientation(body.body_id, physicsClientId=c)
        axis = long_axis(head_orn)
        # Only a spare within reach of the head can touch it: centres no farther apart than
        # the two cylinders' half-diagonals and the tolerance (no contact query else).
        head, spare_gene = body.genotype.modules[0], self.module
        reach = math.hypot(head.length / 2, head.radius) + self.tolerance
        reach += math.hypot(spare_gene.length / 2, spare_gene.radius)
        for spare in self.presented.values():
            dx, dy = spare.position[0] - head_pos[0], spare.position[1] - head_pos[1]
            if dx * dx + dy * dy > reach * reach:
                continue
            points = pb.getClosestPoints(
                body.body_id, spare.body_id, self.tolerance, -1, -1, physicsClientId=c
            )
            for p in points:
                if (np.asarray(p[5]) - np.asarray(head_pos)) @ axis > 0:
                    return spare
        return None

    def take(self, spare: Presented) -> None:
        pb.removeBody(spare.body_id, physicsClientId=self.world.client)
        self.world.props.pop(spare.body_id, None)
        del self.presented[spare.dispenser]
