"""Building a genotype into one PyBullet multibody.

The head (module 0) is the base; every other module is a link whose frame sits on its
joint, in the middle of the gap in front of the module, with the shape and inertial frames
half a length and half a gap behind it. Joints midway between neighbours make the chain the
same read from either end, which is what lets fission turn the rear half round exactly.
The base's inertial offset stays zero, because PyBullet reports and resets base poses at
the centre of mass.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from selfrep_cli.body.genotype import BodyGenotype
from selfrep_cli.body.kinematics import centre_of_mass
from selfrep_cli.body.pybullet_quiet import pb
from selfrep_cli.body.servo import ServoLaw

# A cylinder primitive lies along its local z axis: turn it to lie along the chain (x).
_ALONG_X = pb.getQuaternionFromEuler([0.0, math.pi / 2, 0.0])


@dataclass
class BuiltBody:
    """A genotype in a PyBullet world: ids, per-module constants, and its servo law."""

    genotype: BodyGenotype
    client: int
    body_id: int
    joints: list[int]
    links: list[int]  # -1 for the head (base), then 0..N-2
    masses: np.ndarray
    servo_law: ServoLaw
    max_force: np.ndarray
    lower: np.ndarray
    upper: np.ndarray

    def __post_init__(self) -> None:
        self._lower = self.lower.tolist()
        self._upper = self.upper.tolist()
        self._max_force = self.max_force.tolist()
        self._masses = self.masses.tolist()
        self._links_after_head = self.links[1:]
        self._in_bullet = self.servo_law.runs_in_bullet
        self._kp = [p * self.servo_law.dt for p in self.servo_law.p_gain]
        self._kd = [1.0] * len(self.joints)
        self.resting = False
        modules = self.genotype.modules
        # How far the chain reaches from its head (the whole of it, straight, and a radius):
        # a camera's culling bounds it by that (world/culling.py).
        self.reach = sum(m.length for m in modules) + self.genotype.gap * len(modules)
        self.reach += max(m.radius for m in modules)
        self.link_colours = tuple(
            (link, tuple(m.colour)) for link, m in zip(self.links, modules, strict=True)
        )

    def rest(self) -> None:
        """A body that will not move by itself again: Bullet may let it sleep once it is
        still (and wakes it when something touches it), and the friction model leaves it
        alone. At 64 organisms most of a colony rests, and each resting body awake cost a
        step about as much as a moving one."""
        self.resting = True
        pb.changeDynamics(
            self.body_id,
            -1,
            activationState=pb.ACTIVATION_STATE_ENABLE_SLEEPING,
            physicsClientId=self.client,
        )

    @property
    def module_count(self) -> int:
        return len(self.links)

    @property
    def holds_targets(self) -> bool:
        """Whether Bullet's motors hold the last targets by themselves (the servo law runs
        inside Bullet), so a body whose targets do not change needs no call per step."""
        return self._in_bullet

    def joint_angles(self) -> list[float]:
        states = pb.getJointStates(self.body_id, self.joints, physicsClientId=self.client)
        return [s[0] for s in states]

    def head_yaw_rate(self) -> float:
        """The head module's angular velocity about the world vertical (rad/s): what a
        yaw-rate gyro on a levelled mount in the head reads, noise aside."""
        _, angular = pb.getBaseVelocity(self.body_id, physicsClientId=self.client)
        return float(angular[2])

    def joint_velocities(self) -> np.ndarray:
        states = pb.getJointStates(self.body_id, self.joints, physicsClientId=self.client)
        return np.array([s[1] for s in states])

    def clip_targets(self, targets: Sequence[float]) -> list[float]:
        # Comparisons, not min/max, and the length checked once, not by zip: three times
        # faster, and this runs every physics step.
        if len(targets) != len(self._lower):
            raise ValueError(f"{len(targets)} targets for {len(self._lower)} servos")
        return [
            lo if t < lo else hi if t > hi else t
            for t, lo, hi in zip(targets, self._lower, self._upper, strict=False)
        ]

    def drive(
        self, targets: Sequence[float], position: Sequence[float] | None = None
    ) -> list[float]:
        """One physics step of the servo law towards `targets` (rad).

        `position` is this step's joint angles if the caller has read them already (only
        the Python law needs them). Returns the targets as clipped to the servo range.
        PyBullet does not enforce the limits of a createMultiBody joint driven by a
        velocity motor (measured: a ±0.5 rad joint went to 3 rad), so the servo keeps its
        own: targets are clipped to the range and no step's velocity may cross a limit
        (Bullet's motor cannot overshoot a clipped target, since P·dt ≤ 1); the joint-limit
        force set at build time is only a backstop against outside loads.
        """
        targets = self.clip_targets(targets)
        if self._in_bullet:
            pb.setJointMotorControlArray(
                self.body_id,
                self.joints,
                pb.POSITION_CONTROL,
                targetPositions=targets,
                forces=self._max_force,
                positionGains=self._kp,
                velocityGains=self._kd,
                physicsClientId=self.client,
            )
            return targets
        if position is None:
            position = self.joint_angles()
        velocity = self.servo_law(targets, position)
        rate = 1.0 / self.servo_law.dt
        velocity = [
            min(max(v, (lo - q) * rate), (hi - q) * rate)
            for v, q, lo, hi in zip(velocity, position, self._lower, self._upper, strict=True)
        ]
        pb.setJointMotorControlArray(
            self.body_id,
            self.joints,
            pb.VELOCITY_CONTROL,
            targetVelocities=velocity,
            forces=self._max_force,
            physicsClientId=self.client,
        )
        return targets

    def module_poses(self) -> tuple[np.ndarray, np.ndarray]:
        """Centre-of-mass positions (N, 3) and orientations (N, 4, xyzw) of every module."""
        pos, orn = pb.getBasePositionAndOrientation(self.body_id, physicsClientId=self.client)
        positions, orientations = [pos], [orn]
        if len(self.links) > 1:
            for state in pb.getLinkStates(
                self.body_id, self.links[1:], physicsClientId=self.client
            ):
                positions.append(state[0])
                orientations.append(state[1])
        return np.asarray(positions), np.asarray(orientations)

    def centre_of_mass(self) -> np.ndarray:
        positions, _ = self.module_poses()
        return centre_of_mass(self.masses, positions)


def build_body(
    genotype: BodyGenotype,
    client: int,
    position: tuple[float, float] = (0.0, 0.0),
    heading: float = 0.0,
    dt: float = 1.0 / 240.0,
) -> BuiltBody:
    """Create the multibody with its head at `position`, pointing along `heading` (rad)."""
    genotype.validate()
    mods = genotype.modules

    def shapes(index: int) -> tuple[int, int]:
        m = mods[index]
        offset = [0.0, 0.0, 0.0] if index == 0 else [-(m.length + genotype.gap) / 2, 0.0, 0.0]
        col = pb.createCollisionShape(
            pb.GEOM_CYLINDER,
            radius=m.radius,
            height=m.length,
            collisionFramePosition=offset,
            collisionFrameOrientation=_ALONG_X,
            physicsClientId=client,
        )
        vis = pb.createVisualShape(
            pb.GEOM_CYLINDER,
            radius=m.radius,
            length=m.length,
            rgbaColor=list(m.colour),
            visualFramePosition=offset,
            visualFrameOrientation=_ALONG_X,
            physicsClientId=client,
        )
        return col, vis

    base_col, base_vis = shapes(0)
    link_shapes = [shapes(i) for i in range(1, len(mods))]
    link_positions = []
    for i in range(1, len(mods)):
        # From the head's centre to the first joint; then from joint to joint.
        back = (mods[0].length + genotype.gap) / 2 if i == 1 else mods[i - 1].length + genotype.gap
        link_positions.append([-back, 0.0, 0.0])
    n_links = len(mods) - 1
    body = pb.createMultiBody(
        baseMass=mods[0].mass,
        baseCollisionShapeIndex=base_col,
        baseVisualShapeIndex=base_vis,
        basePosition=[position[0], position[1], mods[0].radius + 1e-3],
        baseOrientation=pb.getQuaternionFromEuler([0.0, 0.0, heading]),
        linkMasses=[m.mass for m in mods[1:]],
        linkCollisionShapeIndices=[c for c, _ in link_shapes],
        linkVisualShapeIndices=[v for _, v in link_shapes],
        linkPositions=link_positions,
        linkOrientations=[[0, 0, 0, 1]] * n_links,
        linkInertialFramePositions=[[-(m.length + genotype.gap) / 2, 0.0, 0.0] for m in mods[1:]],
        linkInertialFrameOrientations=[[0, 0, 0, 1]] * n_links,
        linkParentIndices=list(range(n_links)),
        linkJointTypes=[pb.JOINT_REVOLUTE] * n_links,
        linkJointAxis=[list(e.servo.axis) for e in genotype.edges],
        physicsClientId=client,
    )
    joints = list(range(n_links))
    links = [-1, *joints]
    for module, link in zip(mods, links, strict=True):
        pb.changeDynamics(
            body,
            link,
            restitution=module.restitution,
            linearDamping=0.0,
            angularDamping=0.0,
            physicsClientId=client,
        )
    # A backstop under external load; the servo's own clamp (drive) does the everyday work.
    for joint, edge in zip(joints, genotype.edges, strict=True):
        pb.changeDynamics(
            body,
            joint,
            jointLowerLimit=edge.servo.lower,
            jointUpperLimit=edge.servo.upper,
            jointLimitForce=100.0 * edge.servo.max_force,
            physicsClientId=client,
        )
    # Neighbours overlap at their corners when a joint bends; they are hinged, not colliding.
    for a in range(-1, n_links - 1):
        pb.setCollisionFilterPair(body, body, a, a + 1, 0, physicsClientId=client)
    servos = [e.servo for e in genotype.edges]
    law = ServoLaw(
        p_gain=np.array([s.p_gain for s in servos]),
        max_velocity=np.array([s.max_velocity for s in servos]),
        acceleration=np.array([s.acceleration for s in servos]),
        dt=dt,
    )
    if law.runs_in_bullet:
        # The velocity clamp (rhs clamp) is kept by Bullet across later array commands.
        for joint, s in zip(joints, servos, strict=True):
            pb.setJointMotorControl2(
                body,
                joint,
                pb.POSITION_CONTROL,
                targetPosition=0.0,
                positionGain=s.p_gain * dt,
                velocityGain=1.0,
                maxVelocity=s.max_velocity,
                force=s.max_force,
                physicsClientId=client,
            )
    built = BuiltBody(
        genotype=genotype,
        client=client,
        body_id=body,
        joints=joints,
        links=links,
        masses=np.array([m.mass for m in mods]),
        servo_law=law,
        max_force=np.array([s.max_force for s in servos]),
        lower=np.array([s.lower for s in servos]),
        upper=np.array([s.upper for s in servos]),
    )
    built.drive([0.0] * n_links)
    return built
