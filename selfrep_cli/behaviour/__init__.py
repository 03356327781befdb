"""Controllers acting on a body through sensors and servo targets, and the manoeuvres."""

from selfrep_cli.behaviour.controller import CpgController, DispatchPlan
from selfrep_cli.behaviour.manoeuvres import BEHAVIOURS, ManoeuvrePlan, manoeuvre_plan

__all__ = ["BEHAVIOURS", "CpgController", "DispatchPlan", "ManoeuvrePlan", "manoeuvre_plan"]
