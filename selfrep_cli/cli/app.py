"""The Typer app `selfrep`: one subcommand per entry of the command table
(cli/commands.py), each turning its options into overrides (cli/overrides.py) and handing
them to one job through Hydra (cli/hydra_bridge.py). Help texts live in cli/help.py."""

from __future__ import annotations

import inspect
import signal
import sys
from pathlib import Path
from typing import Any

import typer

from selfrep_cli import __version__, jobs
from selfrep_cli.cli import help as texts
from selfrep_cli.cli.commands import COMMANDS, Command
from selfrep_cli.cli.hydra_bridge import run_hydra
from selfrep_cli.cli.overrides import job_of, overrides_for
from selfrep_cli.errors import RunFailed, UserError
from selfrep_cli.jobs.run import discard_unstarted_run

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


class Interrupted(Exception):
    """Ctrl-C or SIGTERM during a job. Typer would turn KeyboardInterrupt into a bare
    exit status; this keeps it distinct so that `main` can say what happened."""


def _run(command: Command, ctx: typer.Context, values: dict[str, Any]) -> None:
    out = values.get("out")
    made_out = out is not None and not out.exists()
    overrides = overrides_for(command, values, list(ctx.args))
    config, name = job_of(command, values)
    job = jobs.load(name)
    multirun, cfg = values.get("multirun", False), values.get("cfg")
    try:
        run_hydra(command.name, config, job.main, overrides, multirun, cfg, job.parse)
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
