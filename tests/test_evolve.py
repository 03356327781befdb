"""`selfrep evolve`: fitness on known paths, tiny runs end to end, back-ends, resume, errors."""

from __future__ import annotations

import json
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from selfrep_cli.behaviour.locomotion import locomotion_metrics
from selfrep_cli.brain import load_genome
from selfrep_cli.errors import RunFailed
from selfrep_cli.evolution.fitness import Fitness
from selfrep_cli.record import read_messages, topic_counts

TINY = ["debug=evolve"]


def path_metrics(com: np.ndarray, heading: np.ndarray, iterations: int = 100) -> dict:
    time_s = np.linspace(0.0, 10.0, len(com))
    return locomotion_metrics(time_s, com, heading, iterations, averaging_window_s=1.0)


def straight(distance: float, steps: int = 101) -> dict:
    com = np.stack([np.linspace(0.0, distance, steps), np.zeros(steps)], axis=1)
    return path_metrics(com, np.zeros(steps))


def test_fitness_of_straight_paths_is_signed_by_the_behaviour():
    forward, backward = straight(0.1), straight(-0.1)
    stride = Fitness.for_behaviour("auto", "forward")
    assert stride.kind == "stride"
    assert stride.score(forward) == pytest.approx(0.1)  # straight: the progress itself
    assert stride.score(backward) == pytest.approx(-0.1)
    reverse = Fitness.for_behaviour("auto", "backward")
    assert reverse.score(backward) == pytest.approx(0.1)
    signed = Fitness.for_behaviour("signed", "forward")
    assert signed.score(forward) == pytest.approx(0.01)
    assert signed.score(backward) == pytest.approx(-0.01)
    # Eq. 4.1 as written squares the x progress: backward scores as well as forward.
    thesis = Fitness.for_behaviour("thesis", "forward", alpha=1.0, beta=1.0)
    assert thesis.score(forward) == pytest.approx(0.01)
    assert thesis.score(backward) == pytest.approx(0.01)


def test_drift_is_punished():
    steps = 101
    com = np.stack([np.linspace(0.0, 0.1, steps), np.linspace(0.0, 0.02, steps)], axis=1)
    drifting = path_metrics(com, np.zeros(steps))
    signed = Fitness.for_behaviour("signed", "forward", alpha=1.0, beta=10.0)
    assert signed.score(drifting) == pytest.approx(0.01 - 10 * 0.02**2)
    thesis = Fitness.for_behaviour("thesis", "forward", alpha=1.0, beta=1.0)
    assert thesis.score(drifting) == pytest.approx(0.01 - 0.02**2)
    # stride keeps the progress while the drift is within about β of it: 20 % drift at
    # β = 0.03 leaves almost nothing.
    stride = Fitness.for_behaviour("stride", "forward")
    assert stride.score(drifting) < 0.001 * stride.score(straight(0.1))


def test_a_turn_on_the_spot_scores_its_angle():
    steps = 101
    heading = np.radians(np.linspace(0.0, 30.0, steps))
    turn = path_metrics(np.zeros((steps, 2)), heading)
    # Each end's heading is its mean over one second: 30° less 1.5° at either end.
    assert turn["heading_change_deg"] == pytest.approx(27.0, abs=0.5)
    assert Fitness.for_behaviour("auto", "anticlockwise").kind == "turn"  # exploring
    pivot = Fitness.for_behaviour("auto", "anticlockwise", refining=True)
    assert pivot.kind == "pivot"
    assert pivot.score(turn) == pytest.approx(math.radians(turn["heading_change_deg"]))
    spin = Fitness.for_behaviour("spin", "anticlockwise")
    assert spin.score(turn) == pytest.approx(math.radians(turn["heading_change_deg"]))
    assert Fitness.for_behaviour("auto", "clockwise").score(turn) < 0
    assert Fitness.for_behaviour("auto", "clockwise", refining=True).score(turn) < 0
    # Moving the centre of mass 5 cm while turning halves the spin score (β = 20).
    com = np.stack([np.linspace(0.0, 0.05, steps), np.zeros(steps)], axis=1)
    moving = path_metrics(com, heading)
    assert spin.score(moving) == pytest.approx(spin.score(turn) / 2, rel=0.02)
    linear = Fitness.for_behaviour("turn", "anticlockwise", beta=10.0)
    assert linear.score(moving) == pytest.approx(spin.score(turn) - 0.5, rel=0.02)
    # The pivot keeps a quarter of the turn after 5 cm of travel (β = 3 cm: 9/(9 + 25)).
    assert pivot.score(moving) == pytest.approx(pivot.score(turn) * 9 / 34, rel=0.02)


def summary(run: Path) -> dict:
    return json.loads((run / "summary.json").read_text())


@pytest.fixture(scope="module")
def serial_run(tmp_path_factory) -> Path:
    from selfrep_cli.cli.app import main

    out = tmp_path_factory.mktemp("evolve") / "serial"
    assert main(["evolve", "--out", str(out), *TINY, "evolve.backend=serial"]) == 0
    return out


def test_a_tiny_run_writes_everything_and_never_loses_to_its_start(serial_run: Path):
    s = summary(serial_run)
    # The start, two generations exploring, two refining in up to two runs (one from each
    # exploring run's best that beat the start), each run's start scored again.
    refining = [r for r in s["strategy"]["runs"] if r["phase"] == "refine"]
    assert s["strategy"]["refine_starts"] == 2 and 1 <= len(refining) <= 2
    # A walk's refining (`stride`) does not tighten: only a turn's `pivot` does.
    assert s["strategy"]["refine_anneal"] and not any("start_travel_m" in r for r in refining)
    assert s["strategy"]["generations"] == 4
    assert s["timing"]["evaluations"] == 1 + 4 * 4 + len(refining)
    assert [p["phase"] for p in s["fitness"]["phases"]] == ["explore", "refine"]
    assert s["evolved"]["fitness"] >= s["start"]["fitness"]
    # The frozen genome scores what the evolution measured when manoeuvre's rollout
    # replays it.
    assert s["evolved"]["replayed_fitness"] == pytest.approx(s["evolved"]["fitness"], abs=1e-12)
    for name in ("genome.json", "start_genome.json", "checkpoint.npz", "generations.csv"):
        assert (serial_run / name).is_file(), name
    for fig in ("fitness", "paths", "freerun"):
        assert (serial_run / "figures" / f"{fig}.png").is_file()
    assert s["evolved_free_run"]["in_words"]
    assert s["timing"]["real_time_factor"] > 1
    counts = topic_counts(serial_run / "log.mcap")
    assert counts["/evolve/generation"] == 4
    assert {"/scene", "/tf", "/organism/o1/pose", "/organism/o1/joints"} <= set(counts)
    gens = [m.data for m in read_messages(serial_run / "log.mcap", ["/evolve/generation"])]
    assert [g["generation"] for g in gens] == [1, 2, 3, 4]  # 0 is the starting genome
    assert [g["phase"] for g in gens] == [0, 0, 1, 1]
    assert all(g["best"] >= g["mean"] >= g["worst"] for g in gens)


def test_an_evolved_turn_records_the_dispatch_it_was_evolved_in(selfrep, tmp_path):
    """`selfrep evolve` turns the 4-module body in the thesis's 2 → 1 → 3, so its turn says
    so, and replication (or a library given it) turns it in that order; a walk records none."""
    from selfrep_cli.brain import GenomeLibrary

    out = tmp_path / "turn"
    code, _, err = selfrep("evolve", "--behaviour", "anticlockwise", *TINY, "--out", str(out))
    assert code == 0, err
    turn = load_genome(out / "genome.json")
    assert turn.training["turn_order"] == "thesis"
    assert GenomeLibrary("retrain", {"anticlockwise-3": turn}).turn_order(3) == "thesis"


def test_the_evolved_genome_replays_in_manoeuvre(selfrep, serial_run: Path, tmp_path):
    genome = load_genome(serial_run / "genome.json")
    assert "turn_order" not in genome.training, "a walk has no turn order"
    assert genome.training["evolved"]["generations"] == 4
    assert genome.signal == load_genome(serial_run / "start_genome.json").signal
    code, _, err = selfrep(
        "manoeuvre",
        "--genome",
        str(serial_run / "genome.json"),
        "--iterations",
        "20",
        "--out",
        str(tmp_path / "replay"),
        "camera_rate_hz=0",
    )
    assert code == 0, err
    replayed = summary(tmp_path / "replay")["metrics"]["progress_per_100_iterations_m"]
    assert replayed == pytest.approx(
        summary(serial_run)["evolved"]["progress_per_100_iterations_m"], abs=1e-12
    )


def test_a_local_pool_gives_the_serial_result(selfrep, serial_run: Path, tmp_path):
    out = tmp_path / "local"
    code, _, err = selfrep("evolve", "--out", str(out), *TINY, "evolve.workers=2")
    assert code == 0, err
    assert summary(out)["backend"] == {"name": "local", "workers": 2, "ray_address": None}
    assert (out / "genome.json").read_bytes() == (serial_run / "genome.json").read_bytes()
    assert summary(out)["evolved"]["fitness"] == summary(serial_run)["evolved"]["fitness"]


@pytest.mark.xdist_group("ray")  # one worker runs every Ray test: `ray stop` ends them all
def test_ray_gives_the_local_result(selfrep, serial_run: Path, tmp_path):
    pytest.importorskip("ray", reason="make test installs the [ray] extra")
    out = tmp_path / "ray"
    code, _, err = selfrep("evolve", "--out", str(out), *TINY, "evolve.backend=ray")
    assert code == 0, err
    assert (out / "genome.json").read_bytes() == (serial_run / "genome.json").read_bytes()


def _selfrep_process(*args: str) -> subprocess.Popen:
    return subprocess.Popen(
        [sys.executable, "-m", "selfrep_cli.cli.app", *args],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        env={**os.environ, "CI": "1"},
    )


def _phase(checkpoint: Path) -> int | None:
    import json

    import numpy as np

    try:
        with np.load(checkpoint, allow_pickle=False) as saved:
            return json.loads(str(saved["meta"]))["phase"]
    except (OSError, ValueError, KeyError):
        return None


def test_kill_9_then_resume_reaches_the_uninterrupted_result(selfrep, tmp_path):
    """Killed while refining (its strategies built from the exploring runs' bests), resumed
    from the data checkpoint: the same genome, byte for byte."""
    args = [
        *TINY,
        "--generations",
        "3",
        "evolve.refine_generations=12",
        "evolve.backend=serial",
        "evolve.refine_starts=2",
        "seed=1",  # both exploring runs beat the start here: two refining runs
    ]
    whole = tmp_path / "whole"
    assert selfrep("evolve", "--out", str(whole), *args)[0] == 0

    cut = tmp_path / "cut"
    proc = _selfrep_process("evolve", "--out", str(cut), *args)
    deadline = time.monotonic() + 120
    while _phase(cut / "checkpoint.npz") != 1 and time.monotonic() < deadline:
        time.sleep(0.02)
    time.sleep(0.2)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    assert not (cut / "summary.json").exists(), "the run ended before it was killed"

    code, _, err = selfrep("evolve", "--resume", str(cut))
    assert code == 0, err
    assert (cut / "genome.json").read_bytes() == (whole / "genome.json").read_bytes()
    resumed, uninterrupted = summary(cut), summary(whole)
    refining = [r["why"] for r in uninterrupted["strategy"]["runs"] if r["phase"] == "refine"]
    assert refining == ["refine the best", "refine another"], "both refining runs ran"
    assert resumed["strategy"]["runs"] == uninterrupted["strategy"]["runs"]
    assert resumed["evolved"]["fitness"] == uninterrupted["evolved"]["fitness"]
    assert resumed["timing"]["evaluations"] == uninterrupted["timing"]["evaluations"]
    # The killed run's log is kept; the new one holds every generation.
    assert (cut / "log.interrupted-1.mcap").is_file()
    assert topic_counts(cut / "log.mcap")["/evolve/generation"] == 15


@pytest.mark.parametrize(
    "args, message",
    [
        (["evolve.population=1"], "evolve.population must be 2 to 10000"),
        (["evolve.sigma0=0"], "evolve.sigma0 must be a positive number"),
        (["evolve.sigma0=-0.1"], "evolve.sigma0 must be a positive number"),
        (["evolve.backend=mpi"], "Invalid value 'mpi', expected one of [serial, local, ray]"),
        (["fitness.kind=speed"], "Invalid value 'speed', expected one of [auto, thesis"),
        (["fitness.kind=spin"], "scores turns"),
        (["fitness.beta=0"], "fitness.kind=stride needs fitness.beta > 0"),  # found by fuzzing
        (["behaviour=clockwise", "fitness.refine_beta=0"], "kind=pivot needs fitness.beta > 0"),
        (["evolve.start=random"], "Invalid value 'random', expected one of [trained, scratch]"),
        (["evolve.workers=0"], "evolve.workers must be 1 to 1024"),
        (["evolve.ray_address=127.0.0.1:1"], "it needs evolve.backend=ray"),
        (["--generations", "0"], "evolve.generations must be 1 to 100000"),
        (["evolve.fresh_starts=-1"], "evolve.fresh_starts must be 0 to 100"),
        (["evolve.refine_starts=0"], "evolve.refine_starts must be 1 to 100"),
        (["evolve.refine_anneal=maybe"], "evolve.refine_anneal: Value 'maybe' is not a valid bool"),
        (
            ["evolve.fresh_start_after=0"],
            "evolve.fresh_start_after must be 1 to 100",
        ),
    ],
)
def test_bad_values_are_one_line_and_exit_2(selfrep, tmp_path, args, message):
    code, _, err = selfrep("evolve", "--out", str(tmp_path / "bad"), *TINY, *args)
    assert code == 2
    assert message in err and len(err.strip().splitlines()) == 1, err
    assert not (tmp_path / "bad").exists()  # a refused run leaves nothing behind


def test_an_unreachable_ray_cluster_is_refused_quickly(selfrep, tmp_path):
    pytest.importorskip("ray", reason="make test installs the [ray] extra")
    started = time.monotonic()
    code, _, err = selfrep(
        "evolve",
        *TINY,
        "evolve.backend=ray",
        "evolve.ray_address=127.0.0.1:1",
        "--out",
        str(tmp_path / "r"),
    )
    assert code == 2 and "nothing answers there" in err
    assert time.monotonic() - started < 30


def test_a_genome_of_the_wrong_shape_is_refused(selfrep, serial_run, tmp_path):
    code, _, err = selfrep(
        "evolve",
        "--genome",
        str(serial_run / "genome.json"),
        "--modules",
        "5",
        *TINY,
        "--out",
        str(tmp_path / "g"),
    )
    assert code == 2 and "drives 3 servos, but a 5-module body has 4" in err


def test_resume_refuses_what_is_not_a_stopped_evolve_run(selfrep, tiny_run, serial_run, tmp_path):
    code, _, err = selfrep("evolve", "--resume", str(tmp_path / "nowhere"))
    assert code == 2 and "no such directory" in err
    code, _, err = selfrep("evolve", "--resume", str(tiny_run))
    assert code == 2 and "a train-cpg run, not an evolve run" in err
    code, _, err = selfrep("evolve", "--resume", str(serial_run), "evolve.sigma0=0.5")
    assert code == 2 and "--resume continues a run with the config it started with" in err
    broken = tmp_path / "broken"
    broken.mkdir()
    (broken / "checkpoint.npz").write_bytes(b"not a checkpoint")
    (broken / ".hydra").mkdir()
    for name in ("overrides.yaml", "hydra.yaml", "config.yaml"):
        (broken / ".hydra" / name).write_text((serial_run / ".hydra" / name).read_text())
    code, _, err = selfrep("evolve", "--resume", str(broken))
    assert code == 2 and "is unreadable" in err and len(err.strip().splitlines()) == 1


@pytest.fixture(scope="module")
def task(serial_run: Path):
    from selfrep_cli.behaviour import RolloutSpec, manoeuvre_plan
    from selfrep_cli.body import BodyGenotype, ModuleGene, ServoGene
    from selfrep_cli.evolution.backends import EvaluationTask
    from selfrep_cli.world import FrictionModel, PhysicsSettings

    spec = RolloutSpec(
        BodyGenotype.chain(4, ModuleGene(), ServoGene()),
        PhysicsSettings(),
        FrictionModel(),
        manoeuvre_plan("forward", 3),
        lag_periods=1 / 3,
        tick_steps=24,
        iterations=20,
    )
    genome = load_genome(serial_run / "start_genome.json")
    return EvaluationTask(spec, genome, (Fitness.for_behaviour("auto", "forward"),))


def test_a_reset_world_scores_like_a_new_one(task):
    from selfrep_cli.evolution.backends import evaluate_candidate
    from selfrep_cli.world import World

    x = task.base.flat_weights()
    other = x + 0.01 * np.random.default_rng(0).standard_normal(x.size)
    with (
        World(task.spec.physics, task.spec.friction) as used,
        World(task.spec.physics, task.spec.friction) as fresh,
    ):
        evaluate_candidate(task, used, other)
        assert evaluate_candidate(task, used, x) == evaluate_candidate(task, fresh, x)


def test_a_worker_error_or_death_fails_the_evaluation_never_hangs(task):
    from selfrep_cli.evolution.backends import LocalPoolEvaluator

    pool = LocalPoolEvaluator(task, workers=2)
    try:
        with pytest.raises(ValueError, match="weights for a genome with"):
            pool.evaluate([np.zeros(3)])  # the worker's own error comes back
        x = task.base.flat_weights()
        futures = [pool.pool.submit(time.sleep, 30), pool.pool.submit(time.sleep, 30)]
        time.sleep(0.5)
        for pid in list(pool.pool._processes):
            os.kill(pid, signal.SIGKILL)
        with pytest.raises(RunFailed, match="worker process died"):
            pool.evaluate([x])
        del futures
    finally:
        pool.close()


def test_a_checkpoint_is_data_and_names_no_code_but_pycmas(selfrep, serial_run, tmp_path):
    """A run directory from someone else cannot make --resume run code: the checkpoint is
    arrays and JSON, and the only objects it may ask for are pycma's own classes."""
    import json

    import numpy as np

    with np.load(serial_run / "checkpoint.npz", allow_pickle=False) as saved:
        arrays = {k: saved[k] for k in saved.files}
    meta = json.loads(str(arrays["meta"]))
    assert meta["format"] == "selfrep-evolve-checkpoint" and "es" in meta["strategy"]["state"]
    meta["strategy"]["state"]["es"]["children"]["planted"] = {
        "class": "os:system",
        "data": {},
        "children": {},
    }
    forged = tmp_path / "forged"
    forged.mkdir()
    for name in (".hydra",):
        import shutil

        shutil.copytree(serial_run / name, forged / name)
    arrays["meta"] = np.array(json.dumps(meta))
    np.savez(forged / "checkpoint.npz", **arrays)
    code, _, err = selfrep("evolve", "--resume", str(forged))
    assert code == 2 and "may not ask for a os:system" in err, err


def test_a_library_evolves_every_sub_network_on_its_stage_bodies(selfrep, tmp_path):
    out = tmp_path / "library"
    code, _, err = selfrep(
        "evolve",
        "--library",
        "debug=evolve_library",
        "brain.growth=compose",
        "behaviours=[forward,anticlockwise]",
        "--out",
        str(out),
    )
    assert code == 0, err
    s = summary(out)
    assert s["body_turns"] == [], "a composed sub-network turns several bodies: one recipe"
    assert [row["modules"] for row in s["stages"]] == [3, 4, 5, 6]
    for row in s["stages"]:
        for library in ("trained", "evolved"):
            assert {
                "forward_per_100_iterations_m",
                "turn_per_100_iterations_deg",
                "scan_360_s",
            } <= (set(row[library]))
    names = {"forward-2", "forward-3", "anticlockwise-2", "anticlockwise-3"}
    assert {p.stem for p in (out / "library").glob("*.json")} == names
    counts = topic_counts(out / "log.mcap")
    assert all(counts[f"/evolve/{n}/generation"] == 2 for n in names)  # 1 exploring, 1 refining
    # replicate reads it as its genome library.
    code, _, err = selfrep(
        "replicate",
        "--stages",
        "1",
        "sensing=oracle",
        "--genomes",
        str(out / "library"),
        "brain.growth=compose",
        "replication.stage_budget_s=5",
        "--out",
        str(tmp_path / "r"),
    )
    assert code in (0, 1), err
    assert "scan_360_s" in summary(tmp_path / "r")["stage_rollouts"][0]


def test_a_retrained_library_evolves_one_turn_per_stage_body(selfrep, tmp_path):
    """A retrained library (here experiment=library_thesis_turn's, with a body's own
    period): one network per stage body, the turns evolved, the walks kept as trained."""
    out = tmp_path / "library"
    own = (  # the 4-module turn's own recipe, the 3-module turn's own period
        "body_turns=[{modules:4,evolve:{generations:2},turn_fitness:{kind:turn,refine_kind:pivot}},"
        "{modules:3,period:12}]"
    )
    named = "experiment=library_thesis_turn"  # the thesis's order, the 4-module body's recipe
    args = ["evolve", "--library", named, "debug=evolve_library", own, "--out", str(out)]
    code, _, err = selfrep(*args)
    assert code == 0, err
    s = summary(out)
    assert s["growth"] == "retrain"
    assert s["body_turns"][0]["evolve"] == {"generations": 2}
    generations = {
        n: len((out / f"anticlockwise-{n}" / "history.jsonl").read_text().splitlines())
        for n in (2, 3, 4, 5)
    }
    assert generations == {2: 2, 3: 3, 4: 2, 5: 2}, "one exploring more on the 4-module body"
    from selfrep_cli.evolution.checkpoint import load_checkpoint

    refining = load_checkpoint(out / "anticlockwise-3").runs[-1]
    assert refining["phase"] == "refine" and refining["start_travel_m"] > 0, "pivot tightens"
    assert "start_travel_m" not in load_checkpoint(out / "anticlockwise-2").runs[-1], "spin"
    table = (out / "stages.md").read_text().splitlines()
    rows = [line.split("|")[1].strip() for line in table if line.startswith("| ") and "→" in line]
    assert rows == ["3", "4", "5", "6"]
    names = {f"{b}-{n}" for b in ("forward", "anticlockwise") for n in (2, 3, 4, 5)}
    assert {p.stem for p in (out / "library").glob("*.json")} == names
    for name in names:
        genome = load_genome(out / "library" / f"{name}.json")
        evolved = [int(name.rsplit("-", 1)[1]) + 1] if name.startswith("anti") else None
        assert genome.training.get("evolved_on_bodies") == evolved, name
        order = "thesis" if name.startswith("anti") else None  # replayed as it was scored
        assert genome.training.get("turn_order") == order, name
        assert genome.signal["period"] == (12 if name == "anticlockwise-2" else 24), name
    assert s["turn_order"] == "thesis"
    counts = topic_counts(out / "log.mcap")
    assert {t for t in counts if t.startswith("/evolve/")} == {
        f"/evolve/anticlockwise-{n}/generation" for n in (2, 3, 4, 5)
    }
    # Composition would turn the 6-module chain with a turn evolved on 4 modules alone.
    args = ["replicate", "sensing=oracle", "--genomes", str(out / "library")]
    code, _, err = selfrep(*args, "brain.growth=compose", "--out", str(tmp_path / "c"))
    assert code == 2 and "brain.growth=retrain" in err and "Traceback" not in err, err
    code, _, err = selfrep(
        *args,
        "--stages",
        "1",
        "brain.growth=retrain",
        "replication.stage_budget_s=5",
        "--out",
        str(tmp_path / "r"),
    )
    assert code in (0, 1), err
    assert summary(tmp_path / "r")["growth"] == "retrain"
    # Its networks have two periods: not composable, so no composed rows beside.
    assert {r["growth"] for r in summary(tmp_path / "r")["stage_rollouts"]} == {"retrain"}


@pytest.mark.parametrize(
    "args, message",
    [
        (["behaviours=[backward]"], "behaviours must list forward and/or anticlockwise"),
        (["turn_fitness.kind=stride"], "fitness.kind=stride scores walks"),
        (["turn_order=sideways"], "turn_order: Invalid value 'sideways'"),
        (["body_turns=[{modules:7}]"], "body_turns[0].modules must be a stage body"),
        (["body_turns=[{modules:4,walk:1}]"], "body_turns[0] may set modules, period, evolve"),
        (["body_turns=[{modules:3,period:2}]"], "body_turns[0].period must be 4 to 48 ticks"),
        (["body_turns=[{modules:4,evolve:5}]"], "body_turns[0].evolve must be a mapping"),
    ],
)
def test_bad_library_values_are_one_line_and_exit_2(selfrep, tmp_path, args, message):
    out = str(tmp_path / "x")
    code, _, err = selfrep("evolve", "--library", *args, "debug=evolve_library", "--out", out)
    assert code == 2 and message in err and "Traceback" not in err, err


def test_a_given_turn_evolved_under_another_dispatch_is_refused(selfrep, tmp_path):
    """A turn network is replayed in the dispatch it was evolved under, so a library run
    that keeps it and would dispatch it otherwise refuses it before any work."""
    import json
    import shutil

    from selfrep_cli.brain.library import SHIPPED_LIBRARY

    given = tmp_path / "given"
    shutil.copytree(SHIPPED_LIBRARY, given)
    path = given / "anticlockwise-3.json"
    genome = json.loads(path.read_text())
    genome["training"]["turn_order"] = "forward"
    path.write_text(json.dumps(genome))
    args = ["evolve", "--library", "--genomes", str(given), "--out", str(tmp_path / "x")]
    kept = "behaviours=[forward]"  # the turns are kept as given, not evolved again
    code, _, err = selfrep(*args, kept, "turn_order=thesis", "debug=evolve_library")
    assert code == 2 and "turn_order=forward" in err and "Traceback" not in err, err
    # A turn evolved from a given start keeps its wave: another period asked is refused.
    period = "body_turns=[{modules:3,period:8}]"
    code, _, err = selfrep(*args, period, "debug=evolve_library")
    assert code == 2 and "holds anticlockwise-2 on a 12-tick wave" in err, err
    assert "Traceback" not in err, err


def test_evolved_genomes_are_also_scored_on_rollouts_they_were_not_evolved_on(serial_run: Path):
    """Evolution keeps the best on one noise-free rollout; the summary and the log also
    score both genomes with servo noise at other seeds, which evaluate's evolution claim
    judges (in-sample beside)."""
    import json

    from selfrep_cli.analysis.evaluation import EXTRACTORS
    from selfrep_cli.record import read_log

    summary = json.loads((serial_run / "summary.json").read_text())
    unseen = summary["out_of_sample"]
    assert unseen["servo_noise_rad"] > 0 and len(unseen["seeds"]) >= 3
    evolved = unseen["evolved"]["progress_per_100_iterations_m"]
    assert evolved != summary["evolved"]["progress_per_100_iterations_m"]  # another rollout
    rows = EXTRACTORS["evolve"]["evolve"](read_log(serial_run / "log.mcap"), serial_run)
    assert rows[0]["unseen_evolved_progress_per_100_iterations_m"] == evolved


def test_a_checkpoint_stays_the_same_size_as_the_run_goes_on(serial_run: Path):
    """Each generation's record is appended to history.jsonl; the checkpoint holds the
    state and the count of records, so it does not grow with the history."""
    import json

    import numpy as np

    with np.load(serial_run / "checkpoint.npz", allow_pickle=False) as saved:
        meta = json.loads(str(saved["meta"]))
    lines = (serial_run / "history.jsonl").read_text().splitlines()
    assert "history" not in meta and meta["history_records"] == len(lines) > 1
    assert [json.loads(line)["generation"] for line in lines] == list(range(1, len(lines) + 1))


def test_a_fresh_start_is_trained_from_the_seed_after_those_tried(tmp_path):
    """`evolve.fresh_starts`: the job's source of fresh starts trains from the seed after
    every one its start was trained from and keeps it as the run's start_genome.json; a
    run given its genome has none."""
    from hydra import compose, initialize_config_dir

    from selfrep_cli.cli.hydra_bridge import config_dir
    from selfrep_cli.config import schema
    from selfrep_cli.evolution.checkpoint import EvolutionState
    from selfrep_cli.jobs import evolve as job

    schema.register()
    with initialize_config_dir(version_base="1.3", config_dir=str(config_dir())):
        cfg = compose("evolve", [*TINY, "seed=5", "evolve.fresh_starts=1"])
        off = compose("evolve", [*TINY, "seed=5", "evolve.fresh_starts=0"])
    fresh = job._fresh_genome(job.parse(cfg), tmp_path)
    assert fresh is not None and job._fresh_genome(job.parse(off), tmp_path) is None
    state = EvolutionState.__new__(EvolutionState)
    state.start_attempts = [{"seed": 5}, {"seed": 6}]
    genome, tried = fresh(state)
    assert tried[0]["seed"] == 7
    kept = load_genome(tmp_path / "start_genome.json")
    assert np.array_equal(kept.flat_weights(), genome.flat_weights())


def test_the_evolve_table_has_a_row_per_run_and_refuses_what_is_not_one(
    serial_run: Path, tmp_path, capsys
):
    from bench.evolve_table import main as evolve_table

    assert evolve_table([str(serial_run)]) == 0
    header, _, row = capsys.readouterr().out.splitlines()
    assert header.startswith("| behaviour | seed |") and row.startswith("| forward | ")
    assert evolve_table([str(tmp_path)]) == 2
    assert "no evolve run" in capsys.readouterr().err
