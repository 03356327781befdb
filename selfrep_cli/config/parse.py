"""Config → validated room settings, for the pieces several jobs share.

`parse_recipe` reads the signal, brain and train groups (how a genome is trained);
`parse_world`, `parse_controller` and `parse_record` the world, the controller loop and
the log rate; `parse_rollout` the body and behaviour besides (how a genome is driven),
and the genome given or the recipe to train one. train-cpg, manoeuvre, compare-lrn-mlp,
evolve and replicate all parse these the same way, so a knob means one thing everywhere.
"""

from __future__ import annotations

import dataclasses
import json
from dataclasses import dataclass, replace
from typing import Any

from omegaconf import DictConfig, OmegaConf

from selfrep_cli.behaviour import RolloutSpec, check_genome_fits, manoeuvre_plan
from selfrep_cli.behaviour.controller import ControllerSettings
from selfrep_cli.behaviour.manoeuvres import mirror_lag_periods
from selfrep_cli.body import BodyGenotype, ModuleGene, ServoGene
from selfrep_cli.body.genotype import Chain
from selfrep_cli.brain import FtdnnTopology, Genome, GenomeRecipe, TrainSettings, load_genome
from selfrep_cli.brain.genome import check_made_for
from selfrep_cli.brain.recipe import TrainMethod
from selfrep_cli.config.schema import RolloutConfig, SignalConfig
from selfrep_cli.config.values import from_config, require_valid_numbers
from selfrep_cli.errors import UserError
from selfrep_cli.record.writer import RecordSettings
from selfrep_cli.signals import WaveSpec, fundamental_period
from selfrep_cli.vision.camera import CameraSpec
from selfrep_cli.vision.eye import EyeSettings
from selfrep_cli.vision.lamp import LampSpec
from selfrep_cli.vision.training import VisionTraining
from selfrep_cli.world import FrictionModel, PhysicsSettings

MAX_PERIOD_STEPS = 10_000
MAX_TRAIN_STEPS = 2_000_000
MAX_ITERATIONS = 100_000
MAX_PHYSICS_STEPS = 20_000_000
# Levenberg–Marquardt's JᵀJ at this size is 32 MB; the thesis's network has 68 weights.
MAX_LM_WEIGHTS = 2000
# Its Jacobian, residuals × weights: 160 MB of float64 (the thesis's wave needs 50 000).
MAX_LM_JACOBIAN = 20_000_000
MAX_SIGNAL_DT_S = 10.0  # the thesis samples at 0.1 s; a slower wave is a longer period
MAX_MODULES = 12  # a network per servo: beyond a dozen, training alone would take minutes


def parse_recipe(cfg: DictConfig) -> GenomeRecipe:
    """The signal, brain and train groups as a validated recipe; UserError names a bad value."""
    require_valid_numbers(cfg)
    s, b, t = cfg.signal, cfg.brain, cfg.train
    wave = from_config(WaveSpec, s)
    wave.validate()
    topology = FtdnnTopology(servos=s.servos, delays=b.delays, hidden=b.hidden)
    topology.validate()
    settings = from_config(TrainSettings, t)
    settings.validate()
    levenberg_marquardt = settings.method in (TrainMethod.lm, TrainMethod.br)
    if levenberg_marquardt and topology.weight_count > MAX_LM_WEIGHTS:
        raise UserError(
            f"train={settings.method} builds a weights × weights matrix: brain.hidden "
            f"{topology.hidden} with {topology.inputs} inputs gives {topology.weight_count} "
            f"weights, at most {MAX_LM_WEIGHTS} (or train=adam)"
        )
    if not 0 <= t.val_fraction <= 1:
        raise UserError(f"train.val_fraction must be in [0, 1], got {t.val_fraction}")
    period = fundamental_period(wave)
    if period > MAX_PERIOD_STEPS:
        raise UserError(f"the wave's period of {period:g} steps exceeds {MAX_PERIOD_STEPS}")
    train_steps = s.train_periods * period
    if not topology.delays + 3 <= train_steps <= MAX_TRAIN_STEPS:
        raise UserError(
            f"signal.train_periods × period must give {topology.delays + 3} to "
            f"{MAX_TRAIN_STEPS} training steps, got {train_steps:g}"
        )
    jacobian = train_steps * topology.servos * topology.weight_count
    if levenberg_marquardt and jacobian > MAX_LM_JACOBIAN:
        raise UserError(
            f"train={settings.method} holds a residuals × weights Jacobian: "
            f"signal.train_periods {s.train_periods:g} × period {period:g} steps × "
            f"{topology.servos} servos × {topology.weight_count} weights is {jacobian:.3g}, "
            f"at most {MAX_LM_JACOBIAN:.0e} (or train=adam)"
        )
    horizon = cfg.freerun.periods * period
    if (
        not max(2.0, (topology.delays + 2) / period) <= cfg.freerun.periods
        or horizon > MAX_TRAIN_STEPS
    ):
        raise UserError(
            f"freerun.periods must be at least 2 (and cover {topology.delays + 2} steps) "
            f"and give at most {MAX_TRAIN_STEPS} steps, got {cfg.freerun.periods}"
        )
    if not 0 < s.dt <= MAX_SIGNAL_DT_S:  # the wave's sample step, its logs' time base
        raise UserError(f"signal.dt must be in (0, {MAX_SIGNAL_DT_S:g}] seconds, got {s.dt}")
    return GenomeRecipe(
        wave,
        topology,
        settings,
        t.seed,
        t.val_fraction,
        s.train_periods,
        cfg.freerun.periods,
        s.dt,
        s.name,
    )


@dataclass(frozen=True)
class RolloutParts:
    """A validated rollout and where its genome comes from: `genome` (a file given) or
    `recipe` (trained with up to `genome_attempts` seeds)."""

    spec: RolloutSpec
    seed: int
    genome: Genome | None
    recipe: GenomeRecipe | None
    genome_attempts: int


# How many seeds a network may be trained from before it holds its wave (brain.select_genome).
GENOME_ATTEMPTS = (1, 50)


def check_genome_attempts(attempts: int) -> None:
    low, high = GENOME_ATTEMPTS
    if not low <= attempts <= high:
        raise UserError(f"genome_attempts must be {low} to {high}, got {attempts}")


def parse_chain(cfg: DictConfig) -> Chain:
    """The configured module, servo and gap, as a chain of any length."""
    module = from_config(ModuleGene, cfg.body.module)
    servo = from_config(ServoGene, cfg.body.servo)
    return Chain(module, servo, cfg.body.gap)


def chain_genotype(cfg: DictConfig, modules: int) -> BodyGenotype:
    """A chain of `modules` copies of the configured module and servo."""
    return parse_chain(cfg).of(modules)


def parse_eye(cfg: DictConfig) -> EyeSettings:
    """The organisms' camera eye: camera, vision training, module, width test, regions."""
    lamp = None  # a run logged before the sibling cue had the thesis's eye
    if OmegaConf.select(cfg, "eye", default="thesis") == "lamp":
        lamp = from_config(LampSpec, cfg.lamp)
    eye = EyeSettings(
        from_config(CameraSpec, cfg.camera),
        from_config(VisionTraining, cfg.vision),
        chain_genotype(cfg, 3).modules[0],
        cfg.width_margin,
        cfg.eye_regions,
        lamp,
    )
    eye.validate()
    return eye


def parse_world(cfg: DictConfig) -> tuple[PhysicsSettings, FrictionModel]:
    physics = from_config(PhysicsSettings, cfg.world)
    physics.validate()
    friction = from_config(FrictionModel, cfg.world.friction)
    friction.validate()
    return physics, friction


def made_for(genotype: BodyGenotype, tick_s: float) -> dict[str, Any]:
    """What a genome trained here is trained to drive: the module, the servo, the gap and
    the control tick (JSON-shaped, as the genome file keeps it)."""
    record = {
        "module": dataclasses.asdict(genotype.modules[0]),
        "servo": dataclasses.asdict(genotype.edges[0].servo),
        "gap": genotype.gap,
        "tick_s": tick_s,
    }
    return json.loads(json.dumps(record))


def parse_controller(cfg: DictConfig, physics: PhysicsSettings) -> tuple[ControllerSettings, int]:
    """The controller loop, and its tick in physics steps."""
    controller = from_config(ControllerSettings, cfg.controller)
    controller.validate(physics.dt)
    return controller, controller.tick_steps(physics.dt)


def parse_record(cfg: DictConfig, physics: PhysicsSettings) -> int:
    """Physics steps between logged samples of the bodies."""
    record = from_config(RecordSettings, cfg.record)
    record.validate(physics.dt)
    return record.sample_every(physics.dt)


def parse_rollout(cfg: DictConfig) -> RolloutParts:
    """Validate the rollout knobs (a RolloutConfig) before any work; UserError names the
    bad value."""
    require_valid_numbers(cfg)
    if not 3 <= cfg.modules <= MAX_MODULES:
        raise UserError(f"modules must be 3 to {MAX_MODULES}, got {cfg.modules}")
    genotype = chain_genotype(cfg, cfg.modules)
    servos = genotype.servo_count
    plan = manoeuvre_plan(cfg.behaviour, servos, cfg.pulse_servo)
    physics, friction = parse_world(cfg)
    if not 1 <= cfg.iterations <= MAX_ITERATIONS:
        raise UserError(f"iterations must be 1 to {MAX_ITERATIONS}, got {cfg.iterations}")
    controller, tick_steps = parse_controller(cfg, physics)
    lag_periods = mirror_lag_periods(servos, controller.lag_periods)
    sample_every = parse_record(cfg, physics)
    if cfg.iterations * tick_steps > MAX_PHYSICS_STEPS:
        raise UserError(
            f"iterations × controller.tick asks for more than {MAX_PHYSICS_STEPS} physics steps"
        )
    check_genome_attempts(cfg.genome_attempts)
    if not 0 <= cfg.trained_lag <= 1000:
        raise UserError(f"trained_lag must be 0 to 1000 ticks, got {cfg.trained_lag}")
    if not -genotype.edges[0].servo.upper <= cfg.pulse_level <= genotype.edges[0].servo.upper:
        raise UserError(f"pulse_level must lie inside the servo range, got {cfg.pulse_level}")
    refuse_what_the_behaviour_sets(cfg.signal)
    spec = RolloutSpec(
        genotype,
        physics,
        friction,
        plan,
        lag_periods,
        tick_steps,
        cfg.iterations,
        controller.feedback,
        sample_every,
    )

    if cfg.genome is not None:
        if cfg.pulse_level != RolloutConfig.pulse_level:
            raise UserError(
                "pulse_level shapes a genome trained here; a --genome holds the pulse it was "
                "trained with (the summary reports it)"
            )
        genome = load_genome(cfg.genome)
        if genome.topology.servos != servos:
            raise UserError(
                f"genome {cfg.genome} drives {genome.topology.servos} servos, but a "
                f"{cfg.modules}-module body has {servos}"
            )
        check_genome_fits(genome, plan, cfg.genome, cfg.trained_lag)
        check_made_for(genome, made_for(genotype, controller.tick), cfg.genome)
        return RolloutParts(spec, cfg.seed, genome, None, cfg.genome_attempts)

    trained = OmegaConf.structured(OmegaConf.to_object(cfg))
    trained.signal.servos = servos
    trained.signal.pulse_servos = list(plan.pulse_servos)
    trained.signal.pulse_level = plan.pulse_sign * cfg.pulse_level
    trained.signal.name = f"{plan.behaviour}-{servos}-servo"
    trained.signal.lag = cfg.trained_lag  # 0: in phase (the dispatch makes the lag)
    trained.train.seed = cfg.seed
    recipe = replace(parse_recipe(trained), made_for=made_for(genotype, controller.tick))
    return RolloutParts(spec, cfg.seed, None, recipe, cfg.genome_attempts)


def refuse_what_the_behaviour_sets(signal: DictConfig) -> None:
    """The behaviour decides the training wave's servos, pulse and (zero) lag; a value set
    for them under `signal.` would be overwritten without a word, so it is refused."""
    defaults = SignalConfig()
    if signal.servos != defaults.servos:
        raise UserError(
            f"the body decides the trained network's outputs (one per servo, --modules − 1); "
            f"signal.servos cannot be set, got {signal.servos}"
        )
    if list(signal.pulse_servos) or signal.pulse_level != defaults.pulse_level:
        raise UserError(
            "the behaviour sets the turn's pulse: use pulse_level=… and "
            "pulse_servo=… instead of signal.pulse_level / signal.pulse_servos"
        )
    if signal.lag != 0:
        raise UserError(
            f"genomes are trained in phase and the dispatch makes the lag "
            f"(controller.lag_periods); signal.lag must stay 0, got {signal.lag}"
        )
