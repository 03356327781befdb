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

from selfrep_cli.behaviour.replication import ReplicationSettings
from selfrep_cli.body.genotype import BodyGenotype, ModuleGene, ServoGene
from selfrep_cli.vision.camera import CameraSpec
from selfrep_cli.vision.training import VisionTraining
from selfrep_cli.world import FrictionModel, PhysicsSettings
from selfrep_cli.world.factory import DispenserSpec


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


def schema_of(room: type, name: str, exclude: tuple[str, ...] = (), **extra: Any) -> type:
    """A structured-config dataclass with the fields, types and defaults of a room's own
    dataclass, so that a default lives in one place and cannot drift between the room and
    the config. Tuples become lists (what YAML and OmegaConf hold); `extra` adds nested
    nodes, as `name=(type, default_factory)`; `exclude` leaves fields out (set elsewhere).
    """
    hints = typing.get_type_hints(room)
    fields: list[tuple[str, Any, Any]] = []
    for f in dataclasses.fields(room):
        if f.name in exclude:
            continue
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
    made = dataclasses.make_dataclass(name, fields)
    # Importable by name, so that pickling a config (parallel launchers do) finds this very
    # class again in the worker instead of a copy of it.
    made.__module__ = __name__
    return made


ModuleConfig = schema_of(ModuleGene, "ModuleConfig")
ServoConfig = schema_of(ServoGene, "ServoConfig")
FrictionConfig = schema_of(FrictionModel, "FrictionConfig")
WorldConfig = schema_of(PhysicsSettings, "WorldConfig", friction=(FrictionConfig, FrictionConfig))
CameraConfig = schema_of(CameraSpec, "CameraConfig")
VisionSettings = schema_of(VisionTraining, "VisionSettings")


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
    # null = 1 / servos, the lag that makes forward and backward mirror images (for two
    # servos, which are mirror images at any lag, the thesis's quarter period).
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
    # Stream the log's channels to Foxglove over WebSocket while the run goes on.
    live: bool = False
    live_host: str = "127.0.0.1"
    live_port: int = 8765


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


DispenserConfig = schema_of(DispenserSpec, "DispenserConfig")


def _default_dispensers() -> list[Any]:
    """Generation 1: stage 1's module dead ahead; each later one about 35° to the left of
    where the last dock leaves the body, outside the camera's ±30° view, so stages 2 and 3
    must scan (thesis §4.2), and far enough for the wide arcs in which our chains turn.
    Generation 2 (`--generations 2`): the same pattern again from where each copy stands
    after fission (the second dispenser presents a second module once the first organism
    has left it), placed out of the first organism's sight. Every dispenser holds two and
    presents the second once the first has been taken and its spot is clear: with one each
    (nine in all) generation 2 reached four organisms at 2 of seeds 0–3, with two each at
    3 of 4, since a path that misses one spot can find another; with the homing rules of
    docs/physics.md, at 10 of seeds 0–9 (README, replicate)."""
    d = DispenserConfig
    return [
        d(x=0.45, y=0.0, yaw=1.5708, stock=2),
        d(x=1.5, y=0.75, yaw=0.3, stock=2),
        d(x=1.9, y=2.0, yaw=1.0, stock=2),
        d(x=2.02, y=2.52, yaw=2.95, stock=2),
        d(x=1.48, y=3.69, yaw=1.68, stock=2),
        d(x=0.33, y=4.32, yaw=2.38, stock=2),
        d(x=1.4, y=-0.9, yaw=0.0, stock=2),
        d(x=2.09, y=-2.0, yaw=0.5, stock=2),
    ]


@dataclass
class FactoryConfig:
    dispensers: list[DispenserConfig] = field(default_factory=_default_dispensers)
    # A dispenser presents its next module once no organism is this close to its spot (m).
    clearance: float = 0.3
    # Docking: the head's front half this close to a presented module (m).
    touch_tolerance: float = 0.005


ReplicationConfig = schema_of(
    ReplicationSettings, "ReplicationConfig", exclude=("stages", "generations")
)


@dataclass
class TurnConfig:
    """How the turning sub-networks are trained: the 3-servo turn holds its head servo at
    a pulse (as manoeuvre's); the 2-servo turn bends both waves by an offset, because a
    3-module chain with a held joint does not move (README, replicate). The 2-servo
    default is forward's wave bent as far as the servo range allows with the training
    noise unclipped (0.4 + 0.08 + 0.02 = 0.5 rad): 12.5° per 100 iterations with an ideal
    CPG, against 9.5° for 0.32 + 0.16 (`python -m bench.gaits`)."""

    pulse_level: float = 0.3
    steer_amplitude: float = 0.4
    steer_offset: float = 0.08


@dataclass
class ReplicateBrainConfig(BrainConfig):
    # compose: eq. 4.2 from 2- and 3-servo sub-networks; retrain: a whole network per stage.
    growth: str = "compose"


@dataclass
class ReplicateConfig(TrainCpgConfig):
    """Everything of a replication run: the organisms' body and brains, the world and the
    factory, the camera and its classifier, and the stage machine's knobs."""

    stages: int = 4
    generations: int = 1
    seed: int = 0
    # camera: the head camera and the classifier decide; oracle: true positions (tests).
    sensing: str = "camera"
    classifier: str | None = None
    genomes: str | None = None
    brain: ReplicateBrainConfig = field(default_factory=ReplicateBrainConfig)
    genome_attempts: int = 10
    turn: TurnConfig = field(default_factory=TurnConfig)
    body: BodyConfig = field(default_factory=BodyConfig)
    world: WorldConfig = field(default_factory=WorldConfig)
    controller: ControllerConfig = field(default_factory=ControllerConfig)
    record: RecordConfig = field(default_factory=RecordConfig)
    camera: CameraConfig = field(default_factory=CameraConfig)
    vision: VisionSettings = field(default_factory=VisionSettings)
    factory: FactoryConfig = field(default_factory=FactoryConfig)
    replication: ReplicationConfig = field(default_factory=ReplicationConfig)
    # The stereo optical-flow obstacle cue (two 64 px cameras on the head, frames a control
    # tick apart, the head's turn taken out), used while homing with no module in view.
    obstacle_cue: bool = True
    # The eye calls no region a module that is wider, where it meets the floor, than this
    # many times the widest a lying module looks (its side's diagonal); null: shape alone.
    width_margin: float | None = 1.4
    # Stream the log's channels to Foxglove over WebSocket while the run goes on.
    live: bool = False
    live_host: str = "127.0.0.1"
    live_port: int = 8765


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


@dataclass
class TrainVisionConfig:
    seed: int = 0
    camera: CameraConfig = field(default_factory=CameraConfig)
    vision: VisionSettings = field(default_factory=VisionSettings)


@dataclass
class EvaluateConfig:
    # Run directories (or folders of them, or log files) to read; empty = the latest
    # reproduction's runs, or else the newest run of each command under runs/.
    runs: list[str] = field(default_factory=list)


def register() -> None:
    """Make the schemas known to Hydra; safe to call more than once."""
    cs = ConfigStore.instance()
    cs.store(name="train_cpg_schema", node=TrainCpgConfig)
    cs.store(name="manoeuvre_schema", node=ManoeuvreConfig)
    cs.store(name="evolve_schema", node=EvolveConfig)
    cs.store(name="replicate_schema", node=ReplicateConfig)
    cs.store(name="evaluate_schema", node=EvaluateConfig)
    cs.store(name="compare_schema", node=CompareConfig)
    cs.store(name="train_vision_schema", node=TrainVisionConfig)
