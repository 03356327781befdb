"""MCAP logs: writing a run's channels and metadata, and reading them back."""

from selfrep_cli.record.reader import LogMessage, read_messages, read_metadata, topic_counts
from selfrep_cli.record.writer import RunLog

__all__ = ["LogMessage", "RunLog", "read_messages", "read_metadata", "topic_counts"]
