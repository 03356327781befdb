"""The measurements behind `selfrep evolve`'s defaults (docs/evolution.md): the same budget
(60 generations of 10) under single fitnesses and under the default explore-then-refine,
turns and walks, three seeds each. Writes bench/EVOLVE_CHOICE.md.

Not part of `make bench` (it measures evolution, not speed; about 20 minutes on two
cores): `.venv/bin/python -m bench.evolve_choice`.
"""

from __future__ import annotations

import json
import subprocess
import sys
import tempfile
from datetime import UTC, datetime
from pathlib import Path

from selfrep_cli.record.metadata import environment, git_revision

HERE = Path(__file__).resolve().parent
SEEDS = (0, 1, 2)
# (behaviour, label, overrides): 60 generations in every case.
CHOICES = (
    (
        "anticlockwise",
        "spin alone",
        ["fitness.kind=spin", "--generations", "60", "evolve.refine_generations=0"],
    ),
    (
        "anticlockwise",
        "pivot alone",
        ["fitness.kind=pivot", "--generations", "60", "evolve.refine_generations=0"],
    ),
    (
        "anticlockwise",
        "turn alone",
        ["fitness.kind=turn", "--generations", "60", "evolve.refine_generations=0"],
    ),
    ("anticlockwise", "default: turn, then pivot", []),
    (
        "forward",
        "signed alone",
        ["fitness.kind=signed", "--generations", "60", "evolve.refine_generations=0"],
    ),
    ("forward", "default: stride, then stride", []),
)


def run(behaviour: str, seed: int, overrides: list[str], out: Path) -> dict:
    command = [
        sys.executable,
        "-m",
        "selfrep_cli.cli.app",
        "evolve",
        "--behaviour",
        behaviour,
        "--seed",
        str(seed),
        "--out",
        str(out),
        *overrides,
    ]
    subprocess.run(command, check=True, capture_output=True)
    return json.loads((out / "summary.json").read_text())


def main() -> int:
    lines = [
        "# What chose `selfrep evolve`'s defaults",
        "",
        f"Written by `python -m bench.evolve_choice` on {datetime.now(UTC):%Y-%m-%d %H:%M} UTC, "
        f"revision {git_revision()}; " + ", ".join(f"{k} {v}" for k, v in environment().items()),
        "",
        "| behaviour | fitness | seed | goal met | turn (°/100 it) | centre of mass (m/100 it)"
        " | distance ratio | drift share | wall (s) |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    with tempfile.TemporaryDirectory() as tmp:
        for k, (behaviour, label, overrides) in enumerate(CHOICES):
            for seed in SEEDS:
                s = run(behaviour, seed, overrides, Path(tmp) / f"{k}-{seed}")
                g, t = s["goal"], s["timing"]
                wall = t["training_s"] + t["evolution_s"] + t["replay_s"] + t["writing_s"]
                cells = [
                    behaviour,
                    label,
                    str(seed),
                    "yes" if g["met"] else "no",
                    f"{g.get('turn_per_100_iterations_deg', float('nan')):.1f}",
                    f"{g.get('centre_of_mass_travel_per_100_iterations_m', float('nan')):.3f}",
                    f"{g.get('distance_ratio') or float('nan'):.2f}",
                    f"{g.get('drift_share', float('nan')):.3f}",
                    f"{wall:.0f}",
                ]
                lines.append("| " + " | ".join(cells) + " |")
                print(lines[-1], flush=True)
    (HERE / "EVOLVE_CHOICE.md").write_text("\n".join(lines) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
