"""How long a command takes to start: from the process's start to its first physics step.

The command is the evolution issue's replay, `selfrep manoeuvre --modules 6 --genome G
camera_rate_hz=0`, of a genome saved by a first run. A wrapper around the console entry
point notes the wall clock when pybullet's `stepSimulation` is first called; the parent
notes it just before starting the process. Beside it, the floor every command pays: a
process that only imports numpy and pybullet. The fastest of `REPEATS` counts for each.
"""

from __future__ import annotations

import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

REPEATS = 5
GOAL_S = 1.0  # the evolution issue's start-up goal

_WRAPPER = """
import sys, time
import pybullet
step = pybullet.stepSimulation
def first(*args, **kwargs):
    if not getattr(first, "seen", False):
        first.seen = True
        sys.stderr.write(f"FIRST_STEP {time.time()!r}\\n")
    return step(*args, **kwargs)
pybullet.stepSimulation = first
from selfrep_cli.cli.app import main
sys.exit(main(sys.argv[1:]))
"""


def _first_step_s(args: list[str]) -> float:
    began = time.time()
    done = subprocess.run(
        [sys.executable, "-c", _WRAPPER, *args], capture_output=True, text=True, check=True
    )
    line = next(x for x in done.stderr.splitlines() if x.startswith("FIRST_STEP "))
    return float(line.split()[1]) - began


def _bare_import_s() -> float:
    began = time.perf_counter()
    subprocess.run(
        [sys.executable, "-c", "import numpy, pybullet"], capture_output=True, check=True
    )
    return time.perf_counter() - began


def run() -> list[dict[str, Any]]:
    with tempfile.TemporaryDirectory(prefix="selfrep-startup-") as tmp:
        first = Path(tmp) / "first"
        replay = ["manoeuvre", "--modules", "6", "camera_rate_hz=0", "--iterations", "100"]
        subprocess.run(
            [sys.executable, "-m", "selfrep_cli.cli.app", *replay, "--out", str(first)],
            capture_output=True,
            check=True,
        )
        genome = str(first / "genome.json")
        startup = min(
            _first_step_s([*replay, "--genome", genome, "--out", str(Path(tmp) / f"r{k}")])
            for k in range(REPEATS)
        )
    floor = min(_bare_import_s() for _ in range(REPEATS))
    return [
        {
            "name": "startup_to_first_physics_step",
            "figures": {"first_step_s": startup, "import_numpy_pybullet_s": floor},
            "ratio_name": "seconds from the command to its first physics step / the 1 s goal",
            "ratio": startup / GOAL_S,
        }
    ]
