"""Trained artefacts made once per configuration and kept on disk: the eye's classifier,
sub-networks, an evolved library. A run that needs one it has made before, under the same
settings, reads it back instead of training it again, and its summary says so.

The key is a hash of everything the artefact is made from (the settings as JSON, the seed,
and the versions of selfrep and of the package that makes it), so a changed setting makes
a new entry and nothing is ever reused silently across a difference. Entries live under
`runs/cache/<kind>-<key>/` (`cache_dir=` moves them, as does the SELFREP_CACHE environment
variable; `cache_dir=null` turns it off).
"""

from __future__ import annotations

import dataclasses
import enum
import hashlib
import json
import os
import shutil
import tempfile
from collections.abc import Callable
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path
from typing import Any, TypeVar

T = TypeVar("T")


def _version(package: str) -> str:
    try:
        return version(package)
    except PackageNotFoundError:
        return "not installed"


def _plain(value: Any) -> Any:
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return {f.name: _plain(getattr(value, f.name)) for f in dataclasses.fields(value)}
    if isinstance(value, enum.Enum):
        return value.value
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in sorted(value.items(), key=lambda kv: str(kv[0]))}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    return value


def cache_key(kind: str, inputs: Any, makers: tuple[str, ...] = ()) -> str:
    """A short hash of `inputs` and the versions of selfrep and of the `makers` packages."""
    payload = {
        "kind": kind,
        "inputs": _plain(inputs),
        "versions": {k: _version(k) for k in ("selfrep", *makers)},
    }
    text = json.dumps(payload, sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def cached(
    root: Path | None,
    kind: str,
    inputs: Any,
    make: Callable[[], T],
    save: Callable[[T, Path], None],
    load: Callable[[Path], T],
    makers: tuple[str, ...] = (),
) -> tuple[T, dict[str, str]]:
    """The artefact from the cache, or made (and then kept). Also where it came from:
    {"kind", "key", "entry", "source": "reused" | "made" | "made (no cache)"}."""
    if root is None:
        return make(), {"kind": kind, "source": "made (no cache)"}
    key = cache_key(kind, inputs, makers)
    entry = Path(root) / f"{kind}-{key}"
    report = {"kind": kind, "key": key, "entry": str(entry)}
    if (entry / "complete").is_file():
        return load(entry), {**report, "source": "reused"}
    artefact = make()
    entry.parent.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(prefix=f".{kind}-", dir=entry.parent))
    try:
        save(artefact, staging)
        (staging / "inputs.json").write_text(json.dumps(_plain(inputs), indent=1, default=str))
        (staging / "complete").write_text("")
        if entry.exists() and not (entry / "complete").is_file():
            shutil.rmtree(entry, ignore_errors=True)  # half-made by a run that stopped
        try:
            os.replace(staging, entry)
        except OSError:
            if not (entry / "complete").is_file():
                raise
            # a run beside this one made it first: the same inputs, the same artefact
    finally:
        if staging.exists():
            shutil.rmtree(staging, ignore_errors=True)
    return artefact, {**report, "source": "made"}
