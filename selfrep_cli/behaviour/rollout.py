"""The rollout: one genome drives one body through one behaviour for K iterations.

`manoeuvre` is one rollout with logging, `evolve` thousands without, compare's physics
check and `replicate`'s walks are rollouts too: one function, so that the genome a job
scores is the genome another job replays, with the same numbers.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from selfrep_cli.behaviour.controller import CpgController, DispatchPlan
from selfrep_cli.behaviour.locomotion import locomotion_metrics
from selfrep_cli.behaviour.loop import Sample, Trace, run_controller
from selfrep_cli.behaviour.manoeuvres import ManoeuvrePlan
from selfrep_cli.body import BodyGenotype, BuiltBody
from selfrep_cli.brain import Brain
from selfrep_cli.world import FrictionModel, PhysicsSettings, World


@dataclass(frozen=True)
class RolloutSpec:
    """Everything about a rollout but the genome: body, world, dispatch, length."""

    genotype: BodyGenotype
    physics: PhysicsSettings
    friction: FrictionModel
    plan: ManoeuvrePlan
    lag_periods: float  # dispatch lag between consecutive servos, in wave periods
    tick_steps: int  # physics steps per iteration (one control tick)
    iterations: int
    feedback: str = "commanded"
    sample_every: int = 8  # physics steps between samples of the body (30 Hz at 1/240 s)

    @property
    def steps(self) -> int:
        return self.iterations * self.tick_steps

    @property
    def tick_s(self) -> float:
        return self.tick_steps * self.physics.dt


@dataclass
class Rollout:
    trace: Trace
    metrics: dict[str, float]
    period_ticks: float
    lag_ticks: float

    @property
    def simulated_s(self) -> float:
        return self.metrics["seconds"]


def cpg_controller(
    genome: Brain, plan: ManoeuvrePlan, lag_periods: float, tick_steps: int, feedback: str
) -> tuple[CpgController, float, float]:
    """The controller of a genome under a behaviour's dispatch, seeded with the first
    samples of its noise-free training wave; also its wave period and dispatch lag, in
    ticks."""
    period_ticks = genome.period_ticks()
    dispatch = DispatchPlan(plan.order, lag_periods * period_ticks)
    controller = CpgController(
        genome.numpy_brain(), genome.seed_window(), dispatch, tick_steps, feedback
    )
    return controller, period_ticks, dispatch.lag_ticks


def rollout(
    spec: RolloutSpec,
    genome: Brain,
    world: World | None = None,
    on_sample: Callable[[Sample], None] | None = None,
    on_progress: Callable[[int], None] | None = None,
    sensor_every: int = 0,
    on_sensor: Callable[[World, BuiltBody, int], None] | None = None,
) -> Rollout:
    """Run `genome` on a new body at the origin, heading +x, and measure where it went.

    With `world` given (a long-lived client, as evolve's workers keep) the world is reset
    first, which gives the same numbers as a new one; otherwise a world is made and
    closed. `on_sensor(world, body, step)` runs every `sensor_every` steps (the camera).
    """
    controller, period_ticks, lag_ticks = cpg_controller(
        genome, spec.plan, spec.lag_periods, spec.tick_steps, spec.feedback
    )
    own = world is None
    if own:
        world = World(spec.physics, spec.friction)
    else:
        world.reset()
    try:
        body = world.add_body(spec.genotype)
        sensor = None
        if on_sensor is not None and sensor_every:

            def sensor(step: int) -> None:
                on_sensor(world, body, step)

        trace = run_controller(
            world,
            body,
            controller,
            spec.steps,
            spec.sample_every,
            on_sample,
            on_progress,
            sensor_every,
            sensor,
        )
    finally:
        if own:
            world.close()
    metrics = locomotion_metrics(
        trace.array("time"),
        trace.array("com")[:, :2],
        trace.array("heading"),
        spec.iterations,
        period_ticks * spec.tick_s,
    )
    return Rollout(trace, metrics, period_ticks, lag_ticks)
