"""One module per subcommand: compose config → build the parts → run → write the run directory.

Every job module keeps one small protocol (`Job`): `parse(cfg)` validates a composed config
and builds the typed parts of the run without doing any work (the CLI runs it on every
point of a sweep before the first starts), and `main(cfg)` is the Hydra task. The CLI's
command table names a job by its module; `load` imports it only when it runs, so a
command's start costs only its own imports.
"""

from __future__ import annotations

import importlib
from typing import Any, Protocol

from omegaconf import DictConfig


class Job(Protocol):
    def parse(self, cfg: DictConfig) -> Any: ...

    def main(self, cfg: DictConfig) -> dict[str, Any]: ...


def load(name: str) -> Job:
    """The job module `selfrep_cli.jobs.<name>`."""
    return importlib.import_module(f"selfrep_cli.jobs.{name}")  # type: ignore[return-value]
