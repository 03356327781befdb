"""A run's log written by a process of its own: a colony's second CPU builds and writes the
messages while the first steps the world (`log_writer=process`, replicate's default).

One Bullet world steps a colony on one thread, and every part of it feeds the next step
but the log: the 3D scene, poses, joints and camera pictures (bench/colony_parts.py
measures the share). So the recorder sends what it would log down a pipe, in batches: the
JSON channels' dataclasses as they are, and the calls of the objects that build Foxglove
messages (`PopulationScene`, `CameraLog`, `EventLog`), which live in the writer process
(`host`) because a Foxglove message cannot be pickled. One pipe and one reader: every
message is written in the order it was sent, so the file is the one the run would write
itself. The writer ignores Ctrl-C and finalizes the file when the run closes the log or
when the run is gone (its end of the pipe closes): a stopped run still leaves a readable,
indexed log.
"""

from __future__ import annotations

import contextlib
import fcntl
import functools
import multiprocessing
import pickle
import signal
import time
from enum import StrEnum
from multiprocessing.connection import Connection
from pathlib import Path
from typing import Any

from selfrep_cli.errors import UserError
from selfrep_cli.record.writer import ClosedOnExit, RunLog

BATCH = 512  # calls a send: a pipe message per physics step would cost more than it saves
# The pipe's capacity (Linux's default cap, /proc/sys/fs/pipe-max-size): batches with
# pictures run to half a megabyte, and a write that fills a 64 KB pipe waits on the writer.
PIPE_BYTES = 1 << 20
_LOG = 0  # the key of the writer's RunLog; hosted objects take 1, 2, …
_HOST = "__host__"
_CLOSE = None


def _serve(
    connection: Connection,
    reply: Connection,
    path: Path,
    metadata: dict[str, dict[str, str]] | None,
) -> None:
    """The writer process: a RunLog and the objects hosted on it, fed by the pipe; the
    failure, if any, goes back on `reply` once the file is finalized."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the run finishes the log, not Ctrl-C
    failure: str | None = None
    with RunLog(path, metadata) as log:
        objects: dict[int, Any] = {_LOG: log}
        while True:
            try:
                batch = pickle.loads(connection.recv_bytes())
            except EOFError:  # the run is gone: finalize what it sent
                break
            if batch is _CLOSE:
                break
            if failure is not None:
                continue  # keep draining, so the run never blocks on a full pipe
            try:
                for key, method, args, kwargs in batch:
                    if method == _HOST:
                        factory, *rest = args
                        objects[key] = factory(log, *rest, **kwargs)
                    else:
                        getattr(objects[key], method)(*args, **kwargs)
            except Exception as exc:  # reported when the run closes the log
                failure = f"{type(exc).__name__}: {exc}"
    with contextlib.suppress(OSError):  # nobody is waiting
        reply.send(failure)


def _widen(connection: Connection) -> None:
    """Give the pipe `PIPE_BYTES` where the system allows (it keeps its 64 KB if not)."""
    with contextlib.suppress(OSError):
        fcntl.fcntl(connection.fileno(), fcntl.F_SETPIPE_SZ, PIPE_BYTES)


class Hosted:
    """An object living in the writer process: a method call here is sent there (and
    returns nothing)."""

    def __init__(self, writer: LogProcess, key: int) -> None:
        self._writer, self._key = writer, key

    def __getattr__(self, method: str) -> Any:
        return functools.partial(self._writer.call, self._key, method)


class LogProcess(ClosedOnExit):
    """RunLog's interface, the log written by a process of its own."""

    writer = "process"

    def __init__(self, path: Path, metadata: dict[str, dict[str, str]] | None = None) -> None:
        self.path = Path(path)
        # spawn: the writer starts clean, without the run's Bullet client, torch threads
        # or foxglove runtime (none of which survives a fork)
        context = multiprocessing.get_context("spawn")
        incoming, self._connection = context.Pipe(duplex=False)
        self._reply, reply = context.Pipe(duplex=False)
        _widen(self._connection)
        self._process = context.Process(
            target=_serve,
            args=(incoming, reply, self.path, metadata),
            name="selfrep-log-writer",
        )
        self._process.start()
        incoming.close()
        reply.close()
        self._batch: list[tuple[int, str, tuple[Any, ...], dict[str, Any]]] = []
        self._hosted = 0
        self._closed = False
        self.close_s = 0.0

    @property
    def context(self) -> Any:
        raise UserError("--live streams this process's log: it needs log_writer=inline")

    def call(self, key: int, method: str, *args: Any, **kwargs: Any) -> None:
        self._batch.append((key, method, args, kwargs))
        if len(self._batch) >= BATCH:
            self._send()

    def host(self, factory: Any, *args: Any, **kwargs: Any) -> Hosted:
        """`factory(log, *args, **kwargs)` made in the writer process."""
        self._hosted += 1
        self.call(self._hosted, _HOST, factory, *args, **kwargs)
        return Hosted(self, self._hosted)

    def json_channel(self, topic: str, message_type: type) -> None:
        self.call(_LOG, "json_channel", topic, message_type)

    def typed_channel(self, topic: str, channel_type: type) -> None:
        self.call(_LOG, "typed_channel", topic, channel_type)

    def log(self, topic: str, message: Any, time_s: float) -> None:
        self.call(_LOG, "log", topic, message, time_s)

    def attach(self, name: str, media_type: str, data: bytes, time_s: float = 0.0) -> None:
        self.call(_LOG, "attach", name, media_type, data, time_s)

    def _send(self) -> None:
        batch, self._batch = self._batch, []
        try:
            self._connection.send_bytes(pickle.dumps(batch, protocol=pickle.HIGHEST_PROTOCOL))
        except OSError:
            raise RuntimeError(self._stopped()) from None

    def _stopped(self) -> str:
        self._process.join(timeout=5)
        return f"the log writer process stopped (exit code {self._process.exitcode})"

    def close(self) -> None:
        """Send what is left, wait for the writer to finalize the file; RuntimeError if it
        failed on the way."""
        if self._closed:
            return
        self._closed = True
        began = time.perf_counter()
        try:
            if self._batch:
                self._send()
            self._connection.send_bytes(pickle.dumps(_CLOSE))
            failure = self._reply.recv()
        except (OSError, EOFError, RuntimeError):
            failure = self._stopped()
        self._process.join()
        self._connection.close()
        self._reply.close()
        self.close_s = time.perf_counter() - began  # the writer's backlog, waited for
        if failure is not None:
            raise RuntimeError(f"writing {self.path} failed: {failure}")


class LogWriter(StrEnum):
    """Where a colony's log is built and written (`log_writer`)."""

    inline = "inline"  # by the process that steps the world
    process = "process"  # by a process of its own, on the second CPU


AnyLog = RunLog | LogProcess


def open_run_log(
    path: Path, metadata: dict[str, dict[str, str]], writer: LogWriter, live: bool
) -> AnyLog:
    """The run's log as `writer` asks; --live serves this process's log context, so it
    writes inline."""
    if writer == LogWriter.process and not live:
        return LogProcess(path, metadata)
    return RunLog(path, metadata)
