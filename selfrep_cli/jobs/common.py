"""What every job does alike: find its run directory, describe the run, show progress."""

from __future__ import annotations

import dataclasses
import json
import math
import os
import shutil
import subprocess
import sys
from collections.abc import Callable
from contextlib import contextmanager
from pathlib import Path
from typing import Any, TypeVar

from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig, OmegaConf
from rich.console import Console
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

from selfrep_cli import __version__
from selfrep_cli.errors import UserError

console = Console(soft_wrap=True)


def run_directory() -> Path:
    """The run directory Hydra made for this job (runs/<command>/<stamp>/ by default)."""
    return Path(HydraConfig.get().runtime.output_dir)


def discard_unstarted_run(run_dir: Path) -> None:
    """Remove a run directory that holds nothing but Hydra's own files.

    Called when a job refuses its config before doing any work, so a rejected command
    leaves no empty run behind; a directory holding anything else is left alone.
    """
    if not run_dir.is_dir():
        return
    figures = run_dir / "figures"
    if figures.is_dir() and not any(figures.iterdir()):
        figures.rmdir()
    if {p.name for p in run_dir.iterdir()} <= {".hydra"}:
        shutil.rmtree(run_dir)


T = TypeVar("T")


def from_config(cls: type[T], node: DictConfig) -> T:
    """Build a room's dataclass from the config node that mirrors it.

    Keys the dataclass does not have (a signal's `name`, `dt`) are ignored; lists become
    tuples, as the frozen dataclasses hold them. One place instead of a hand-copied field
    list per job, so a field added to a room needs only its schema entry.
    """
    names = {f.name for f in dataclasses.fields(cls)}
    values = OmegaConf.to_container(node, resolve=True)
    kwargs = {k: tuple(v) if isinstance(v, list) else v for k, v in values.items() if k in names}
    return cls(**kwargs)


def start_run(parse: Callable[[DictConfig], T], cfg: DictConfig) -> tuple[Path, T]:
    """Validate a job's config before it writes anything, then prepare its run directory.

    A refused config leaves no half-made run behind (the UserError goes on to the CLI);
    an accepted one gets `figures/`.
    """
    run_dir = run_directory()
    try:
        parts = parse(cfg)
    except UserError:
        discard_unstarted_run(run_dir)
        raise
    (run_dir / "figures").mkdir(parents=True, exist_ok=True)
    return run_dir, parts


def git_revision() -> str:
    root = Path(__file__).resolve().parents[2]
    try:
        rev = subprocess.run(
            ["git", "-C", str(root), "rev-parse", "HEAD"],
            capture_output=True,
            text=True,
            timeout=5,
            check=True,
        ).stdout.strip()
        dirty = subprocess.run(
            ["git", "-C", str(root), "status", "--porcelain", "--untracked-files=no"],
            capture_output=True,
            text=True,
            timeout=5,
            check=True,
        ).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    return rev + ("-dirty" if dirty else "")


def run_metadata(command: str, cfg: DictConfig, seed: int) -> dict[str, dict[str, str]]:
    """The MCAP metadata record of a run: enough to run it again."""
    return {
        "run": {
            "command": command,
            "seed": str(seed),
            "selfrep_version": __version__,
            "git_revision": git_revision(),
            "python": sys.version.split()[0],
        },
        "config": {"yaml": OmegaConf.to_yaml(cfg, resolve=True)},
    }


def _json_safe(value: Any) -> Any:
    """NaN and ±inf have no JSON spelling: write them as null."""
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {k: _json_safe(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_json_safe(v) for v in value]
    return value


def write_json(path: Path, data: Any) -> Path:
    path.write_text(json.dumps(_json_safe(data), indent=2, allow_nan=False) + "\n")
    return path


MAX_SEED = 2**32 - 1


def require_valid_numbers(cfg: DictConfig, prefix: str = "") -> None:
    """Refuse NaN or infinite numbers anywhere in a config, and seeds numpy cannot take,
    naming the key.

    Every range check compares, and a comparison with NaN is always false, so without
    this a NaN would slip through all of them.
    """
    for key, value in cfg.items():
        name = f"{prefix}{key}"
        if isinstance(value, DictConfig):
            require_valid_numbers(value, name + ".")
        elif isinstance(value, float) and not math.isfinite(value):
            raise UserError(f"{name} must be a finite number, got {value}")
        elif key == "seed" and isinstance(value, int) and not 0 <= value <= MAX_SEED:
            raise UserError(f"{name} must be 0 to {MAX_SEED}, got {value}")


def show_progress() -> bool:
    """Progress bars on a terminal only; CI logs and pipes stay quiet."""
    return sys.stderr.isatty() and not os.environ.get("CI")


@contextmanager
def progress_bar(description: str, total: int):
    """Yield an `advance(n=1)` function that drives a progress bar, or does nothing."""
    if not show_progress():
        yield lambda n=1: None
        return
    with Progress(
        TextColumn("{task.description}"),
        BarColumn(),
        MofNCompleteColumn(),
        TimeElapsedColumn(),
        console=Console(stderr=True),
        transient=True,
    ) as progress:
        task = progress.add_task(description, total=total)
        yield lambda n=1: progress.advance(task, n)


@contextmanager
def live_server(log, host: str, port: int, enabled: bool, name: str):
    """With `enabled`, stream the log's channels to Foxglove over WebSocket (foxglove-sdk's
    server on the log's own context) for as long as the block runs."""
    if not enabled:
        yield None
        return
    import foxglove

    try:
        server = foxglove.start_server(name=name, host=host, port=port, context=log.context)
    except Exception as exc:  # the port is taken, or the host is not this machine's
        raise UserError(f"--live could not serve on {host}:{port}: {exc}") from None
    console.print(f"live: in Foxglove, Open connection → ws://{host}:{server.port}")
    try:
        yield server
    finally:
        server.stop()
