"""Waiting on a child process by its own CPU time: on a loaded machine wall time says
little about how far a job has got."""

from __future__ import annotations

import os
import subprocess
import time
from pathlib import Path


def cpu_seconds(pid: int) -> float:
    """User + system CPU time of a running process (Linux /proc)."""
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def wait_for_cpu(
    proc: subprocess.Popen, seconds: float, min_wall_s: float = 10.0, limit_s: float = 180.0
) -> None:
    """Return once `proc` has used `seconds` of CPU and `min_wall_s` have passed (or it
    has ended, or `limit_s` passed). Start the child with `SINGLE_THREADED`: torch's
    worker threads spin while they wait, and on a loaded machine that is CPU time
    without progress."""
    start = time.monotonic()
    while proc.poll() is None and time.monotonic() - start < limit_s:
        if cpu_seconds(proc.pid) >= seconds and time.monotonic() - start >= min_wall_s:
            return
        time.sleep(0.2)


SINGLE_THREADED = {"OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}
