"""Reading a run's `log.mcap` back: JSON channels decoded to dicts, Foxglove ones to protobuf.

The `mcap` package ships no JSON decoder, so a small factory provides one.
"""

from __future__ import annotations

import json
from collections import Counter
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from typing import Any, TypeVar

from google.protobuf.message import DecodeError
from mcap.decoder import DecoderFactory as McapDecoderFactory
from mcap.exceptions import McapError
from mcap.reader import make_reader
from mcap.records import Channel, Message, Schema
from mcap_protobuf.decoder import DecoderFactory as ProtobufDecoderFactory

from selfrep_cli.errors import UserError
from selfrep_cli.record.channels import from_message

T = TypeVar("T")


class JsonDecoderFactory(McapDecoderFactory):
    def decoder_for(
        self, message_encoding: str, schema: Schema | None
    ) -> Callable[[bytes], Any] | None:
        return json.loads if message_encoding == "json" else None


_FACTORIES = (JsonDecoderFactory(), ProtobufDecoderFactory())


def _decoder(channel: Channel, schema: Schema | None) -> Callable[[bytes], Any]:
    for factory in _FACTORIES:
        decoder = factory.decoder_for(channel.message_encoding, schema)
        if decoder is not None:
            return decoder
    return bytes


@dataclass(frozen=True)
class LogMessage:
    """One message; decoded when first read (a report reads a few topics of a log whose
    bulk is 3D scenes and images)."""

    topic: str
    schema: str
    log_time_ns: int
    raw: bytes
    decode: Callable[[bytes], Any]

    @cached_property
    def data(self) -> Any:
        try:
            return self.decode(self.raw)
        except (ValueError, DecodeError) as exc:
            raise UserError(f"a message on {self.topic} cannot be decoded: {exc}") from None


def _message(
    channel: Channel, schema: Schema | None, message: Message, decoders: dict[int, Callable]
) -> LogMessage:
    if channel.id not in decoders:
        decoders[channel.id] = _decoder(channel, schema)
    name = schema.name if schema else ""
    return LogMessage(channel.topic, name, message.log_time, message.data, decoders[channel.id])


def _open(path: Path):
    try:
        return open(path, "rb")
    except OSError as exc:
        raise UserError(f"cannot open log {path}: {exc.strerror}") from None


def read_messages(path: str | Path, topics: list[str] | None = None) -> Iterator[LogMessage]:
    """Yield every message (optionally of some topics) in log-time order, decoded."""
    path = Path(path)
    with _open(path) as f:
        reader = make_reader(f)
        decoders: dict[int, Callable[[bytes], Any]] = {}
        try:
            # In file order, sorted here: the reader's own log-time merge costs more than
            # the rest of reading a replication's log.
            messages = []
            for schema, channel, message in reader.iter_messages(topics, log_time_order=False):
                messages.append(_message(channel, schema, message, decoders))
        except (McapError, ValueError, EOFError) as exc:
            raise UserError(f"log {path} is corrupt or truncated: {exc}") from None
    messages.sort(key=lambda m: m.log_time_ns)
    yield from messages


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


MAGIC = b"\x89MCAP0\r\n"


@dataclass
class LogContents:
    """Everything readable in a log: messages in log-time order, metadata, and whether the
    file was whole (`complete`) or cut off, with what was wrong (`problem`)."""

    path: Path
    messages: list[LogMessage]
    metadata: dict[str, dict[str, str]]
    complete: bool
    problem: str | None = None

    def topic(self, name: str) -> list[Any]:
        return [m.data for m in self.messages if m.topic == name]

    def read(self, name: str, message_type: type[T]) -> list[T]:
        """A JSON channel's messages, read back into its dataclass (record/channels.py)."""
        return [from_message(message_type, data) for data in self.topic(name)]


def _stream(path: Path) -> LogContents:
    """Read record by record, as MCAP's recover tool does: a log cut off by a crash (no
    footer, a last chunk half written) still yields every complete chunk."""
    from mcap.records import Metadata
    from mcap.stream_reader import StreamReader

    schemas: dict[int, Schema] = {}
    channels: dict[int, Channel] = {}
    decoders: dict[int, Callable[[bytes], Any]] = {}
    messages, metadata, problem = [], {}, None
    with _open(path) as f:
        try:
            for record in StreamReader(f).records:
                if isinstance(record, Schema):
                    schemas[record.id] = record
                elif isinstance(record, Channel):
                    channels[record.id] = record
                elif isinstance(record, Metadata):
                    metadata[record.name] = dict(record.metadata)
                elif isinstance(record, Message) and record.channel_id in channels:
                    channel = channels[record.channel_id]
                    schema = schemas.get(channel.schema_id)
                    messages.append(_message(channel, schema, record, decoders))
        except Exception as exc:  # whatever a torn record raises, what came before stands
            problem = f"cut off after {len(messages)} messages ({type(exc).__name__})"
    messages.sort(key=lambda m: m.log_time_ns)
    return LogContents(path, messages, metadata, complete=problem is None, problem=problem)


def read_log(path: str | Path) -> LogContents:
    """The whole of a log: through its index when it was finalized, else record by record.

    UserError if the file is missing or is not MCAP at all.
    """
    path = Path(path)
    with _open(path) as f:
        head = f.read(len(MAGIC))
    if head != MAGIC:
        raise UserError(f"{path} is not an MCAP file (it does not start with MCAP's magic bytes)")
    try:
        messages = list(read_messages(path))
        metadata = read_metadata(path)
        return LogContents(path, messages, metadata, complete=True)
    except UserError:
        contents = _stream(path)
        if contents.complete:  # read whole record by record, but its index was unusable
            contents.complete, contents.problem = False, "its index or summary is unreadable"
        return contents
