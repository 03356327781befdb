"""Where one colony's wall time goes, and the most a second CPU could take off it.

One Bullet world steps one colony, on one thread: the part a second process could take is
what the next physics step does not wait for, the log. This runs
`selfrep replicate --stages 4 --generations G seed=S` twice, in this process, one after the
other:

- **as is**, timing Bullet's own calls (`stepSimulation`, `getCameraImage`) as they go;
- **without the log's pictures and 3D scene**: the messages a writer process would build
  and write instead (`/scene`, `/tf`, poses, joints, camera images) are never built, so
  the wall time saved is the most such a process could take off this one.

The log never feeds back, so both simulate the same colony; the summaries' `simulation_s`
are compared. A writer process built to take that share gave none of it back, pair by
pair (docs/experiments-previous.md, "A writer process for the log"). Writes
bench/COLONY_PARTS.md. Not part of `make bench` (two colonies, about 3 minutes at four
generations):
`.venv/bin/python -m bench.colony_parts [GENERATIONS] [SEED]`.
"""

from __future__ import annotations

import json
import sys
import tempfile
import time
from collections.abc import Iterator
from contextlib import contextmanager
from datetime import UTC, datetime
from pathlib import Path
from typing import Any
from unittest import mock

from selfrep_cli.body.pybullet_quiet import pb
from selfrep_cli.cli.app import main as selfrep
from selfrep_cli.record.camera import CameraLog
from selfrep_cli.record.metadata import environment, git_revision
from selfrep_cli.record.scene import PopulationScene
from selfrep_cli.record.writer import RunLog

HERE = Path(__file__).resolve().parent
# The topics a writer process would take: everything but the colony's history, events and
# snapshot verdicts, which the run's own figures read back.
WRITER_TOPICS = ("/scene", "/tf", "/organism/", "/camera/", "/vision/lamp")


@contextmanager
def _timed(owner: Any, name: str, spent: dict[str, float]) -> Iterator[None]:
    """Add the wall time of every call of `owner.name` to `spent[name]`."""
    original = getattr(owner, name)
    spent[name] = 0.0

    def timed(*args: Any, **kwargs: Any) -> Any:
        began = time.perf_counter()
        try:
            return original(*args, **kwargs)
        finally:
            spent[name] += time.perf_counter() - began

    with mock.patch.object(owner, name, timed):
        yield


def _replicate(out: Path, generations: int, seed: int) -> dict[str, Any]:
    argv = ["replicate", "--stages", "4", "--generations", str(generations), f"seed={seed}"]
    assert selfrep([*argv, "--out", str(out)]) == 0
    return json.loads((out / "summary.json").read_text())


def _as_is(out: Path, generations: int, seed: int) -> dict[str, Any]:
    spent: dict[str, float] = {}
    with _timed(pb, "stepSimulation", spent), _timed(pb, "getCameraImage", spent):
        summary = _replicate(out, generations, seed)
    return {
        "summary": summary,
        "bullet_step_s": spent["stepSimulation"],
        "bullet_render_s": spent["getCameraImage"],
    }


def _without_writer_topics(out: Path, generations: int, seed: int) -> dict[str, Any]:
    original_log = RunLog.log

    def log(self: RunLog, topic: str, message: Any, time_s: float) -> None:
        if not topic.startswith(WRITER_TOPICS):
            original_log(self, topic, message, time_s)

    def nothing(*_: Any, **__: Any) -> None:
        return None

    with (
        mock.patch.object(RunLog, "log", log),
        mock.patch.object(PopulationScene, "record", nothing),
        mock.patch.object(CameraLog, "log_frame", nothing),
    ):
        return {"summary": _replicate(out, generations, seed)}


def _same_colony(a: dict[str, Any], b: dict[str, Any]) -> bool:
    """The same organisms at the same simulated time: the log fed nothing back."""
    return (
        a["organisms"] == b["organisms"]
        and a["timing"]["simulated_s"] == b["timing"]["simulated_s"]
    )


def measure(generations: int, seed: int) -> dict[str, Any]:
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        as_is = _as_is(root / "as-is", generations, seed)
        lean = _without_writer_topics(root / "lean", generations, seed)
    a, b = as_is["summary"], lean["summary"]
    wall = a["timing"]["simulation_s"]
    writer = wall - b["timing"]["simulation_s"]
    step, render = as_is["bullet_step_s"], as_is["bullet_render_s"]
    return {
        "generations": generations,
        "seed": seed,
        "same_colony": _same_colony(a, b),
        "simulated_s": a["timing"]["simulated_s"],
        "shares": {
            "bullet_step": step / wall,
            "bullet_render": render / wall,
            "log_messages": writer / wall,
            "everything_else": (wall - step - render - writer) / wall,
        },
        "wall_s": {"as_is": wall, "without_log_messages": wall - writer},
        "bound": wall / (wall - writer),
    }


def write(result: dict[str, Any]) -> str:
    shares = result["shares"]
    lines = [
        "# Where a colony's wall time goes",
        "",
        "Written by `python -m bench.colony_parts` (generated: do not edit). Run: "
        + f"date {datetime.now(UTC):%Y-%m-%d %H:%M} UTC, revision {git_revision()}, "
        + ", ".join(f"{k} {v}" for k, v in environment().items()),
        "",
        f"`selfrep replicate --stages 4 --generations {result['generations']} "
        f"seed={result['seed']}`, simulated {result['simulated_s']:.0f} s, the same colony "
        f"in both runs: {'yes' if result['same_colony'] else 'NO'}.",
        "",
        "| part | share of the simulation's wall time |",
        "|---|---|",
        *(f"| {part} | {share:.3f} |" for part, share in shares.items()),
        "",
        "| run | simulation wall s |",
        "|---|---|",
        *(f"| {run} | {wall:.1f} |" for run, wall in result["wall_s"].items()),
        "",
        "the most a writer process could speed the colony up (as is / without): "
        f"{result['bound']:.3f}",
    ]
    text = "\n".join(lines) + "\n"
    (HERE / "COLONY_PARTS.md").write_text(text)
    return text


if __name__ == "__main__":
    args = [int(a) for a in sys.argv[1:3]]
    generations, seed = (args + [4, 0][len(args) :])[:2]
    print(write(measure(generations, seed)))
