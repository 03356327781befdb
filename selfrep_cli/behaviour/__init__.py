"""Controllers acting on a body through sensors and servo targets, the manoeuvres, and the
rollout that every physics job shares."""

from selfrep_cli.behaviour.controller import CpgController, DispatchPlan
from selfrep_cli.behaviour.manoeuvres import (
    BEHAVIOURS,
    ManoeuvrePlan,
    check_genome_fits,
    manoeuvre_plan,
)
from selfrep_cli.behaviour.rollout import Rollout, RolloutSpec, cpg_controller, rollout

__all__ = [
    "BEHAVIOURS",
    "CpgController",
    "DispatchPlan",
    "ManoeuvrePlan",
    "Rollout",
    "RolloutSpec",
    "check_genome_fits",
    "cpg_controller",
    "manoeuvre_plan",
    "rollout",
]
