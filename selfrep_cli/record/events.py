"""`/events`: what happened in a run, as foxglove.Log messages a Log panel shows (the
organism is the message's name). A run whose events `evaluate` reads back also writes
them, structured, on their own JSON channel (replicate's `/replication/events`)."""

from __future__ import annotations

from typing import Any

import foxglove.channels as fch
import foxglove.messages as fm

from selfrep_cli.record.scene import stamp_of
from selfrep_cli.record.writer import RunLog

EVENTS_TOPIC = "/events"
_SKIP = ("time_s", "organism", "event")


def describe(event: str, details: dict[str, Any]) -> str:
    """An event in words: its kind and its details."""
    shown = ", ".join(
        f"{k} {v:.3g}" if isinstance(v, float) else f"{k} {v}"
        for k, v in details.items()
        if k not in _SKIP and v is not None
    )
    return f"{event} ({shown})" if shown else event


class EventLog:
    def __init__(self, log: RunLog) -> None:
        self.log = log
        log.typed_channel(EVENTS_TOPIC, fch.LogChannel)

    def note(self, time_s: float, who: str, text: str, warning: bool = False) -> None:
        level = fm.LogLevel.Warning if warning else fm.LogLevel.Info
        message = fm.Log(
            timestamp=stamp_of(time_s), level=level, message=text, name=who, file="", line=0
        )
        self.log.log(EVENTS_TOPIC, message, time_s)
