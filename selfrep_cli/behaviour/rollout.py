"""The rollout: one genome drives one body through one behaviour for K iterations.

A rollout is a Scene with one organism. `manoeuvre` is one rollout with logging, `evolve`
thousands without, compare's physics check and `replicate`'s walks are rollouts too, and
the Gymnasium env steps the same scene: one function, so that the genome a job scores is
the genome another job replays, with the same numbers.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace

import numpy as np

from selfrep_cli.behaviour.controller import ControllerSettings, Feedback
from selfrep_cli.behaviour.locomotion import locomotion_metrics
from selfrep_cli.behaviour.manoeuvres import (
    ManoeuvrePlan,
    manoeuvre_plan,
    mirror_lag_periods,
    turn_plan,
)
from selfrep_cli.behaviour.organism import Move, Organism, rollout_mind
from selfrep_cli.behaviour.scene import Scene, Watcher
from selfrep_cli.body import BodyGenotype
from selfrep_cli.body.kinematics import centre_of_mass, heading_of
from selfrep_cli.brain import Brain, GenomeLibrary
from selfrep_cli.world import FrictionModel, PhysicsSettings, World
from selfrep_cli.world.faults import ServoNoise, fault_rng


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
    feedback: Feedback = Feedback.commanded
    sample_every: int = 8  # physics steps between samples of the body (30 Hz at 1/240 s)
    # A servo position error drawn every control tick (world/faults.py), from `noise_seed`:
    # a rollout a genome was not evolved on (0: the servos hold their targets).
    servo_noise_rad: float = 0.0
    noise_seed: int = 0

    @property
    def steps(self) -> int:
        return self.iterations * self.tick_steps

    @property
    def tick_s(self) -> float:
        return self.tick_steps * self.physics.dt


@dataclass
class Sample:
    time: float
    com: np.ndarray  # (3,)
    heading: float
    angles: np.ndarray
    targets: np.ndarray
    positions: np.ndarray  # (N, 3) module centres
    orientations: np.ndarray  # (N, 4) xyzw


def sample_of(organism: Organism, time: float) -> Sample:
    """The state of an organism's body, as a rollout's trace and logs record it."""
    body = organism.body
    positions, orientations = body.module_poses()
    return Sample(
        time,
        centre_of_mass(body.masses, positions),
        heading_of(positions),
        np.array(body.joint_angles()),
        np.array(organism.targets),
        positions,
        orientations,
    )


@dataclass
class Trace:
    samples: list[Sample] = field(default_factory=list)

    def array(self, name: str) -> np.ndarray:
        return np.array([getattr(s, name) for s in self.samples])


@dataclass
class Rollout:
    trace: Trace
    metrics: dict[str, float]
    period_ticks: float
    lag_ticks: float

    @property
    def simulated_s(self) -> float:
        return self.metrics["seconds"]


def rollout_organism(spec: RolloutSpec, genome: Brain, world: World) -> Organism:
    """A new body at the origin, heading +x, running the genome under the behaviour's
    dispatch from its first step."""
    body = world.add_body(spec.genotype)
    moves = {spec.plan.behaviour: Move(genome, spec.plan.order, spec.lag_periods)}
    mind = rollout_mind(
        body, moves, spec.plan.behaviour, spec.tick_steps, world.steps, feedback=spec.feedback
    )
    return Organism("organism", body, mind)


def rollout_scene(spec: RolloutSpec, genome: Brain, world: World) -> Scene:
    """The scene of a rollout: one organism; `reset(seed)` puts it back at the start."""

    def populate(scene: Scene, seed: int) -> None:
        scene.add(rollout_organism(spec, genome, scene.world))
        if spec.servo_noise_rad:
            rng = fault_rng(spec.noise_seed, 2)
            scene.actuate = ServoNoise(spec.servo_noise_rad, spec.tick_steps, rng).apply

    return Scene(world, spec.tick_steps, populate=populate)


def rollout(
    spec: RolloutSpec,
    genome: Brain,
    world: World | None = None,
    on_sample: Callable[[Sample], None] | None = None,
    on_progress: Callable[[int], None] | None = None,
    watchers: Sequence[Watcher] = (),
) -> Rollout:
    """Run `genome` on a new body at the origin, heading +x, and measure where it went.

    With `world` given (a long-lived client, as evolve's workers keep) the world is reset
    first, which gives the same numbers as a new one; otherwise a world is made and
    closed. `watchers` see the scene at their own rates (manoeuvre's camera log).
    """
    own = world is None
    if own:
        world = World(spec.physics, spec.friction)
    trace = Trace()
    try:
        scene = rollout_scene(spec, genome, world)
        scene.reset()
        organism = scene.organisms[0]

        def sample(s: Scene) -> None:
            state = sample_of(organism, s.time_s)
            trace.samples.append(state)
            if on_sample is not None:
                on_sample(state)

        every = [Watcher(spec.sample_every, sample, final=True), *watchers]
        if on_progress is not None:
            steps = spec.steps
            every.append(Watcher(240, lambda s: on_progress(min(240, steps - s.now))))
        scene.run(spec.steps, every)
    finally:
        if own:
            world.close()
    metrics = locomotion_metrics(
        trace.array("time"),
        trace.array("com")[:, :2],
        trace.array("heading"),
        spec.iterations,
        genome.period_ticks() * spec.tick_s,
    )
    period_ticks = genome.period_ticks()
    return Rollout(trace, metrics, period_ticks, spec.lag_periods * period_ticks)


def stage_spec(
    chain: Callable[[int], BodyGenotype],
    modules: int,
    physics: PhysicsSettings,
    friction: FrictionModel,
    lag_periods: float | None,
    tick_steps: int,
    iterations: int,
) -> RolloutSpec:
    """A stage body's rollout, dispatched as replication dispatches a walk: the forward
    order (a turn's bend is in its head sub-network; `turn_spec` gives a turn the order its
    network records)."""
    servos = modules - 1
    return RolloutSpec(
        chain(modules),
        physics,
        friction,
        manoeuvre_plan("forward", servos),
        mirror_lag_periods(servos, lag_periods),
        tick_steps,
        iterations,
        sample_every=tick_steps,
    )


def turn_spec(spec: RolloutSpec, turn_order: str) -> RolloutSpec:
    """A stage body's turn, dispatched in the order its network was evolved under
    (`TurnOrder`), as replication turns it."""
    turn = turn_plan(spec.genotype.servo_count, turn_order)
    return replace(spec, plan=replace(spec.plan, order=turn.order, thesis_order=turn.thesis_order))


def stage_walks(
    libraries: dict[str, GenomeLibrary],
    stages: int,
    chain: Callable[[int], BodyGenotype],
    physics: PhysicsSettings,
    friction: FrictionModel,
    lag_periods: float | None,
    tick_steps: int,
    sample_every: int,
    iterations: int = 100,
) -> list[dict]:
    """Each stage's brains on their body, alone, from rest: forward and the anticlockwise
    turn, the same rollout as `selfrep manoeuvre` (forward distance per stage is the
    thesis's fig. 5.6). `chain(modules)` is the stage's body."""
    rows = []
    for growth, library in libraries.items():
        for stage in range(1, stages + 1):
            servos = stage + 1
            brains = library.brains(servos)
            row: dict = {"growth": growth, "stage": stage, "modules": servos + 1}
            spec = stage_spec(
                chain, servos + 1, physics, friction, lag_periods, tick_steps, iterations
            )
            spec = replace(spec, sample_every=sample_every)
            turning = turn_spec(spec, library.turn_order(servos))
            for behaviour in ("forward", "anticlockwise"):
                m = rollout(turning if behaviour != "forward" else spec, brains[behaviour]).metrics
                if behaviour == "forward":
                    row["distance_per_100_iterations_m"] = m["progress_per_100_iterations_m"]
                    row["forward_lateral_drift_m"] = m["lateral_drift_m"]
                else:
                    degrees = m["heading_change_per_100_iterations_deg"]
                    row["turn_per_100_iterations_deg"] = degrees
                    row["turn_com_travel_m"] = m["displacement_m"]
                    # A full scan (360°) at this turn, simulated seconds.
                    seconds = 100 * tick_steps * physics.dt
                    row["scan_360_s"] = 360.0 / degrees * seconds if degrees > 0 else None
            row["composition"] = {b: [p.name for p in brain.parts] for b, brain in brains.items()}
            rows.append(row)
    return rows


def turn_rates(rows: list[dict], growth: str) -> tuple[tuple[int, float], ...]:
    """(modules, degrees a second) of each stage body's turn under `growth`, from
    `stage_walks`' rows: what an organism knows of how fast its own body turns."""
    return tuple(
        (r["modules"], 360.0 / r["scan_360_s"])
        for r in rows
        if r["growth"] == growth and r.get("scan_360_s")
    )


def default_spec(
    behaviour: str = "forward", modules: int = 4, iterations: int = 100
) -> RolloutSpec:
    """A rollout in the defaults every command starts from (conf/): the cylinder chain,
    the lateral-friction world, 0.1 s ticks, the behaviour's own dispatch. For notebooks:
    `rollout(default_spec("forward"), load_genome("genome.json")).metrics`."""
    from selfrep_cli.body import ModuleGene, ServoGene

    servos = modules - 1
    physics = PhysicsSettings()
    tick_steps = ControllerSettings().tick_steps(physics.dt)
    return RolloutSpec(
        BodyGenotype.chain(modules, ModuleGene(), ServoGene()),
        physics,
        FrictionModel(),
        manoeuvre_plan(behaviour, servos),
        mirror_lag_periods(servos),
        tick_steps,
        iterations,
    )
