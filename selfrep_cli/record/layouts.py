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
  heading, and the chosen organism's snapshots: their verdicts, and the latest in full;
- `foxglove/train-cpg.json`: the training loss per epoch, and each servo's target wave
  against the trained network's free run.

Looked at once in Lichtblick's web app (built from its source, a replicate and a train-cpg
log opened in headless Chromium): every channel showed, none was dropped. What that look
changed: the 3D panel's camera starts 1.5 m from the chain (the viewer's 20 m made a
4-module chain a speck) over the world's floor grid, with frame labels small enough not to
cover it, and a panel's title goes under both viewers' keys
(Lichtblick reads `lichtblickPanelTitle`, Foxglove `foxglovePanelTitle`).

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
LOSS, TARGET, GENERATED = "/train/loss", "/cpg/target", "/cpg/generated"  # train-cpg's
# What the importer requires of a layout file, and the panel types these layouts use.
REQUIRED_KEYS = ("configById", "globalVariables", "userNodes", "playbackConfig", "layout")
PANEL_TYPES = ("3D", "Image", "Plot", "RosOut", "RawMessages")

Panels = dict[str, dict[str, Any]]


def _title(text: str) -> dict[str, str]:
    return {"foxglovePanelTitle": text, "lichtblickPanelTitle": text}


def _series(value: str, label: str) -> dict[str, Any]:
    return {"value": value, "label": label, "enabled": True, "timestampMethod": "receiveTime"}


def _scene(panels: Panels, name: str) -> str:
    panels["3D!scene"] = {
        "followTf": f"{name}/module0",
        "followMode": "follow-position",
        "topics": {SCENE_TOPIC: {"visible": True}},
        # A module is 10 cm long: looked at from 1.5 m, half up, a chain fills the panel.
        "cameraState": {
            "distance": 1.5,
            "perspective": True,
            "phi": 55,
            "thetaOffset": 45,
            "fovy": 45,
            "near": 0.01,
            "far": 5000,
            "target": [0, 0, 0],
            "targetOffset": [0, 0, 0],
            "targetOrientation": [0, 0, 0, 1],
        },
        # Frame labels at a tenth of the viewer's 0.2 m, which from 1.5 m hid the scene.
        "scene": {"transforms": {"labelSize": 0.02}},
        "layers": {
            "grid": {
                "frameId": "world",  # the floor, not the followed module's frame
                "layerId": "foxglove.Grid",
                "instanceId": "grid",
                "label": "Grid (10 cm)",
                "visible": True,
                "frameLocked": True,
                "size": 10,
                "divisions": 100,
            }
        },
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
        **_title(f"{name}'s joints (rad)"),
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
        **_title(f"{FIRST}'s heading (rad)"),
        "paths": [_series(f"/organism/{FIRST}/pose.heading", "heading")],
    }
    chosen = f"{SNAPSHOTS}{{organism==$organism}}"  # the organism the variable names
    panels["Plot!verdicts"] = {
        **_title("the chosen organism's snapshots: module seen (1), in view (1), lamps read"),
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


def train_cpg_layout() -> dict[str, Any]:
    panels: Panels = {}
    panels["Plot!loss"] = {
        **_title("training loss per epoch (scaled MSE)"),
        "paths": [_series(f"{LOSS}.train_mse", "train"), _series(f"{LOSS}.val_mse", "validation")],
        "showLegend": True,
    }
    panels["Plot!waves"] = {
        **_title("target wave against the network's free run (rad)"),
        "paths": [
            _series(f"{topic}.angles[{k}]", f"servo {k} {label}")
            for k in range(SERVOS_SHOWN - 1)  # the travelling wave's two servos
            for topic, label in ((TARGET, "target"), (GENERATED, "generated"))
        ],
        "showLegend": True,
    }
    panels["RawMessages!loss"] = {"topicPath": LOSS, "diffEnabled": False}
    right = _split("column", "Plot!waves", "RawMessages!loss", 70)
    return _layout(panels, _split("row", "Plot!loss", right, 45))


LAYOUTS = {
    "manoeuvre": manoeuvre_layout,
    "replicate": replicate_layout,
    "train-cpg": train_cpg_layout,
}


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
