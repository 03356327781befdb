"""How a claim is judged: the verdict words and the rules that give them, the same for every
claim of their kind (analysis/claims.py holds the claims).

- a number the thesis gives: **reproduced** when our median lies within ±25 % of it,
  **partly** within a factor of two, **not reproduced** otherwise;
- a share of runs that should do something (hold a wave, settle at ±1): **reproduced** at
  80 % or more of the runs, **partly** when some do, **not reproduced** when none do;
- a yes/no outcome: reproduced or not;
- **thesis gives no number**: the thesis shows it (a curve, a figure) without a figure to
  compare with; ours is judged against a criterion of ours, named in the reason, met or not;
- **beyond the thesis**: the thesis envisions it and does not show it; ours shows it (the
  reason says what was shown, and whether our criterion was met);
- **in-sample**: the figure is scored on what was optimised (an evolved genome replayed on
  the rollout it was evolved on), so "more than the start" is nearly given; the reason says
  so, beside any out-of-sample figure;
- a claim whose runs are missing: **not evaluated**, never dropped.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import pandas as pd

from selfrep_cli import reference

REPRODUCED, PARTLY, NOT, MISSING = "reproduced", "partly", "not reproduced", "not evaluated"
NO_NUMBER, BEYOND, IN_SAMPLE = "thesis gives no number", "beyond the thesis", "in-sample"
VERDICTS = (REPRODUCED, PARTLY, NOT, NO_NUMBER, BEYOND, IN_SAMPLE, MISSING)
NUMBER_TOLERANCE = reference.WITHIN_SHARE
SHARE_REPRODUCED = reference.SHARE_REPRODUCED


@dataclass(frozen=True)
class Judgement:
    ours: str
    verdict: str
    reason: str
    runs: list[str]
    values: list[float]


@dataclass(frozen=True)
class Claim:
    key: str
    section: str
    text: str
    thesis: str
    judge: Callable[[dict[str, pd.DataFrame]], Judgement | None]
    # What we measured as the cause where ours differs (analysis/causes.py), or None.
    cause: Callable[[dict[str, pd.DataFrame]], str | None] | None = None


def runs_text(n: int) -> str:
    return "1 run" if n == 1 else f"{n} runs"


def spread(values: list[float], unit: str, digits: int = 3) -> str:
    v = np.asarray(values, dtype=float)
    if len(v) == 1:
        return f"{v[0]:.{digits}g} {unit} (1 run)"
    q1, med, q3 = np.percentile(v, [25, 50, 75])
    return f"{med:.{digits}g} {unit} [{q1:.{digits}g}, {q3:.{digits}g}] over {len(v)} runs"


def judge_number(ours: float, thesis: float) -> tuple[str, str]:
    ratio = ours / thesis if thesis else float("inf")
    if abs(ratio - 1) <= NUMBER_TOLERANCE:
        return REPRODUCED, f"ours is {ratio:.2f}× the thesis's, within ±{NUMBER_TOLERANCE:.0%}"
    if 0.5 <= ratio <= 2 and ratio > 0:
        return PARTLY, f"ours is {ratio:.2f}× the thesis's: within a factor of two"
    return NOT, f"ours is {ratio:.2f}× the thesis's"


def judge_criterion(verdict: str, met: bool, criterion: str) -> tuple[str, str]:
    """A claim the thesis gives no number for (`NO_NUMBER`) or only envisions (`BEYOND`),
    judged against a criterion of ours: the verdict says which, the reason whether it met."""
    return verdict, f"{'meets' if met else 'misses'} our criterion: {criterion}"


def judge_share(share: float, what: str) -> tuple[str, str]:
    if share >= SHARE_REPRODUCED:
        return REPRODUCED, f"{share:.0%} of the runs {what}"
    if share > 0:
        return PARTLY, f"only {share:.0%} of the runs {what}"
    return NOT, f"0 % of the runs {what}"


def rows_of(tables: dict[str, pd.DataFrame], name: str, **where: object) -> pd.DataFrame | None:
    table = tables.get(name)
    if table is None or table.empty:
        return None
    for key, value in where.items():
        if key not in table:
            return None
        table = table[table[key] == value]
    return table if not table.empty else None


def number_claim(table: str, column: str, thesis: float, unit: str, **where: object):
    def judge(tables: dict[str, pd.DataFrame]) -> Judgement | None:
        rows = rows_of(tables, table, **where)
        if rows is None:
            return None
        values = rows[column].astype(float).tolist()
        verdict, reason = judge_number(float(np.median(values)), thesis)
        return Judgement(spread(values, unit), verdict, reason, sorted(rows["run"]), values)

    return judge


def share_claim(table: str, column: str, what: str, **where: object):
    def judge(tables: dict[str, pd.DataFrame]) -> Judgement | None:
        rows = rows_of(tables, table, **where)
        if rows is None or column not in rows:
            return None
        flags = rows[column].fillna(False).astype(bool)
        share = float(flags.mean())
        verdict, reason = judge_share(share, what)
        return Judgement(
            f"{share:.0%} of {runs_text(len(rows))}",
            verdict,
            reason,
            sorted(set(rows["run"])),
            [share],
        )

    return judge
