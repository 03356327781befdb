"""The comparison table: one row per network × dataset, rates and medians over seeds."""

from __future__ import annotations

import numpy as np
import pandas as pd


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
