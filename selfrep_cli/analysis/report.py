"""The reproduction's reports: REPRODUCTION.md beside its runs, and docs/results.md, the
repository's copy of the verdicts, with where and when they were measured."""

from __future__ import annotations

from collections import Counter
from datetime import UTC, datetime
from pathlib import Path

import pandas as pd

from selfrep_cli.analysis.job_times import JobTimes
from selfrep_cli.analysis.verdicts import NUMBER_TOLERANCE
from selfrep_cli.record.metadata import environment, git_revision


def relative(path: str | Path, *bases: Path) -> str:
    """`path` relative to the first of `bases` it lies in (the reproduction's directory, the
    repository), so that a report names no directory of the machine that wrote it; a path in
    none of them is named by its last two parts."""
    target = Path(path).resolve()
    for base in bases:
        try:
            return target.relative_to(base.resolve()).as_posix() or "."
        except ValueError:
            continue
    return "…/" + "/".join(target.parts[-2:])


def write_report(
    path: Path,
    claims: pd.DataFrame,
    tables: dict[str, pd.DataFrame],
    quick: bool = False,
    times: JobTimes | None = None,
) -> None:
    """REPRODUCTION.md: every run named relative to the report's directory (where a
    reproduction keeps its runs) or the repository; the quick form says so first; the
    jobs' wall time where the Makefile stamped it."""
    counts = Counter(claims["verdict"])
    bases = (path.parent, Path.cwd())
    lines = [
        "# Reproduction of Dutta (2007), *Reconfigurable Self-Replicating Robotics*",
        "",
        *(_quick_header(claims) if quick else []),
        "Every number below was recomputed by `selfrep evaluate` from the runs' logs",
        "(`log.mcap`), not copied from their summaries or from the thesis. Each claim lists the",
        "runs it came from; `tables/` holds the numbers per run.",
        "",
        f"Verdicts: {', '.join(f'{n} {v}' for v, n in counts.most_common())}. A number the "
        f"thesis gives is *reproduced* when our median is within ±{NUMBER_TOLERANCE:.0%} of it,",
        "*partly* within a factor of two; a share of runs at 80 % or more; a claim without runs",
        "is *not evaluated*.",
        "",
        *([time_sentence(times), ""] if times else []),
        *_claims_table(claims),
    ]
    lines += ["", "## Runs behind each claim", ""]
    for r in claims.itertuples():
        runs = ", ".join(f"`{relative(run, *bases)}`" for run in r.runs) if r.runs else "none"
        lines.append(f"- **{r.claim}** ({r.section}): {runs}")
    lines += ["", "## Tables", ""]
    for name, table in tables.items():
        lines.append(f"- `tables/{name}.csv`: {len(table)} rows")
    path.write_text("\n".join(lines) + "\n")


def _quick_header(claims: pd.DataFrame) -> list[str]:
    """What the quick form (`make reproduce-quick`) cannot judge: a claim from one run has
    no spread, and a share of one run is 0 % or 100 %."""
    single = [r.claim for r in claims.itertuples() if len(r.runs) == 1]
    return [
        "**The quick form** (`make reproduce-quick`): one seed each, the colony at three",
        "generations at seed 0, the shipped replication library. These claims rest on a single",
        "run and cannot be judged over seeds here: "
        + (", ".join(f"`{c}`" for c in single) or "none")
        + ". `make reproduce-figures` judges every claim over its seeds.",
        "",
    ]


def time_sentence(times: JobTimes) -> str:
    """What the reproduction cost in wall time, the figure a newcomer waits for."""
    longest = times.longest
    return (
        f"Wall time: {times.total_s / 60:.1f} min from the first job's start to the last "
        f"one's end ({len(times.wall_s)} jobs, {sum(times.wall_s.values()) / 60:.1f} min "
        f"summed; the longest, `{longest}`, {times.wall_s[longest] / 60:.1f} min); each "
        "job's in `summary.json` under `timing.jobs`."
    )


def _claims_table(claims: pd.DataFrame) -> list[str]:
    rows = [
        f"| {r.text} | {r.section} | {r.thesis} | {r.ours} | **{r.verdict}** | {r.reason} |"
        for r in claims.itertuples()
    ]
    return [
        "| claim | section | thesis | ours | verdict | why |",
        "|---|---|---|---|---|---|",
        *rows,
    ]


def write_results(
    path: Path, claims: pd.DataFrame, report: Path, times: JobTimes | None = None
) -> None:
    """docs/results.md: the claims table of `report`, with the date, revision and
    versions it was measured under (the README and docs/ quote numbers only from here)."""
    env = environment()
    lines = [
        "# Results (generated: do not edit)",
        "",
        f"Written by `selfrep evaluate` on {datetime.now(UTC):%Y-%m-%d %H:%M} UTC from "
        f"`{relative(report, Path.cwd())}`, revision {git_revision()}; "
        + ", ".join(f"{k} {v}" for k, v in env.items())
        + ". `make reproduce-figures` rewrites it.",
        "",
        *([time_sentence(times), ""] if times else []),
        *_claims_table(claims),
    ]
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(lines) + "\n")
