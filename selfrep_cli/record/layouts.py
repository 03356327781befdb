"""The Foxglove layouts that ship in `foxglove/`, in the file format "Import from file…" reads.

That format (Foxglove Studio's, and Lichtblick's, its open-source fork) is a layout's saved
state: `configById` (each panel's config by its id, `<type>!<name>`), `globalVariables`,
`userNodes`, `playbackConfig` (with `speed`) and `layout`, a mosaic of splits
(`first`, `second`, `direction`, `splitPercentage`) whose leaves are panel ids. The panel
types are the viewer's: `3D`, `Image`, `Plot`, `RosOut` (the log panel) and `RawMessages`.
A plot series must say `enabled: true`, or the viewer skips it; a 3D or image panel draws a
scene topic only when that topic is `visible`, and over a picture only with a calibration.

One topic scheme serves every command (`/organism/<name>/…`, `/camera/<name>/image` and
`…/calibration`, `/scene`, `/tf`, `/events`), so a layout names the first organism, `o1`;
the snapshot panels read the organism in the global variable `organism` (set it in the
Variables panel to follow another):

- `foxglove/manoeuvre.json`: the 3D scene following o1's head, o1's camera with the scene
  drawn over it, o1's joint angles against their targets, and the event log;
- `foxglove/replicate.json`: the same, its camera's truth image beside the picture, its
  heading, and the chosen organism's snapshots: their verdicts, and the latest in full.

`python -m selfrep_cli.record.layouts` writes them; tests/test_layouts.py checks them against
the importer's required keys and panel types, and every topic they name against a real log.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any

from selfrep_cli.record.camera import camera_topics, truth_topic
from selfrep_cli.record.events import EVENTS_TOPIC
from selfrep_cli.record.scene import SCENE_TOPIC

FIRST = "o1"
SERVOS_SHOWN = 3  # a 4-module body's servos; a longer body's further servos can be added
SNAPSHOTS = "/vision/snapshot"
# What the importer requires of a layout file, and the panel types these layouts use.
REQUIRED_KEYS = ("configById", "globalVariables", "userNodes", "playbackConfig", "layout")
PANEL_TYPES = ("3D", "Image", "Plot", "RosOut", "RawMessages")

Panels = dict[str, dict[str, Any]]


def _series(value: str, label: str) -> dict[str, Any]:
    return {"value": value, "label": label, "enabled": True, "timestampMethod": "receiveTime"}


def _scene(panels: Panels, name: str) -> str:
    panels["3D!scene"] = {
        "followTf": f"{name}/module0",
        "followMode": "follow-position",
        "topics": {SCENE_TOPIC: {"visible": True}},
    }
    return "3D!scene"


def _camera(panels: Panels, name: str, truth: bool = False) -> str:
    image, calibration = camera_topics(name)
    key = "Image!truth" if truth else "Image!camera"
    panels[key] = {
        "imageMode": {
            "imageTopic": truth_topic(name) if truth else image,
            "calibrationTopic": calibration,
        },
        # The bodies drawn over the picture, where the calibration puts them.
        "topics": {SCENE_TOPIC: {"visible": not truth}},
    }
    return key


def _joints(panels: Panels, name: str) -> str:
    topic = f"/organism/{name}/joints"
    panels["Plot!joints"] = {
        "title": f"{name}'s joints (rad)",
        "paths": [
            _series(f"{topic}.{field}[{k}]", f"servo {k} {field}")
            for k in range(SERVOS_SHOWN)
            for field in ("angle", "target")
        ],
        "showLegend": True,
    }
    return "Plot!joints"


def _events(panels: Panels) -> str:
    panels["RosOut!events"] = {"topicToRender": EVENTS_TOPIC, "searchTerms": [], "minLogLevel": 1}
    return "RosOut!events"


def _split(direction: str, first: Any, second: Any, percent: float = 50) -> dict[str, Any]:
    return {"first": first, "second": second, "direction": direction, "splitPercentage": percent}


def _layout(panels: Panels, mosaic: Any) -> dict[str, Any]:
    return {
        "configById": panels,
        "globalVariables": {"organism": FIRST},
        "userNodes": {},
        "playbackConfig": {"speed": 1},
        "layout": mosaic,
    }


def manoeuvre_layout() -> dict[str, Any]:
    panels: Panels = {}
    right = _split(
        "column",
        _camera(panels, FIRST),
        _split("column", _joints(panels, FIRST), _events(panels), 66),
        40,
    )
    return _layout(panels, _split("row", _scene(panels, FIRST), right, 60))


def replicate_layout() -> dict[str, Any]:
    panels: Panels = {}
    panels["Plot!heading"] = {
        "title": f"{FIRST}'s heading (rad)",
        "paths": [_series(f"/organism/{FIRST}/pose.heading", "heading")],
    }
    chosen = f"{SNAPSHOTS}{{organism==$organism}}"  # the organism the variable names
    panels["Plot!verdicts"] = {
        "title": "$organism's snapshots: module seen (1), in view (1), lamps read",
        "paths": [
            _series(f"{chosen}.seen", "seen"),
            _series(f"{chosen}.truth_in_view", "in view"),
            _series(f"{chosen}.lit", "lamps read"),
        ],
        "showLegend": True,
    }
    panels["RawMessages!snapshot"] = {"topicPath": chosen, "diffEnabled": False}
    cameras = _split("row", _camera(panels, FIRST), _camera(panels, FIRST, truth=True))
    plots = _split("row", "Plot!heading", "Plot!verdicts")
    lower = _split("column", plots, _split("row", _events(panels), "RawMessages!snapshot"), 50)
    right = _split("column", cameras, _split("column", _joints(panels, FIRST), lower, 33), 35)
    return _layout(panels, _split("row", _scene(panels, FIRST), right, 55))


LAYOUTS = {"manoeuvre": manoeuvre_layout, "replicate": replicate_layout}


def layout_json(command: str) -> str:
    return json.dumps(LAYOUTS[command](), indent=2) + "\n"


def write_layouts(folder: Path) -> list[Path]:
    folder.mkdir(parents=True, exist_ok=True)
    written = []
    for command in LAYOUTS:
        path = folder / f"{command}.json"
        path.write_text(layout_json(command))
        written.append(path)
    return written


if __name__ == "__main__":
    root = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(__file__).resolve().parents[2]
    for path in write_layouts(root / "foxglove"):
        print(path)
