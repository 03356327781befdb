"""Bodies, the servo law and friction models in real PyBullet physics."""

from __future__ import annotations

import numpy as np
import pytest

from selfrep_cli.body import BodyGenotype, ModuleGene, ServoGene, ServoLaw
from selfrep_cli.errors import UserError
from selfrep_cli.world import FrictionModel, PhysicsSettings, World


def chain(n: int, **servo) -> BodyGenotype:
    return BodyGenotype.chain(n, ModuleGene(), ServoGene(**servo))


def drive_wave(model: str, n: int = 4, seconds: float = 6.0, direction: float = 1.0):
    """A travelling sine wave (120° per servo) for `seconds`; returns the x-y displacement."""
    with World(PhysicsSettings(), FrictionModel(model=model)) as world:
        body = world.add_body(chain(n))
        start = body.centre_of_mass()
        servos = np.arange(n - 1)
        for _ in range(round(seconds / world.physics.dt)):
            body.drive(0.4 * np.sin(2 * np.pi * (world.time / 2.4 - direction * servos / 3)))
            world.step()
        return (body.centre_of_mass() - start)[:2]


@pytest.mark.parametrize("n", range(2, 9))
def test_bodies_build_and_stand_still_with_zero_targets(n):
    with World(PhysicsSettings(), FrictionModel()) as world:
        body = world.add_body(chain(n))
        assert body.module_count == n and len(body.joints) == n - 1
        start = body.centre_of_mass()
        for _ in range(480):
            body.drive(np.zeros(n - 1))
            world.step()
        assert np.linalg.norm(body.centre_of_mass() - start) < 2e-3
        assert np.abs(body.joint_angles()).max() < 1e-2
        assert abs(body.centre_of_mass()[2] - 0.03) < 2e-3  # resting on the ground


def test_a_travelling_wave_moves_a_chain_under_lateral_friction_not_isotropic():
    lateral = np.linalg.norm(drive_wave("lateral"))
    isotropic = np.linalg.norm(drive_wave("isotropic"))
    assert lateral > 0.05
    assert isotropic < lateral / 5


def test_the_lateral_force_opposes_each_modules_sideways_slip(monkeypatch):
    """A straight chain slipping sideways at v: every module is pushed back across its
    long axis by μ·m·g·tanh(v / v0), at its own centre of mass, and not along it."""
    from selfrep_cli.body.pybullet_quiet import pb
    from selfrep_cli.world.friction import GRAVITY

    model = FrictionModel()
    with World(PhysicsSettings(), model) as world:
        body = world.add_body(chain(5))
        slip = 0.03
        pb.resetBaseVelocity(body.body_id, (0.0, slip, 0.0), (0.0, 0.0, 0.0), world.client)
        pushed = []
        monkeypatch.setattr(pb, "applyExternalForce", lambda *args: pushed.append(args))
        model.apply(body)
        positions, _ = body.module_poses()
    expected = model.lateral_mu * GRAVITY * np.tanh(slip / model.v0)
    assert [args[1] for args in pushed] == body.links
    for (_, _, force, at, _, _), mass, position in zip(pushed, body.masses, positions, strict=True):
        assert force[0] == pytest.approx(0.0, abs=1e-9)
        assert force[1] == pytest.approx(-mass * expected, rel=1e-9)
        assert np.allclose(at, position, atol=1e-9)


@pytest.mark.parametrize("n", [3, 6])
def test_reversing_the_wave_reverses_the_motion(n):
    ahead = drive_wave("lateral", n, direction=1.0)
    back = drive_wave("lateral", n, direction=-1.0)
    assert ahead[0] > 0.05 and back[0] < -0.05
    assert abs(ahead[0] + back[0]) < 0.1 * abs(ahead[0])
    assert abs(ahead[1]) < 0.1 * abs(ahead[0]) and abs(back[1]) < 0.1 * abs(back[0])


def test_bullets_joint_motor_is_the_python_servo_law_without_an_acceleration_limit():
    """The default servo runs inside Bullet; a limit too large to bite forces the Python
    law, which must then give the same joint trajectory."""

    def trajectory(acceleration: float) -> np.ndarray:
        with World(PhysicsSettings(), FrictionModel()) as world:
            body = world.add_body(chain(4, acceleration=acceleration))
            assert body.servo_law.runs_in_bullet == (acceleration < 0)
            angles = []
            for step in range(720):
                sign = 1.0 if (step // 120) % 2 == 0 else -1.0
                body.drive(sign * np.array([0.45, -0.2, 0.3]))
                world.step()
                angles.append(body.joint_angles())
            return np.array(angles)

    in_bullet, in_python = trajectory(-1.0), trajectory(1e9)
    assert np.ptp(in_bullet) > 0.5  # the joints really swing
    np.testing.assert_allclose(in_bullet, in_python, atol=1e-9)


def test_the_servo_law_reaches_a_step_target_within_its_velocity_limit():
    with World(PhysicsSettings(), FrictionModel()) as world:
        body = world.add_body(chain(3, max_velocity=1.5))
        target = np.array([0.3, -0.3])
        peak = 0.0
        for _ in range(240):
            body.drive(target)
            world.step()
            peak = max(peak, np.abs(body.joint_velocities()).max())
        np.testing.assert_allclose(body.joint_angles(), target, atol=0.02)
        assert peak <= 1.5 * 1.05


def test_limits_hold_when_the_target_is_beyond_them():
    with World(PhysicsSettings(), FrictionModel()) as world:
        body = world.add_body(chain(3, max_force=5.0))
        for _ in range(480):
            body.drive(np.array([3.0, -3.0]))  # the law drives past the limit; the joint stops
            world.step()
        assert np.abs(body.joint_angles()).max() <= 0.5 + 5e-3


def test_the_acceleration_limit_ramps_the_velocity_command():
    law = ServoLaw(np.array([100.0]), np.array([5.0]), np.array([10.0]), dt=0.01)
    commands = [law(np.array([1.0]), np.array([0.0]))[0] for _ in range(5)]
    np.testing.assert_allclose(commands, [0.1, 0.2, 0.3, 0.4, 0.5])


@pytest.mark.parametrize(
    "make, word",
    [
        (lambda: BodyGenotype.chain(0, ModuleGene(), ServoGene()), "at least 2 modules"),
        (
            lambda: chain(3).__class__.chain(3, ModuleGene(radius=-1), ServoGene()).validate(),
            "radius",
        ),
        (lambda: chain(3, upper=4.0).validate(), "limits"),
    ],
)
def test_bad_bodies_name_the_problem(make, word):
    with pytest.raises(UserError, match=word):
        make()


def test_heading_change_keeps_whole_turns():
    from selfrep_cli.behaviour.locomotion import locomotion_metrics

    time = np.linspace(0, 10, 301)
    heading = np.angle(np.exp(1j * np.radians(270) * time / 10))  # wrapped to (-π, π]
    com = np.zeros((301, 2))
    metrics = locomotion_metrics(time, com, heading, 100, averaging_window_s=0.1)
    assert metrics["heading_change_deg"] == pytest.approx(270, abs=3)


def test_a_servo_holds_its_first_target_until_its_first_dispatch():
    from selfrep_cli.behaviour import CpgController, DispatchPlan

    seed = np.array([[0.1, 0.2], [0.15, 0.25], [0.2, 0.3]])
    plan = DispatchPlan((0, 1), 4.0)  # servo 1 gets its targets 4 ticks (16 steps) late
    controller = CpgController(lambda taps: taps[:, 0] + 0.05, seed, plan, tick_steps=4)
    targets = [controller.control(step, lambda: [0.0, 0.0])[1] for step in range(12)]
    # Before its seed history begins it holds the first value (no ramp and snap back), then
    # it replays the seed: 0.2 → 0.25 over one tick.
    assert targets[:8] == [0.2] * 8
    assert targets[8:12] == pytest.approx([0.2, 0.2125, 0.225, 0.2375])
