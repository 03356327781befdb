"""`selfrep replicate` end to end: docking, fission, the camera, the log, determinism, errors."""

from __future__ import annotations

import asyncio
import json
import math
import os
import signal
import socket
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import pytest
from processes import SINGLE_THREADED, wait_for_cpu

from selfrep_cli.record import read_messages, topic_counts


def summary(run: Path) -> dict:
    return json.loads((run / "summary.json").read_text())


@pytest.fixture(scope="module")
def oracle_run(tmp_path_factory) -> Path:
    """The whole default replication with true positions: trains the sub-networks once."""
    from selfrep_cli.cli.app import main

    out = tmp_path_factory.mktemp("replicate") / "oracle"
    assert main(["replicate", "--stages", "4", "sensing=oracle", "--out", str(out)]) == 0
    return out


@pytest.fixture(scope="module")
def genomes(oracle_run: Path) -> Path:
    """The networks the oracle run drove its organisms with (the shipped evolved library),
    for the shorter runs below."""
    return oracle_run / "organisms" / "o1" / "subnets"


@pytest.fixture(scope="module")
def composed_genomes(tmp_path_factory) -> Path:
    """eq. 4.2's four sub-networks, trained (as experiment=replication runs): gaits that
    turn on arcs, which the homing rules below were made for."""
    from selfrep_cli.cli.app import main

    out = tmp_path_factory.mktemp("replicate") / "composed"
    args = ["--stages", "1", "sensing=oracle", "brain.growth=compose", "genomes=null"]
    assert main(["replicate", *args, "replication.stage_budget_s=1", "--out", str(out)]) in (0, 1)
    return out / "organisms" / "o1" / "subnets"


def test_four_stages_end_in_two_three_module_copies_with_identical_genomes(oracle_run):
    s = summary(oracle_run)
    assert s["outcome"] == "completed"
    assert s["organisms"]["final"] == {"o1.1": 3, "o1.2": 3}
    a, b = (oracle_run / "organisms" / n / "genome.json" for n in ("o1.1", "o1.2"))
    assert a.read_bytes() == b.read_bytes()
    assert s["factory"]["modules_taken"] == 3
    assert [r["ended_by"] for r in s["stages_table"]] == ["dock", "dock", "dock", "fission"]
    assert [r["modules"] for r in s["stages_table"]] == [3, 4, 5, 6]
    # One network per stage body (eq. 4.2's composition: tests/test_brain.py); the shipped
    # library's turns run on more than one period, so no composed rows beside.
    forward = {r["stage"]: r["composition"]["forward"] for r in s["stage_rollouts"]}
    assert forward == {1: ["forward-2"], 2: ["forward-3"], 3: ["forward-4"], 4: ["forward-5"]}
    assert {r["growth"] for r in s["stage_rollouts"]} == {"retrain"}
    # Each body's turn rate, as its organisms knew it (replication.turn_step_deg).
    rates = {str(r["modules"]): 360.0 / r["scan_360_s"] for r in s["stage_rollouts"]}
    assert s["turn_rates_deg_s"] == pytest.approx(rates) and len(rates) == 4
    assert s["timing"]["real_time_factor"] > 1 and s["timing"]["simulated_s"] > 0
    homing = s["homing_to_dock"]  # every dock here follows a homing
    assert homing["count"] == s["factory"]["modules_taken"]
    assert 0 < homing["median_s"] <= homing["longest_s"] < s["timing"]["simulated_s"]
    for fig in ("timeline", "paths", "stage_distance"):
        assert (oracle_run / "figures" / f"{fig}.png").is_file()


def test_the_log_replays_every_organism_and_spare(oracle_run):
    log = oracle_run / "log.mcap"
    counts = topic_counts(log)
    assert {"/scene", "/tf", "/events", "/organism/o1/pose", "/organism/o1.2/joints"} <= set(counts)
    assert next(read_messages(log, ["/events"])).schema == "foxglove.Log"
    notes = [m.data["event"] for m in read_messages(log, ["/colony/notes"])]
    for kind in ("detected", "touched", "grown"):
        assert kind in notes, kind
    for topic in ("/colony/born", "/colony/docked", "/colony/split", "/colony/stage"):
        assert counts[topic] > 0, topic
    states = {m.data["state"] for m in read_messages(log, ["/colony/state"])}
    assert {"scan", "home", "split", "depart", "done"} <= states
    scenes = [m.data for m in read_messages(log, ["/scene"])]
    ids = {e.id for s in scenes for e in s.entities}
    assert {"o1", "o1.1", "o1.2", "spare-0-1", "spare-1-1", "spare-2-1"} <= ids
    deleted = {d.id for s in scenes for d in s.deletions}
    taken = json.loads((oracle_run / "summary.json").read_text())["factory"]["modules_taken"]
    assert "o1" in deleted, "the split parent goes away"
    assert len({d for d in deleted if d.startswith("spare-")}) == taken, "and each module taken"
    sizes = {len(e.cylinders) for s in scenes for e in s.entities if e.id == "o1"}
    assert sizes == {3, 4, 5, 6}


def run(selfrep, tmp_path: Path, name: str, *args: str) -> tuple[int, str, str, Path]:
    out = tmp_path / name
    code, stdout, err = selfrep("replicate", "--out", str(out), *args)
    return code, stdout, err, out


def test_a_spare_close_by_is_docked_with_oracle_sensing(selfrep, genomes, tmp_path):
    code, _, err, out = run(
        selfrep, tmp_path, "dock", "--stages", "1", "sensing=oracle", "--genomes", str(genomes)
    )
    assert code == 0, err
    s = summary(out)
    assert s["organisms"]["final"] == {"o1": 4}
    assert s["sub_networks"] == {}  # nothing trained: every network came from --genomes


@pytest.mark.parametrize("fault", ["faults.dock_failure=0.9", "faults=servo", "faults=camera"])
def test_a_colony_docks_through_its_faults(selfrep, genomes, tmp_path, fault):
    """A latch that fails nine touches in ten (the organism backs off and comes in again),
    servos off their targets, noisy pictures: the spare ahead is still docked."""
    sensing = "sensing=camera" if fault == "faults=camera" else "sensing=oracle"
    code, _, err, out = run(
        selfrep, tmp_path, "faulty", "--stages", "1", sensing, fault, "debug=replicate",
        "--genomes", str(genomes),
    )  # fmt: skip
    assert code == 0, err
    s = summary(out)
    assert s["organisms"]["final"] == {"o1": 4}
    notes = [m.data["event"] for m in read_messages(out / "log.mcap", ["/colony/notes"])]
    if "dock_failure" in fault:
        assert s["faults"]["latch_failures"] >= 1
        _colony_table_counts_the_failed_latches(out, s["faults"]["latch_failures"])
        assert notes.count("latch failed") == s["faults"]["latch_failures"]
        assert "backs off to dock again" in notes
    else:
        assert s["faults"]["latch_failures"] == 0


def _colony_table_counts_the_failed_latches(out: Path, failures: int) -> None:
    """`python -m bench.colony_table`: the row of this run names its failed latches and
    the log's size."""
    import statistics

    from omegaconf import OmegaConf

    from bench.colony_table import COLUMNS, by_name, row, scans

    r = row(out)
    assert set(r) == set(COLUMNS)
    assert r["latch_failures"] == str(failures)
    assert r["log_mb"] == f"{(out / 'log.mcap').stat().st_size / 1e6:.0f}"
    assert by_name([out]).splitlines()[-1].startswith(f"| {out.name} | 1 | 0 |")  # stage 1 only
    stages = json.loads((out / "summary.json").read_text())["stages_table"]
    turns = [r["scan_turns"] for r in stages if r["modules"] == 3]
    scan_s = OmegaConf.load(out / ".hydra" / "config.yaml").replication.scan_turn_s
    first = scans([out]).splitlines()[2].split("|")
    assert [c.strip() for c in first[1:5]] == [
        out.name,
        "3",
        str(len(turns)),
        f"{statistics.median(turns) * scan_s:.0f}",
    ]
    # The summary says it too, for the run alone.
    scans_3 = json.loads((out / "summary.json").read_text())["scans"]["3"]
    assert scans_3["median_scan_s"] == statistics.median(turns) * scan_s
    assert scans_3["stages"] == len(turns)


def test_the_camera_detects_the_module_in_view(selfrep, genomes, tmp_path):
    code, _, err, out = run(
        selfrep,
        tmp_path,
        "camera",
        "--stages",
        "1",
        "--genomes",
        str(genomes),
        "debug=replicate",
        "obstacle_cue=true",
    )
    assert code == 0, err
    s = summary(out)
    assert s["detections"]["by"] == "camera" and s["detections"]["count"] >= 1
    assert s["vision_training"]["scenes"] == 300
    snaps = [m.data for m in read_messages(out / "log.mcap", ["/vision/snapshot"])]
    assert snaps and all(m["sensing"] == "camera" for m in snaps)
    assert any(m["seen"] and m["truth_in_view"] for m in snaps)
    # A "seen" is right only when the region the classifier judged lies on a spare.
    assert any(m["seen"] and m["region_on_module"] for m in snaps)
    from selfrep_cli.analysis.replication import is_right
    from selfrep_cli.record.channels import VisionSnapshot, from_message

    snapshots = [from_message(VisionSnapshot, m) for m in snaps]  # the data contract
    assert all(is_right(s) == bool(s.region_on_module) for s in snapshots if s.seen)
    assert {m["avoid"] for m in snaps} <= {-1, 0, 1}  # the flow cue, computed per snapshot
    counts = topic_counts(out / "log.mcap")
    assert counts["/camera/o1/image"] == counts["/camera/o1/truth"] == len(snaps)
    from layouts import check_layout

    check_layout("replicate", out / "log.mcap")
    assert (out / "classifier.json").is_file()


def test_colonies_in_other_worlds_share_one_eye(selfrep, genomes, tmp_path):
    """The eye's cache key holds what it is made from (its own `vision.seed`), not the
    world's seed: a second world trains no eye of its own."""
    cache = f"cache_dir={tmp_path / 'cache'}"
    sources = []
    for seed in (101, 102):
        code, _, err, out = run(
            selfrep, tmp_path, f"w{seed}", "--stages", "1", "--seed", str(seed),
            "--genomes", str(genomes), "debug=replicate", cache,
        )  # fmt: skip
        assert code == 0, err
        sources.append(summary(out)["artefacts"]["eye"])
    assert [s["source"] for s in sources] == ["made", "reused"]
    assert sources[0]["key"] == sources[1]["key"]


def test_the_same_seed_gives_the_same_event_times(selfrep, genomes, tmp_path):
    times = []
    for k in range(2):
        code, _, err, out = run(
            selfrep,
            tmp_path,
            f"same{k}",
            "--stages",
            "2",
            "sensing=oracle",
            "--genomes",
            str(genomes),
        )
        assert code == 0, err
        times.append(
            [
                (m.topic, m.data["organism"], m.data["time_s"])
                for m in read_messages(out / "log.mcap", ["/colony/notes", "/colony/state"])
            ]
        )
    assert times[0] == times[1]


def test_running_out_of_time_is_exit_1_with_a_report(selfrep, genomes, tmp_path):
    code, _, err, out = run(
        selfrep,
        tmp_path,
        "late",
        "--stages",
        "1",
        "sensing=oracle",
        "--genomes",
        str(genomes),
        "replication.stage_budget_s=3",
    )
    assert code == 1
    assert "ran out of its stage budget" in err and len(err.strip().splitlines()) == 1
    assert summary(out)["outcome"] == "failed"
    assert topic_counts(out / "log.mcap")["/colony/out_of_time"] == 1


def test_a_sweep_goes_on_past_a_job_out_of_time_and_exits_1(selfrep, genomes, tmp_path):
    """A replication out of time is a result: the sweep's other jobs still run."""
    code, _, err, out = run(
        selfrep,
        tmp_path,
        "sweep",
        "-m",
        "--stages",
        "1",
        "sensing=oracle",
        "--genomes",
        str(genomes),
        "replication.stage_budget_s=3,1000",
    )
    assert code == 1
    assert "1 of the sweep's jobs failed (the others ran)" in err, err
    assert "ran out of its stage budget" in err and len(err.strip().splitlines()) == 1
    assert summary(out / "0")["outcome"] == "failed"
    assert summary(out / "1")["outcome"] == "completed"


@pytest.mark.parametrize(
    "args, message",
    [
        (["--stages", "0"], "--stages must be 1 to 4"),
        (["--stages", "5"], "--stages must be 1 to 4"),
        (["--stages", "abc"], "Invalid value for '--stages'"),
        (["--generations", "0"], "--generations must be 1 to 7"),
        (["sensing=lidar"], "sensing: Invalid value 'lidar', expected one of [camera, oracle]"),
        (["brain.growth=graft"], "Invalid value 'graft', expected one of [compose, retrain]"),
        (["brain.growth=compose"], "genomes=evolved is the shipped library of one network"),
        (["brain.delays=3"], "the shipped library (genomes=evolved) is for the default body"),
        (["body.module.length=0.12"], "give genomes=null to train the networks for this one"),
        (["eye_regions=0"], "eye_regions must be a whole number ≥ 1, got 0"),
        (["replication.wander_s=0"], "replication.wander_after_s must be ≥ 0 seconds"),
        (["replication.turn_step_deg=-1"], "replication.turn_step_deg must be ≥ 0, got -1"),
        (
            ["factory=thesis", "factory.dispensers=[{x:1,y:0,yaw:0,stock:0}]"],
            "the factory has no stock",
        ),
    ],
)
def test_bad_input_is_one_line_and_exit_2(selfrep, tmp_path, args, message):
    code, _, err, out = run(selfrep, tmp_path, "bad", *args)
    assert code == 2, err
    assert message in err and len(err.strip().splitlines()) == 1, err
    assert not out.exists()


def test_bad_files_are_one_line_and_exit_2(selfrep, genomes, tiny_run, tmp_path):
    wrong = tmp_path / "wrong"
    wrong.mkdir()
    (wrong / "forward-2.json").write_text((genomes / "forward-3.json").read_text())
    broken = tmp_path / "broken"
    broken.mkdir()
    (broken / "forward-3.json").write_text("{not json")
    bad_classifier = tmp_path / "classifier.json"
    bad_classifier.write_text('{"format": "selfrep-vision-classifier"}')
    cases = [
        (["--genomes", str(wrong)], "forward-2 needs a 2-servo FTDNN"),
        (["--genomes", str(broken)], "is not readable JSON"),
        (["--genomes", str(tmp_path / "nowhere")], "is not a directory"),
        (["--classifier", str(bad_classifier)], "is unreadable"),
        (["--classifier", str(tmp_path / "none.json")], "does not exist"),
        (["--classifier", str(tiny_run / "genome.json")], "is unreadable"),
    ]
    for args, message in cases:
        code, _, err, _ = run(selfrep, tmp_path, "badfile", *args)
        assert code == 2 and message in err and len(err.strip().splitlines()) == 1, err


def _replicate_process(*args: str) -> subprocess.Popen:
    return subprocess.Popen(
        [sys.executable, "-m", "selfrep_cli.cli.app", "replicate", *args],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        env={**os.environ, "CI": "1", **SINGLE_THREADED},
    )


def test_ctrl_c_leaves_a_readable_log(genomes, tmp_path):
    out = tmp_path / "interrupted"
    proc = _replicate_process(
        "--out",
        str(out),
        "--stages",
        "4",
        "sensing=oracle",
        "--genomes",
        str(genomes),
        "replication.stage_budget_s=1000",
        "factory=thesis",
        "factory.dispensers=[{x:30,y:30,yaw:0,stock:1}]",
    )
    wait_for_cpu(proc, 8.0)  # past start-up, walking
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    # 130 from `main`; CPython may instead end the process by SIGINT itself once `main`
    # has reported it (a shell reports that as 130 too).
    assert proc.returncode in (130, -signal.SIGINT), err
    assert b"interrupted" in err and b"Traceback" not in err
    assert topic_counts(out / "log.mcap")["/scene"] > 0


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_live_streams_the_scene_to_a_websocket_client(genomes, tmp_path):
    websockets = pytest.importorskip("websockets")
    port = _free_port()
    proc = _replicate_process(
        "--out",
        str(tmp_path / "live"),
        "--live",
        f"live_port={port}",
        "--stages",
        "4",
        "sensing=oracle",
        "--genomes",
        str(genomes),
        "factory=thesis",
        # A spare out of reach and a long stage: the run outlasts the client's connection
        # under a loaded CI (at 900 s it once ended first); the test stops it.
        "factory.dispensers=[{x:30,y:30,yaw:0,stock:1}]",
        "replication.stage_budget_s=7200",
    )

    async def scene_frame(ws) -> bytes:
        while True:
            raw = await ws.recv()
            message = json.loads(raw) if isinstance(raw, str) else None
            if isinstance(message, dict) and message.get("op") == "advertise":
                scene = next((c for c in message["channels"] if c["topic"] == "/scene"), None)
                if scene is not None:
                    break
        await ws.send(
            json.dumps({"op": "subscribe", "subscriptions": [{"id": 1, "channelId": scene["id"]}]})
        )
        while True:
            frame = await ws.recv()
            if isinstance(frame, bytes) and frame[0] == 1:
                return frame

    async def first_scene() -> bytes:
        # The port may take connections before the server's handshake is ready: under a
        # loaded CI a first connection was reset once. Connect again, as a viewer would.
        for _ in range(200):
            try:
                async with await websockets.connect(
                    f"ws://127.0.0.1:{port}", subprotocols=["foxglove.sdk.v1"]
                ) as ws:
                    return await scene_frame(ws)
            except (OSError, websockets.exceptions.InvalidHandshake):
                await asyncio.sleep(0.1)
        raise AssertionError("no connection to the live server")

    try:
        frame = asyncio.run(asyncio.wait_for(first_scene(), timeout=60))
        assert len(frame) > 13  # opcode, subscription id, log time, then a SceneUpdate
    finally:
        proc.send_signal(signal.SIGINT)
        proc.communicate(timeout=60)


def test_two_generations_end_with_four_organisms(selfrep, composed_genomes, tmp_path):
    """The thesis's hand-placed world, eye (the largest region only) and composed brain, as
    experiment=replication runs them, at seed 0."""
    code, _, err, out = run(
        selfrep,
        tmp_path,
        "gen2",
        "--stages",
        "4",
        "--generations",
        "2",
        "factory=thesis",
        "eye_regions=1",
        "eye=thesis",
        "brain.growth=compose",
        "--genomes",
        str(composed_genomes),
    )
    assert code == 0, err
    s = summary(out)
    assert sorted(s["organisms"]["final"]) == ["o1.1.1", "o1.1.2", "o1.2.1", "o1.2.2"]
    assert set(s["organisms"]["final"].values()) == {3}
    assert s["organisms"]["identical_genomes"]
    assert s["factory"]["modules_taken"] == 9
    assert (out / "figures" / "population.png").is_file()
    assert (out / "figures" / "lineage.png").is_file()
    assert set(s["lineage"]["o1"]["children"]) == {"o1.1", "o1.2"}
    # The colony from above, drawn from the log: two frames per simulated second.
    import cv2

    video = cv2.VideoCapture(str(out / "figures" / "colony.mp4"))
    assert video.isOpened()
    frames = int(video.get(cv2.CAP_PROP_FRAME_COUNT))
    assert frames == s["video_frames"]
    assert abs(frames - 2 * s["timing"]["simulated_s"]) <= 2
    # evaluate reads the colony back from the log: who is left, when it doubled.
    code, _, err = selfrep("evaluate", str(out), "--out", str(tmp_path / "report"))
    assert code == 0, err
    import pandas as pd

    row = pd.read_csv(tmp_path / "report" / "tables" / "replicate.csv").iloc[0]
    assert row["organisms_at_end"] == 4 and row["identical_genomes"]
    doublings = [float(t) for t in str(row["doublings_s"]).split(", ")]
    births = sorted({o["born_s"] for o in s["lineage"].values() if o["parent"]})
    assert doublings[0] == pytest.approx(births[0], abs=0.5)  # the first fission
    assert doublings[1] == pytest.approx(births[-1], abs=0.5)  # the fourth organism's birth
    report = json.loads((tmp_path / "report" / "summary.json").read_text())
    verdict = next(c for c in report["claims"] if c["claim"] == "generations")["verdict"]
    assert verdict == "reproduced"
    _judged_again_as_logged(out, s)


def _judged_again_as_logged(out: Path, s: dict) -> None:
    """`python -m bench.rejudge`: the run's eye on the logged pictures gives every verdict
    and the summary's figures as logged; without the width test it calls other things
    modules; bad input is one line and exit 2."""
    root = Path(__file__).resolve().parents[1]

    def rejudge(*args: str) -> subprocess.CompletedProcess:
        command = [sys.executable, "-m", "bench.rejudge", *args]
        return subprocess.run(command, cwd=root, capture_output=True, text=True, timeout=300)

    same = rejudge(str(out))
    assert same.returncode == 0, same.stderr
    snaps = s["snapshots"]["in_trained_range"]
    taken, recognised = snaps["organism_taken_for_module"], snaps["detected_when_in_view"]
    assert f"reported): 0 of {s['snapshots']['count']}" in same.stdout
    assert "every verdict as logged" in same.stdout
    again = same.stdout.split("judged again:")[1]
    assert f"organism taken for a module {taken:.3f}" in again
    assert f"module recognised {recognised:.3f}" in again
    unwidthed = rejudge(str(out), "--width-margin", "none")
    assert unwidthed.returncode == 0, unwidthed.stderr
    changed = int(unwidthed.stdout.split("reported): ")[1].split(" of ")[0])
    assert changed > 0  # the thesis-world run's siblings, too wide, now called modules
    for bad, message in (
        ([str(out / "organisms")], "not a replicate run directory"),
        ([str(out), "--confidence", "1.5"], "--confidence"),
        ([str(out), "--eye-regions", "0"], "eye_regions must be"),
    ):
        result = rejudge(*bad)
        assert result.returncode == 2 and result.stderr.count("\n") == 1, result.stderr
        assert message in result.stderr


def test_three_generations_by_true_positions_grow_to_eight_organisms(selfrep, genomes, tmp_path):
    """A colony on a ring laid out for three generations (from the seed, no coordinate of
    the thesis's list), seen by true positions: 1 → 2 → 4 → 8, every replication docking
    three modules, one genome throughout."""
    code, _, err, out = run(
        selfrep,
        tmp_path,
        "gen3",
        "--stages",
        "4",
        "--generations",
        "3",
        "factory=ring",
        "sensing=oracle",
        "--genomes",
        str(genomes),
    )
    assert code == 0, err
    s = summary(out)
    final = s["organisms"]["final"]
    assert len(final) == 8 and set(final.values()) == {3}
    assert all(name.count(".") == 3 for name in final)  # o1.a.b.c: three fissions deep
    assert s["organisms"]["identical_genomes"]
    assert s["factory"]["modules_taken"] == 21  # 3 · (2^3 − 1)
    placed = s["factory"]["dispensers"]
    assert sum(d["stock"] for d in placed) >= 21 and {"x": 0.45, "y": 0.0} not in [
        {"x": d["x"], "y": d["y"]} for d in placed
    ]
    births = sorted(o["born_s"] for o in s["lineage"].values())
    assert len(births) == 15 and births[0] == 0  # o1, 2 children, 4, 8


@pytest.mark.parametrize(
    "obstacle, allowed",
    [((0.6, 0.25), {-1}), ((0.6, -0.25), {1}), ((2.2, 0.8), set()), (None, set())],
    ids=["near-left", "near-right", "far-left", "nothing"],
)
def test_the_flow_cue_of_a_walking_head_turns_away_from_a_near_organism_only(
    genomes, obstacle, allowed
):
    """A 4-module organism walks; another organism stands near on one side, far, or not at
    all. A look a second, frames a control tick apart, the head's swing (up to 3° in that
    tick) taken out: the cue turns away from the near one on most looks and never towards
    it, and says nothing of the far one or of nothing."""
    from selfrep_cli.behaviour import Scene, Watcher
    from selfrep_cli.behaviour.organism import Organism, repertoire, rollout_mind
    from selfrep_cli.body import BodyGenotype, ModuleGene, ServoGene
    from selfrep_cli.brain import GenomeLibrary, load_genome
    from selfrep_cli.vision.camera import CameraSpec, head_pose
    from selfrep_cli.vision.flow import StereoRig
    from selfrep_cli.world import FrictionModel, PhysicsSettings, World

    library = GenomeLibrary(
        "compose", {p.stem: load_genome(p) for p in Path(genomes).glob("*.json")}
    )
    world = World(PhysicsSettings(), FrictionModel())
    try:
        genotype = BodyGenotype.chain(4, ModuleGene(), ServoGene())
        body = world.add_body(genotype)
        if obstacle is not None:
            world.add_body(BodyGenotype.chain(3, ModuleGene(), ServoGene()), obstacle)
        scene = Scene(world, 24)
        mind = rollout_mind(body, repertoire(library, 3, None), "forward", 24, 0, blend_steps=120)
        scene.add(Organism("o", body, mind))
        rig = StereoRig(CameraSpec(width=64, height=64))
        look, lead = round(1.0 / world.physics.dt), round(rig.pair_s / world.physics.dt)
        verdicts, before = [], [None]

        def cue(s: Scene) -> None:
            step = s.now
            eye, yaw = head_pose(body)
            if step % look == look - lead:
                before[0] = (yaw, rig.frames(world.client, eye[0], eye[1], yaw))
            elif step % look == 0 and step and before[0] is not None:
                turned = yaw - before[0][0]
                now = rig.frames(world.client, eye[0], eye[1], yaw)
                verdicts.append(rig.turn(*rig.parallaxes(before[0][1], now, turned)))

        scene.run(20 * look, [Watcher(1, cue, final=True)])
    finally:
        world.close()
    fired = [v for v in verdicts if v]
    assert set(fired) <= allowed
    if allowed:
        assert len(fired) >= len(verdicts) // 2, verdicts


def _home_in(genomes: Path, spares: list[tuple[float, float]], **settings) -> list[dict]:
    """A 5-module organism homes (true positions) on spares placed at (distance m, bearing
    deg) from its lens; 60 s of stage budget. Returns the events."""
    import math

    from selfrep_cli.behaviour import Scene
    from selfrep_cli.behaviour.eyes import OracleEye
    from selfrep_cli.behaviour.organism import Organism
    from selfrep_cli.behaviour.policy import ReplicationPolicy, ReplicationSettings
    from selfrep_cli.behaviour.replication import Replication, replicating_mind
    from selfrep_cli.body import BodyGenotype, ModuleGene, ServoGene
    from selfrep_cli.brain import GenomeLibrary, load_genome
    from selfrep_cli.vision.camera import head_pose
    from selfrep_cli.world import FrictionModel, PhysicsSettings, World
    from selfrep_cli.world.factory import DispenserSpec, Factory, FactorySettings

    library = GenomeLibrary(
        "compose", {p.stem: load_genome(p) for p in Path(genomes).glob("*.json")}
    )
    world = World(PhysicsSettings(), FrictionModel())
    try:
        body = world.add_body(BodyGenotype.chain(5, ModuleGene(), ServoGene()))
        (x, y, _), yaw = head_pose(body)
        specs = [
            DispenserSpec(
                x + d * math.cos(yaw + math.radians(deg)),
                y + d * math.sin(yaw + math.radians(deg)),
                yaw=yaw + math.radians(deg) + math.pi / 2,
            )
            for d, deg in spares
        ]
        factory = Factory(world, FactorySettings(tuple(specs)), ModuleGene())
        events: list[dict] = []
        rules = Replication(factory, ReplicationSettings(stages=3, stage_budget_s=60.0, **settings))
        scene = Scene(world, 24, OracleEye(factory, range_m=3.0), rules, on_event=events.append)
        mind = replicating_mind(scene, body, library, ReplicationPolicy(rules.settings), None, 0.5)
        rules.start(scene, Organism("o", body, mind))
        scene.run(scene.done)
    finally:
        world.close()
    return events


def _docked(events: list[dict]) -> list[str]:
    return [e["spare"] for e in events if e["event"] == "docked"]


def test_homing_keeps_to_the_near_module_when_a_far_one_shows_between_looks(composed_genomes):
    """The head swings with the gait: a module 0.4 m away and 25° to the left drops out
    of view at every other look, and a far one 20° to the right shows instead. Steering
    to whichever is in view left a 5-module organism turning on the spot (seed 2 of two
    generations, 700 s); keeping to the nearer docks it."""
    spares, genomes = [(0.4, 25.0), (2.0, -20.0)], composed_genomes
    assert _docked(_home_in(genomes, spares)) == ["spare-0-1"]
    # Without it (and without the jump rule, which also keeps to the target here).
    assert _docked(_home_in(genomes, spares, farther_share=0.0, jump_deg=0.0)) == []
    # The jump rule alone keeps to it too: the far one is 45° off the target.
    assert _docked(_home_in(genomes, spares, farther_share=0.0)) == ["spare-0-1"]


def test_a_module_near_and_to_the_side_is_reached_by_backing_off(composed_genomes):
    """0.5 m away and 28° off, inside the arc a 5-module body turns on: it backs off until
    the module is ahead, then docks; without backing off it walks past and is lost."""
    spares = [(0.5, 28.0)]
    assert _docked(_home_in(composed_genomes, spares)) == ["spare-0-1"]
    assert _docked(_home_in(composed_genomes, spares, back_off=False)) == []


def test_a_sibling_taken_for_a_module_is_not_agreement_though_a_module_is_in_view():
    from selfrep_cli.analysis.replication import snapshot_agreement
    from selfrep_cli.record.channels import VisionSnapshot

    snaps = [
        VisionSnapshot("o1", seen=True, truth_in_view=True, region_on_module=True),
        VisionSnapshot(
            "o1", seen=True, truth_in_view=True, region_on_module=False, truth_organism_in_view=True
        ),  # the sibling taken for the module beside it
        VisionSnapshot("o1", seen=False, truth_in_view=False, truth_organism_in_view=True),
        VisionSnapshot("o1", seen=True, truth_in_view=False, region_on_module=False),
    ]
    report = snapshot_agreement(snaps)
    assert report["accuracy"] == 0.5
    assert report["detected_when_in_view"] == 0.5
    assert report["other_thing_taken_for_module"] == 2
    assert report["organism_in_view"] == 2
    assert report["organism_taken_for_module"] == 0.5  # of the two views with a sibling


def test_a_classifier_trained_under_other_settings_is_refused_in_one_line(selfrep, tmp_path):
    """An eye trained with Otsu's threshold never sees a module through the default
    threshold: the run is refused before it starts, not after 900 s of blindness."""
    trained = tmp_path / "otsu"
    code, _, err = selfrep(
        "train-vision", "--out", str(trained), "vision.threshold=otsu", "vision.scenes_per_class=4"
    )
    assert code == 0, err
    code, _, err = selfrep(
        "replicate", "--classifier", str(trained / "classifier.json"), "--out", str(tmp_path / "r")
    )
    assert code == 2 and len(err.strip().splitlines()) == 1, err
    assert "was trained with threshold=otsu; this run has threshold=below_background" in err


def _percepts(dispensers, until_s: float = 60.0, after_dock_s: float = 3.0):
    """Every percept o1's mind got, by step, in a world with these dispensers, until
    `after_dock_s` after its first dock; and whether any dispenser presented a second
    module by then."""
    from selfrep_cli.behaviour.eyes import build_eye
    from selfrep_cli.behaviour.mind import Mind
    from selfrep_cli.behaviour.policy import ReplicationSettings
    from selfrep_cli.behaviour.replication import ReplicationSetup, replication_scene
    from selfrep_cli.body import BodyGenotype, ModuleGene, ServoGene
    from selfrep_cli.brain.ideal import ideal_library
    from selfrep_cli.vision.eye import EyeSettings
    from selfrep_cli.vision.training import trained_eye
    from selfrep_cli.world import FrictionModel, PhysicsSettings, World
    from selfrep_cli.world.factory import FactorySettings

    eye = EyeSettings()
    cache = Path(os.environ["SELFREP_CACHE"])
    classifier, _, _ = trained_eye(eye.camera, eye.training, eye.module, cache)
    setup = ReplicationSetup(
        FactorySettings(tuple(dispensers)),
        ModuleGene(),
        BodyGenotype.chain(3, ModuleGene(), ServoGene()),
        ideal_library(),
        ReplicationSettings(stages=1),
        lambda factory: build_eye(eye, classifier, obstacle_cue=True, seed=4),
    )
    seen: list[tuple[int, object]] = []
    act = Mind.act

    def spy(mind, step, percept):
        seen.append((step, percept))
        return act(mind, step, percept)

    events: list[dict] = []
    with World(PhysicsSettings(), FrictionModel()) as world:
        Mind.act = spy
        try:
            scene = replication_scene(world, setup, 24, events.append)
            docked = lambda: next((e["time_s"] for e in events if e["event"] == "docked"), None)  # noqa: E731
            scene.run(
                lambda: (
                    scene.time_s > until_s
                    or (docked() is not None and scene.time_s > docked() + after_dock_s)
                )
            )
        finally:
            Mind.act = act
        restocked = any(p.serial > 1 for p in scene.rules.factory.presented.values())
    return seen, docked(), restocked


def test_what_no_sensor_can_see_leaves_every_percept_as_it_was():
    """Only what a robot can sense reaches its mind: the same world but for what no
    sensor of o1 reaches (three more modules in stock behind the dispenser it docks from,
    and a second dispenser with stock 4 m behind it, outside every camera's view) gives
    the same percept at every step, before its dock and after it (a stock beacon, as the
    percept once had, told them apart from the dock on)."""
    from selfrep_cli.world.factory import DispenserSpec

    ahead = DispenserSpec(0.45, 0.0, yaw=math.pi / 2, stock=1)
    plain, docked_at, _ = _percepts([ahead])
    hidden = [replace(ahead, stock=4), DispenserSpec(-4.0, 0.0, yaw=0.0, stock=3)]
    other, other_docked_at, restocked = _percepts(hidden)
    assert docked_at is not None and docked_at == other_docked_at
    assert not restocked, "a module presented in view would be a sensed difference"
    assert len(plain) == len(other) > 0
    looks = [p for _, p in plain if p.view is not None]
    assert looks and any(p.view.seen for p in looks), "the camera was read and saw the spare"
    assert [s for s, _ in plain] == [s for s, _ in other]
    assert [p for _, p in plain] == [p for _, p in other]


@pytest.mark.xdist_group("ray")  # one worker runs every Ray test: `ray stop` ends them all
def test_a_sweep_of_colonies_runs_on_a_local_ray_cluster(selfrep, genomes, tmp_path):
    """Two small colonies swept with the official Hydra Ray launcher, on a Ray cluster of
    its own (`ray start`, as a second machine would join it; `hydra/launcher=ray_cluster`):
    both runs complete, each in its own directory, and give what the same run gives alone."""
    pytest.importorskip("hydra_plugins.hydra_ray_launcher", reason="make setup-ray installs it")
    ray = Path(sys.executable).with_name("ray")
    port = _free_port()
    env = {**os.environ, "RAY_USAGE_STATS_ENABLED": "0"}
    head = [
        str(ray),
        "start",
        "--head",
        f"--port={port}",
        "--num-cpus=2",
        "--include-dashboard=false",
    ]
    subprocess.run(head, check=True, capture_output=True, env=env, timeout=120)
    try:
        common = ("--stages", "1", "sensing=oracle", "--genomes", str(genomes))
        code, _, err = selfrep(
            "replicate", "-m", *common, "seed=0,1", "hydra/launcher=ray_cluster",
            f"hydra.launcher.ray.init.address=127.0.0.1:{port}", "--out", str(tmp_path / "ray"),
        )  # fmt: skip
    finally:
        # The launcher made this test process a Ray driver; a driver whose cluster is gone
        # exits the whole process a minute later (Ray's GCS reconnect timeout), which took
        # the test worker, and whatever test it was running, with it. Disconnect first.
        import ray as ray_api

        ray_api.shutdown()
        subprocess.run([str(ray), "stop", "--force"], capture_output=True, env=env, timeout=120)
    assert code == 0, err
    swept = [summary(tmp_path / "ray" / str(seed)) for seed in (0, 1)]
    assert [s["organisms"]["final"] for s in swept] == [{"o1": 4}, {"o1": 4}]
    code, _, err, alone = run(selfrep, tmp_path, "alone", *common, "--seed", "1")
    assert code == 0, err  # the same run as the cluster's second, alone: the same stages
    assert swept[1]["stages_table"] == summary(alone)["stages_table"]
