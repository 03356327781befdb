"""A pycma strategy's state as data (arrays and numbers), and the strategy rebuilt from it.

A pickle would run whatever code a file names, so a checkpoint from someone else's run
directory could execute on `--resume`. Instead, every attribute of the strategy's objects
that is plain data (numbers, strings, ranges, arrays, and lists, tuples and dicts of them) is
written out, by its path from the strategy; what is not data (functions, the logger) is
left to a strategy built afresh with the same settings, onto which the data is laid back.
An object that only a running strategy has made (pycma creates some on the way) is made
empty of its class and filled, and only classes of pycma's own modules are made so.

pycma shares arrays between its objects (the sampler's covariance is the strategy's, its
diagonal a view into it) and updates them in place, so sharing is state too: each array
that owns its memory is written once, and every attribute that is it or a view into it
is written as that, and read back as a view into the same array.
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


class _Arrays:
    """The arrays of one snapshot, each owner of memory written once under the path it was
    first met at; `roots` keeps them alive while their ids are the memo's keys."""

    def __init__(self, arrays: dict[str, np.ndarray]) -> None:
        self.arrays, self.keys, self.roots = arrays, {}, []

    def encode(self, value: np.ndarray, key: str) -> dict[str, Any]:
        root = value
        while isinstance(root.base, np.ndarray):
            root = root.base
        if not (root.flags.c_contiguous or root.flags.f_contiguous):
            root = value = np.array(value)  # memory we cannot see the start of: a copy
        if id(root) not in self.keys:
            self.keys[id(root)] = key
            self.roots.append(root)
            self.arrays[key] = root
        root_key = self.keys[id(root)]
        if value is root:
            return {"array": root_key}
        return {
            "view": root_key,
            "offset": value.__array_interface__["data"][0] - root.__array_interface__["data"][0],
            "shape": list(value.shape),
            "strides": list(value.strides),
            "dtype": value.dtype.str,
            "writeable": bool(value.flags.writeable),
        }


def _view(record: dict[str, Any], arrays: dict[str, np.ndarray]) -> np.ndarray:
    root = arrays[record["view"]]
    view = np.ndarray(
        tuple(record["shape"]),
        np.dtype(record["dtype"]),
        buffer=root,
        offset=int(record["offset"]),
        strides=tuple(record["strides"]),
    )
    view.flags.writeable = bool(record["writeable"]) and root.flags.writeable
    return view


def _encode(value: Any, arrays: _Arrays, key: str) -> Any:
    if isinstance(value, np.ndarray):
        if value.dtype == object:
            raise NotData(key)
        return arrays.encode(value, key)
    if isinstance(value, np.generic):
        return {"scalar": value.item(), "dtype": str(value.dtype)}
    if isinstance(value, float) and not math.isfinite(value):
        return {"float": repr(value)}
    if isinstance(value, _PLAIN):
        return value
    if type(value) is range:  # pycma keeps which candidates were mirrors as one
        return {"range": [value.start, value.stop, value.step]}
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
    if "view" in value:
        return _view(value, arrays)
    if "scalar" in value:
        return np.dtype(value["dtype"]).type(value["scalar"])
    if "float" in value:
        return float(value["float"])
    if "range" in value:
        return range(*value["range"])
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
    memo = _Arrays(arrays)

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
                data[name] = _encode(value, memo, f"{where}.{name}")
        if isinstance(obj, dict):  # pycma's archives are dicts with attributes
            with contextlib.suppress(NotData):
                record["items"] = _encode(dict(obj), memo, f"{where}[items]")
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
