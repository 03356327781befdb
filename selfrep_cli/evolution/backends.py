"""Where the rollouts of a generation run: in this process, a local pool, or Ray.

Every back-end runs the same `evaluate_candidate` on the same task, and every rollout
starts from a reset world, so the same candidates get the same fitnesses on any back-end
and any number of workers. Workers are long-lived: each keeps one PyBullet DIRECT client
(a `World`) for the whole run and resets it per rollout.

- `serial`: in this process (tests, debugging, one core).
- `local` (default): a process pool, one single-threaded worker per core. A worker that
  dies fails the run with a clear error (concurrent.futures notices; multiprocessing.Pool
  would hang), and an exception inside a worker fails the run with that exception.
- `ray`: `ray.util.multiprocessing.Pool` on a local Ray started here, or on a running
  cluster at `ray_address` (every node needs selfrep installed).
"""

from __future__ import annotations

import multiprocessing
import os
import signal
import socket
import threading
import time
from concurrent.futures import ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass
from enum import StrEnum
from typing import Any, Protocol

import numpy as np

from selfrep_cli.behaviour import RolloutSpec, rollout
from selfrep_cli.brain import Genome
from selfrep_cli.errors import RunFailed, UserError, missing_extra
from selfrep_cli.evolution.fitness import Fitness
from selfrep_cli.world import World


class Backend(StrEnum):
    """Where candidates are scored: in this process, a local pool, or Ray."""

    serial = "serial"
    local = "local"
    ray = "ray"


BACKENDS = tuple(b.value for b in Backend)


@dataclass(frozen=True)
class Evaluation:
    fitness: float
    metrics: dict[str, float]


class Task(Protocol):
    """What every worker needs once: how to score a candidate's weights in a world."""

    @property
    def spec(self) -> RolloutSpec: ...  # the world the worker builds

    @property
    def fitnesses(self) -> tuple[Fitness, ...]: ...  # per phase: exploring, refining

    def evaluate(self, world: World, weights: np.ndarray, phase: int) -> Evaluation: ...


@dataclass(frozen=True)
class EvaluationTask:
    """One genome's weights varied, each candidate scored by one rollout, under the
    fitness of the evolution's phase (exploring, then refining)."""

    spec: RolloutSpec
    base: Genome
    fitnesses: tuple[Fitness, ...]

    def evaluate(self, world: World, weights: np.ndarray, phase: int = 0) -> Evaluation:
        """One rollout of the base genome with `weights`, in `world` (reset first)."""
        genome = self.base.with_flat_weights(weights, self.base.training)
        result = rollout(self.spec, genome, world=world)
        return Evaluation(self.fitnesses[phase].score(result.metrics), result.metrics)


def evaluate_candidate(task: Task, world: World, weights: np.ndarray, phase: int = 0) -> Evaluation:
    return task.evaluate(world, weights, phase)


# One task and one world per worker process, set by the pool's initializer.
_worker: dict[str, Any] = {}


def _exit_with(parent: int) -> None:
    """Exit when the run's process is gone. A pool worker holds both ends of its task
    queue, so after a `kill -9` of the run it would wait for work for ever."""
    while True:
        time.sleep(1.0)
        try:
            os.kill(parent, 0)
        except ProcessLookupError:
            os._exit(1)


def _init_worker(task: Task, parent: int | None = None) -> None:
    # Ctrl-C is the parent's to handle: it stops the run, shuts the pool and keeps the
    # checkpoint; a worker would only print its own traceback.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    if parent is not None:
        threading.Thread(target=_exit_with, args=(parent,), daemon=True).start()
    _worker["task"] = task
    _worker["world"] = World(task.spec.physics, task.spec.friction)


def _evaluate_in_worker(item: tuple[np.ndarray, int]) -> Evaluation:
    weights, phase = item
    return evaluate_candidate(_worker["task"], _worker["world"], weights, phase)


class Evaluator(Protocol):
    workers: int

    def evaluate(self, candidates: list[np.ndarray], phase: int = 0) -> list[Evaluation]: ...

    def close(self) -> None: ...


class SerialEvaluator:
    def __init__(self, task: Task) -> None:
        self.task = task
        self.world = World(task.spec.physics, task.spec.friction)
        self.workers = 1

    def evaluate(self, candidates: list[np.ndarray], phase: int = 0) -> list[Evaluation]:
        return [evaluate_candidate(self.task, self.world, c, phase) for c in candidates]

    def close(self) -> None:
        self.world.close()


class LocalPoolEvaluator:
    def __init__(self, task: Task, workers: int) -> None:
        # forkserver: workers fork from a clean server process, not from this one, which
        # holds an MCAP writer's threads; they import the package once, at start-up.
        context = multiprocessing.get_context("forkserver")
        context.set_forkserver_preload(["selfrep_cli.evolution.backends"])
        self.workers = workers
        self.pool = ProcessPoolExecutor(
            max_workers=workers,
            mp_context=context,
            initializer=_init_worker,
            initargs=(task, os.getpid()),
        )

    def evaluate(self, candidates: list[np.ndarray], phase: int = 0) -> list[Evaluation]:
        try:
            return list(self.pool.map(_evaluate_in_worker, [(c, phase) for c in candidates]))
        except BrokenProcessPool:
            raise RunFailed(
                "an evaluation worker process died (killed, or out of memory); the run "
                "stopped here and its last checkpoint is kept (--resume continues it)"
            ) from None

    def close(self) -> None:
        self.pool.shutdown(wait=True, cancel_futures=True)


def check_ray_address(address: str) -> None:
    """Refuse an address nothing listens on, in seconds rather than Ray's long retries."""
    target = address.removeprefix("ray://")
    host, _, port = target.rpartition(":")
    if not host or not port.isdigit():
        raise UserError(f"evolve.ray_address must be host:port or ray://host:port, got {address!r}")
    try:
        socket.create_connection((host, int(port)), timeout=3).close()
    except OSError as exc:
        raise UserError(
            f"evolve.ray_address {address}: nothing answers there ({exc.strerror or exc})"
        ) from None


def require_ray(address: str | None) -> None:
    """Refuse the Ray back-end before any work when Ray is missing or the cluster is not
    there."""
    try:
        import ray  # noqa: F401
    except ImportError:
        raise UserError(missing_extra("ray")) from None
    if address is not None:
        check_ray_address(address)


class RayPoolEvaluator:
    def __init__(self, task: Task, workers: int, address: str | None) -> None:
        require_ray(address)
        import ray
        from ray.util.multiprocessing import Pool

        self._ray = ray
        self._started_here = not ray.is_initialized()
        if self._started_here:
            # With no address (evolve.ray_address, or RAY_ADDRESS) a Ray of its own, even
            # when another cluster runs on the machine: Ray would join that one unasked.
            address = address or os.environ.get("RAY_ADDRESS")
            ray.init(
                address=address or "local",
                include_dashboard=False,
                log_to_driver=False,
                configure_logging=False,
                num_cpus=None if address else workers,
            )
        self.workers = workers
        self.pool = Pool(processes=workers, initializer=_init_worker, initargs=(task,))

    def evaluate(self, candidates: list[np.ndarray], phase: int = 0) -> list[Evaluation]:
        items = [(c, phase) for c in candidates]
        return list(self.pool.map(_evaluate_in_worker, items, chunksize=1))

    def close(self) -> None:
        self.pool.terminate()
        if self._started_here:
            self._ray.shutdown()


def default_workers() -> int:
    return max(1, len(os.sched_getaffinity(0)))


def make_evaluator(
    backend: str, task: Task, workers: int, ray_address: str | None = None
) -> Evaluator:
    if backend == "serial":
        return SerialEvaluator(task)
    if backend == "local":
        return LocalPoolEvaluator(task, workers)
    if backend == "ray":
        return RayPoolEvaluator(task, workers, ray_address)
    raise UserError(f"evolve.backend must be one of {', '.join(BACKENDS)}, got {backend!r}")
