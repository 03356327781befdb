"""The PyBullet world: client, ground, stepping and the friction model."""

from selfrep_cli.world.friction import FRICTION_MODELS, FrictionKind, FrictionModel
from selfrep_cli.world.world import PhysicsSettings, World

__all__ = ["FRICTION_MODELS", "FrictionKind", "FrictionModel", "PhysicsSettings", "World"]
