"""A pycma strategy's state as data (arrays and numbers), and the strategy rebuilt from it.

A pickle would run whatever code a file names, so a checkpoint from someone else's run
directory could execute on `--resume`. Instead, every attribute of the strategy's objects
that is plain data (numbers, strings, arrays, and lists, tuples and dicts of them) is
written out, by its path from the strategy; what is not data (functions, the logger) is
left to a strategy built afresh with the same settings, onto which the data is laid back.
An object that only a running strategy has made (pycma creates some on the way) is made
empty of its class and filled, and only classes of pycma's own modules are made so.
"""

from __future__ import annotations

import contextlib
import importlib
import math
from typing import Any

import numpy as np

_PLAIN = (bool, int, float, str, type(None))
_MODULES = ("cma.",)  # the only classes a state may ask to be made


class NotData(Exception):
    """A value that is not plain data (it stays with the freshly built strategy)."""


def _encode(value: Any, arrays: dict[str, np.ndarray], key: str) -> Any:
    if isinstance(value, np.ndarray):
        if value.dtype == object:
            raise NotData(key)
        arrays[key] = value
        return {"array": key}
    if isinstance(value, np.generic):
        return {"scalar": value.item(), "dtype": str(value.dtype)}
    if isinstance(value, float) and not math.isfinite(value):
        return {"float": repr(value)}
    if isinstance(value, _PLAIN):
        return value
    if type(value) in (list, tuple):
        items = [_encode(v, arrays, f"{key}[{i}]") for i, v in enumerate(value)]
        return {type(value).__name__: items}
    if type(value) is dict and all(isinstance(k, str) for k in value):
        return {"dict": {k: _encode(v, arrays, f"{key}.{k}") for k, v in value.items()}}
    raise NotData(key)


def _decode(value: Any, arrays: dict[str, np.ndarray]) -> Any:
    if not isinstance(value, dict):
        return value
    if "array" in value:
        return arrays[value["array"]]
    if "scalar" in value:
        return np.dtype(value["dtype"]).type(value["scalar"])
    if "float" in value:
        return float(value["float"])
    if "list" in value:
        return [_decode(v, arrays) for v in value["list"]]
    if "tuple" in value:
        return tuple(_decode(v, arrays) for v in value["tuple"])
    return {k: _decode(v, arrays) for k, v in value["dict"].items()}


def _is_state_object(value: Any) -> bool:
    module = type(value).__module__
    return hasattr(value, "__dict__") and module.startswith(_MODULES) and "logger" not in module


def snapshot(root: Any, arrays: dict[str, np.ndarray], path: str = "es") -> dict[str, Any]:
    """Every data attribute of `root` and of the pycma objects it holds, by path."""
    seen: set[int] = set()

    def walk(obj: Any, where: str) -> dict[str, Any]:
        seen.add(id(obj))
        record: dict[str, Any] = {"class": f"{type(obj).__module__}:{type(obj).__qualname__}"}
        data, children = {}, {}
        for name, value in vars(obj).items():
            if _is_state_object(value):
                if id(value) not in seen:
                    children[name] = walk(value, f"{where}.{name}")
                continue
            with contextlib.suppress(NotData):
                data[name] = _encode(value, arrays, f"{where}.{name}")
        if isinstance(obj, dict):  # pycma's archives are dicts with attributes
            with contextlib.suppress(NotData):
                record["items"] = _encode(dict(obj), arrays, f"{where}[items]")
        record["data"], record["children"] = data, children
        return record

    return walk(root, path)


def _made_empty(class_path: str) -> Any:
    module, _, name = class_path.partition(":")
    if not module.startswith(_MODULES):
        raise ValueError(f"a strategy's state may not ask for a {class_path}")
    cls: Any = importlib.import_module(module)
    for part in name.split("."):
        cls = getattr(cls, part)
    return cls.__new__(cls)


def restore(root: Any, record: dict[str, Any], arrays: dict[str, np.ndarray]) -> None:
    """Lay the recorded data back onto a freshly built strategy (`root`), in place."""
    for name, value in record["data"].items():
        setattr(root, name, _decode(value, arrays))
    if "items" in record and isinstance(root, dict):
        root.clear()
        root.update(_decode(record["items"], arrays))
    for name, child in record["children"].items():
        current = getattr(root, name, None)
        expected = child["class"]
        if current is None or f"{type(current).__module__}:{type(current).__qualname__}" != (
            expected
        ):
            current = _made_empty(expected)
            setattr(root, name, current)
        restore(current, child, arrays)
