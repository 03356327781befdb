"""The Typer app `selfrep`: one table of commands, each handing its options and overrides
to one job through Hydra (cli/hydra_bridge.py). Help texts live in cli/help.py."""

from __future__ import annotations

import importlib
import inspect
import signal
import sys
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import typer

from selfrep_cli import __version__
from selfrep_cli.behaviour.manoeuvres import Behaviour
from selfrep_cli.cli import help as texts
from selfrep_cli.cli.hydra_bridge import quote_value, run_hydra
from selfrep_cli.errors import RunFailed, UserError
from selfrep_cli.jobs.run import discard_unstarted_run

CFG_CHOICES = ("job", "hydra", "all")

# Unknown words are Hydra overrides; Typer keeps --help for itself.
HYDRA_ARGS = {"allow_extra_args": True, "ignore_unknown_options": True}

app = typer.Typer(
    name="selfrep",
    help=texts.APP,
    add_completion=True,
    no_args_is_help=True,
    pretty_exceptions_enable=False,
    rich_markup_mode=None,
)


@dataclass(frozen=True)
class Option:
    """A Typer option that sets one Hydra override (`key`), or that a command's `prepare`
    reads itself (`key` None)."""

    name: str  # the parameter's name
    flag: str
    kind: type
    help: str
    key: str | None = None


@dataclass(frozen=True)
class Command:
    name: str
    config: str  # conf/<config>.yaml
    job: str  # selfrep_cli.jobs.<job>
    validator: str  # the job's config check, run on every point of a sweep first
    help: str
    options: tuple[Option, ...] = ()
    seed_key: str = "seed"  # what --seed sets
    multirun: bool = True
    # Turns the given options and extra words into overrides, for a command whose
    # options do more than set a key (evolve --resume, evaluate's run directories).
    prepare: Callable[[dict[str, Any], list[str]], list[str]] | None = None
    # A flag that runs another job of the same command: flag → (config, job, validator).
    variants: dict[str, tuple[str, str, str]] | None = None


SEED = Option("seed", "--seed", int, "Random seed of the run.")
BEHAVIOUR = Option(
    "behaviour", "--behaviour", Behaviour, "The manoeuvre (default forward).", "behaviour"
)
MODULES = Option("modules", "--modules", int, "Modules in the chain (default 4).", "modules")
ITERATIONS = Option(
    "iterations",
    "--iterations",
    int,
    "Control ticks to run, 0.1 s each (default 100).",
    "iterations",
)
GENOME = Option(
    "genome",
    "--genome",
    Path,
    "A genome.json to drive the body; default: train one first.",
    "genome",
)
LIVE = Option(
    "live",
    "--live",
    bool,
    "Also stream the run to Foxglove over WebSocket (ws://127.0.0.1:8765).",
    "live",
)


def _evolve_prepare(values: dict[str, Any], extra: list[str]) -> list[str]:
    if values.get("resume") is None:
        return extra
    given = [n for n, v in values.items() if n not in ("resume", "cfg") and v not in (None, False)]
    if given:
        raise UserError("--resume takes no other options: the run keeps its own config")
    from selfrep_cli.jobs.evolve import resume_overrides

    return resume_overrides(values["resume"], extra)


def _evaluate_prepare(values: dict[str, Any], extra: list[str]) -> list[str]:
    paths = [a for a in extra if "=" not in a and not a.startswith("-")]
    overrides = [a for a in extra if a not in paths]
    if paths:
        overrides.append("runs=[" + ",".join(quote_value(str(Path(p))) for p in paths) + "]")
    report, out = values.get("report"), values.get("out")
    if report is not None and out is not None:
        raise UserError("--report and --out both say where to write; give one")
    if report is not None:
        if (report / "REPRODUCTION.md").exists():
            raise UserError(f"--report {report} already holds a REPRODUCTION.md")
        report.mkdir(parents=True, exist_ok=True)
        overrides.append(f"hydra.run.dir={quote_value(str(report))}")
    return overrides


COMMANDS = (
    Command(
        "train-cpg",
        "train_cpg",
        "train_cpg",
        "parse_recipe",
        texts.TRAIN_CPG,
        (SEED,),
        seed_key="train.seed",
    ),
    Command(
        "manoeuvre",
        "manoeuvre",
        "manoeuvre",
        "parse_manoeuvre",
        texts.MANOEUVRE,
        (BEHAVIOUR, MODULES, ITERATIONS, GENOME, LIVE, SEED),
    ),
    Command(
        "evolve",
        "evolve",
        "evolve",
        "parse_evolve",
        texts.EVOLVE,
        (
            BEHAVIOUR,
            MODULES,
            ITERATIONS,
            GENOME,
            Option(
                "generations",
                "--generations",
                int,
                "Exploring CMA-ES generations (default 30, then 30 refining: "
                "evolve.refine_generations).",
                "evolve.generations",
            ),
            SEED,
            Option(
                "resume",
                "--resume",
                Path,
                "Continue a stopped evolve run in its own directory, with its own config.",
            ),
            Option(
                "library",
                "--library",
                bool,
                "Evolve replication's sub-networks instead, each on the stage bodies it drives "
                "(brain.growth=retrain: one per body); writes library/ for replicate --genomes.",
            ),
            Option(
                "genomes",
                "--genomes",
                Path,
                "With --library: the starting sub-networks (forward-2.json, …); missing ones are "
                "trained.",
                "genomes",
            ),
        ),
        prepare=_evolve_prepare,
        variants={"library": ("evolve_library", "evolve_library", "parse_library")},
    ),
    Command(
        "replicate",
        "replicate",
        "replicate",
        "parse_replicate",
        texts.REPLICATE,
        (
            Option(
                "stages",
                "--stages",
                int,
                "Stages to run, 1 to 4 (default 4: three docks, then fission).",
                "stages",
            ),
            Option(
                "generations",
                "--generations",
                int,
                "Generations: after fission each copy replicates again (default 1).",
                "generations",
            ),
            Option(
                "classifier",
                "--classifier",
                Path,
                "A classifier.json from train-vision; default: train one first.",
                "classifier",
            ),
            Option(
                "genomes",
                "--genomes",
                Path,
                "A directory of networks (forward-2.json, anticlockwise-3.json, …; missing "
                "ones are trained); default: the shipped evolved library (genomes=evolved), "
                "genomes=null trains them all.",
                "genomes",
            ),
            LIVE,
            SEED,
        ),
    ),
    Command(
        "evaluate",
        "evaluate",
        "evaluate",
        "parse_evaluate",
        texts.EVALUATE,
        (
            Option(
                "report",
                "--report",
                Path,
                "Write the report into this directory (it may "
                "hold the runs themselves, e.g. a reproduction folder), instead of "
                "runs/evaluate/<stamp>/.",
            ),
        ),
        multirun=False,
        prepare=_evaluate_prepare,
    ),
    Command(
        "compare-lrn-mlp",
        "compare_lrn_mlp",
        "compare_lrn_mlp",
        "parse_compare",
        texts.COMPARE,
        (SEED,),
        seed_key="train.seed",
    ),
    Command("train-vision", "train_vision", "train_vision", "parse", texts.TRAIN_VISION, (SEED,)),
)


class Interrupted(Exception):
    """Ctrl-C or SIGTERM during a job. Typer would turn KeyboardInterrupt into a bare
    exit status; this keeps it distinct so that `main` can say what happened."""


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


def _option_override(key: str, value: object) -> str:
    """A given option as an override: a path resolved and quoted, a flag as `true`."""
    if isinstance(value, Path):
        value = quote_value(str(value.resolve()))
    elif value is True:
        value = "true"
    return f"{key}={value}"


def _run(command: Command, ctx: typer.Context, values: dict[str, Any]) -> None:
    extra, multirun, cfg = list(ctx.args), values.get("multirun", False), values.get("cfg")
    if cfg is not None and cfg not in CFG_CHOICES:
        raise UserError(f"--cfg must be one of {', '.join(CFG_CHOICES)}, got {cfg!r}")
    if cfg is not None and multirun:
        raise UserError("--cfg prints one composed config; drop -m/--multirun")
    overrides = command.prepare(values, extra) if command.prepare else extra
    out = values.get("out")
    made_out = out is not None and not out.exists()
    if values.get("resume") is None:  # a resumed run keeps its own overrides, and only them
        overrides += _out_override(values.get("out"), multirun)
        for option in command.options:
            value = values.get(option.name)
            if option.key is not None and value is not None and value is not False:
                overrides.append(_option_override(option.key, value))
        seed = values.get("seed")
        if seed is not None:
            if any(o.lstrip("+~").startswith(f"{command.seed_key}=") for o in overrides):
                raise UserError(
                    f"--seed and {command.seed_key}= both set the seed; give one of them"
                )
            overrides.append(f"{command.seed_key}={seed}")
    config, job_name, validator = command.config, command.job, command.validator
    for flag, variant in (command.variants or {}).items():
        if values.get(flag):
            config, job_name, validator = variant
    job = importlib.import_module(f"selfrep_cli.jobs.{job_name}")
    validate = getattr(job, validator)
    try:
        run_hydra(command.name, config, job.main, overrides, multirun, cfg, validate)
    except KeyboardInterrupt:
        raise Interrupted from None
    except UserError:
        if made_out:  # refused while composing: leave no directory behind
            discard_unstarted_run(out)
        raise


def _parameters(command: Command) -> list[inspect.Parameter]:
    keyword = inspect.Parameter.KEYWORD_ONLY
    params = [
        inspect.Parameter("ctx", inspect.Parameter.POSITIONAL_OR_KEYWORD, annotation=typer.Context)
    ]
    for o in command.options:
        default = typer.Option(False if o.kind is bool else None, o.flag, help=o.help)
        kind = bool if o.kind is bool else o.kind | None
        params.append(inspect.Parameter(o.name, keyword, default=default, annotation=kind))
    params.append(
        inspect.Parameter(
            "out",
            keyword,
            default=typer.Option(
                None,
                "--out",
                help="Run directory to write (default runs/<command>/<stamp>/); must be new.",
            ),
            annotation=Path | None,
        )
    )
    if command.multirun:
        params.append(
            inspect.Parameter(
                "multirun",
                keyword,
                default=typer.Option(
                    False,
                    "-m",
                    "--multirun",
                    help="Sweep: run once per combination of comma-separated values.",
                ),
                annotation=bool,
            )
        )
    params.append(
        inspect.Parameter(
            "cfg",
            keyword,
            default=typer.Option(
                None,
                "--cfg",
                help="Print the composed config (job, hydra or all) and exit without running.",
            ),
            annotation=str | None,
        )
    )
    return params


def _register(command: Command) -> None:
    def run(ctx: typer.Context, **values: Any) -> None:
        _run(command, ctx, values)

    run.__signature__ = inspect.Signature(_parameters(command))  # type: ignore[attr-defined]
    run.__doc__ = command.help
    app.command(command.name, context_settings=HYDRA_ARGS)(run)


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


for _command in COMMANDS:
    _register(_command)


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
    except typer.TyperException as exc:  # Typer vendors Click: its errors are these too
        print(f"selfrep: error: {exc.format_message()}", file=sys.stderr)
        return 2
    except (Interrupted, KeyboardInterrupt, typer.Abort):
        print("selfrep: interrupted; logs written so far are finalized", file=sys.stderr)
        return 130
    # Without standalone mode, Typer returns an exit status (from --help, --version) or None.
    return status if isinstance(status, int) else 0


if __name__ == "__main__":
    sys.exit(main())
