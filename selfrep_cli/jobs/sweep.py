"""A Hydra callback that gathers a sweep's runs into one table and one figure.

When `selfrep manoeuvre -m modules=3,4,5,6` ends, every job's summary.json is read back
and the sweep directory gets `sweep.csv`, `sweep.md` and `figures/sweep.png`: distance and
turn per 100 iterations against the swept value, with the thesis's numbers where it has
them (the §5.4 question: how does distance grow with length?).
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from hydra.experimental.callback import Callback
from omegaconf import DictConfig, OmegaConf

from selfrep_cli.terminal import console

COLUMNS = {
    "displacement_per_100_iterations_m": "displacement / 100 it (m)",
    "progress_per_100_iterations_m": "progress / 100 it (m)",
    "heading_change_per_100_iterations_deg": "turn / 100 it (deg)",
    "lateral_drift_m": "drift (m)",
    "straightness": "straightness",
}


def _overrides(job_dir: Path) -> str:
    """The job's command-line overrides as Hydra saved them: what this row varied."""
    saved = job_dir / ".hydra" / "overrides.yaml"
    if not saved.is_file():
        return ""
    return " ".join(OmegaConf.load(saved))


def sweep_table(sweep_dir: Path):
    import pandas as pd  # only when a sweep ends: every single run loads this callback

    rows: list[dict[str, Any]] = []
    for path in sorted(sweep_dir.glob("*/summary.json"), key=lambda p: int(p.parent.name)):
        s = json.loads(path.read_text())
        thesis = s.get("thesis") or {}
        row = {
            "job": int(path.parent.name),
            "overrides": _overrides(path.parent),
            "behaviour": s["behaviour"],
            "modules": s["modules"],
            "friction": s["friction_model"],
            **{label: s["metrics"][key] for key, label in COLUMNS.items()},
            "thesis": thesis.get("value"),
            "thesis metric": COLUMNS.get(thesis.get("metric", ""), ""),
        }
        rows.append(row)
    return pd.DataFrame(rows)


def _x_axis(table):
    """The x axis that tells the rows apart: one varied summary column if it alone does,
    else what differs between the rows' overrides (e.g. behaviour and pulse_servo)."""
    varied = [c for c in ("modules", "behaviour", "friction") if table[c].nunique() > 1]
    if len(varied) == 1 and table[varied[0]].nunique() == len(table):
        return varied[0], table[varied[0]]
    tokens = [row.split() for row in table["overrides"]]
    common = set.intersection(*(set(t) for t in tokens)) if tokens else set()
    labels = [" ".join(t for t in row if t not in common) or "—" for row in tokens]
    import pandas as pd

    return "varied", pd.Series(labels, index=table.index)


class ManoeuvreSweepSummary(Callback):
    def on_multirun_end(self, config: DictConfig, **kwargs: Any) -> None:
        sweep_dir = Path(config.hydra.sweep.dir)
        table = sweep_table(sweep_dir)
        if table.empty:
            return
        table.to_csv(sweep_dir / "sweep.csv", index=False)
        (sweep_dir / "sweep.md").write_text(table.to_markdown(index=False, floatfmt=".3f") + "\n")
        (sweep_dir / "figures").mkdir(exist_ok=True)
        from selfrep_cli.analysis.figures import plot_sweep

        by, x = _x_axis(table)
        plot_sweep(table.assign(**{by: x}), by, sweep_dir / "figures" / "sweep.png")
        console.print(table.to_string(index=False, float_format=lambda v: f"{v:.3f}"))
        console.print(f"sweep table: {sweep_dir / 'sweep.md'}")
