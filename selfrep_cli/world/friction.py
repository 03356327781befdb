"""How the ground pushes back on a module: the choice that decides locomotion.

With isotropic Coulomb friction a chain driven by a travelling wave barely moves; snake
motion needs low friction along a module and high friction across it (DESIGN.md,
"Physics defaults"). Three models, so the difference can be shown:

- `lateral` (default): a low contact μ plus an explicit force per module across its long
  axis, −μ_lat·m·g·tanh(v_lat/v0). v0 ≥ 0.025 m/s keeps it from flipping sign every step.
- `anisotropic`: Bullet's own anisotropic friction, scaled down along the module.
- `isotropic`: plain Coulomb friction, the same in every direction.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pybullet as pb

from selfrep_cli.body.build import BuiltBody, module_axes
from selfrep_cli.errors import UserError

FRICTION_MODELS = ("lateral", "anisotropic", "isotropic")
GRAVITY = 9.81


@dataclass(frozen=True)
class FrictionModel:
    model: str = "lateral"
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
        """Per physics step: the explicit lateral force (the other models need nothing)."""
        if self.model != "lateral":
            return
        positions, orientations, velocities = body.module_states()
        axes = module_axes(orientations)
        across = np.stack([-axes[:, 1], axes[:, 0], np.zeros(len(axes))], axis=1)
        across /= np.linalg.norm(across, axis=1, keepdims=True)
        v_lat = np.einsum("ij,ij->i", velocities, across)
        magnitude = -self.lateral_mu * body.masses * GRAVITY * np.tanh(v_lat / self.v0)
        forces = magnitude[:, None] * across
        for link, force, pos in zip(body.links, forces.tolist(), positions.tolist(), strict=True):
            pb.applyExternalForce(
                body.body_id, link, force, pos, pb.WORLD_FRAME, physicsClientId=body.client
            )
