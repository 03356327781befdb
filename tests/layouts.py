"""What a shipped Foxglove layout names, for the tests that check it against a real log."""

from __future__ import annotations

import json
from pathlib import Path

from selfrep_cli.record import read_messages, topic_counts

ROOT = Path(__file__).resolve().parents[1]
TOPIC_KEYS = ("imageTopic", "calibrationTopic", "topicToRender")


def named(layout: object) -> tuple[set[str], set[str]]:
    """The topics a layout names, and the message paths its plots read."""
    topics: set[str] = set()
    paths: set[str] = set()

    def walk(node: object) -> None:
        if isinstance(node, dict):
            for key, value in node.items():
                if key == "topics" and isinstance(value, dict):
                    topics.update(value)
                elif key in TOPIC_KEYS and isinstance(value, str):
                    topics.add(value)
                elif key == "value" and isinstance(value, str) and value.startswith("/"):
                    paths.add(value)
                walk(value)
        elif isinstance(node, list):
            for item in node:
                walk(item)

    walk(layout)
    return topics, paths


def check_layout(command: str, log: Path) -> None:
    """Every topic the layout names is in the log, with messages; every plotted field is a
    field of that topic's messages."""
    layout = json.loads((ROOT / "foxglove" / f"{command}.json").read_text())
    topics, paths = named(layout)
    counts = topic_counts(log)
    missing = {t for t in topics if not counts.get(t)}
    assert not missing, f"{command} layout names topics its log lacks: {missing}"
    for path in paths:
        topic = max((t for t in counts if path.startswith(t + ".")), key=len, default=None)
        assert topic is not None, f"{command} layout plots {path}, from no topic of its log"
        field = path[len(topic) + 1 :].split("[")[0]
        message = next(read_messages(log, [topic])).data
        assert field in message, f"{command} layout plots {path}; {topic} has {sorted(message)}"
