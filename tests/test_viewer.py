"""What a viewer opens: the shipped layout files in the format "Import from file…" reads,
and every JSON channel's schema in the subset its parser accepts (Lichtblick's
`parseJsonSchema`: a channel whose schema it cannot read is dropped whole, silently)."""

from __future__ import annotations

import dataclasses
import inspect
import json
import types
import typing

import pytest

from selfrep_cli.record import channels
from selfrep_cli.record.channels import from_message, json_schema, to_message
from selfrep_cli.record.layouts import LAYOUTS

SCALARS = {"boolean", "number", "integer", "string"}
CHANNELS = [
    cls
    for _, cls in inspect.getmembers(channels, inspect.isclass)
    if dataclasses.is_dataclass(cls) and cls.__module__ == channels.__name__
]


def _readable(schema: dict, where: str) -> None:
    """The viewer's rules: one type per property, from its list; arrays of scalars or
    objects; a string's only encoding base64; objects recursively."""
    kind = schema.get("type")
    assert isinstance(kind, str), f"{where}: type {kind!r} (a type array drops the channel)"
    assert kind in SCALARS | {"object", "array"}, f"{where}: type {kind!r}"
    if kind == "string":
        assert schema.get("contentEncoding", "base64") == "base64", where
    if kind == "array":
        items = schema.get("items", {})
        assert items.get("type") in SCALARS | {"object"}, f"{where}: items {items}"
        _readable(items, where + "[]")
    if kind == "object":
        for name, sub in schema.get("properties", {}).items():
            _readable(sub, f"{where}.{name}")


def test_there_are_channels_to_check():
    assert len(CHANNELS) >= 15 and channels.VisionSnapshot in CHANNELS


@pytest.mark.parametrize("cls", CHANNELS, ids=lambda c: c.__name__)
def test_every_channel_schema_is_in_the_subset_a_viewer_parses(cls):
    schema = json_schema(cls)
    assert schema["type"] == "object"
    _readable(schema, cls.__name__)
    hints = typing.get_type_hints(cls)
    for f in dataclasses.fields(cls):
        optional = typing.get_origin(hints[f.name]) in (typing.Union, types.UnionType)
        has_default = (
            f.default is not dataclasses.MISSING or f.default_factory is not dataclasses.MISSING
        )
        assert not optional or has_default, f"{cls.__name__}.{f.name}: left out, it must default"


def test_a_missing_value_is_left_out_and_reads_back():
    snapshot = channels.VisionSnapshot("o1", seen=False, truth_in_view=True)
    message = to_message(snapshot)
    assert "bearing_deg" not in message and "posterior_module" not in message
    assert from_message(channels.VisionSnapshot, json.loads(json.dumps(message))) == snapshot


@pytest.mark.parametrize("command", sorted(LAYOUTS))
def test_the_layout_files_are_what_the_importer_takes(command):
    from layouts import ROOT, check_format

    layout = json.loads((ROOT / "foxglove" / f"{command}.json").read_text())
    check_format(layout)
    assert "version" not in layout and "content" not in layout  # not foxglove-sdk's wrapper
    if command == "train-cpg":  # no bodies: a training run logs no scene
        assert not any(panel.startswith("3D!") for panel in layout["configById"])
        return
    three_d = layout["configById"]["3D!scene"]
    assert three_d["topics"]["/scene"]["visible"] is True and three_d["followTf"] == "o1/module0"
    # Near enough that a 10 cm module is seen (the viewer's own 20 m made it a speck).
    assert three_d["cameraState"]["distance"] <= 2.0
