"""The log written by a process of its own (`log_writer=process`): the same messages as the
run would write itself, a file finalized even when the run is killed, and a failure in the
writer reported, not lost."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest
from mcap.reader import make_reader

from selfrep_cli.body import ModuleGene
from selfrep_cli.record.camera import CameraLog
from selfrep_cli.record.channels import Joints, OrganismPose
from selfrep_cli.record.events import EventLog
from selfrep_cli.record.scene import EntityPose, ModuleShape, PopulationScene
from selfrep_cli.record.writer import RunLog
from selfrep_cli.record.writer_process import BATCH, LogProcess, LogWriter, open_run_log
from selfrep_cli.vision.camera import CameraSpec

ROOT = Path(__file__).resolve().parents[1]
SHAPE = ModuleShape(0.03, 0.1, (0.2, 0.4, 0.6, 1.0))


def _messages(path: Path) -> list[tuple[str, int, bytes]]:
    with path.open("rb") as f:
        reader = make_reader(f)
        return [(c.topic, m.log_time, m.data) for _, c, m in reader.iter_messages()]


def _finalized(path: Path) -> bool:
    """Whether the file ends in MCAP's summary and footer (a writer closed it)."""
    try:
        with path.open("rb") as f:
            return make_reader(f).get_summary() is not None
    except Exception:
        return False


def _write(log: RunLog | LogProcess) -> None:
    """A little of everything a colony logs: JSON channels, the 3D scene, events and a
    camera picture, more calls than one batch holds."""
    scene, events = log.host(PopulationScene), log.host(EventLog)
    camera = log.host(CameraLog, "o1", CameraSpec(), ModuleGene(), truth=True)
    log.json_channel("/organism/o1/pose", OrganismPose)
    log.json_channel("/organism/o1/joints", Joints)
    picture = np.arange(64 * 64 * 3, dtype=np.uint8).reshape(64, 64, 3)
    for k in range(BATCH):
        t = k * 0.05
        log.log("/organism/o1/pose", OrganismPose(0.01 * k, 0.0, 0.1), t)
        log.log("/organism/o1/joints", Joints([0.1, -0.1], [0.2, 0.0]), t)
        pose = EntityPose(
            "o1", [SHAPE] * 2, [[0.01 * k, 0, 0.03], [0.1, 0, 0.03]], [[0, 0, 0, 1]] * 2
        )
        scene.record(t, [pose], ["spare3"] if k == 7 else [])
        if k % 100 == 0:
            events.note(t, "o1", f"step {k}", warning=k == 200)
            camera.log_frame(picture, t, picture[:, :, 0])
    log.attach("table.csv", "text/csv", b"a,b\n1,2\n", 1.0)


def test_a_writer_process_writes_the_messages_the_run_would(tmp_path):
    with RunLog(tmp_path / "inline.mcap") as inline:
        _write(inline)
    with LogProcess(tmp_path / "process.mcap") as process:
        _write(process)
    written = _messages(tmp_path / "process.mcap")
    assert len(written) > 4 * BATCH
    assert written == _messages(tmp_path / "inline.mcap")
    with (tmp_path / "process.mcap").open("rb") as f:
        [attachment] = list(make_reader(f).iter_attachments())
    assert (attachment.name, attachment.data) == ("table.csv", b"a,b\n1,2\n")
    assert process.writer == "process" and process.close_s >= 0


def test_live_streaming_writes_inline_where_the_server_is(tmp_path):
    with open_run_log(tmp_path / "a.mcap", {}, LogWriter.process, live=True) as log:
        assert isinstance(log, RunLog)
    with open_run_log(tmp_path / "b.mcap", {}, LogWriter.process, live=False) as log:
        assert isinstance(log, LogProcess)
        with pytest.raises(Exception, match="log_writer=inline"):
            _ = log.context


def test_a_run_killed_mid_log_still_leaves_a_finalized_log_of_what_it_sent(tmp_path):
    """kill -9 of the run: the writer reads to the pipe's end and finalizes the file, with
    every batch the run had sent (only the unsent last one is lost)."""
    path = tmp_path / "killed.mcap"
    script = textwrap.dedent(
        f"""
        import os, signal, time
        from selfrep_cli.record.channels import OrganismPose
        from selfrep_cli.record.writer_process import LogProcess
        log = LogProcess({str(path)!r})
        log.json_channel("/pose", OrganismPose)
        for k in range({3 * BATCH}):
            log.log("/pose", OrganismPose(k, 0.0, 0.0), k * 0.01)
        time.sleep(2.0)  # the sender thread has the full batches in the pipe by now
        os.kill(os.getpid(), signal.SIGKILL)
        """
    )
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    run = subprocess.run(
        [sys.executable, "-c", script], capture_output=True, text=True, env=env, timeout=120
    )
    assert run.returncode == -signal.SIGKILL, run.stderr
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and not _finalized(path):
        time.sleep(0.1)  # the orphaned writer is still finishing the file
    assert _finalized(path), "the writer never finalized the log"
    messages = _messages(path)
    assert 2 * BATCH <= len(messages) <= 3 * BATCH
    assert [m[1] for m in messages] == sorted(m[1] for m in messages)


class _Broken:
    def __init__(self, log: RunLog) -> None:
        raise OSError("no space left on the device")


def test_a_failure_in_the_writer_is_reported_when_the_log_closes(tmp_path):
    log = LogProcess(tmp_path / "broken.mcap")
    log.host(_Broken)
    with pytest.raises(RuntimeError, match="no space left on the device"):
        log.close()
    assert _messages(tmp_path / "broken.mcap") == []
