"""How long a reproduction's jobs took, from the stamps the Makefile leaves in `done/`.

Each job of `make reproduce-figures` (or `reproduce-quick`) is a make target: it writes the
epoch second it began to `done/<job>.began` and, when it has run, the one it ended to
`done/<job>`. With `JOBS=N` jobs overlap, so the reproduction's wall time is the first
start to the last end, not the sum; both are kept, so a report says what a newcomer waits
and what a cluster could divide."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

BEGAN = ".began"


@dataclass(frozen=True)
class JobTimes:
    began: dict[str, float]  # seconds after the first job began
    wall_s: dict[str, float]  # each job, start to end

    @property
    def total_s(self) -> float:
        """The reproduction's wall time: the first job's start to the last one's end."""
        return max(self.began[j] + self.wall_s[j] for j in self.wall_s)

    @property
    def longest(self) -> str:
        return max(self.wall_s, key=self.wall_s.__getitem__)

    def as_dict(self) -> dict[str, Any]:
        return {
            "reproduction_wall_s": round(self.total_s, 1),
            "sum_of_jobs_s": round(sum(self.wall_s.values()), 1),
            "jobs": {
                j: {"began_s": round(self.began[j], 1), "wall_s": round(self.wall_s[j], 1)}
                for j in sorted(self.wall_s, key=self.began.__getitem__)
            },
        }


def _second(path: Path) -> float | None:
    try:
        return float(path.read_text().strip())
    except (OSError, ValueError):  # an empty stamp (an older Makefile) or a torn one
        return None


def job_times(report_dir: Path) -> JobTimes | None:
    """The jobs that left both stamps in `report_dir/done/`, or None where none did (a
    report made by hand, or from a reproduction of an older Makefile)."""
    done = report_dir / "done"
    starts, ends = {}, {}
    for began in done.glob(f"*{BEGAN}"):
        job = began.name.removesuffix(BEGAN)
        start, end = _second(began), _second(done / job)
        if start is not None and end is not None and end >= start:
            starts[job], ends[job] = start, end
    if not starts:
        return None
    first = min(starts.values())
    return JobTimes(
        {j: s - first for j, s in starts.items()}, {j: ends[j] - starts[j] for j in starts}
    )
