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


def wait_for_cpu(proc: subprocess.Popen, seconds: float, limit_s: float = 180.0) -> None:
    """Return once `proc` has used `seconds` of CPU (or has ended, or `limit_s` passed)."""
    deadline = time.monotonic() + limit_s
    while proc.poll() is None and time.monotonic() < deadline:
        if cpu_seconds(proc.pid) >= seconds:
            return
        time.sleep(0.2)
