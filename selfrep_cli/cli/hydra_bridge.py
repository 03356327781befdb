"""Run a real Hydra job from inside a Typer command.

Sweeps (`-m`) and `--cfg` go through `@hydra.main`: Hydra owns `sys.argv`, so the bridge
sets it to the job name, then Hydra's own flags, then the overrides (Hydra's parser needs
them contiguous), calls the decorated task and restores `sys.argv`. A single run goes
through Hydra's own `run` under `initialize_config_dir`, which writes the same run
directory and `.hydra/` files but composes the config once (`@hydra.main` composes it a
first time only to read `hydra.mode`). HYDRA_FULL_ERROR makes Hydra raise instead of
printing its own multi-line report, so that the CLI can turn config errors into one line.
"""

from __future__ import annotations

import functools
import itertools
import os
import re
import sys
import tempfile
import time
import uuid
from collections.abc import Callable
from pathlib import Path
from typing import Any

import hydra
from hydra import compose, initialize_config_dir
from hydra.core.global_hydra import GlobalHydra
from hydra.core.override_parser.overrides_parser import OverridesParser
from hydra.errors import HydraException
from omegaconf import DictConfig, OmegaConf
from omegaconf.errors import OmegaConfBaseException

from selfrep_cli.config import schema
from selfrep_cli.errors import RunFailed, UserError, missing_extra

Task = Callable[[DictConfig], Any]
Validator = Callable[[DictConfig], Any]


class _Escape(BaseException):
    """Carries a job's exception past Hydra's launchers, which store and drop failures."""

    def __init__(self, error: Exception) -> None:
        super().__init__(str(error))
        self.error = error


def config_dir() -> Path:
    """`conf/` at the top of the source tree, or the copy packed into an installed wheel."""
    package = Path(__file__).resolve().parents[1]
    for candidate in (package / "conf", package.parent / "conf"):
        if candidate.is_dir():
            return candidate
    raise UserError(f"selfrep's config directory was not found next to {package}")


def describe_config_error(exc: BaseException) -> str:
    """One line from a Hydra/OmegaConf error, naming the key and what was wrong (or, for a
    launcher an extra provides, the extra)."""
    if "Could not find 'hydra/launcher/submitit" in str(exc):
        return missing_extra("cluster")
    full_key = getattr(exc, "full_key", None)
    cause = exc.__cause__
    if not full_key and cause is not None:
        full_key = getattr(cause, "full_key", None)
    text = str(exc)
    if isinstance(cause, OmegaConfBaseException) and len(str(cause)) > 0:
        text = str(cause)
    text = text.split("\n    full_key:")[0]
    text = text.split("Config search path")[0]
    text = text.replace(":\n\t", ": ").replace("\n\t", ", ").replace("\n\n", "; ")
    text = re.sub(r"\s+", " ", text).strip().rstrip(";,")
    if "not in" in text and text.startswith("Key "):
        text += " (list the knobs with --cfg job)"
    if full_key and full_key not in text:
        text = f"{full_key}: {text}"
    return text


def quote_value(value: str) -> str:
    """Quote a value for a Hydra override so paths with spaces or '=' pass through."""
    return "'" + value.replace("\\", "\\\\").replace("'", "\\'") + "'"


def sweep_points(overrides: list[str]) -> list[list[str]]:
    """Every job's overrides of a sweep (Hydra's basic sweeper: the cartesian product)."""
    choices = []
    for o in OverridesParser.create().parse_overrides(overrides):
        if o.is_hydra_override():
            continue
        key = o.get_key_element()
        if o.is_sweep_override():
            choices.append([f"{key}={value}" for value in o.sweep_string_iterator()])
        else:
            choices.append([o.input_line])
    return [list(point) for point in itertools.product(*choices)]


def _key(override: str) -> str:
    return override.split("=", 1)[0].lstrip("+~")


def validate_sweep(config_name: str, overrides: list[str], validate: Validator) -> None:
    """Compose and validate every job of a sweep before the first one starts: the sweep
    given on the command line and the one an experiment file defines
    (`hydra.sweeper.params`; the command line wins for a key both set).

    A bad value in one job would otherwise stop the sweep halfway (and, under a parallel
    launcher, kill the jobs running beside it mid-log).
    """
    number = 0
    with initialize_config_dir(version_base="1.3", config_dir=str(config_dir())):
        for point in sweep_points(overrides):
            composed = compose(config_name, overrides=point, return_hydra_config=True)
            params = OmegaConf.select(composed, "hydra.sweeper.params") or {}
            given = {_key(o) for o in point}
            extra = [f"{k}={v}" for k, v in params.items() if k not in given]
            for job in sweep_points(point + extra):
                cfg = compose(config_name, overrides=job)
                try:
                    validate(cfg)
                except UserError as exc:
                    raise UserError(f"sweep job #{number} ({' '.join(job)}): {exc}") from None
                number += 1


# A sweep's job that fails (a replication out of time: exit 1 with its report) is a
# result; the sweep goes on to its other jobs and the command exits 1 at the end. Jobs
# may run in a launcher's worker processes, so each failure is a file in a directory the
# command made.
_FAILURES = "SELFREP_SWEEP_FAILURES"


def _record_failure(exc: RunFailed) -> None:
    folder = Path(os.environ[_FAILURES])
    (folder / f"{time.time_ns()}-{uuid.uuid4().hex}.txt").write_text(str(exc))


def _raise_recorded_failures(folder: Path) -> None:
    messages = [path.read_text() for path in sorted(folder.glob("*.txt"))]
    if messages:
        count = f"{len(messages)} of the sweep's jobs failed (the others ran)"
        raise _Escape(RunFailed(f"{count}; the first: {messages[0]}"))


def _run_once(job_name: str, config_name: str, job: Task, overrides: list[str]) -> None:
    """One job, as `@hydra.main` runs it (run directory, `.hydra/`, logging), but composed
    once: `hydra.main` composes the whole config a first time only to read `hydra.mode`,
    which no selfrep config sets (0.16 s before every run)."""
    with initialize_config_dir(version_base="1.3", config_dir=str(config_dir()), job_name=job_name):
        GlobalHydra.instance().hydra.run(  # type: ignore[union-attr]
            config_name=config_name, task_function=job, overrides=[*overrides, "hydra.mode=RUN"]
        )


def run_hydra(
    job_name: str,
    config_name: str,
    task: Task,
    overrides: list[str],
    multirun: bool = False,
    show_cfg: str | None = None,
    validate: Validator | None = None,
) -> None:
    """Compose `conf/<config_name>.yaml` with `overrides` and run `task` through Hydra.

    With `multirun`, `validate` (the job's own config check) first runs on every point of
    the sweep.
    """
    for arg in overrides:
        if arg.startswith("-"):
            raise UserError(
                f"unknown option {arg}; see --help (other knobs are overrides like key=value)"
            )
    schema.register(config_name)
    if multirun and validate is not None:
        try:
            validate_sweep(config_name, overrides, validate)
        except (HydraException, OmegaConfBaseException, ValueError) as exc:
            raise UserError(describe_config_error(exc)) from None

    def _job(cfg: DictConfig) -> Any:
        try:
            return task(cfg)
        except RunFailed as exc:
            if not multirun:
                raise _Escape(exc) from exc
            _record_failure(exc)
        except Exception as exc:
            raise _Escape(exc) from exc

    if multirun or show_cfg:
        entry = hydra.main(
            version_base="1.3", config_path=str(config_dir()), config_name=config_name
        )(_job)
    else:
        entry = functools.partial(_run_once, job_name, config_name, _job, overrides)
    argv = [job_name]
    if multirun:
        argv.append("--multirun")
    if show_cfg:
        argv += ["--cfg", show_cfg]
    argv += overrides
    saved_argv, saved_env = sys.argv, os.environ.get("HYDRA_FULL_ERROR")
    sys.argv = argv
    os.environ["HYDRA_FULL_ERROR"] = "1"
    failures = tempfile.TemporaryDirectory(prefix="selfrep-sweep-")
    os.environ[_FAILURES] = failures.name  # the launcher's worker processes inherit it
    try:
        entry()
        _raise_recorded_failures(Path(failures.name))
    except _Escape as escaped:
        raise escaped.error from None
    except (HydraException, OmegaConfBaseException, ValueError) as exc:
        # Jobs' own errors arrive as _Escape, so these come from composing the config
        # (a ValueError, e.g., for `signal=3`: a group option that is not a name).
        raise UserError(describe_config_error(exc)) from None
    finally:
        failures.cleanup()
        os.environ.pop(_FAILURES, None)
        sys.argv = saved_argv
        if saved_env is None:
            os.environ.pop("HYDRA_FULL_ERROR", None)
        else:
            os.environ["HYDRA_FULL_ERROR"] = saved_env
