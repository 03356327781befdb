"""An evolve run's checkpoint: everything needed to continue it as if never stopped.

Written after every generation to a temporary file and then renamed over the old one
(an atomic replace on POSIX), so a `kill -9` at any moment leaves either the previous
generation's checkpoint or this one's, never half a file: a resumed run loses at most the
generation that was running. The generations' records are not in it: each is appended to
`history.jsonl` (and synced) before the checkpoint that counts it, so a checkpoint's size and
its writing time stay flat however long the run; a record appended after the last
checkpoint (a kill between the two) is dropped on resume. It is data, not a pickle: one
`.npz` of arrays with the rest as JSON inside it, and the CMA-ES rebuilt from its settings
with its state laid back on (evolution/state_data.py), so resuming a run directory from
anyone runs no code from it.
"""

from __future__ import annotations

import json
import math
import os
import shutil
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from omegaconf import DictConfig, OmegaConf

from selfrep_cli.brain import Genome
from selfrep_cli.brain.genome import genome_from_dict
from selfrep_cli.errors import UserError
from selfrep_cli.evolution.settings import StrategySettings
from selfrep_cli.evolution.strategy import CmaStrategy

FORMAT = "selfrep-evolve-checkpoint"
VERSION = 6  # 4: the runs (restarts) and which found the best; 5: each run's best;
# 6: a refining run's start travel (evolve.refine_anneal)
FILE_NAME = "checkpoint.npz"
HISTORY_NAME = "history.jsonl"


@dataclass
class Best:
    weights: np.ndarray
    fitness: float
    metrics: dict[str, float]
    generation: int  # 0 = the starting genome


@dataclass
class EvolutionState:
    """Where an evolution stands: `generation` generations done, of which the present
    strategy ran `strategy.generation` (the refining phase starts a strategy of its own)."""

    config_yaml: str  # the resolved config it runs under (without `resume`)
    start: Genome
    start_attempts: list[dict[str, Any]]
    start_evaluation: Best
    strategy: CmaStrategy
    best: Best
    history: list[dict[str, Any]] = field(default_factory=list)
    evaluations: int = 0
    wall_s: dict[str, float] = field(default_factory=dict)  # phases, summed over resumes
    phase: int = 0  # 0 exploring, 1 refining
    earlier_generations: int = 0  # done by the strategies before this one
    # The best of each phase, each under its own fitness (the last is `best`).
    phase_best: list[dict[str, Any]] = field(default_factory=list)
    # Each CMA-ES run (loop.run_record) and the index of the one that found `best`.
    runs: list[dict[str, Any]] = field(default_factory=list)
    best_run: int = 0
    # Each exploring run's own best since the present start, by run index (what refining
    # may start from: `evolve.refine_starts`).
    run_bests: dict[int, Best] = field(default_factory=dict)
    # How many of `history` are in history.jsonl (this process's count; None: not read yet).
    history_written: int | None = None

    @property
    def generation(self) -> int:
        return self.earlier_generations + self.strategy.generation


def _best(best: Best, key: str, arrays: dict[str, np.ndarray]) -> dict[str, Any]:
    arrays[key] = np.asarray(best.weights, float)
    return {"fitness": best.fitness, "metrics": best.metrics, "generation": best.generation}


def _best_from(doc: dict[str, Any], key: str, arrays: dict[str, np.ndarray]) -> Best:
    return Best(arrays[key], float(doc["fitness"]), dict(doc["metrics"]), int(doc["generation"]))


def _append_history(state: EvolutionState, run_dir: Path) -> None:
    """The records not yet in `history.jsonl`, appended and synced (one line each); the
    file is read once per process (a resumed run's stale tail is cut then)."""
    path = run_dir / HISTORY_NAME
    if state.history_written is None:
        kept = _history_lines(path)[: len(state.history)]
        path.write_text("".join(line + "\n" for line in kept))
        state.history_written = len(kept)
    with open(path, "a") as f:
        for record in state.history[state.history_written :]:
            f.write(json.dumps(record) + "\n")
        f.flush()
        os.fsync(f.fileno())
    state.history_written = len(state.history)


def _history_lines(path: Path) -> list[str]:
    if not path.is_file():
        return []
    return [line for line in path.read_text().splitlines() if line.strip()]


def save_checkpoint(state: EvolutionState, run_dir: Path) -> Path:
    _append_history(state, run_dir)
    arrays: dict[str, np.ndarray] = {"strategy_x0": state.strategy.x0}
    meta = {
        "format": FORMAT,
        "version": VERSION,
        "config_yaml": state.config_yaml,
        "start": state.start.to_dict(),
        "start_attempts": state.start_attempts,
        "start_evaluation": _best(state.start_evaluation, "start_weights", arrays),
        "best": _best(state.best, "best_weights", arrays),
        "history_records": len(state.history),  # in history.jsonl
        "evaluations": state.evaluations,
        "wall_s": state.wall_s,
        "phase": state.phase,
        "earlier_generations": state.earlier_generations,
        "phase_best": state.phase_best,
        "runs": state.runs,
        "best_run": state.best_run,
        "run_bests": {
            str(run): _best(best, f"run_best_{run}", arrays)
            for run, best in state.run_bests.items()
        },
        "strategy": {
            "population": state.strategy.settings.population,
            "sigma0": state.strategy.settings.sigma0,
            "generations": state.strategy.settings.generations,
            "elitist": state.strategy.settings.elitist,
            "seed": state.strategy.seed,
            "x0": "strategy_x0",
            "state": state.strategy.state(arrays),
        },
    }
    path = run_dir / FILE_NAME
    temporary = run_dir / f"{FILE_NAME}.tmp"
    with open(temporary, "wb") as f:
        np.savez(f, meta=np.array(json.dumps(meta)), **arrays)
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
        with np.load(path, allow_pickle=False) as saved:
            arrays = {k: saved[k] for k in saved.files}
        meta = json.loads(str(arrays.pop("meta")))
        if meta.get("format") != FORMAT or meta.get("version") != VERSION:
            raise ValueError(f"not a {FORMAT} version {VERSION}")
        start = genome_from_dict(meta["start"])
        s = meta["strategy"]
        settings = StrategySettings(
            s["population"], s["sigma0"], s["generations"], bool(s.get("elitist", False))
        )
        strategy = CmaStrategy.rebuilt(
            arrays[s["x0"]], settings, int(s["seed"]), s["state"], arrays
        )
        # After the strategy, so a forged state is refused before any other file is read.
        lines = _history_lines(run_dir / HISTORY_NAME)
        if len(lines) < meta["history_records"]:
            raise ValueError(f"{HISTORY_NAME} holds fewer generations than the checkpoint")
        history = [json.loads(line) for line in lines[: meta["history_records"]]]
        return EvolutionState(
            meta["config_yaml"],
            start,
            meta["start_attempts"],
            _best_from(meta["start_evaluation"], "start_weights", arrays),
            strategy,
            _best_from(meta["best"], "best_weights", arrays),
            history,
            int(meta["evaluations"]),
            dict(meta["wall_s"]),
            int(meta["phase"]),
            int(meta["earlier_generations"]),
            list(meta["phase_best"]),
            list(meta["runs"]),
            int(meta["best_run"]),
            {
                int(run): _best_from(doc, f"run_best_{run}", arrays)
                for run, doc in meta["run_bests"].items()
            },
        )
    except (OSError, EOFError, ValueError, KeyError, TypeError, AttributeError) as exc:
        raise UserError(f"checkpoint {path} is unreadable: {exc}") from None


def config_yaml(cfg: DictConfig) -> str:
    """The resolved config that a checkpoint must match on resume."""
    plain = OmegaConf.to_container(cfg, resolve=True, enum_to_str=True)
    plain.pop("resume", None)
    return OmegaConf.to_yaml(OmegaConf.create(plain))


def resumed_state(run_dir: Path, cfg: DictConfig) -> EvolutionState:
    state = load_checkpoint(run_dir)
    if state.config_yaml != config_yaml(cfg):
        raise UserError(
            f"{run_dir}: the config differs from the one its checkpoint was written under "
            f"(resume takes no overrides; the selfrep version may have changed)"
        )
    return state


def keep_interrupted_log(run_dir: Path) -> str | None:
    """A stopped run's log has no footer; keep it beside the new one rather than lose it."""
    log = run_dir / "log.mcap"
    if not log.exists():
        return None
    k = 1
    while (run_dir / f"log.interrupted-{k}.mcap").exists():
        k += 1
    kept = run_dir / f"log.interrupted-{k}.mcap"
    shutil.move(log, kept)
    return kept.name


def resume_overrides(run_dir: Path, extra: list[str]) -> list[str]:
    """The overrides a stopped evolve run was started with, to run it again in place."""
    if extra:
        raise UserError(
            f"--resume continues a run with the config it started with; drop {' '.join(extra)}"
        )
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
    if not (run_dir / FILE_NAME).is_file():
        raise UserError(
            f"--resume {run_dir}: it stopped before its first checkpoint (while training its "
            f"starting genome); start it again instead"
        )
    kept = [o for o in previous if not o.startswith("resume=")]
    where = "'" + str(run_dir.resolve()).replace("\\", "\\\\").replace("'", "\\'") + "'"
    return [*kept, f"resume={where}", f"hydra.run.dir={where}"]


def fresh_state(
    cfg: DictConfig, start: Genome, attempts: list[dict[str, Any]], strategy: CmaStrategy
) -> EvolutionState:
    """A new evolution from `start`, not yet scored (the loop scores it first)."""
    x0 = start.flat_weights()
    unscored = Best(x0, math.nan, {}, 0)
    return EvolutionState(config_yaml(cfg), start, attempts, unscored, strategy, unscored)
