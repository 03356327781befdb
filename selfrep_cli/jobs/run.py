"""The run directory of a job: found from Hydra, refused configs leave none behind."""

from __future__ import annotations

import shutil
from collections.abc import Callable
from pathlib import Path
from typing import TypeVar

from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig

from selfrep_cli.errors import UserError

T = TypeVar("T")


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
