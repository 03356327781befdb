"""`selfrep manoeuvre` end to end on tiny runs: motion, Foxglove log, determinism, errors."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import pytest

from selfrep_cli.record import read_messages, topic_counts


def summary(run: Path) -> dict:
    return json.loads((run / "summary.json").read_text())


@pytest.fixture(scope="module")
def forward_run(tmp_path_factory) -> Path:
    from selfrep_cli.cli.app import main

    out = tmp_path_factory.mktemp("manoeuvre") / "forward"
    assert (
        main(
            [
                "manoeuvre",
                "--behaviour",
                "forward",
                "--iterations",
                "40",
                "--out",
                str(out),
                "train.epochs=60",
            ]
        )
        == 0
    )
    return out


def test_forward_moves_the_four_module_body_head_first(forward_run: Path):
    s = summary(forward_run)
    assert s["modules"] == 4 and s["dispatch"]["thesis_order"] == "1 → 3 → 2"
    assert s["metrics"]["progress_along_heading_m"] > 0.02
    assert (forward_run / "figures" / "path.png").is_file()
    assert (forward_run / "genome.json").is_file()


def test_the_log_replays_in_foxglove(forward_run: Path):
    log = forward_run / "log.mcap"
    counts = topic_counts(log)
    assert {"/scene", "/tf", "/organism/o1/pose", "/organism/o1/joints", "/train/loss"} <= set(
        counts
    )
    # The head camera at its own 5 Hz: 40 iterations of 0.1 s, each frame calibrated.
    assert counts["/camera/o1/image"] == counts["/camera/o1/calibration"] == 20
    image = next(read_messages(log, ["/camera/o1/image"]))
    assert image.schema == "foxglove.CompressedImage" and image.data.frame_id == "o1/head_camera"
    frames = {
        t.child_frame_id: t.parent_frame_id
        for m in read_messages(log, ["/tf"])
        for t in m.data.transforms
    }
    assert frames["o1/head_camera"] == "o1/module0"
    events = [m for m in read_messages(log, ["/events"])]
    assert events and events[0].schema == "foxglove.Log"
    # 40 iterations of 0.1 s at 30 Hz, plus the final sample.
    assert counts["/scene"] == counts["/organism/o1/pose"] == 121
    scene = next(read_messages(log, ["/scene"]))
    assert scene.schema == "foxglove.SceneUpdate"
    assert len(scene.data.entities[0].cylinders) == 4
    assert next(read_messages(log, ["/tf"])).schema == "foxglove.FrameTransforms"
    times = [m.log_time_ns for m in read_messages(log, ["/organism/o1/pose"])]
    assert times[0] == 0 and times[-1] == pytest.approx(4e9, rel=1e-6)  # simulated time


def test_backward_goes_the_other_way_and_a_genome_file_is_reused(selfrep, forward_run, tmp_path):
    out = tmp_path / "back"
    code, _, err = selfrep(
        "manoeuvre",
        "--behaviour",
        "backward",
        "--iterations",
        "40",
        "--genome",
        str(forward_run / "genome.json"),
        "--out",
        str(out),
    )
    assert code == 0, err
    s = summary(out)
    assert not s["genome"]["trained_here"]
    assert s["metrics"]["progress_along_heading_m"] < -0.02


def test_the_same_seed_gives_the_same_path(selfrep, forward_run, tmp_path):
    genome = str(forward_run / "genome.json")
    for name in ("a", "b"):
        args = (
            "manoeuvre",
            "--iterations",
            "15",
            "--genome",
            genome,
            "--out",
            str(tmp_path / name),
        )
        assert selfrep(*args)[0] == 0
    paths = [
        [m.data for m in read_messages(tmp_path / n / "log.mcap", ["/organism/o1/pose"])]
        for n in ("a", "b")
    ]
    assert paths[0] == paths[1]


@pytest.mark.parametrize(
    "args, words",
    [
        (["--modules", "0"], "modules must be 3 to 12"),
        (["body.module.radius=-0.1"], "radius"),
        (["body.servo.upper=4"], "limits"),
        (["--behaviour", "sideways"], "'sideways' is not one of 'forward', 'backward'"),
        (["--behaviour", "clockwise", "--modules", "5"], "4-module"),
        (["world.friction.model=ice"], "friction.model"),
        (["--behaviour", "anticlockwise", "signal.pulse_level=0.45"], "use pulse_level="),
        (["signal.lag=6"], "signal.lag must stay 0"),
        (["signal.servos=3"], "signal.servos cannot be set"),
    ],
)
def test_bad_input_is_one_line_and_exit_2(selfrep, tmp_path, monkeypatch, args, words):
    monkeypatch.chdir(tmp_path)
    code, _, err = selfrep("manoeuvre", *args)
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1 and words in lines[0], err


def test_a_genome_for_the_wrong_number_of_servos_is_refused(selfrep, forward_run, tmp_path):
    code, _, err = selfrep(
        "manoeuvre",
        "--modules",
        "6",
        "--genome",
        str(forward_run / "genome.json"),
        "--out",
        str(tmp_path / "x"),
    )
    assert code == 2 and "drives 3 servos" in err


def test_a_sweep_gathers_its_runs_into_one_table_and_figure(selfrep, forward_run, tmp_path):
    out = tmp_path / "sweep"
    code, _, err = selfrep(
        "manoeuvre",
        "-m",
        "--out",
        str(out),
        "iterations=10",
        f"genome={forward_run / 'genome.json'}",
        "behaviour=forward,backward",
    )
    assert code == 0, err
    with (out / "sweep.csv").open() as f:
        rows = list(csv.DictReader(f))
    assert [r["behaviour"] for r in rows] == ["forward", "backward"]
    assert "behaviour=backward" in rows[1]["overrides"]  # what the row varied
    assert (out / "figures" / "sweep.png").is_file() and (out / "sweep.md").is_file()


def test_genomes_that_contradict_the_manoeuvre_are_refused(
    selfrep, forward_run, tiny_run, tmp_path
):
    code, _, err = selfrep(
        "manoeuvre",
        "--modules",
        "3",
        "--genome",
        str(tiny_run / "genome.json"),
        "--out",
        str(tmp_path / "lagged"),
    )
    assert code == 2 and "signal.lag=0" in err
    code, _, err = selfrep(
        "manoeuvre",
        "--behaviour",
        "clockwise",
        "--genome",
        str(forward_run / "genome.json"),
        "--out",
        str(tmp_path / "turn"),
    )
    assert code == 2 and "clockwise needs [3]" in err  # thesis numbering
    code, _, err = selfrep(
        "manoeuvre",
        "--genome",
        str(forward_run / "genome.json"),
        "pulse_level=0.45",
        "--out",
        str(tmp_path / "level"),
    )
    assert code == 2 and "holds the pulse it was trained with" in err


def test_measured_feedback_feeds_the_brain_what_the_joints_read(selfrep, forward_run, tmp_path):
    """With the joint angles in its delay line instead of its own outputs, the brain sees
    the servos' lag behind their targets. The body still goes forward, if less far (the
    default genome: 0.188 m against 0.240 m per 100 iterations; this tiny one, far less)."""
    out = tmp_path / "measured"
    code, _, err = selfrep(
        "manoeuvre",
        "--iterations",
        "40",
        "--genome",
        str(forward_run / "genome.json"),
        "--out",
        str(out),
        "controller.feedback=measured",
    )
    assert code == 0, err
    s = summary(out)
    assert s["feedback"] == "measured"
    assert s["metrics"]["progress_along_heading_m"] > 0.0
    joints = [m.data for m in read_messages(out / "log.mcap", ["/organism/o1/joints"])]
    commanded = summary(forward_run)
    assert commanded["feedback"] == "commanded"
    # The targets differ from the commanded-feedback run once the measured angles enter.
    reference = [m.data for m in read_messages(forward_run / "log.mcap", ["/organism/o1/joints"])]
    assert joints[-1]["target"] != reference[len(joints) - 1]["target"]


def test_a_genome_trained_for_another_body_is_refused(selfrep, tmp_path):
    first = tmp_path / "first"
    code, _, err = selfrep(
        "manoeuvre",
        "--out",
        str(first),
        "debug=tiny",
        "iterations=5",
        "camera_rate_hz=0",
        "genome_attempts=1",
    )
    assert code == 0, err
    code, _, err = selfrep(
        "manoeuvre",
        "--genome",
        str(first / "genome.json"),
        "--out",
        str(tmp_path / "again"),
        "iterations=5",
        "camera_rate_hz=0",
        "body.module.length=0.12",
    )
    assert code == 2 and len(err.strip().splitlines()) == 1, err
    assert "was trained for module=" in err


def test_the_shipped_layout_names_only_what_the_log_holds(forward_run: Path):
    from layouts import check_layout

    check_layout("manoeuvre", forward_run / "log.mcap")


def test_the_shipped_layouts_are_what_the_layout_module_makes():
    from layouts import ROOT

    from selfrep_cli.record.layouts import LAYOUTS, layout_json

    for command in LAYOUTS:
        assert (ROOT / "foxglove" / f"{command}.json").read_text() == layout_json(command)
