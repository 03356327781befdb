"""The supervisor: the only code that changes bodies mid-run (thesis §4.2: "a Supervisor
aided with a touch sensor for the purpose of docking").

Both operations rebuild multibodies, which keeps Bullet's native motors and hard joint
limits (a constraint hinge overshoots a ±0.5 rad limit to 0.66 rad), and set the new
bodies' base pose and velocity and joint states so that every existing module keeps its
pose and velocity exactly: a multibody's links are where forward kinematics puts them, so
a rebuilt body with the same base state and joint states has the same links.

- `dock_at_head`: the spare module joins at the **head**. It becomes the new head (module
  0, the camera's module) in line with the old head, joined by a new servo at 0 rad; the
  old head is module 1 and every old servo's index goes up by one. The spare itself is
  where the docking magnets pull it: in line, wherever it lay within the touch tolerance.
- `split`: binary fission at a servo. The front half keeps the head (and the camera). The
  rear half is turned round: its head is the parent's tail module, so its camera looks
  away from its sibling and both can walk away head first. (Joints sit midway between
  neighbours, so a chain read from the other end is the same chain: every joint angle
  and velocity changes sign, and every module keeps its pose.)
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from selfrep_cli.body import BodyGenotype, BuiltBody, ModuleGene
from selfrep_cli.body.genotype import Edge
from selfrep_cli.body.kinematics import long_axis
from selfrep_cli.body.pybullet_quiet import pb
from selfrep_cli.world.world import World


@dataclass(frozen=True)
class ModuleState:
    position: tuple[float, float, float]  # centre of mass (= module centre)
    orientation: tuple[float, float, float, float]  # xyzw
    linear: tuple[float, float, float]
    angular: tuple[float, float, float]


def module_states(body: BuiltBody) -> list[ModuleState]:
    """Pose and velocity of every module, head first."""
    c = body.client
    pos, orn = pb.getBasePositionAndOrientation(body.body_id, physicsClientId=c)
    lin, ang = pb.getBaseVelocity(body.body_id, physicsClientId=c)
    states = [ModuleState(pos, orn, lin, ang)]
    if body.module_count > 1:
        for s in pb.getLinkStates(
            body.body_id,
            body.links[1:],
            computeLinkVelocity=1,
            computeForwardKinematics=1,
            physicsClientId=c,
        ):
            states.append(ModuleState(s[0], s[1], s[6], s[7]))
    return states


def _joint_states(body: BuiltBody) -> list[tuple[float, float]]:
    return [
        (s[0], s[1])
        for s in pb.getJointStates(body.body_id, body.joints, physicsClientId=body.client)
    ]


def _place(
    world: World,
    genotype: BodyGenotype,
    base: ModuleState,
    joints: list[tuple[float, float]],
) -> BuiltBody:
    """A new body whose base and joints are in exactly the given states."""
    axis = long_axis(base.orientation)
    yaw = math.atan2(axis[1], axis[0])
    body = world.add_body(genotype, (base.position[0], base.position[1]), yaw)
    c = body.client
    pb.resetBasePositionAndOrientation(
        body.body_id, base.position, base.orientation, physicsClientId=c
    )
    pb.resetBaseVelocity(body.body_id, base.linear, base.angular, physicsClientId=c)
    for joint, (angle, velocity) in zip(body.joints, joints, strict=True):
        pb.resetJointState(body.body_id, joint, angle, velocity, physicsClientId=c)
    return body


def dock_at_head(world: World, body: BuiltBody, spare: ModuleGene) -> BuiltBody:
    """Rebuild `body` with `spare` as its new head; returns the new body (the old one is
    removed from the world). The new servo is a copy of the old head servo."""
    old = body.genotype
    states = module_states(body)
    head = states[0]
    axis = long_axis(head.orientation)
    # The new head lies in line in front of the old one (the new joint at 0 rad): centre to
    # centre, half of each length and the gap between them.
    offset = (old.modules[0].length / 2 + old.gap + spare.length / 2) * axis
    centre = np.asarray(head.position) + offset
    linear = np.asarray(head.linear) + np.cross(np.asarray(head.angular), offset)
    new_head = ModuleState(tuple(centre), head.orientation, tuple(linear), head.angular)
    servo = old.edges[0].servo
    n = len(old.modules) + 1
    genotype = BodyGenotype(
        modules=(spare, *old.modules),
        edges=tuple(
            Edge(i, i + 1, servo if i == 0 else old.edges[i - 1].servo) for i in range(n - 1)
        ),
        camera_on_head=old.camera_on_head,
        gap=old.gap,
        touch_sensors=old.touch_sensors,
        name=f"chain{n}",
    )
    joints = [(0.0, 0.0), *_joint_states(body)]
    grown = _place(world, genotype, new_head, joints)
    world.remove_body(body)
    return grown


def _turned_round(state: ModuleState) -> ModuleState:
    """The same module with its frame turned by 180° about the vertical."""
    x, y, z, w = state.orientation
    # q ⊗ (0, 0, 1, 0): a half turn about z in the module's own frame.
    return ModuleState(state.position, (y, -x, w, -z), state.linear, state.angular)


def split(world: World, body: BuiltBody, cut: int) -> tuple[BuiltBody, BuiltBody]:
    """Let go at servo `cut` (0 = head joint): modules 0..cut become the front body, and
    modules N−1..cut+1 (turned round) the rear body, in the poses and velocities they
    had; the old body is removed."""
    old = body.genotype
    if not 0 <= cut < old.servo_count:
        raise ValueError(f"servo {cut} is not in a body of {old.servo_count} servos")
    states, joints = module_states(body), _joint_states(body)

    def chain(modules: tuple, servos: list) -> BodyGenotype:
        return BodyGenotype(
            modules=modules,
            edges=tuple(Edge(i, i + 1, servo) for i, servo in enumerate(servos)),
            camera_on_head=old.camera_on_head,
            gap=old.gap,
            touch_sensors=old.touch_sensors,
            name=f"chain{len(modules)}",
        )

    n = len(old.modules)
    servos = [e.servo for e in old.edges]
    front = _place(world, chain(old.modules[: cut + 1], servos[:cut]), states[0], joints[:cut])
    rear_modules = old.modules[cut + 1 :][::-1]
    rear_joints = [(-q, -v) for q, v in joints[cut + 1 :][::-1]]
    rear = _place(
        world,
        chain(rear_modules, servos[cut + 1 :][::-1]),
        _turned_round(states[n - 1]),
        rear_joints,
    )
    world.remove_body(body)
    return front, rear
