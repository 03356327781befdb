"""The Foxglove layouts that ship in `foxglove/`, made with foxglove-sdk's layout API.

One topic scheme serves every command (`/organism/<name>/…`, `/camera/<name>/image` and
`…/calibration`, `/scene`, `/tf`, `/events`), so a layout names the first organism, `o1`:

- `foxglove/manoeuvre.json`: the 3D scene following o1's head, o1's camera with its
  calibration, o1's joint angles against their targets, and the event log;
- `foxglove/replicate.json`: the same for the first organism, its camera's truth image
  beside the picture, its heading, and the snapshots' verdicts.

`python -m selfrep_cli.record.layouts` writes them; tests/test_layouts.py checks that the
files are what this module makes and that every topic they name is in that command's log.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import foxglove.layouts as fl

from selfrep_cli.record.camera import camera_topics, truth_topic
from selfrep_cli.record.events import EVENTS_TOPIC
from selfrep_cli.record.scene import SCENE_TOPIC

FIRST = "o1"
SERVOS_SHOWN = 3  # a 4-module body's servos; a longer body's further servos can be added


def _scene(name: str) -> fl.ThreeDeePanel:
    topics = {
        SCENE_TOPIC: fl.BaseRendererSceneUpdateTopicSettings(visible=True),
        camera_topics(name)[0]: fl.BaseRendererImageTopicSettings(visible=True),
    }
    config = fl.ThreeDeeConfig(follow_tf=f"{name}/module0", follow_mode="follow-position")
    config.topics = topics  # type: ignore[assignment]
    return fl.ThreeDeePanel(title="3D: bodies and spare modules", config=config)


def _camera(name: str) -> fl.ImagePanel:
    image, calibration = camera_topics(name)
    mode = fl.ImageModeConfig(image_topic=image, calibration_topic=calibration)
    return fl.ImagePanel(title=f"{name}'s head camera", config=fl.ImageConfig(image_mode=mode))


def _truth(name: str) -> fl.ImagePanel:
    mode = fl.ImageModeConfig(
        image_topic=truth_topic(name), calibration_topic=camera_topics(name)[1]
    )
    title = f"{name}'s camera, truth: spare white, organism grey"
    return fl.ImagePanel(title=title, config=fl.ImageConfig(image_mode=mode))


def _joints(name: str) -> fl.PlotPanel:
    topic = f"/organism/{name}/joints"
    paths = [
        fl.PlotSeries(value=f"{topic}.{field}[{k}]", label=f"servo {k} {field}")
        for k in range(SERVOS_SHOWN)
        for field in ("angle", "target")
    ]
    return fl.PlotPanel(title=f"{name}'s joints (rad)", config=fl.PlotConfig(paths=paths))


def _events() -> fl.LogPanel:
    return fl.LogPanel(title="events", config=fl.LogConfig(topic_to_render=EVENTS_TOPIC))


def _split(direction: str, *contents, proportions=None) -> fl.SplitContainer:
    proportions = proportions or [1] * len(contents)
    items = [
        fl.SplitItem(proportion=p, content=c) for p, c in zip(proportions, contents, strict=True)
    ]
    return fl.SplitContainer(direction=direction, items=items)


def manoeuvre_layout() -> fl.Layout:
    right = _split("column", _camera(FIRST), _joints(FIRST), _events(), proportions=[2, 2, 1])
    return fl.Layout(content=_split("row", _scene(FIRST), right, proportions=[3, 2]))


def replicate_layout() -> fl.Layout:
    headings = fl.PlotPanel(
        title=f"{FIRST}'s heading (rad)",
        config=fl.PlotConfig(paths=[fl.PlotSeries(value=f"/organism/{FIRST}/pose.heading")]),
    )
    verdicts = fl.PlotPanel(
        title="snapshots: module seen (1) and in view (1)",
        config=fl.PlotConfig(
            paths=[
                fl.PlotSeries(value="/vision/snapshot.seen", label="seen"),
                fl.PlotSeries(value="/vision/snapshot.truth_in_view", label="in view"),
            ]
        ),
    )
    cameras = _split("row", _camera(FIRST), _truth(FIRST))
    right = _split("column", cameras, _joints(FIRST), _split("row", headings, verdicts), _events())
    return fl.Layout(content=_split("row", _scene(FIRST), right, proportions=[3, 2]))


LAYOUTS = {"manoeuvre": manoeuvre_layout, "replicate": replicate_layout}


def layout_json(command: str) -> str:
    return json.dumps(json.loads(LAYOUTS[command]().to_json()), indent=2) + "\n"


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
