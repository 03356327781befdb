"""Reading a run's `log.mcap` back: JSON channels decoded to dicts, Foxglove ones to protobuf.

The `mcap` package ships no JSON decoder, so a small factory provides one.
"""

from __future__ import annotations

import json
from collections import Counter
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from mcap.decoder import DecoderFactory as McapDecoderFactory
from mcap.exceptions import McapError
from mcap.reader import make_reader
from mcap.records import Schema
from mcap_protobuf.decoder import DecoderFactory as ProtobufDecoderFactory

from selfrep_cli.errors import UserError


class JsonDecoderFactory(McapDecoderFactory):
    def decoder_for(
        self, message_encoding: str, schema: Schema | None
    ) -> Callable[[bytes], Any] | None:
        return json.loads if message_encoding == "json" else None


@dataclass(frozen=True)
class LogMessage:
    topic: str
    schema: str
    log_time_ns: int
    data: Any


def _open(path: Path):
    try:
        return open(path, "rb")
    except OSError as exc:
        raise UserError(f"cannot open log {path}: {exc.strerror}") from None


def read_messages(path: str | Path, topics: list[str] | None = None) -> Iterator[LogMessage]:
    """Yield every message (optionally of some topics) in log-time order, decoded."""
    path = Path(path)
    with _open(path) as f:
        reader = make_reader(f, decoder_factories=[JsonDecoderFactory(), ProtobufDecoderFactory()])
        try:
            for schema, channel, message, decoded in reader.iter_decoded_messages(
                topics=topics, log_time_order=True
            ):
                yield LogMessage(
                    channel.topic, schema.name if schema else "", message.log_time, decoded
                )
        except (McapError, ValueError, EOFError) as exc:
            raise UserError(f"log {path} is corrupt or truncated: {exc}") from None


def read_metadata(path: str | Path) -> dict[str, dict[str, str]]:
    path = Path(path)
    with _open(path) as f:
        try:
            return {m.name: dict(m.metadata) for m in make_reader(f).iter_metadata()}
        except (McapError, ValueError, EOFError) as exc:
            raise UserError(f"log {path} is corrupt or truncated: {exc}") from None


def topic_counts(path: str | Path) -> Counter[str]:
    """Message count per topic, from the summary's statistics (an indexed, finalized file)."""
    path = Path(path)
    with _open(path) as f:
        try:
            summary = make_reader(f).get_summary()
        except (McapError, ValueError, EOFError) as exc:
            raise UserError(f"log {path} is corrupt or truncated: {exc}") from None
        if summary is None or summary.statistics is None:
            raise UserError(f"log {path} has no summary: it was not finalized")
        counts: Counter[str] = Counter()
        for channel_id, n in summary.statistics.channel_message_counts.items():
            counts[summary.channels[channel_id].topic] += n
        return counts
