"""The command table of `selfrep`: each subcommand's config, job, options and help.

A `Command` names its Hydra config (conf/<config>.yaml) and its job module
(selfrep_cli.jobs.<job>, which keeps the `jobs.Job` protocol); each `Option` is a Typer
option that sets one Hydra override, or that the command's `prepare` reads itself.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from selfrep_cli.behaviour.manoeuvres import Behaviour
from selfrep_cli.cli import help as texts
from selfrep_cli.cli.hydra_bridge import quote_value
from selfrep_cli.errors import UserError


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
    job: str  # selfrep_cli.jobs.<job>: its parse runs on every point of a sweep first
    help: str
    options: tuple[Option, ...] = ()
    seed_key: str = "seed"  # what --seed sets
    multirun: bool = True
    # Turns the given options and extra words into overrides, for a command whose
    # options do more than set a key (evolve --resume, evaluate's run directories).
    prepare: Callable[[dict[str, Any], list[str]], list[str]] | None = None
    # A flag that runs another job of the same command: flag → (config, job).
    variants: dict[str, tuple[str, str]] | None = None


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
        texts.TRAIN_CPG,
        (SEED,),
        seed_key="train.seed",
    ),
    Command(
        "manoeuvre",
        "manoeuvre",
        "manoeuvre",
        texts.MANOEUVRE,
        (BEHAVIOUR, MODULES, ITERATIONS, GENOME, LIVE, SEED),
    ),
    Command(
        "evolve",
        "evolve",
        "evolve",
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
                "Exploring CMA-ES generations (default 60, in evolve.restarts=6 shares; "
                "then 30 refining: evolve.refine_generations, in evolve.refine_starts=2 "
                "runs).",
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
        variants={"library": ("evolve_library", "evolve_library")},
    ),
    Command(
        "replicate",
        "replicate",
        "replicate",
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
        texts.COMPARE,
        (SEED,),
        seed_key="train.seed",
    ),
    Command("train-vision", "train_vision", "train_vision", texts.TRAIN_VISION, (SEED,)),
)
