"""Genotype of a modular body, building it into PyBullet, and the servo law."""

from selfrep_cli.body.build import BuiltBody, build_body
from selfrep_cli.body.genotype import BodyGenotype, ModuleGene, ServoGene
from selfrep_cli.body.servo import ServoLaw

__all__ = ["BodyGenotype", "BuiltBody", "ModuleGene", "ServoGene", "ServoLaw", "build_body"]
