"""The Typer app `selfrep`. Each subcommand hands its options and overrides to one job."""

from __future__ import annotations

import signal
import sys
from pathlib import Path

import typer

from selfrep_cli import __version__
from selfrep_cli.cli.hydra_bridge import Task, Validator, quote_value, run_hydra
from selfrep_cli.errors import RunFailed, UserError

CFG_CHOICES = ("job", "hydra", "all")

# Unknown words are Hydra overrides; Typer keeps --help for itself.
HYDRA_ARGS = {"allow_extra_args": True, "ignore_unknown_options": True}

app = typer.Typer(
    name="selfrep",
    help=(
        "Self-replicating modular robots after Dutta (2007): CPG-trained time-delay networks, "
        "PyBullet bodies, MCAP logs you can replay in Foxglove. Every run writes "
        "runs/<command>/<stamp>/ with log.mcap, figures/, summary.json and its outputs."
    ),
    add_completion=False,
    no_args_is_help=True,
    pretty_exceptions_enable=False,
    rich_markup_mode=None,
)

SeedOption = typer.Option(None, "--seed", help="Random seed of the run (sets train.seed).")
OutOption = typer.Option(
    None, "--out", help="Run directory to write (default runs/<command>/<stamp>/); must be new."
)
MultirunOption = typer.Option(
    False, "-m", "--multirun", help="Sweep: run once per combination of comma-separated values."
)
CfgOption = typer.Option(
    None, "--cfg", help="Print the composed config (job, hydra or all) and exit without running."
)


class Interrupted(Exception):
    """Ctrl-C or SIGTERM during a job. Typer would turn KeyboardInterrupt into a bare
    exit status; this keeps it distinct so that `main` can say what happened."""


def _launch(
    job_name: str,
    config_name: str,
    task: Task,
    overrides: list[str],
    multirun: bool,
    cfg: str | None,
    validate: Validator | None = None,
) -> None:
    if cfg is not None and cfg not in CFG_CHOICES:
        raise UserError(f"--cfg must be one of {', '.join(CFG_CHOICES)}, got {cfg!r}")
    if cfg is not None and multirun:
        raise UserError("--cfg prints one composed config; drop -m/--multirun")
    try:
        run_hydra(job_name, config_name, task, overrides, multirun, cfg, validate)
    except KeyboardInterrupt:
        raise Interrupted from None


def _out_override(out: Path | None, multirun: bool) -> list[str]:
    """Refuse an --out that would overwrite something, before Hydra creates anything."""
    if out is None:
        return []
    if out.exists() and not out.is_dir():
        raise UserError(f"--out {out} is an existing file; give a new directory")
    if out.is_dir() and any(out.iterdir()):
        raise UserError(f"--out {out} already holds files; give a new or empty directory")
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise UserError(f"--out {out} cannot be created: {exc.strerror}") from None
    key = "hydra.sweep.dir" if multirun else "hydra.run.dir"
    return [f"{key}={quote_value(str(out))}"]


BehaviourOption = typer.Option(
    None, "--behaviour", help="forward | backward | clockwise | anticlockwise (default forward)."
)
ModulesOption = typer.Option(None, "--modules", help="Modules in the chain (default 4).")
IterationsOption = typer.Option(
    None, "--iterations", help="Control ticks to run, 0.1 s each (default 100)."
)
GenomeOption = typer.Option(
    None, "--genome", help="A genome.json to drive the body; default: train one first."
)
ManoeuvreSeedOption = typer.Option(None, "--seed", help="Seed of the run (sets seed).")
LiveOption = typer.Option(
    False, "--live", help="Also stream the run to Foxglove over WebSocket (ws://127.0.0.1:8765)."
)


def _seed_override(seed: int | None, key: str, overrides: list[str]) -> list[str]:
    if seed is None:
        return []
    if any(o.lstrip("+~").startswith(f"{key}=") for o in overrides):
        raise UserError(f"--seed and {key}= both set the seed; give one of them")
    return [f"{key}={seed}"]


def _option_overrides(values: dict[str, object]) -> list[str]:
    """Overrides for the options that were given: paths resolved and quoted, a flag as
    `true`, anything else as it came."""
    out = []
    for key, value in values.items():
        if value is None or value is False:
            continue
        if isinstance(value, Path):
            value = quote_value(str(value.resolve()))
        elif value is True:
            value = "true"
        out.append(f"{key}={value}")
    return out


def _version(value: bool) -> None:
    if value:
        typer.echo(f"selfrep {__version__}")
        raise typer.Exit()


@app.callback()
def _root(
    version: bool = typer.Option(
        False, "--version", callback=_version, is_eager=True, help="Print the version and exit."
    ),
) -> None:
    """Self-replicating modular robots after Dutta (2007)."""


@app.command("train-cpg", context_settings=HYDRA_ARGS)
def train_cpg(
    ctx: typer.Context,
    seed: int | None = SeedOption,
    out: Path | None = OutOption,
    multirun: bool = MultirunOption,
    cfg: str | None = CfgOption,
) -> None:
    """Train the FTDNN on a CPG wave (thesis §5.2), then run it closed loop and judge it.

    Writes log.mcap, figures/mse.png (fig. 5.1), figures/freerun.png (fig. 5.2),
    genome.json and summary.json, and prints what the free run did.

    Overrides after the options, e.g.:

      selfrep train-cpg signal=mixture

      selfrep train-cpg signal.servos=3 brain.hidden=8 train.epochs=500

      selfrep train-cpg train=adam            (train: lm | adam | lbfgs)

      selfrep train-cpg -m train.seed=0,1,2   (one run directory per seed)

    Config groups: signal (travelling | mixture | turn), brain (ftdnn),
    train (lm | adam | lbfgs), debug (tiny). See every knob with --cfg job.
    """
    from selfrep_cli.jobs import train_cpg as job

    overrides = list(ctx.args) + _out_override(out, multirun)
    overrides += _seed_override(seed, "train.seed", overrides)
    _launch("train-cpg", "train_cpg", job.main, overrides, multirun, cfg, job.parse_recipe)


@app.command("manoeuvre", context_settings=HYDRA_ARGS)
def manoeuvre(
    ctx: typer.Context,
    behaviour: str | None = BehaviourOption,
    modules: int | None = ModulesOption,
    iterations: int | None = IterationsOption,
    genome: Path | None = GenomeOption,
    live: bool = LiveOption,
    seed: int | None = ManoeuvreSeedOption,
    out: Path | None = OutOption,
    multirun: bool = MultirunOption,
    cfg: str | None = CfgOption,
) -> None:
    """Drive a cylinder chain in PyBullet with a trained genome (thesis §5.3, §5.4).

    The network's outputs are dispatched to the servos in the behaviour's order (thesis
    numbering, 1 = tail-end servo: forward 1→3→2, backward 3→1→2, turns 2→1→3 with a
    constant pulse on the head joint, servo 3; pulse_servo=1 is §5.3's literal servo,
    which does not steer here). Writes log.mcap (3D scene for Foxglove),
    figures/path.png, genome.json and summary.json, and prints the metres and degrees per
    100 iterations beside the thesis's.

      selfrep manoeuvre --behaviour forward

      selfrep manoeuvre --behaviour anticlockwise --iterations 300

      selfrep manoeuvre -m modules=3,4,5,6          (forward for 3 to 6 modules)

      selfrep manoeuvre world=isotropic             (world: lateral | anisotropic | isotropic)

      selfrep manoeuvre --genome runs/manoeuvre/<stamp>/genome.json --behaviour backward

      selfrep manoeuvre --behaviour anticlockwise pulse_servo=1   (§5.3's servo 1: the tail joint)
    """
    from selfrep_cli.jobs import manoeuvre as job

    overrides = list(ctx.args) + _out_override(out, multirun)
    overrides += _option_overrides(
        {
            "behaviour": behaviour,
            "modules": modules,
            "iterations": iterations,
            "genome": genome,
            "live": live,
        }
    )
    overrides += _seed_override(seed, "seed", overrides)
    _launch("manoeuvre", "manoeuvre", job.main, overrides, multirun, cfg, job.parse_manoeuvre)


GenerationsOption = typer.Option(
    None, "--generations", help="CMA-ES generations (default 60; sets evolve.generations)."
)
ResumeOption = typer.Option(
    None,
    "--resume",
    help="Continue a stopped evolve run in its own directory, with its own config.",
)


def _resume_overrides(run_dir: Path, extra: list[str]) -> list[str]:
    """The overrides a stopped evolve run was started with, to run it again in place."""
    if extra:
        raise UserError(
            f"--resume continues a run with the config it started with; drop {' '.join(extra)}"
        )
    from omegaconf import OmegaConf

    if not run_dir.is_dir():
        raise UserError(f"--resume {run_dir}: no such directory")
    saved, hydra_yaml = run_dir / ".hydra" / "overrides.yaml", run_dir / ".hydra" / "hydra.yaml"
    if not saved.is_file() or not hydra_yaml.is_file():
        raise UserError(f"--resume {run_dir}: not a run directory (it has no .hydra/)")
    try:
        job = OmegaConf.select(OmegaConf.load(hydra_yaml), "hydra.job.name")
        previous = [str(o) for o in OmegaConf.load(saved)]
    except Exception as exc:  # a hand-edited or truncated YAML file
        raise UserError(f"--resume {run_dir}: unreadable .hydra/ files: {exc}") from None
    if job != "evolve":
        raise UserError(f"--resume {run_dir}: a {job} run, not an evolve run")
    if not (run_dir / "checkpoint.pkl").is_file():
        raise UserError(
            f"--resume {run_dir}: it stopped before its first checkpoint (while training its "
            f"starting genome); start it again instead"
        )
    kept = [o for o in previous if not o.startswith("resume=")]
    where = quote_value(str(run_dir.resolve()))
    return [*kept, f"resume={where}", f"hydra.run.dir={where}"]


@app.command("evolve", context_settings=HYDRA_ARGS)
def evolve(
    ctx: typer.Context,
    behaviour: str | None = BehaviourOption,
    modules: int | None = ModulesOption,
    iterations: int | None = IterationsOption,
    genome: Path | None = GenomeOption,
    generations: int | None = GenerationsOption,
    seed: int | None = ManoeuvreSeedOption,
    resume: Path | None = ResumeOption,
    out: Path | None = OutOption,
    multirun: bool = MultirunOption,
    cfg: str | None = CfgOption,
) -> None:
    """Evolve a trained genome's weights with CMA-ES, scored in physics (thesis §3.4, eq. 4.1).

    Starts from --genome or a genome trained as manoeuvre trains it, samples candidates
    around its weights (pycma, small sigma0: "bounded stochasticity"), scores each with the
    rollout `selfrep manoeuvre` replays, and keeps the best. Forward and backward are scored
    by signed progress minus drift, the turns by heading change minus centre-of-mass travel.
    Rollouts run on a pool of worker processes (one per core), or on Ray. Every generation
    is checkpointed: --resume RUN_DIR continues a stopped run to the same result. Writes
    genome.json (the evolved genome), start_genome.json, generations.csv, figures/
    (fitness, paths, free run), summary.json and log.mcap.

      selfrep evolve

      selfrep evolve --behaviour anticlockwise

      selfrep evolve --generations 60 evolve.population=16 evolve.sigma0=0.02

      selfrep evolve evolve.backend=ray             (pip install -e '.[ray]' first)

      selfrep evolve evolve.backend=ray evolve.ray_address=HEAD:6379   (a running cluster)

      selfrep evolve --resume runs/evolve/<stamp>

      selfrep manoeuvre --genome runs/evolve/<stamp>/genome.json   (replay the result)
    """
    from selfrep_cli.jobs import evolve as job

    if resume is not None:
        if (
            multirun
            or out is not None
            or any(
                v is not None for v in (behaviour, modules, iterations, genome, generations, seed)
            )
        ):
            raise UserError("--resume takes no other options: the run keeps its own config")
        overrides = _resume_overrides(resume, list(ctx.args))
    else:
        overrides = list(ctx.args) + _out_override(out, multirun)
        overrides += _option_overrides(
            {
                "behaviour": behaviour,
                "modules": modules,
                "iterations": iterations,
                "evolve.generations": generations,
                "genome": genome,
            }
        )
        overrides += _seed_override(seed, "seed", overrides)
    _launch("evolve", "evolve", job.main, overrides, multirun, cfg, job.parse_evolve)


StagesOption = typer.Option(
    None, "--stages", help="Stages to run, 1 to 4 (default 4: three docks, then fission)."
)
ReplicateGenerationsOption = typer.Option(
    None, "--generations", help="Generations: after fission each copy replicates again (default 1)."
)
ClassifierOption = typer.Option(
    None, "--classifier", help="A classifier.json from train-vision; default: train one first."
)
GenomesOption = typer.Option(
    None,
    "--genomes",
    help="A directory of sub-network genomes (forward-2.json, anticlockwise-3.json, …); "
    "missing ones are trained.",
)


@app.command("replicate", context_settings=HYDRA_ARGS)
def replicate(
    ctx: typer.Context,
    stages: int | None = StagesOption,
    generations: int | None = ReplicateGenerationsOption,
    classifier: Path | None = ClassifierOption,
    genomes: Path | None = GenomesOption,
    live: bool = LiveOption,
    seed: int | None = ManoeuvreSeedOption,
    out: Path | None = OutOption,
    multirun: bool = MultirunOption,
    cfg: str | None = CfgOption,
) -> None:
    """Self-replication (thesis §4.2): see a spare module, home, dock, grow from 3 to 6
    modules, split into two copies that carry the genome.

    A 3-module organism finds spare modules that a factory presents, with its head camera
    and the Gaussian classifier of train-vision (trained first, in this world, unless
    --classifier is given); it scans in discrete turns, homes forward, and docks when its
    head touches one; with other organisms about it turns away from what its stereo
    optical-flow cue says is near (obstacle_cue=false: off). Its brain grows by eq. 4.2
    from 2- and 3-servo sub-networks. At six
    modules it splits at the middle servo; with --generations 2 both copies replicate
    again. Writes log.mcap (every organism in 3D, events, camera frames), figures/
    (timeline, paths, distance per stage), stages.csv, organisms/<name>/genome.json and
    summary.json. Exit status 1 if a stage runs out of its time budget.

      selfrep replicate --stages 4

      selfrep replicate --stages 4 --generations 2

      selfrep replicate --stages 4 brain.growth=retrain      (a whole network per stage)

      selfrep replicate --stages 2 sensing=oracle            (true positions: debugging)

      selfrep replicate --classifier runs/train-vision/<stamp>/classifier.json --live
    """
    from selfrep_cli.jobs import replicate as job

    overrides = list(ctx.args) + _out_override(out, multirun)
    overrides += _option_overrides(
        {
            "stages": stages,
            "generations": generations,
            "classifier": classifier,
            "genomes": genomes,
            "live": live,
        }
    )
    overrides += _seed_override(seed, "seed", overrides)
    _launch("replicate", "replicate", job.main, overrides, multirun, cfg, job.parse_replicate)


ReportOption = typer.Option(
    None,
    "--report",
    help="Write the report into this directory (it may hold the runs themselves, e.g. a "
    "reproduction folder), instead of runs/evaluate/<stamp>/.",
)


@app.command("evaluate", context_settings=HYDRA_ARGS)
def evaluate(
    ctx: typer.Context,
    report: Path | None = ReportOption,
    out: Path | None = OutOption,
    cfg: str | None = CfgOption,
) -> None:
    """Rebuild the thesis's evaluation from runs' logs: selfrep evaluate [RUN_DIR ...].

    Reads each run's log.mcap (a log cut off by a crash is read as far as it goes, with a
    warning), recomputes MSE curves, free-run verdicts, the network comparison, metres and
    degrees per 100 iterations, distance against length, fitness curves, replication
    outcomes and vision accuracy from the logged channels, and writes REPRODUCTION.md (each
    thesis claim beside ours, a verdict and the runs it came from), tables/*.csv and
    figures/. Without run directories: the latest reproduction, or else the newest run of
    each command under runs/.

      selfrep evaluate

      selfrep evaluate runs/manoeuvre/<stamp> runs/train-cpg/<stamp>

      selfrep evaluate runs/reproduction/<stamp>/runs --report runs/reproduction/<stamp>
    """
    from selfrep_cli.jobs import evaluate as job

    paths = [a for a in ctx.args if "=" not in a and not a.startswith("-")]
    overrides = [a for a in ctx.args if a not in paths]
    if paths:
        overrides.append("runs=[" + ",".join(quote_value(str(Path(p))) for p in paths) + "]")
    if report is not None and out is not None:
        raise UserError("--report and --out both say where to write; give one")
    if report is not None:
        if (report / "REPRODUCTION.md").exists():
            raise UserError(f"--report {report} already holds a REPRODUCTION.md")
        report.mkdir(parents=True, exist_ok=True)
        overrides.append(f"hydra.run.dir={quote_value(str(report))}")
    overrides += _out_override(out, False)
    _launch("evaluate", "evaluate", job.main, overrides, False, cfg, job.parse_evaluate)


@app.command("compare-lrn-mlp", context_settings=HYDRA_ARGS)
def compare_lrn_mlp(
    ctx: typer.Context,
    seed: int | None = SeedOption,
    out: Path | None = OutOption,
    multirun: bool = MultirunOption,
    cfg: str | None = CfgOption,
) -> None:
    """Does the FTDNN keep oscillating where an MLP and a recurrent network do not? (§5.2)

    Trains the FTDNN, an MLP (no delay line) and a layered recurrent network (8 hidden,
    Bayesian regularisation, 50 epochs) on a single-servo wave, travelling waves for 2 and
    3 servos and the eq. 5.1 mixture, over 10 seeds; runs each closed loop for 60 periods
    and judges it with train-cpg's measure; drives the 4-module body with each 3-servo
    controller. Writes table.md/table.csv, runs.csv, figures/ and log.mcap.

      selfrep compare-lrn-mlp

      selfrep compare-lrn-mlp compare.seeds=3 compare.datasets=[mixture]

      selfrep compare-lrn-mlp compare.networks=[ftdnn,lrn] compare.physics=false
    """
    from selfrep_cli.jobs import compare_lrn_mlp as job

    overrides = list(ctx.args) + _out_override(out, multirun)
    overrides += _seed_override(seed, "train.seed", overrides)
    _launch(
        "compare-lrn-mlp", "compare_lrn_mlp", job.main, overrides, multirun, cfg, job.parse_compare
    )


@app.command("train-vision", context_settings=HYDRA_ARGS)
def train_vision(
    ctx: typer.Context,
    seed: int | None = ManoeuvreSeedOption,
    out: Path | None = OutOption,
    multirun: bool = MultirunOption,
    cfg: str | None = CfgOption,
) -> None:
    """Train the head camera's recognition of self (thesis §3.2): render, segment, classify.

    Renders scenes of a spare module, distractors and nothing from the head camera,
    segments them (grey, smoothed histogram, threshold, largest region), describes the
    region (compactness, central, normalised and Hu moments) and fits a Gaussian Bayes
    classifier. Writes classifier.json, figures/confusion.png, figures/samples.png,
    summary.json (held-out accuracy, bearing error) and log.mcap.

      selfrep train-vision

      selfrep train-vision camera.width=128 camera.height=128 vision.scenes_per_class=400

      selfrep train-vision vision.threshold=otsu     (below-background | otsu | adaptive)
    """
    from selfrep_cli.jobs import train_vision as job

    overrides = list(ctx.args) + _out_override(out, multirun)
    overrides += _seed_override(seed, "seed", overrides)
    _launch("train-vision", "train_vision", job.main, overrides, multirun, cfg, job.parse)


def _terminate(signum: int, frame: object) -> None:
    raise KeyboardInterrupt


def main(argv: list[str] | None = None) -> int:
    """Console entry point: one line and exit 2 for bad input, 130 when interrupted."""
    # Ctrl-C and SIGTERM both unwind the job, so that open MCAP files are finalized. The
    # SIGINT handler is set explicitly: a process started in the background inherits an
    # ignored SIGINT, and Python then installs none.
    signal.signal(signal.SIGINT, signal.default_int_handler)
    signal.signal(signal.SIGTERM, _terminate)
    command = typer.main.get_command(app)
    if not (sys.argv[1:] if argv is None else argv):
        argv = ["--help"]
    try:
        status = command.main(args=argv, prog_name="selfrep", standalone_mode=False)
    except UserError as exc:
        print(f"selfrep: error: {exc}", file=sys.stderr)
        return 2
    except RunFailed as exc:
        print(f"selfrep: run failed: {exc}", file=sys.stderr)
        return 1
    except typer.Exit as exc:
        return exc.exit_code
    except typer.TyperException as exc:
        print(f"selfrep: error: {exc.format_message()}", file=sys.stderr)
        return 2
    except (Interrupted, KeyboardInterrupt, typer.Abort):
        print("selfrep: interrupted; logs written so far are finalized", file=sys.stderr)
        return 130
    # Without standalone mode, Typer returns an exit status (from --help, --version) or None.
    return status if isinstance(status, int) else 0


if __name__ == "__main__":
    sys.exit(main())
