"""Files a run writes beside its log: JSON that any tool reads."""

from __future__ import annotations

import hashlib
import json
import math
from pathlib import Path
from typing import Any


def _json_safe(value: Any) -> Any:
    """NaN and ±inf have no JSON spelling: write them as null."""
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {k: _json_safe(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_json_safe(v) for v in value]
    return value


def write_json(path: Path, data: Any) -> Path:
    path.write_text(json.dumps(_json_safe(data), indent=2, allow_nan=False) + "\n")
    return path


def write_summary(run_dir: Path, summary: dict[str, Any]) -> Path:
    """A run's summary.json, with the environment its numbers were measured in."""
    from selfrep_cli.record.metadata import environment

    return write_json(run_dir / "summary.json", {**summary, "environment": environment()})


def with_real_time(phases: dict[str, float], simulated_s: float) -> dict[str, float | None]:
    """A job's wall time per phase, the simulated time, and the real-time factor of its
    `simulation_s` phase."""
    wall = phases.get("simulation_s")
    return {
        **phases,
        "simulated_s": simulated_s,
        "real_time_factor": simulated_s / wall if wall else None,
    }


def write_genomes(run_dir: Path, organisms: dict[str, Any]) -> dict[str, str]:
    """Per organism: the genome it carries (the library of networks it builds its brains
    from) as `organisms/<name>/genome.json`, and those sub-networks under `subnets/`;
    returns each genome file's SHA-256, so that the copies fission made can be compared
    byte for byte."""
    digests = {}
    for name, organism in organisms.items():
        library = organism.mind.library
        folder = run_dir / "organisms" / name
        (folder / "subnets").mkdir(parents=True, exist_ok=True)
        genome_file = folder / "genome.json"
        genome_file.write_text(json.dumps(library.to_dict(), indent=1) + "\n")
        for subnet, genome in sorted(library.genomes.items()):
            genome.save(folder / "subnets" / f"{subnet}.json")
        digests[name] = hashlib.sha256(genome_file.read_bytes()).hexdigest()
    return digests
