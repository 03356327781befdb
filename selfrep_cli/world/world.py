"""A PyBullet client with the measured physics defaults, a ground plane and bodies in it.

DIRECT by default; `gui=True` opens the PyBullet window. Like a Gymnasium environment it is
driven by explicit calls (`add_body`, `step`), so a notebook can drive it as the CLI does.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from types import TracebackType

from selfrep_cli.body import BodyGenotype, BuiltBody, build_body
from selfrep_cli.body.pybullet_quiet import pb
from selfrep_cli.errors import UserError
from selfrep_cli.world.culling import Prop
from selfrep_cli.world.friction import GRAVITY, FrictionModel

FLOOR_RGBA = (0.72, 0.72, 0.68, 1.0)
FLOOR_HALF_SIZE = 30.0  # m


@dataclass(frozen=True)
class PhysicsSettings:
    """The measured defaults (docs/physics.md): 1/240 s, no substeps, 10 solver iterations."""

    dt: float = 1.0 / 240.0
    solver_iterations: int = 10
    gui: bool = False
    # Bullet's cone friction for contacts (its default); false: the pyramid, which steps a
    # colony of 64 three-module chains at under half the cost per body (the cone's solver
    # grows faster than the bodies), measured side by side in docs/experiments-first.md.
    cone_friction: bool = True

    def validate(self) -> None:
        if not 0 < self.dt <= 0.05:
            raise UserError(f"world.dt must be in (0, 0.05] seconds, got {self.dt}")
        if self.solver_iterations < 1:
            raise UserError("world.solver_iterations must be at least 1")
        if self.gui and not os.environ.get("DISPLAY"):
            raise UserError("world.gui=true needs a display (DISPLAY is not set)")


class World:
    def __init__(self, physics: PhysicsSettings, friction: FrictionModel) -> None:
        physics.validate()
        friction.validate()
        self.physics = physics
        self.friction = friction
        self.client = pb.connect(pb.GUI if physics.gui else pb.DIRECT)
        if self.client < 0:
            raise UserError("could not open the PyBullet GUI (is there a display?)")
        self._setup()

    def _setup(self) -> None:
        """Engine parameters, gravity and the ground: what a fresh or reset world holds."""
        physics = self.physics
        pb.setPhysicsEngineParameter(
            fixedTimeStep=physics.dt,
            numSubSteps=0,
            numSolverIterations=physics.solver_iterations,
            enableConeFriction=int(physics.cone_friction),
            physicsClientId=self.client,
        )
        pb.setGravity(0, 0, -GRAVITY, physicsClientId=self.client)
        plane = pb.createCollisionShape(pb.GEOM_PLANE, physicsClientId=self.client)
        # A uniform floor for the camera: with no visual of its own, the plane renders as
        # Bullet's blue-and-white checker, which breaks every global threshold (README,
        # train-vision). The same floor is what train-vision's scenes are rendered on.
        floor = pb.createVisualShape(
            pb.GEOM_BOX,
            halfExtents=[FLOOR_HALF_SIZE, FLOOR_HALF_SIZE, 0.0005],
            rgbaColor=list(FLOOR_RGBA),
            visualFramePosition=[0.0, 0.0, -0.0005],
            physicsClientId=self.client,
        )
        self.ground = pb.createMultiBody(0, plane, floor, physicsClientId=self.client)
        pb.changeDynamics(self.ground, -1, lateralFriction=1.0, physicsClientId=self.client)
        self.bodies: list[BuiltBody] = []
        self.props: dict[int, Prop] = {}  # visuals besides the bodies (presented spares)
        self.steps = 0

    def reset(self) -> None:
        """Empty the world and restart its clock, keeping the client.

        Bullet's state (contact caches, body ids) is rebuilt from nothing, so a rollout
        in a reset world gives the same numbers as one in a new world: the long-lived
        workers of `evolve` rely on it (tested).
        """
        pb.resetSimulation(physicsClientId=self.client)
        self._setup()

    @property
    def time(self) -> float:
        return self.steps * self.physics.dt

    def add_body(
        self,
        genotype: BodyGenotype,
        position: tuple[float, float] = (0.0, 0.0),
        heading: float = 0.0,
    ) -> BuiltBody:
        body = build_body(genotype, self.client, position, heading, self.physics.dt)
        self.friction.prepare(body)
        self.bodies.append(body)
        return body

    def remove_body(self, body: BuiltBody) -> None:
        """Take a body out of the world (Bullet recycles its id: keep your own ids)."""
        pb.removeBody(body.body_id, physicsClientId=self.client)
        self.bodies.remove(body)

    def visuals(self) -> list[Prop]:
        """Every body and prop as a circle that bounds it, for a camera's culling
        (world/culling.py): a chain from its head, as far as it is long."""
        visuals = list(self.props.values())
        for body in self.bodies:
            (x, y, _), _ = pb.getBasePositionAndOrientation(
                body.body_id, physicsClientId=self.client
            )
            visuals.append(Prop(body.body_id, x, y, body.reach, body.link_colours))
        return visuals

    def step(self) -> None:
        """Advance one physics step, the friction model applied to every body first."""
        for body in self.bodies:
            if not body.resting:  # a resting body is still: its lateral force is nil
                self.friction.apply(body)
        pb.stepSimulation(physicsClientId=self.client)
        self.steps += 1

    def close(self) -> None:
        if self.client >= 0 and pb.isConnected(self.client):
            pb.disconnect(self.client)
        self.client = -1

    def __enter__(self) -> World:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()
