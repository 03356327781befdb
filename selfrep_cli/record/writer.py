"""One `log.mcap` per run, written with foxglove-sdk (zstd chunks, indexes, statistics).

Each RunLog has its own foxglove Context, so two runs in one process never share
channels. Used as a context manager it finalizes the file however the block ends,
Ctrl-C included: a run that is stopped still leaves a readable, indexed log.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path
from types import TracebackType
from typing import Any

import foxglove
from foxglove.mcap import MCAPCompression, MCAPWriteOptions

from selfrep_cli.errors import UserError
from selfrep_cli.record.channels import json_schema, to_message

NANOSECONDS = 1_000_000_000
MIN_RECORD_HZ = 30.0


@dataclass(frozen=True)
class RecordSettings:
    """How often the 3D scene, pose and joint channels are logged (`record.*`)."""

    rate_hz: float = 30.0  # simulated Hz

    def validate(self, dt: float) -> None:
        if not MIN_RECORD_HZ <= self.rate_hz <= 1.0 / dt:
            raise UserError(
                f"record.rate_hz must be {MIN_RECORD_HZ:g} to {1.0 / dt:g} (the physics rate), "
                f"got {self.rate_hz}"
            )

    def sample_every(self, dt: float) -> int:
        """Physics steps between samples."""
        return max(1, round(1.0 / (self.rate_hz * dt)))


class RunLog:
    def __init__(self, path: Path, metadata: dict[str, dict[str, str]] | None = None) -> None:
        self.path = Path(path)
        self._context = foxglove.Context()
        self._writer = foxglove.open_mcap(
            self.path,
            context=self._context,
            writer_options=MCAPWriteOptions(compression=MCAPCompression.Zstd),
        )
        self._channels: dict[str, foxglove.Channel] = {}
        self._closed = False
        for name, values in (metadata or {}).items():
            self._writer.write_metadata(name, {k: str(v) for k, v in values.items()})

    @property
    def context(self) -> foxglove.Context:
        """The log's own foxglove context: a live WebSocket server started on it streams
        the same channels the file records."""
        return self._context

    def json_channel(self, topic: str, message_type: type) -> foxglove.Channel:
        """Declare (once) a JSON channel of one of selfrep's channel dataclasses
        (record/channels.py), its schema generated from it; later calls return the same."""
        if topic not in self._channels:
            schema = json_schema(message_type)
            self._channels[topic] = foxglove.Channel(topic, schema=schema, context=self._context)
        return self._channels[topic]

    def typed_channel(self, topic: str, channel_type: type) -> Any:
        """Declare (once) a Foxglove-schema channel, e.g. `foxglove.channels.SceneUpdateChannel`."""
        if topic not in self._channels:
            self._channels[topic] = channel_type(topic, context=self._context)
        return self._channels[topic]

    def log(self, topic: str, message: Any, time_s: float) -> None:
        """Log on a declared channel (a channel dataclass on JSON ones, a Foxglove message
        on typed ones); `time_s` is simulated time."""
        if dataclasses.is_dataclass(message):
            message = to_message(message)
        self._channels[topic].log(message, log_time=round(time_s * NANOSECONDS))

    def attach(self, name: str, media_type: str, data: bytes, time_s: float = 0.0) -> None:
        """Store a file (a table, a figure) inside the log, beside the messages."""
        stamp = round(time_s * NANOSECONDS)
        self._writer.attach(
            log_time=stamp, create_time=stamp, name=name, media_type=media_type, data=data
        )

    def close(self) -> None:
        if not self._closed:
            self._closed = True
            self._writer.close()

    def __enter__(self) -> RunLog:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()
