"""The comparison's outputs: the table (one row per network × dataset, rates and medians
over seeds), the per-run CSV, the figures, and the free-run traces in the log."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from selfrep_cli.analysis.figures import plot_compare_traces, plot_sustained_rates
from selfrep_cli.record import RunLog
from selfrep_cli.record.channels import CompareTrace
from selfrep_cli.terminal import console


def _median_iqr(values: pd.Series) -> str:
    v = pd.to_numeric(values, errors="coerce").dropna()
    if v.empty:
        return "—"
    q1, med, q3 = np.percentile(v, [25, 50, 75])
    return f"{med:.3g} [{q1:.3g}, {q3:.3g}]"


def comparison_table(runs: pd.DataFrame) -> pd.DataFrame:
    """Rates (share of seeds) and median [interquartile range] of each measure."""
    rows = []
    for (dataset, network), group in runs.groupby(["dataset", "network"], sort=False):
        fixed = group[group["verdict"] == "fixed_point"]["fixed_point"]
        rows.append(
            {
                "dataset": dataset,
                "network": network,
                "seeds": len(group),
                "sustained": float((group["verdict"] == "sustained").mean()),
                "trained wave": float(group["matches_target"].astype(bool).mean()),
                "fixed point": float((group["verdict"] == "fixed_point").mean()),
                "decaying": float((group["verdict"] == "decaying").mean()),
                "inside ±limit": float(group["within_limit"].astype(bool).mean()),
                "attractor stable (Floquet)": (
                    float((group["stability"] == "attracting").mean())
                    if "stability" in group and group["stability"].notna().any()
                    else "—"
                ),
                "late/early amplitude": _median_iqr(group["amplitude_ratio"]),
                "period error": _median_iqr(
                    pd.to_numeric(group["period_error"], errors="coerce").abs()
                ),
                "fixed at ±1": float(group["fixed_at_limit"].astype(bool).mean()),
                "saturated, late half": _median_iqr(group["saturated_fraction"]),
                "wave's own saturated": f"{group['wave_saturated_fraction'].median():.3g}",
                "MSE first 2 periods (rad²)": _median_iqr(group["early_mse_rad2"]),
                "fixed points (first)": (
                    "[" + ", ".join(f"{v:+.2f}" for v in fixed.iloc[0]) + "]" if len(fixed) else "—"
                ),
                "forward distance (m)": _median_iqr(group["distance_m"]),
            }
        )
    return pd.DataFrame(rows)


def log_traces(log: RunLog, results: list[dict[str, Any]]) -> None:
    """The first seed's free runs, one message per step (log time: step × 0.1 s)."""
    for result in results:
        trace = result.get("trace")
        if trace is None:
            continue
        for step, (target, generated) in enumerate(
            zip(trace["target"], trace["generated"], strict=True)
        ):
            row = CompareTrace(result["network"], result["dataset"], step, target, generated)
            log.log("/compare/trace", row, step * 0.1)


def write_outputs(
    compare: Any, run_dir: Path, results: list[dict[str, Any]], first_seed: int, log: RunLog
) -> dict[str, Any]:
    """Table, per-run CSV, figures and summary, each also attached to the log."""
    figures = run_dir / "figures"
    runs = pd.DataFrame([{k: v for k, v in r.items() if k != "trace"} for r in results])
    runs.to_csv(run_dir / "runs.csv", index=False)
    table = comparison_table(runs)
    table.to_csv(run_dir / "table.csv", index=False)
    markdown = table.to_markdown(index=False)
    (run_dir / "table.md").write_text(markdown + "\n")
    for dataset in compare.datasets:
        traces = {
            r["network"]: r["trace"] for r in results if r["dataset"] == dataset and "trace" in r
        }
        plot_compare_traces(dataset, traces, first_seed, figures / f"traces_{dataset}.png")
    plot_sustained_rates(table, figures / "sustained_rate.png")
    summary = {
        "seeds": compare.seeds,
        "networks": list(compare.networks),
        "datasets": list(compare.datasets),
        "rows": table.to_dict(orient="records"),
        "files": {
            "log": "log.mcap",
            "table": "table.md",
            "runs": "runs.csv",
            "figures": sorted(p.name for p in figures.glob("*.png")),
        },
    }
    for path in [run_dir / "table.md", run_dir / "runs.csv", *sorted(figures.glob("*.png"))]:
        media = "image/png" if path.suffix == ".png" else "text/plain"
        log.attach(str(path.relative_to(run_dir)), media, path.read_bytes())
    brief = [
        "dataset",
        "network",
        "sustained",
        "trained wave",
        "fixed point",
        "late/early amplitude",
        "forward distance (m)",
    ]
    console.print(table[brief].to_string(index=False))
    console.print(f"full table: {run_dir / 'table.md'}")
    return summary
