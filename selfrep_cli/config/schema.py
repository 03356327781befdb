"""Typed configs (Hydra structured configs) for every job, made of the rooms' own settings.

Each concern's settings dataclass lives in its room and validates itself (`validate()`);
here it is mirrored as a structured config by `schema_of` (same fields, types and
defaults, lists for tuples), so nothing is listed twice. They are registered in Hydra's
ConfigStore as the first entry of each primary config's defaults list, so a value of the
wrong type (`train.epochs=abc`) or a choice that does not exist (`behaviour=sideways`,
refused with the choices listed) fails while the config is composed, before any work.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import StrEnum
from typing import Any

from hydra.core.config_store import ConfigStore

from selfrep_cli.behaviour.controller import ControllerSettings
from selfrep_cli.behaviour.eyes import Sensing
from selfrep_cli.behaviour.gyro import GyroSpec
from selfrep_cli.behaviour.manoeuvres import Behaviour, TurnOrder
from selfrep_cli.behaviour.policy import ReplicationSettings
from selfrep_cli.body.genotype import BodyGenotype, ModuleGene, ServoGene
from selfrep_cli.brain.compose import Growth
from selfrep_cli.brain.ftdnn import FtdnnTopology
from selfrep_cli.brain.library import TurnSettings
from selfrep_cli.brain.recipe import TrainMethod, TrainSettings
from selfrep_cli.config.values import schema_of
from selfrep_cli.evolution.fitness import FitnessSettings
from selfrep_cli.evolution.settings import EvolveSettings
from selfrep_cli.record.writer import RecordSettings
from selfrep_cli.signals import WaveSpec
from selfrep_cli.vision.camera import CameraSpec
from selfrep_cli.vision.lamp import LampSpec
from selfrep_cli.vision.training import VisionTraining
from selfrep_cli.world import FrictionModel, PhysicsSettings
from selfrep_cli.world.factory import DispenserSpec, FactorySettings
from selfrep_cli.world.faults import Faults
from selfrep_cli.world.layouts import LayoutRule


class BrainKind(StrEnum):
    """The network a genome is trained as (compare-lrn-mlp also trains mlp and lrn)."""

    ftdnn = "ftdnn"


# The CPG wave a brain is trained on, with the recipe's name, time axis and length.
SignalConfig = schema_of(
    WaveSpec,
    "SignalConfig",
    exclude=("mirror",),
    more=(
        ("name", str, "travelling"),
        # Seconds per control step: the time axis of the logs and figures.
        ("dt", float, 0.1),
        # Length of the training trajectory, in periods of the wave.
        ("train_periods", float, 10.0),
    ),
)
BrainConfig = schema_of(
    FtdnnTopology, "BrainConfig", exclude=("servos",), more=(("kind", BrainKind, BrainKind.ftdnn),)
)
TrainConfig = schema_of(
    TrainSettings,
    "TrainConfig",
    more=(
        ("seed", int, 0),
        # Share of the samples, taken from the end of the trajectory, held out for validation.
        ("val_fraction", float, 0.2),
    ),
)
ModuleConfig = schema_of(ModuleGene, "ModuleConfig")
ServoConfig = schema_of(ServoGene, "ServoConfig")
FrictionConfig = schema_of(FrictionModel, "FrictionConfig")
WorldConfig = schema_of(
    PhysicsSettings, "WorldConfig", more=(("friction", FrictionConfig, FrictionConfig),)
)
ControllerConfig = schema_of(ControllerSettings, "ControllerConfig")
GyroConfig = schema_of(GyroSpec, "GyroConfig")
LampConfig = schema_of(LampSpec, "LampConfig")
FaultsConfig = schema_of(Faults, "FaultsConfig")


class EyeKind(StrEnum):
    """lamp: the camera eye reads the organisms' lamps before the thesis's grey pipeline
    (the sibling cue); thesis: the thesis's eye alone, and organisms carry no lamp."""

    lamp = "lamp"
    thesis = "thesis"


RecordConfig = schema_of(RecordSettings, "RecordConfig")
CameraConfig = schema_of(CameraSpec, "CameraConfig")
VisionSettings = schema_of(VisionTraining, "VisionSettings")
EvolveStrategyConfig = schema_of(EvolveSettings, "EvolveStrategyConfig")
FitnessConfig = schema_of(FitnessSettings, "FitnessConfig")
TurnConfig = schema_of(TurnSettings, "TurnConfig")
DispenserConfig = schema_of(DispenserSpec, "DispenserConfig")
# The layout is a `factory=` group (conf/factory/): no dispenser is written here.
RuleConfig = schema_of(LayoutRule, "RuleConfig")
FactoryConfig = schema_of(
    FactorySettings, "FactoryConfig", nested={"dispensers": DispenserConfig, "rule": RuleConfig}
)
ReplicationConfig = schema_of(
    ReplicationSettings,
    "ReplicationConfig",
    exclude=("stages", "generations", "turn_rates_deg_s"),
)


@dataclass
class FreeRunConfig:
    # Length of the closed-loop free run, in periods of the training wave.
    periods: float = 60.0


@dataclass
class BodyConfig:
    """A chain of identical modules; the number of modules is the job's `modules`."""

    module: ModuleConfig = field(default_factory=ModuleConfig)
    servo: ServoConfig = field(default_factory=ServoConfig)
    gap: float = BodyGenotype.__dataclass_fields__["gap"].default


@dataclass
class TrainCpgConfig:
    signal: SignalConfig = field(default_factory=SignalConfig)
    brain: BrainConfig = field(default_factory=BrainConfig)
    train: TrainConfig = field(default_factory=TrainConfig)
    freerun: FreeRunConfig = field(default_factory=FreeRunConfig)


@dataclass
class LiveConfig:
    # Stream the log's channels to Foxglove over WebSocket while the run goes on.
    live: bool = False
    live_host: str = "127.0.0.1"
    live_port: int = 8765


@dataclass
class DrivenConfig:
    """The body, the world it lies in and the controller loop that drives it."""

    body: BodyConfig = field(default_factory=BodyConfig)
    world: WorldConfig = field(default_factory=WorldConfig)
    controller: ControllerConfig = field(default_factory=ControllerConfig)


@dataclass
class PhysicsConfig(TrainCpgConfig, DrivenConfig):
    """train-cpg's knobs (how a genome is trained when none is given) plus the body, the
    world, the controller loop and the log rate: what every job that drives a body reads."""

    seed: int = 0
    # Genomes trained (seeds seed, seed+1, …) until one holds its trained wave closed loop.
    genome_attempts: int = 10
    record: RecordConfig = field(default_factory=RecordConfig)
    # Where trained artefacts are kept, per configuration (record/cache.py); null: none.
    cache_dir: str | None = "${oc.env:SELFREP_CACHE,runs/cache}"


@dataclass
class RolloutConfig(PhysicsConfig):
    """One rollout's settings, shared by manoeuvre and evolve so that evolve scores what
    manoeuvre replays."""

    behaviour: Behaviour = Behaviour.forward
    modules: int = 4
    iterations: int = 100
    genome: str | None = None
    # Constant pulse of the turning genomes (rad, before the sign of the turn) and the servo
    # that holds it (thesis numbering, 1 = tail end): 3, the head joint, by default; §5.3's
    # servo 1 is the tail joint in this numbering and does not steer (behaviour/manoeuvres.py).
    pulse_level: float = 0.3
    pulse_servo: int = 3
    # Ticks between consecutive servos of the wave the genome is trained on. 0 (ours): in
    # phase, the dispatch makes the travelling wave. The thesis's reading of its turn (§5.3:
    # "two out of phase CPG signals", dispensed 2 → 1 → 3 through the robot server's
    # latency) trains out of phase and dispatches a tick apart
    # (conf/experiment/turn_thesis_reading.yaml).
    trained_lag: float = 0.0


@dataclass
class ManoeuvreConfig(RolloutConfig, LiveConfig):
    """One rollout, logged, with the head camera."""

    # The head camera, rendered at its own rate (0 = off) and logged to /camera/image.
    camera: CameraConfig = field(default_factory=CameraConfig)
    camera_rate_hz: float = 5.0


@dataclass
class EvolveConfig(RolloutConfig):
    """One rollout's settings (what a candidate is scored on, as manoeuvre replays it),
    the fitness and the strategy."""

    evolve: EvolveStrategyConfig = field(default_factory=EvolveStrategyConfig)
    fitness: FitnessConfig = field(default_factory=FitnessConfig)
    # An evolve run directory to continue (set by `selfrep evolve --resume DIR`).
    resume: str | None = None


@dataclass
class ReplicateBrainConfig(BrainConfig):
    """A replication's brains, and how its bodies get theirs: composed (eq. 4.2) or one
    network per stage body."""

    growth: Growth = Growth.compose


@dataclass
class EvolveLibraryConfig(PhysicsConfig):
    """The sub-networks a replication runs, each evolved on its stage bodies: the body,
    world and controller they drive, how the starting ones are trained (or `genomes`: a
    directory of them), which behaviours are evolved (the rest kept as trained), the
    rollout length, the strategy, and the fitness of the walks and of the turns."""

    genomes: str | None = None
    behaviours: list[str] = field(default_factory=lambda: ["forward", "anticlockwise"])
    iterations: int = 100
    turn: TurnConfig = field(default_factory=TurnConfig)
    brain: ReplicateBrainConfig = field(default_factory=ReplicateBrainConfig)
    evolve: EvolveStrategyConfig = field(default_factory=EvolveStrategyConfig)
    fitness: FitnessConfig = field(default_factory=FitnessConfig)
    turn_fitness: FitnessConfig = field(default_factory=FitnessConfig)
    # The dispatch the turns are evolved (and then replayed) under: forward's order on
    # every body, or the thesis's 2 → 1 → 3 on the 4-module body (TurnOrder; retrain only).
    turn_order: TurnOrder = TurnOrder.forward
    # Per stage body (`modules`; retrain only): a turn evolved with its own `evolve` and
    # `turn_fitness`, merged over the blocks above (config/library_strategy.py).
    body_turns: list[Any] = field(default_factory=list)


@dataclass
class ReplicateConfig(PhysicsConfig, LiveConfig):
    """Everything of a replication run: the organisms' body and brains, the world and the
    factory, the camera and its classifier, and the stage machine's knobs."""

    stages: int = 4
    generations: int = 1
    sensing: Sensing = Sensing.camera
    classifier: str | None = None
    genomes: str | None = None
    brain: ReplicateBrainConfig = field(default_factory=ReplicateBrainConfig)
    turn: TurnConfig = field(default_factory=TurnConfig)
    camera: CameraConfig = field(default_factory=CameraConfig)
    vision: VisionSettings = field(default_factory=VisionSettings)
    factory: FactoryConfig = field(default_factory=FactoryConfig)
    replication: ReplicationConfig = field(default_factory=ReplicationConfig)
    # The stereo optical-flow obstacle cue (two 64 px cameras on the head, frames a control
    # tick apart, the head's turn taken out), used while homing with no module in view.
    obstacle_cue: bool = True
    # The head's yaw-rate gyro the cue takes the head's turn from (behaviour/gyro.py).
    gyro: GyroConfig = field(default_factory=GyroConfig)
    # How the eye tells a sibling from a spare (vision/lamp.py): by the lamp every module of
    # an organism carries, or (thesis) by one picture's grey shapes alone.
    eye: EyeKind = EyeKind.lamp
    lamp: LampConfig = field(default_factory=LampConfig)
    # What goes wrong (world/faults.py, conf/faults/): latches, camera noise, servo error.
    faults: FaultsConfig = field(default_factory=FaultsConfig)
    # The eye calls no region a module that is wider, where it meets the floor, than this
    # many times the widest a lying module looks (its side's diagonal); null: shape alone.
    width_margin: float | None = 1.4
    # How many of a snapshot's regions, largest first, the eye judges: the largest called a
    # module is the one it reports. 1: the thesis's largest region only.
    eye_regions: int = 3


class Network(StrEnum):
    ftdnn = "ftdnn"
    mlp = "mlp"
    lrn = "lrn"


class Dataset(StrEnum):
    """The comparison's waves: one servo, travelling waves for 2 and 3, the eq. 5.1 mix."""

    single = "single"
    travelling2 = "travelling2"
    travelling3 = "travelling3"
    mixture = "mixture"


@dataclass
class CompareSettings:
    seeds: int = 10
    networks: list[Network] = field(default_factory=lambda: list(Network))
    datasets: list[Dataset] = field(default_factory=lambda: list(Dataset))
    # The MLP: the FTDNN's hidden layer with no delay line.
    mlp_hidden: int = 5
    # The layered recurrent network of §5.2: 8 hidden units, Bayesian regularisation.
    lrn_hidden: int = 8
    lrn_method: TrainMethod = TrainMethod.br
    lrn_epochs: int = 50
    # Drive the 4-module body with each 3-servo controller and record the distance.
    physics: bool = True
    physics_iterations: int = 100
    # Worker processes for the runs (each runs single-threaded).
    workers: int = 2


@dataclass
class CompareConfig(TrainCpgConfig, DrivenConfig):
    """train-cpg's signal (the shared wave shape), train (FTDNN and MLP training) and
    freerun settings, the body and world the controllers drive, and what to compare."""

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
    # Also write the verdicts here (make reproduce-figures: docs/results.md); null: not.
    results: str | None = None
    # The quick form (make reproduce-quick): one seed each, said in the report's header.
    quick: bool = False


# conf/<config>.yaml → the schema its defaults list names.
SCHEMAS = {
    "train_cpg": ("train_cpg_schema", TrainCpgConfig),
    "manoeuvre": ("manoeuvre_schema", ManoeuvreConfig),
    "evolve": ("evolve_schema", EvolveConfig),
    "evolve_library": ("evolve_library_schema", EvolveLibraryConfig),
    "replicate": ("replicate_schema", ReplicateConfig),
    "evaluate": ("evaluate_schema", EvaluateConfig),
    "compare_lrn_mlp": ("compare_schema", CompareConfig),
    "train_vision": ("train_vision_schema", TrainVisionConfig),
}


def register(config: str | None = None) -> None:
    """Make the schema of `conf/<config>.yaml` (None: every one) known to Hydra; safe to
    call more than once. Storing one costs about as much as composing a config, so a
    command stores only its own."""
    cs = ConfigStore.instance()
    for name, (schema_name, node) in SCHEMAS.items():
        if config is None or name == config:
            cs.store(name=schema_name, node=node)
