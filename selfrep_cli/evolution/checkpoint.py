"""An evolve run's checkpoint: everything needed to continue it as if never stopped.

Written after every generation to a temporary file and then renamed over the old one
(an atomic replace on POSIX), so a `kill -9` at any moment leaves either the previous
generation's checkpoint or this one's, never half a file: a resumed run loses at most the
generation that was running. It is a pickle, like pycma's own state; load only
checkpoints your own runs wrote.
"""

from __future__ import annotations

import os
import pickle
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from selfrep_cli.brain import Genome
from selfrep_cli.errors import UserError
from selfrep_cli.evolution.strategy import CmaStrategy

FORMAT = "selfrep-evolve-checkpoint"
VERSION = 1
FILE_NAME = "checkpoint.pkl"


@dataclass
class Best:
    weights: np.ndarray
    fitness: float
    metrics: dict[str, float]
    generation: int  # 0 = the starting genome


@dataclass
class EvolutionState:
    """Where an evolution stands after `strategy.generation` generations."""

    config_yaml: str  # the resolved config it runs under (without `resume`)
    start: Genome
    start_attempts: list[dict[str, Any]]
    start_evaluation: Best
    strategy: CmaStrategy
    best: Best
    history: list[dict[str, Any]] = field(default_factory=list)
    evaluations: int = 0
    wall_s: dict[str, float] = field(default_factory=dict)  # phases, summed over resumes

    @property
    def generation(self) -> int:
        return self.strategy.generation


def save_checkpoint(state: EvolutionState, run_dir: Path) -> Path:
    path = run_dir / FILE_NAME
    temporary = path.with_suffix(".tmp")
    payload = {
        "format": FORMAT,
        "version": VERSION,
        "state": {**state.__dict__, "strategy": state.strategy.to_bytes()},
    }
    with open(temporary, "wb") as f:
        pickle.dump(payload, f, protocol=pickle.HIGHEST_PROTOCOL)
        f.flush()
        os.fsync(f.fileno())
    os.replace(temporary, path)
    return path


def load_checkpoint(run_dir: Path) -> EvolutionState:
    """The state saved in `run_dir`; UserError if there is none or it is not one of ours."""
    path = run_dir / FILE_NAME
    if not path.is_file():
        raise UserError(f"{run_dir} holds no {FILE_NAME}: it is not an evolve run directory")
    try:
        with open(path, "rb") as f:
            payload = pickle.load(f)
        if payload.get("format") != FORMAT or payload.get("version") != VERSION:
            raise ValueError(f"not a {FORMAT} version {VERSION}")
        fields = dict(payload["state"])
        fields["strategy"] = CmaStrategy.from_bytes(fields["strategy"])
        return EvolutionState(**fields)
    except (
        OSError,
        EOFError,
        pickle.UnpicklingError,
        ValueError,
        KeyError,
        TypeError,
        AttributeError,
    ) as exc:
        raise UserError(f"checkpoint {path} is unreadable: {exc}") from None
