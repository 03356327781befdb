"""Between a composed config and a room's settings: mirror a settings dataclass as a
structured config, build it back from a config node, and refuse numbers no check can see.
"""

from __future__ import annotations

import dataclasses
import math
import typing
from dataclasses import field
from typing import Any, TypeVar

from omegaconf import DictConfig, OmegaConf

from selfrep_cli.errors import UserError

T = TypeVar("T")
MAX_SEED = 2**32 - 1


def schema_of(
    room: type,
    name: str,
    exclude: tuple[str, ...] = (),
    nested: dict[str, type] | None = None,
    more: tuple[tuple[str, Any, Any], ...] = (),
    module: str = "selfrep_cli.config.schema",
) -> type:
    """A structured-config dataclass with the fields, types and defaults of a room's own
    dataclass, so that a default lives in one place and cannot drift between the room and
    the config. Tuples become lists (what YAML and OmegaConf hold); `nested` gives the
    schema of a field that holds a room's dataclass (or a tuple of them); `more` adds
    fields the room does not have, as (name, type, default), a config class as default
    making a nested node; `exclude` leaves fields out.
    """
    hints = typing.get_type_hints(room)
    nested = nested or {}
    fields: list[tuple[str, Any, Any]] = []
    for f in dataclasses.fields(room):
        if f.name in exclude:
            continue
        kind = hints[f.name]
        args = typing.get_args(kind)
        if f.name in nested:
            inner = nested[f.name]
            if typing.get_origin(kind) is tuple:
                items = [inner(**dataclasses.asdict(v)) for v in _default(f)]
                fields.append((f.name, list[inner], field(default_factory=lambda v=items: v)))
            else:
                fields.append((f.name, inner, field(default_factory=inner)))
        elif typing.get_origin(kind) is tuple or (
            args and any(typing.get_origin(a) is tuple for a in args)
        ):
            items = _default(f)
            inner_type = next(
                typing.get_args(a)[0] for a in (kind, *args) if typing.get_origin(a) is tuple
            )
            list_type = list[inner_type] if items is not None else list[inner_type] | None
            fields.append(
                (
                    f.name,
                    list_type,
                    field(default_factory=lambda v=items: None if v is None else list(v)),
                )
            )
        else:
            fields.append((f.name, kind, field(default=_default(f))))
    for key, kind, default in more:
        made_by = default if isinstance(default, type) else None  # a nested config node
        fields.append(
            (key, kind, field(default_factory=made_by) if made_by else field(default=default))
        )
    made = dataclasses.make_dataclass(name, fields)
    # Importable by name, so that pickling a config (parallel launchers do) finds this very
    # class again in the worker instead of a copy of it.
    made.__module__ = module
    return made


def _default(f: dataclasses.Field) -> Any:
    if f.default_factory is not dataclasses.MISSING:
        return f.default_factory()
    return f.default


def from_config(cls: type[T], node: DictConfig, **given: Any) -> T:
    """Build a room's dataclass from the config node that mirrors it.

    Keys the dataclass does not have (a signal's `name`, `dt`) are ignored; lists become
    tuples, as the frozen dataclasses hold them; `given` sets fields the node does not
    hold (the command's options). One place instead of a hand-copied field list per job.
    """
    names = {f.name for f in dataclasses.fields(cls)}
    values = OmegaConf.to_container(node, resolve=True)
    kwargs = {k: tuple(v) if isinstance(v, list) else v for k, v in values.items() if k in names}
    return cls(**{**kwargs, **given})


def validated(cls: type[T], node: DictConfig) -> T:
    """`from_config`, then the settings' own `validate()` (one that needs nothing else)."""
    settings = from_config(cls, node)
    settings.validate()  # type: ignore[attr-defined]
    return settings


def require_valid_numbers(cfg: DictConfig, prefix: str = "") -> None:
    """Refuse NaN or infinite numbers anywhere in a config, and seeds numpy cannot take,
    naming the key.

    Every range check compares, and a comparison with NaN is always false, so without
    this a NaN would slip through all of them.
    """
    for key, value in cfg.items():
        name = f"{prefix}{key}"
        if isinstance(value, DictConfig):
            require_valid_numbers(value, name + ".")
        elif isinstance(value, float) and not math.isfinite(value):
            raise UserError(f"{name} must be a finite number, got {value}")
        elif key == "seed" and isinstance(value, int) and not 0 <= value <= MAX_SEED:
            raise UserError(f"{name} must be 0 to {MAX_SEED}, got {value}")
