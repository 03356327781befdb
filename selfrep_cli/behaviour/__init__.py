"""Organisms acting on bodies through percepts and servo targets, the manoeuvres, the
replication policy, and the Scene loop that every physics job steps."""

from selfrep_cli.behaviour.controller import CpgController, DispatchPlan, Feedback
from selfrep_cli.behaviour.manoeuvres import (
    BEHAVIOURS,
    Behaviour,
    ManoeuvrePlan,
    TurnOrder,
    check_genome_fits,
    manoeuvre_plan,
)
from selfrep_cli.behaviour.rollout import (
    Rollout,
    RolloutSpec,
    Sample,
    rollout,
    stage_spec,
    turn_spec,
)
from selfrep_cli.behaviour.scene import Scene, Watcher

__all__ = [
    "BEHAVIOURS",
    "Behaviour",
    "CpgController",
    "DispatchPlan",
    "Feedback",
    "ManoeuvrePlan",
    "Rollout",
    "RolloutSpec",
    "Sample",
    "Scene",
    "TurnOrder",
    "Watcher",
    "check_genome_fits",
    "manoeuvre_plan",
    "rollout",
    "stage_spec",
    "turn_spec",
]
