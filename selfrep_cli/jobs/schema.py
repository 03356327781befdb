"""Typed configs (Hydra structured configs) for every job.

They are registered in Hydra's ConfigStore as the first entry of each primary config's
defaults list, so a value of the wrong type (`train.epochs=abc`) or an unknown key fails
while the config is composed, before any work starts. Ranges are checked by the rooms'
own `validate()` methods, which know what a value means.
"""

from __future__ import annotations

import dataclasses
import typing
from dataclasses import dataclass, field
from typing import Any

from hydra.core.config_store import ConfigStore

from selfrep_cli.body.genotype import BodyGenotype, ModuleGene, ServoGene
from selfrep_cli.vision.camera import CameraSpec
from selfrep_cli.vision.training import VisionTraining
from selfrep_cli.world import FrictionModel, PhysicsSettings


@dataclass
class SignalConfig:
    """The CPG wave a brain is trained on (see `selfrep_cli.signals.WaveSpec`)."""

    name: str = "travelling"
    servos: int = 2
    shape: str = "sine"
    amplitude: float = 0.4
    period: float = 24.0
    lag: float = 6.0
    x_step: float = 0.25
    order: list[int] | None = None
    pulse_servos: list[int] = field(default_factory=list)
    pulse_level: float = 0.3
    noise: float = 0.0
    servo_limit: float = 0.5
    # Added to every oscillating servo (a wave bent to one side, which steers).
    offset: float = 0.0
    # Seconds per control step: the time axis of the logs and figures.
    dt: float = 0.1
    # Length of the training trajectory, in periods of the wave.
    train_periods: float = 10.0


@dataclass
class BrainConfig:
    kind: str = "ftdnn"
    delays: int = 2
    hidden: int = 5


@dataclass
class TrainConfig:
    method: str = "lm"
    epochs: int = 200
    seed: int = 0
    lr: float = 0.01
    mu: float = 1e-3
    mu_dec: float = 0.1
    mu_inc: float = 10.0
    mu_max: float = 1e10
    # Share of the samples, taken from the end of the trajectory, held out for validation.
    val_fraction: float = 0.2


@dataclass
class FreeRunConfig:
    # Length of the closed-loop free run, in periods of the training wave.
    periods: float = 60.0


@dataclass
class TrainCpgConfig:
    signal: SignalConfig = field(default_factory=SignalConfig)
    brain: BrainConfig = field(default_factory=BrainConfig)
    train: TrainConfig = field(default_factory=TrainConfig)
    freerun: FreeRunConfig = field(default_factory=FreeRunConfig)


def schema_of(room: type, name: str, **extra: Any) -> type:
    """A structured-config dataclass with the fields, types and defaults of a room's own
    dataclass, so that a default lives in one place and cannot drift between the room and
    the config. Tuples become lists (what YAML and OmegaConf hold); `extra` adds nested
    nodes, as `name=(type, default_factory)`.
    """
    hints = typing.get_type_hints(room)
    fields: list[tuple[str, Any, Any]] = []
    for f in dataclasses.fields(room):
        kind = hints[f.name]
        if typing.get_origin(kind) is tuple:
            items = f.default
            fields.append(
                (
                    f.name,
                    list[typing.get_args(kind)[0]],
                    field(default_factory=lambda v=items: list(v)),
                )
            )
        else:
            fields.append((f.name, kind, field(default=f.default)))
    for key, (kind, factory) in extra.items():
        fields.append((key, kind, field(default_factory=factory)))
    return dataclasses.make_dataclass(name, fields)


ModuleConfig = schema_of(ModuleGene, "ModuleConfig")
ServoConfig = schema_of(ServoGene, "ServoConfig")
FrictionConfig = schema_of(FrictionModel, "FrictionConfig")
WorldConfig = schema_of(PhysicsSettings, "WorldConfig", friction=(FrictionConfig, FrictionConfig))
CameraConfig = schema_of(CameraSpec, "CameraConfig")


@dataclass
class BodyConfig:
    """A chain of identical modules; the number of modules is the job's `modules`."""

    module: ModuleConfig = field(default_factory=ModuleConfig)
    servo: ServoConfig = field(default_factory=ServoConfig)
    gap: float = BodyGenotype.__dataclass_fields__["gap"].default


@dataclass
class ControllerConfig:
    # Seconds per iteration (one control tick of the robot server).
    tick: float = 0.1
    feedback: str = "commanded"
    # Dispatch lag between consecutive servos, as a fraction of the wave's period;
    # null = 1 / max(servos, 3), the lag that makes forward and backward mirror images.
    lag_periods: float | None = None


@dataclass
class RecordConfig:
    # Rate of the 3D scene, pose and joint channels, in simulated Hz.
    rate_hz: float = 30.0


@dataclass
class RolloutConfig(TrainCpgConfig):
    """train-cpg's knobs (signal, brain, train, freerun: how a genome is trained when none
    is given) plus the body, the world and the controller loop: one rollout's settings,
    shared by manoeuvre and evolve so that evolve scores what manoeuvre replays."""

    behaviour: str = "forward"
    modules: int = 4
    iterations: int = 100
    seed: int = 0
    genome: str | None = None
    # Genomes trained (seeds seed, seed+1, …) until one holds its trained wave closed loop.
    genome_attempts: int = 10
    # Constant pulse of the turning genomes (rad, before the sign of the turn) and the servo
    # that holds it (thesis numbering, 1 = tail end): 3, the head joint, by default; §5.3's
    # servo 1 is the tail joint in this numbering and does not steer (behaviour/manoeuvres.py).
    pulse_level: float = 0.3
    pulse_servo: int = 3
    body: BodyConfig = field(default_factory=BodyConfig)
    world: WorldConfig = field(default_factory=WorldConfig)
    controller: ControllerConfig = field(default_factory=ControllerConfig)
    record: RecordConfig = field(default_factory=RecordConfig)


@dataclass
class ManoeuvreConfig(RolloutConfig):
    """One rollout, logged, with the head camera."""

    # The head camera, rendered at its own rate (0 = off) and logged to /camera/image.
    camera: CameraConfig = field(default_factory=CameraConfig)
    camera_rate_hz: float = 5.0


@dataclass
class EvolveSettings:
    # CMA-ES over the genome's weights (pycma): population per generation, initial step
    # size (in weight units: small, "bounded stochasticity" around a trained genome).
    population: int = 12
    sigma0: float = 0.01
    generations: int = 60
    # trained: start from --genome or a genome trained here; scratch: from the network's
    # initial weights (then a larger sigma0 makes sense).
    start: str = "trained"
    # serial | local (a pool of worker processes) | ray
    backend: str = "local"
    # Worker processes (local) or Ray workers; null = the cores this process may use.
    workers: int | None = None
    # A running Ray cluster to join (host:port or ray://host:port); null = start Ray here.
    ray_address: str | None = None


@dataclass
class FitnessConfig:
    # auto (signed for forward/backward, turn for the turns) | thesis | signed | turn
    kind: str = "auto"
    alpha: float = 1.0
    # null = the kind's default (evolution/fitness.py: 10 for signed and turn, 1 for thesis)
    beta: float | None = None


@dataclass
class EvolveConfig(RolloutConfig):
    """One rollout's settings (what a candidate is scored on, as manoeuvre replays it),
    the fitness and the strategy."""

    evolve: EvolveSettings = field(default_factory=EvolveSettings)
    fitness: FitnessConfig = field(default_factory=FitnessConfig)
    # An evolve run directory to continue (set by `selfrep evolve --resume DIR`).
    resume: str | None = None


@dataclass
class CompareSettings:
    seeds: int = 10
    networks: list[str] = field(default_factory=lambda: ["ftdnn", "mlp", "lrn"])
    datasets: list[str] = field(
        default_factory=lambda: ["single", "travelling2", "travelling3", "mixture"]
    )
    # The MLP: the FTDNN's hidden layer with no delay line.
    mlp_hidden: int = 5
    # The layered recurrent network of §5.2: 8 hidden units, Bayesian regularisation.
    lrn_hidden: int = 8
    lrn_method: str = "br"
    lrn_epochs: int = 50
    # Drive the 4-module body with each 3-servo controller and record the distance.
    physics: bool = True
    physics_iterations: int = 100
    # Worker processes for the runs (each runs single-threaded).
    workers: int = 2


@dataclass
class CompareConfig(TrainCpgConfig):
    """train-cpg's signal (the shared wave shape), train (FTDNN and MLP training) and
    freerun settings, plus what to compare."""

    compare: CompareSettings = field(default_factory=CompareSettings)


VisionSettings = schema_of(VisionTraining, "VisionSettings")


@dataclass
class TrainVisionConfig:
    seed: int = 0
    camera: CameraConfig = field(default_factory=CameraConfig)
    vision: VisionSettings = field(default_factory=VisionSettings)


def register() -> None:
    """Make the schemas known to Hydra; safe to call more than once."""
    cs = ConfigStore.instance()
    cs.store(name="train_cpg_schema", node=TrainCpgConfig)
    cs.store(name="manoeuvre_schema", node=ManoeuvreConfig)
    cs.store(name="evolve_schema", node=EvolveConfig)
    cs.store(name="compare_schema", node=CompareConfig)
    cs.store(name="train_vision_schema", node=TrainVisionConfig)
