"""The supervisor's docking and fission: rebuilt bodies keep every module's pose and speed."""

from __future__ import annotations

import numpy as np
import pytest

from selfrep_cli.body import BodyGenotype, ModuleGene, ServoGene
from selfrep_cli.body.kinematics import long_axis
from selfrep_cli.world import FrictionModel, PhysicsSettings, World
from selfrep_cli.world.supervisor import dock_at_head, module_states, split


def moving_body(world: World, modules: int):
    """A chain swinging a travelling wave for a second, so every module has a velocity."""
    body = world.add_body(BodyGenotype.chain(modules, ModuleGene(), ServoGene()))
    phase = np.arange(modules - 1) / 3
    for _ in range(240):
        body.drive(0.4 * np.sin(2 * np.pi * (world.time / 2.4 - phase)))
        world.step()
    return body


def poses(states) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    return (
        np.array([s.position for s in states]),
        np.array([s.linear for s in states]),
        np.array([s.angular for s in states]),
    )


def test_docking_adds_a_head_and_keeps_every_module_where_it_was():
    with World(PhysicsSettings(), FrictionModel()) as world:
        body = moving_body(world, 3)
        before = poses(module_states(body))
        grown = dock_at_head(world, body, ModuleGene())
        assert grown.module_count == 4 and grown.genotype.servo_count == 3
        assert world.bodies == [grown]
        after = poses(module_states(grown))
        # Old modules are modules 1..3 now: no jump (the issue asks < 1 mm; measured 1e-16
        # m), no burst of speed.
        assert np.abs(after[0][1:] - before[0]).max() < 1e-6
        assert np.abs(after[1][1:] - before[1]).max() < 1e-6
        assert np.abs(after[2][1:] - before[2]).max() < 1e-6
        # The new head sits in line in front of the old one, a length and a gap ahead.
        ahead = np.linalg.norm(after[0][0] - after[0][1])
        assert ahead == pytest.approx(0.1 + 0.004, abs=1e-6)
        assert grown.joint_angles()[0] == pytest.approx(0.0)


def test_fission_gives_two_bodies_in_the_parents_poses():
    with World(PhysicsSettings(), FrictionModel()) as world:
        body = moving_body(world, 6)
        before = poses(module_states(body))
        angles = body.joint_angles()
        front, rear = split(world, body, cut=2)
        assert (front.module_count, rear.module_count) == (3, 3)
        assert world.bodies == [front, rear]
        # The rear half is turned round: its head is the parent's tail.
        joined = [
            np.vstack([a, b[::-1]])
            for a, b in zip(poses(module_states(front)), poses(module_states(rear)), strict=True)
        ]
        assert np.abs(joined[0] - before[0]).max() < 1e-6
        assert np.abs(joined[1] - before[1]).max() < 1e-6
        assert np.abs(joined[2] - before[2]).max() < 1e-6
        np.testing.assert_allclose(front.joint_angles(), angles[:2], atol=1e-9)
        np.testing.assert_allclose(rear.joint_angles(), -np.array(angles[3:][::-1]), atol=1e-9)
        # Its head looks the other way: away from its sibling.
        head_f, head_r = (module_states(b)[0] for b in (front, rear))
        apart = np.subtract(head_f.position, head_r.position)
        assert long_axis(head_f.orientation) @ apart > 0.4  # the front head looks forward
        assert long_axis(head_r.orientation) @ apart < -0.4  # the rear head looks back


def test_rebuilt_bodies_keep_the_servo_limits_and_motors():
    with World(PhysicsSettings(), FrictionModel()) as world:
        grown = dock_at_head(world, moving_body(world, 3), ModuleGene())
        for _ in range(480):
            grown.drive([3.0, -3.0, 3.0])  # past the limits: clipped, and the joints stop there
            world.step()
        assert np.max(np.abs(grown.joint_angles())) <= 0.5 + 1e-3
        assert np.allclose(np.abs(grown.joint_angles()), 0.5, atol=0.02)


def test_a_presented_module_stays_where_the_dispenser_put_it():
    from selfrep_cli.body.pybullet_quiet import pb
    from selfrep_cli.world.factory import DispenserSpec, Factory, FactorySettings

    with World(PhysicsSettings(), FrictionModel()) as world:
        factory = Factory(world, FactorySettings((DispenserSpec(0.5, 0.2, yaw=0.7),)), ModuleGene())
        [spare] = factory.restock([])
        for _ in range(2400):  # 10 s
            world.step()
        position, _ = pb.getBasePositionAndOrientation(spare.body_id, physicsClientId=world.client)
        assert np.allclose(position, spare.position, atol=1e-9)
