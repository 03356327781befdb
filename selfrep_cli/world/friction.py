"""How the ground pushes back on a module: the choice that decides locomotion.

With isotropic Coulomb friction a chain driven by a travelling wave barely moves; snake
motion needs low friction along a module and high friction across it (docs/physics.md,
"Physics defaults"). Three models, so the difference can be shown:

- `lateral` (default): a low contact μ plus an explicit force per module across its long
  axis, −μ_lat·m·g·tanh(v_lat/v0). v0 ≥ 0.025 m/s keeps it from flipping sign every step.
- `anisotropic`: Bullet's own anisotropic friction, scaled down along the module. It is
  weak and not symmetric (docs/physics.md), under Bullet's friction cone and under its pyramid
  alike. A 120°-per-servo wave for 10 s, forward / backward (x displacement, m; the
  anisotropic model at μ 1, ratio 0.02; scratch measurement, not a test):

      modules   lateral         cone            pyramid
      3         +0.127/−0.126   +0.051/−0.058   −0.041/−0.187
      4         +0.294/−0.294   +0.325/−0.220   +0.563/−0.562
      5         +0.289/−0.287   +0.025/+0.019   +0.081/−0.254
      6         +0.286/−0.288   +0.227/−0.157   +0.550/−0.267

- `isotropic`: plain Coulomb friction, the same in every direction.

`lateral` is the default: symmetric at every length measured (tested at 3 and 6), and its
tanh is linear at low slip, like the force-dependent slip of the thesis's ODE contacts.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import StrEnum

from selfrep_cli.body.build import BuiltBody
from selfrep_cli.body.pybullet_quiet import pb
from selfrep_cli.errors import UserError


class FrictionKind(StrEnum):
    """How the ground pushes back on a module (the module docstring)."""

    lateral = "lateral"
    anisotropic = "anisotropic"
    isotropic = "isotropic"


FRICTION_MODELS = tuple(k.value for k in FrictionKind)
GRAVITY = 9.81
WORLD_FRAME = pb.WORLD_FRAME


@dataclass(frozen=True)
class FrictionModel:
    model: FrictionKind = FrictionKind.lateral
    # Contact μ of the lateral model: low, so that the explicit force does the gripping.
    contact_mu: float = 0.02
    lateral_mu: float = 1.0
    v0: float = 0.05
    # Contact μ of the isotropic and anisotropic models.
    mu: float = 0.5
    anisotropic_ratio: float = 0.02

    def validate(self) -> None:
        if self.model not in FRICTION_MODELS:
            raise UserError(
                f"world.friction.model must be one of {', '.join(FRICTION_MODELS)}, "
                f"got {self.model!r}"
            )
        if self.contact_mu < 0 or self.lateral_mu < 0 or self.mu < 0:
            raise UserError("world.friction coefficients must be ≥ 0")
        if self.v0 < 0.025:
            raise UserError(f"world.friction.v0 must be ≥ 0.025 m/s, got {self.v0}")
        if not 0 < self.anisotropic_ratio <= 1:
            raise UserError("world.friction.anisotropic_ratio must be in (0, 1]")

    def prepare(self, body: BuiltBody) -> None:
        """Set the contact friction of every module for this model (once, after building)."""
        for link in body.links:
            if self.model == "anisotropic":
                pb.changeDynamics(
                    body.body_id,
                    link,
                    lateralFriction=self.mu,
                    anisotropicFriction=[self.anisotropic_ratio, 1.0, 1.0],
                    physicsClientId=body.client,
                )
            else:
                mu = self.contact_mu if self.model == "lateral" else self.mu
                pb.changeDynamics(
                    body.body_id, link, lateralFriction=mu, physicsClientId=body.client
                )

    def apply(self, body: BuiltBody) -> None:
        """Per physics step: the explicit lateral force (the other models need nothing).

        This runs every physics step for every module, so it is written for the
        interpreter: plain floats, one batched read of the links' states, PyBullet's
        functions bound once and called with positional arguments (keywords cost more
        to parse than the arithmetic around them); bench/friction_bench.py measures it.
        """
        if self.model != "lateral":
            return
        scale = self.lateral_mu * GRAVITY
        inv_v0 = 1.0 / self.v0
        body_id, client = body.body_id, body.client
        push, tanh, hypot = pb.applyExternalForce, math.tanh, math.hypot
        head_pos, head_orn = pb.getBasePositionAndOrientation(body_id, client)
        head_vel = pb.getBaseVelocity(body_id, client)[0]
        states = [(head_pos, head_orn, None, None, None, None, head_vel)]
        if body._links_after_head:
            states += pb.getLinkStates(body_id, body._links_after_head, 1, 0, client)
        for link, mass, state in zip(body.links, body._masses, states, strict=True):
            x, y, z, w = state[1]
            # The module's long axis is its local x; "across" is that axis turned 90° in
            # the ground plane.
            ax = 1 - 2 * (y * y + z * z)
            ay = 2 * (x * y + w * z)
            norm = hypot(ax, ay)
            if norm < 1e-9:
                continue
            cx, cy = -ay / norm, ax / norm
            vel = state[6]
            magnitude = -scale * mass * tanh((vel[0] * cx + vel[1] * cy) * inv_v0)
            push(
                body_id, link, (magnitude * cx, magnitude * cy, 0.0), state[0], WORLD_FRAME, client
            )
