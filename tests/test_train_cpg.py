"""`selfrep train-cpg` end to end on tiny configs: files, log, sweeps and bad input."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from processes import SINGLE_THREADED, wait_for_cpu

from selfrep_cli.brain import load_genome
from selfrep_cli.record import read_messages, read_metadata, topic_counts
from selfrep_cli.signals.oscillation import measure_oscillation


def read_summary(run_dir: Path) -> dict:
    return json.loads((run_dir / "summary.json").read_text())


def test_a_run_writes_log_figures_genome_and_summary(tiny_run: Path):
    for name in (
        "log.mcap",
        "genome.json",
        "summary.json",
        "figures/mse.png",
        "figures/freerun.png",
    ):
        assert (tiny_run / name).is_file(), name
    assert (tiny_run / ".hydra" / "config.yaml").is_file()
    summary = read_summary(tiny_run)
    assert summary["training"]["epochs_run"] == 5
    free = summary["free_run"]
    assert free["periods"] >= 6 and free["shorter_than_50_periods"]
    # The printed verdict is the measure's, applied to the logged free run.
    assert (
        free["verdict"]
        == measure_oscillation(
            np.array(
                [m.data["angles"] for m in read_messages(tiny_run / "log.mcap", ["/cpg/generated"])]
            )
        ).verdict
    )
    genome = load_genome(tiny_run / "genome.json")
    assert genome.topology.servos == 2 and genome.topology.delays == 2
    assert genome.signal["name"] == "travelling"


def test_the_log_reads_back_with_the_expected_channels_and_counts(tiny_run: Path):
    summary = read_summary(tiny_run)
    counts = topic_counts(tiny_run / "log.mcap")
    steps = summary["free_run"]["steps"]
    assert counts == {"/train/loss": 6, "/cpg/target": steps, "/cpg/generated": steps}
    losses = [m for m in read_messages(tiny_run / "log.mcap", ["/train/loss"])]
    assert losses[0].schema == "selfrep.TrainLoss"
    assert [m.data["epoch"] for m in losses] == list(range(6))
    assert losses[-1].data["train_mse"] == pytest.approx(summary["training"]["final_train_mse"])
    generated = next(read_messages(tiny_run / "log.mcap", ["/cpg/generated"]))
    assert len(generated.data["angles"]) == 2
    meta = read_metadata(tiny_run / "log.mcap")
    assert meta["run"]["seed"] == "3" and meta["run"]["command"] == "train-cpg"
    assert meta["run"]["git_revision"] and meta["run"]["selfrep_version"]
    assert "hidden: 5" in meta["config"]["yaml"]


def test_overrides_shape_the_run(selfrep, tmp_path: Path):
    out = tmp_path / "three"
    code, stdout, _ = selfrep(
        "train-cpg", "--out", str(out), "debug=tiny", "signal=mixture", "signal.servos=3"
    )
    assert code == 0, stdout
    assert "verdict" in stdout
    summary = read_summary(out)
    assert summary["signal"]["shape"] == "mixture" and summary["signal"]["servos"] == 3
    assert len(summary["free_run"]["amplitude_early"]) == 3


def test_a_sweep_writes_one_directory_per_seed(selfrep, tmp_path: Path):
    out = tmp_path / "sweep"
    code, _, err = selfrep("train-cpg", "-m", "--out", str(out), "debug=tiny", "train.seed=0,1,2")
    assert code == 0, err
    seeds = sorted(read_summary(out / str(i))["training"]["seed"] for i in range(3))
    assert seeds == [0, 1, 2]


def test_same_seed_gives_the_same_numbers(selfrep, tmp_path: Path):
    for name in ("a", "b"):
        assert selfrep("train-cpg", "--out", str(tmp_path / name), "debug=tiny")[0] == 0
    a, b = read_summary(tmp_path / "a"), read_summary(tmp_path / "b")
    assert a["training"] == b["training"] and a["free_run"] == b["free_run"]


@pytest.mark.parametrize(
    "args, words",
    [
        (["brain.hidden=-1"], "brain.hidden"),
        (["brain.hidden=1149"], "at most 2000 (or train=adam)"),
        (["train.method=br", "brain.hidden=1149"], "train=br builds a weights × weights matrix"),
        (["signal.train_periods=40000"], "residuals × weights Jacobian"),
        (["signal=nosuch"], "signal/nosuch"),
        (["train.epochs=abc"], "train.epochs"),
        (["train.method=sgd"], "train.method"),
        (["no.such.key=1"], "Key 'no' not in"),
        (["train.mu=0"], "train.mu"),
        (["signal.lag=nan"], "signal.lag must be a finite number"),
        (["signal.dt=129008145.0"], "signal.dt must be in (0, 10] seconds"),
        (["signal=3"], "Config group override"),
        (["--cfg", "nonsense"], "--cfg"),
        (["--seed", "1", "train.seed=2"], "--seed"),
        (["--bogus"], "--bogus"),
        (["--seed", "x"], "--seed"),
    ],
)
def test_bad_input_is_one_line_and_exit_2(selfrep, tmp_path, monkeypatch, args, words):
    monkeypatch.chdir(tmp_path)
    code, _, err = selfrep("train-cpg", *args)
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("selfrep: error:") and words in lines[0]
    assert "Traceback" not in err
    # A refused config leaves no half-made run directory behind.
    assert not any((tmp_path / "runs").glob("train-cpg/*"))


def test_out_to_an_existing_file_is_refused(selfrep, tmp_path: Path):
    taken = tmp_path / "taken"
    taken.write_text("keep me")
    code, _, err = selfrep("train-cpg", "--out", str(taken), "debug=tiny")
    assert code == 2 and "existing file" in err
    assert taken.read_text() == "keep me"


def test_cfg_job_prints_the_config_without_running(selfrep, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, out, _ = selfrep("train-cpg", "--cfg", "job", "brain.hidden=8")
    assert code == 0 and "hidden: 8" in out
    assert not (tmp_path / "runs").exists()


def test_sigint_during_training_leaves_a_readable_log(tmp_path: Path):
    out = tmp_path / "interrupted"
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "selfrep_cli.cli.app",
            "train-cpg",
            "--out",
            str(out),
            "train=adam",
            "train.epochs=1000000",
        ],
        cwd=tmp_path,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env={**os.environ, "CI": "1", **SINGLE_THREADED},
    )

    log = out / "log.mcap"
    wait_for_cpu(proc, 8.0)  # past torch's import, well into training
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    # 130 from `main`; with stdout on a pipe CPython may instead end the process by
    # SIGINT itself, which a shell also reports as 130.
    assert proc.returncode in (130, -signal.SIGINT), err
    assert "interrupted" in err and "Traceback" not in err
    counts = topic_counts(log)
    assert counts["/train/loss"] > 10
    assert sum(1 for _ in read_messages(log, ["/train/loss"])) == counts["/train/loss"]


def test_a_sweep_with_one_bad_point_is_refused_before_any_job_runs(selfrep, tmp_path: Path):
    out = tmp_path / "bad-sweep"
    code, _, err = selfrep("train-cpg", "-m", "--out", str(out), "debug=tiny", "brain.hidden=5,-1")
    assert code == 2 and "sweep job #1" in err and "brain.hidden" in err
    assert not any(out.glob("*/log.mcap"))


def test_a_launcher_from_a_missing_extra_names_the_extra(selfrep, tmp_path):
    import importlib.util

    if importlib.util.find_spec("hydra_plugins.hydra_submitit_launcher") is not None:
        pytest.skip("the [cluster] extra is installed here")
    code, _, err = selfrep(
        "train-cpg",
        "-m",
        "hydra/launcher=submitit_local",
        "debug=tiny",
        "--out",
        str(tmp_path / "s"),
    )
    assert code == 2 and len(err.strip().splitlines()) == 1, err
    assert "needs the [cluster] extra: pip install -e '.[cluster]'" in err


def test_the_shipped_layout_names_only_what_the_log_holds(tiny_run: Path):
    from layouts import check_layout

    check_layout("train-cpg", tiny_run / "log.mcap")
