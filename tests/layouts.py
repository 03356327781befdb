"""What a shipped Foxglove layout names, and whether the viewer's importer takes it, for the
tests that check it against a real log."""

from __future__ import annotations

import json
import re
from pathlib import Path

from selfrep_cli.record import read_messages, topic_counts
from selfrep_cli.record.layouts import PANEL_TYPES, REQUIRED_KEYS

ROOT = Path(__file__).resolve().parents[1]
TOPIC_KEYS = ("imageTopic", "calibrationTopic", "topicToRender")
FILTER = re.compile(r"\{[^}]*\}")  # a message path's filter: /topic{field==value}.field


def leaves(node: object) -> list[str]:
    if isinstance(node, str):
        return [node]
    assert isinstance(node, dict) and set(node) >= {"first", "second", "direction"}, node
    assert node["direction"] in ("row", "column")
    return leaves(node["first"]) + leaves(node["second"])


def check_format(layout: dict) -> None:
    """What Foxglove's and Lichtblick's "Import from file…" validate (a missing key, a
    panel type it does not know, a plot series it would skip)."""
    missing = [k for k in REQUIRED_KEYS if k not in layout]
    assert not missing, f"an importer refuses a layout without {missing}"
    for key in ("configById", "globalVariables", "userNodes", "playbackConfig"):
        assert isinstance(layout[key], dict), key
    assert isinstance(layout["playbackConfig"].get("speed"), (int, float))
    panels = leaves(layout["layout"])
    assert sorted(panels) == sorted(layout["configById"]), "every panel placed, once"
    for panel in panels:
        assert panel.split("!")[0] in PANEL_TYPES, panel
        config = layout["configById"][panel]
        titles = {config.get(k) for k in ("foxglovePanelTitle", "lichtblickPanelTitle")}
        assert len(titles) == 1, f"{panel}: a title both viewers show, or none"
        for series in layout["configById"][panel].get("paths", []):
            assert series.get("enabled") is True, f"{panel}: a series without enabled is skipped"


def named(layout: dict) -> tuple[set[str], set[str]]:
    """The topics a layout names, and the message paths its plots and panels read."""
    topics: set[str] = set()
    paths: set[str] = set()
    for config in layout["configById"].values():
        topics.update(config.get("topics", {}))
        topics.update(v for k, v in config.get("imageMode", {}).items() if k in TOPIC_KEYS)
        if "topicToRender" in config:
            topics.add(config["topicToRender"])
        paths.update(s["value"] for s in config.get("paths", []))
        if "topicPath" in config:
            topics.add(FILTER.sub("", config["topicPath"]))
    return topics, {FILTER.sub("", p) for p in paths}


def check_layout(command: str, log: Path) -> None:
    """The layout file is one the importer takes; every topic it names is in the log, with
    messages; every plotted field is a field of that topic's messages."""
    layout = json.loads((ROOT / "foxglove" / f"{command}.json").read_text())
    check_format(layout)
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
