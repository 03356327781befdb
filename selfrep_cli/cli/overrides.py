"""From a command's given options and extra words to Hydra overrides: pure (it reads the
filesystem only to refuse an --out that would overwrite something, and makes that
directory), so every rule is tested without running a job."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from selfrep_cli.cli.commands import Command
from selfrep_cli.cli.hydra_bridge import quote_value
from selfrep_cli.errors import UserError

CFG_CHOICES = ("job", "hydra", "all")


def out_override(out: Path | None, multirun: bool) -> list[str]:
    """Refuse an --out that would overwrite something, before Hydra creates anything."""
    if out is None:
        return []
    if out.exists() and not out.is_dir():
        raise UserError(f"--out {out} is an existing file; give a new directory")
    if out.is_dir() and any(out.iterdir()):
        raise UserError(f"--out {out} already holds files; give a new or empty directory")
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise UserError(f"--out {out} cannot be created: {exc.strerror}") from None
    key = "hydra.sweep.dir" if multirun else "hydra.run.dir"
    return [f"{key}={quote_value(str(out))}"]


def option_override(key: str, value: object) -> str:
    """A given option as an override: a path resolved and quoted, a flag as `true`."""
    if isinstance(value, Path):
        value = quote_value(str(value.resolve()))
    elif value is True:
        value = "true"
    return f"{key}={value}"


def overrides_for(command: Command, values: dict[str, Any], extra: list[str]) -> list[str]:
    """The overrides a command line asks for: the extra words (through the command's
    `prepare`), --out, each option's key and --seed; --cfg and -m checked."""
    multirun, cfg = values.get("multirun", False), values.get("cfg")
    if cfg is not None and cfg not in CFG_CHOICES:
        raise UserError(f"--cfg must be one of {', '.join(CFG_CHOICES)}, got {cfg!r}")
    if cfg is not None and multirun:
        raise UserError("--cfg prints one composed config; drop -m/--multirun")
    overrides = command.prepare(values, extra) if command.prepare else list(extra)
    if values.get("resume") is not None:  # a resumed run keeps its own overrides, and only them
        return overrides
    overrides += out_override(values.get("out"), multirun)
    for option in command.options:
        value = values.get(option.name)
        if option.key is not None and value is not None and value is not False:
            overrides.append(option_override(option.key, value))
    seed = values.get("seed")
    if seed is not None:
        if any(o.lstrip("+~").startswith(f"{command.seed_key}=") for o in overrides):
            raise UserError(f"--seed and {command.seed_key}= both set the seed; give one of them")
        overrides.append(f"{command.seed_key}={seed}")
    return overrides


def job_of(command: Command, values: dict[str, Any]) -> tuple[str, str]:
    """The config and job a command line runs: the command's, or a flagged variant's."""
    config, job = command.config, command.job
    for flag, variant in (command.variants or {}).items():
        if values.get(flag):
            config, job = variant
    return config, job
