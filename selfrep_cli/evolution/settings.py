"""What `selfrep evolve` is asked to do (`evolve.*`): the strategy, where evolution starts,
and where its candidates are scored."""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum

from selfrep_cli.errors import UserError
from selfrep_cli.evolution.backends import Backend, default_workers, require_ray
from selfrep_cli.evolution.strategy import StrategySettings


class Start(StrEnum):
    """trained: from --genome or a genome trained first; scratch: the initial weights."""

    trained = "trained"
    scratch = "scratch"


@dataclass(frozen=True)
class EvolveSettings(StrategySettings):
    start: Start = Start.trained
    backend: Backend = Backend.local
    # Worker processes (local) or Ray workers; null = the cores this process may use.
    workers: int | None = None
    # A running Ray cluster to join (host:port or ray://host:port); null = start Ray here.
    ray_address: str | None = None

    @property
    def worker_count(self) -> int:
        if self.backend == Backend.serial:
            return 1
        return default_workers() if self.workers is None else self.workers

    def validate(self) -> None:
        super().validate()
        if not 1 <= self.worker_count <= 1024:
            raise UserError(f"evolve.workers must be 1 to 1024, got {self.workers}")
        if self.ray_address is not None and self.backend != Backend.ray:
            raise UserError("evolve.ray_address joins a Ray cluster: it needs evolve.backend=ray")
        if self.backend == Backend.ray:
            require_ray(self.ray_address)
