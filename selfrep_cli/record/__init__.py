"""MCAP logs: writing a run's channels and metadata, and reading them back."""

from selfrep_cli.record.reader import (
    LogContents,
    LogMessage,
    read_log,
    read_messages,
    read_metadata,
    topic_counts,
)
from selfrep_cli.record.writer import RunLog

__all__ = [
    "LogContents",
    "LogMessage",
    "RunLog",
    "read_log",
    "read_messages",
    "read_metadata",
    "topic_counts",
]
