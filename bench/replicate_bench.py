"""A replication stage's real-time factor (camera on) beside the manoeuvre loop's, one run.

Both through the real commands, in this process: `selfrep replicate --stages 1` (the
3-module organism sees, homes on and docks the module ahead, its head camera at every
snapshot, 128 px) and `selfrep manoeuvre --modules 3` with the same forward genome and the
camera at 5 Hz. The sub-networks and the classifier are trained once first, so both
measure simulation alone (their summaries' `simulation_s`).
"""

from __future__ import annotations

import json
import tempfile
from pathlib import Path
from typing import Any

from selfrep_cli.cli.app import main


def _summary(run: Path) -> dict[str, Any]:
    return json.loads((run / "summary.json").read_text())


def run() -> list[dict[str, Any]]:
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        first = root / "first"
        assert main(["replicate", "--stages", "1", "--out", str(first)]) == 0
        subnets = first / "organisms" / "o1" / "subnets"
        again = root / "again"
        assert (
            main(
                [
                    "replicate",
                    "--stages",
                    "1",
                    "--out",
                    str(again),
                    "--genomes",
                    str(subnets),
                    "--classifier",
                    str(first / "classifier.json"),
                ]
            )
            == 0
        )
        walk = root / "manoeuvre"
        assert (
            main(
                [
                    "manoeuvre",
                    "--modules",
                    "3",
                    "--genome",
                    str(subnets / "forward-2.json"),
                    "--iterations",
                    "300",
                    "--out",
                    str(walk),
                ]
            )
            == 0
        )
        replicate, manoeuvre = _summary(again)["timing"], _summary(walk)["timing"]
    return [
        {
            "name": "replication_stage_1_camera_on",
            "figures": {
                "replicate_real_time_factor": replicate["real_time_factor"],
                "replicate_simulated_s": replicate["simulated_s"],
                "manoeuvre_3_modules_real_time_factor": manoeuvre["real_time_factor"],
            },
            "ratio_name": "replication stage / manoeuvre loop, real-time factor (stage goal ≥ 20×)",
            "ratio": replicate["real_time_factor"] / manoeuvre["real_time_factor"],
        }
    ]
