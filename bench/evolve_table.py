"""A table of evolve runs, one row each, from their summaries: what each run came to.

    .venv/bin/python -m bench.evolve_table RUN [RUN ...]

Each RUN is an evolve run directory (or a folder of them, a sweep). A row: the behaviour
and seed, the goal's figure (a walk's distance ratio to its start, a turn's degrees per 100
iterations and its centre of mass's travel), whether the goal was met, which CMA-ES run
found the best (`strategy.runs`), how many starts the run explored from, and the wall
seconds of its evolution. Printed as a Markdown table: what docs/experiments.md quotes,
with the command that made it.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

from omegaconf import OmegaConf

from bench.colony_table import runs_in

COLUMNS = ("behaviour", "seed", "ratio_or_turn", "travel_m", "met", "found_by", "starts", "wall_s")


def row(run: Path) -> dict[str, str]:
    summary = json.loads((run / "summary.json").read_text())
    goal, strategy = summary["goal"], summary["strategy"]
    runs = strategy["runs"]
    found = runs[strategy["best_found_by_run"]]
    turning = "turn_per_100_iterations_deg" in goal
    figure = goal["turn_per_100_iterations_deg"] if turning else goal["distance_ratio"]
    travel = goal.get("centre_of_mass_travel_per_100_iterations_m")
    return {
        "behaviour": summary["behaviour"],
        "seed": str(OmegaConf.load(run / ".hydra" / "config.yaml").seed),
        "ratio_or_turn": f"{figure:.2f}",
        "travel_m": "–" if travel is None else f"{travel:.3f}",
        "met": "yes" if goal["met"] else "no",
        "found_by": f"{found['why']} (generation {found['first_generation']}+)",
        "starts": str(1 + sum(r["why"] == "a fresh start" for r in runs)),
        "wall_s": f"{summary['timing']['evolution_s']:.0f}",
    }


def main(argv: list[str]) -> int:
    runs = runs_in([Path(a) for a in argv])
    if not runs:
        print("no evolve run (a directory with summary.json) in " + " ".join(argv), file=sys.stderr)
        return 2
    try:
        rows = [row(r) for r in runs]
    except (KeyError, OSError, json.JSONDecodeError) as exc:
        print(f"not an evolve summary: {exc}", file=sys.stderr)
        return 2
    print("| " + " | ".join(COLUMNS) + " |")
    print("|" + "---|" * len(COLUMNS))
    for r in rows:
        print("| " + " | ".join(r[c] for c in COLUMNS) + " |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
