"""The lateral friction model's Python cost per physics step, against the way the issue
found it: one state read and one keyword-argument force call per module.

Two identical worlds drive a 6-module chain with the same travelling sine targets; one
applies the friction force with `FrictionModel.apply` (one batched read of every link,
positional calls), the other with the per-module reference below. Each physics step is
timed in two parts, the friction call and `stepSimulation`, so the Python share of a
physics step is measured before and after in one run. The two chains must end where each
other ends (to 1e-9 m): the same forces, only cheaper to compute.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from typing import Any

from selfrep_cli.body import BodyGenotype, BuiltBody, ModuleGene, ServoGene
from selfrep_cli.body.pybullet_quiet import pb
from selfrep_cli.world import FrictionModel, PhysicsSettings, World
from selfrep_cli.world.friction import GRAVITY

MODULES = 6
STEPS = 4800  # 20 s simulated
SWING_RAD = 0.45
PERIOD_S = 1.2


def per_module_reference(model: FrictionModel, body: BuiltBody) -> None:
    """The same force as `FrictionModel.apply`, read and applied one module at a time."""
    scale, inv_v0 = model.lateral_mu * GRAVITY, 1.0 / model.v0
    for link, mass in zip(body.links, body._masses, strict=True):
        if link == -1:
            pos, orn = pb.getBasePositionAndOrientation(body.body_id, physicsClientId=body.client)
            vel, _ = pb.getBaseVelocity(body.body_id, physicsClientId=body.client)
        else:
            state = pb.getLinkState(
                body.body_id, link, computeLinkVelocity=1, physicsClientId=body.client
            )
            pos, orn, vel = state[0], state[1], state[6]
        x, y, z, w = orn
        ax = 1 - 2 * (y * y + z * z)
        ay = 2 * (x * y + w * z)
        norm = math.hypot(ax, ay)
        if norm < 1e-9:
            continue
        cx, cy = -ay / norm, ax / norm
        magnitude = -scale * mass * math.tanh((vel[0] * cx + vel[1] * cy) * inv_v0)
        pb.applyExternalForce(
            body.body_id,
            link,
            (magnitude * cx, magnitude * cy, 0.0),
            pos,
            pb.WORLD_FRAME,
            physicsClientId=body.client,
        )


def _drive(apply: Callable[[FrictionModel, BuiltBody], None]) -> tuple[float, float, tuple]:
    """Seconds in the friction call and in stepSimulation over STEPS, and where the head
    ended."""
    model = FrictionModel()
    friction_s = physics_s = 0.0
    with World(PhysicsSettings(), model) as world:
        body = world.add_body(BodyGenotype.chain(MODULES, ModuleGene(), ServoGene()))
        servos = len(body.joints)
        for step in range(STEPS):
            phase = 2 * math.pi * step * world.physics.dt / PERIOD_S
            body.drive([SWING_RAD * math.sin(phase - 2.1 * i) for i in range(servos)])
            started = time.perf_counter()
            apply(model, body)
            between = time.perf_counter()
            pb.stepSimulation(physicsClientId=world.client)
            friction_s += between - started
            physics_s += time.perf_counter() - between
        head = pb.getBasePositionAndOrientation(body.body_id, physicsClientId=world.client)[0]
    return friction_s, physics_s, head


def run() -> list[dict[str, Any]]:
    _drive(FrictionModel.apply)  # warm-up
    ref_friction, ref_physics, ref_head = _drive(per_module_reference)
    friction, physics, head = _drive(FrictionModel.apply)
    apart = math.dist(ref_head, head)
    if apart > 1e-9:
        raise AssertionError(f"the two friction codes part: heads {apart:.3g} m apart")
    per_step = 1e6 / STEPS
    return [
        {
            "name": f"lateral_friction_per_step_{MODULES}_modules",
            "figures": {
                "per_module_calls_us": ref_friction * per_step,
                "batched_us": friction * per_step,
                "step_simulation_us": physics * per_step,
                "python_share_per_module_calls": ref_friction / (ref_friction + ref_physics),
                "python_share_batched": friction / (friction + physics),
                "heads_apart_m": apart,
            },
            "ratio_name": "per-module calls / batched, µs of friction per physics step (goal ≥ 2)",
            "ratio": ref_friction / friction,
        }
    ]


if __name__ == "__main__":
    for row in run():
        print(row)
