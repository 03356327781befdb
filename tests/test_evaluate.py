"""`selfrep evaluate`: metrics recomputed from small synthetic logs, verdicts that follow the
numbers, and logs that are cut off, missing or not MCAP at all."""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from selfrep_cli.analysis.claims import judge_claims
from selfrep_cli.record import RunLog
from selfrep_cli.record.channels import OrganismPose, ServoAngles, TrainLoss

MANOEUVRE_CONFIG = """
behaviour: {behaviour}
modules: 4
iterations: 100
genome: null
pulse_servo: 3
controller: {{tick: 0.1}}
signal: {{period: 24, servo_limit: 0.5}}
world: {{friction: {{model: lateral}}}}
"""


def manoeuvre_log(
    run: Path, behaviour: str, dx: float, turn_deg: float, seed: int = 0, modules: int = 4
) -> Path:
    """A 10 s manoeuvre at 30 Hz that moves the centre of mass `dx` along x and turns."""
    run.mkdir(parents=True)
    config = MANOEUVRE_CONFIG.format(behaviour=behaviour).replace(
        "modules: 4", f"modules: {modules}"
    )
    meta = {
        "run": {"command": "manoeuvre", "seed": str(seed)},
        "config": {"yaml": config + f"seed: {seed}\n"},
    }
    with RunLog(run / "log.mcap", meta) as log:
        log.json_channel("/organism/o1/pose", OrganismPose)
        for k in range(301):
            t = k / 30
            pose = {"x": dx * t / 10, "y": 0.0, "heading": math.radians(turn_deg) * t / 10}
            log.log("/organism/o1/pose", pose, t)
    return run


def train_cpg_log(run: Path, holds: bool) -> Path:
    run.mkdir(parents=True)
    meta = {
        "run": {"command": "train-cpg", "seed": "0"},
        "config": {
            "yaml": "signal: {name: travelling, servos: 2, servo_limit: 0.5}\n"
            f"train: {{seed: {int(holds)}}}"
        },
    }
    t = np.arange(24 * 60)
    wave = 0.4 * np.stack([np.sin(2 * np.pi * t / 24), np.sin(2 * np.pi * (t - 6) / 24)], 1)
    generated = wave if holds else wave * np.exp(-t / 100)[:, None]
    with RunLog(run / "log.mcap", meta) as log:
        log.json_channel("/train/loss", TrainLoss)
        for epoch in range(201):
            log.log(
                "/train/loss",
                {"epoch": epoch, "train_mse": 0.9 * 10 ** (-epoch / 25), "val_mse": None},
                float(epoch),
            )
        log.json_channel("/cpg/target", ServoAngles)
        log.json_channel("/cpg/generated", ServoAngles)
        for step in range(len(t)):
            log.log("/cpg/target", {"step": step, "angles": wave[step].tolist()}, step * 0.1)
            log.log(
                "/cpg/generated", {"step": step, "angles": generated[step].tolist()}, step * 0.1
            )
    return run


def evaluate(selfrep, out: Path, *runs: Path) -> tuple[int, str, dict]:
    code, _, err = selfrep("evaluate", *map(str, runs), "--out", str(out))
    summary = json.loads((out / "summary.json").read_text()) if code == 0 else {}
    return code, err, summary


def claim(summary: dict, key: str) -> dict:
    return next(c for c in summary["claims"] if c["claim"] == key)


def test_metres_and_degrees_are_recomputed_from_the_pose_channel(selfrep, tmp_path):
    fwd = manoeuvre_log(tmp_path / "fwd", "forward", dx=0.1, turn_deg=0.0)
    acw = manoeuvre_log(tmp_path / "acw", "anticlockwise", dx=0.0, turn_deg=30.0)
    code, err, _ = evaluate(selfrep, tmp_path / "report", fwd, acw)
    assert code == 0, err
    rows = pd.read_csv(tmp_path / "report" / "tables" / "manoeuvre.csv").set_index("behaviour")
    assert rows.loc["forward", "displacement_per_100_iterations_m"] == pytest.approx(0.1, rel=1e-3)
    # The heading's ends are means over one wave period (2.4 s): 30° less 3.6° at each end.
    assert rows.loc["anticlockwise", "turn_per_100_iterations_deg"] == pytest.approx(22.8, abs=0.3)
    assert (tmp_path / "report" / "REPRODUCTION.md").is_file()
    assert (tmp_path / "report" / "figures" / "fig5_4_manoeuvres.png").is_file()


def test_the_same_experiment_twice_counts_once(selfrep, tmp_path):
    one = manoeuvre_log(tmp_path / "a", "forward", dx=0.1, turn_deg=0.0)
    again = manoeuvre_log(tmp_path / "b", "forward", dx=0.1, turn_deg=0.0)
    other = manoeuvre_log(tmp_path / "c", "forward", dx=0.1, turn_deg=0.0, seed=1)
    code, err, summary = evaluate(selfrep, tmp_path / "r", one, again, other)
    assert code == 0, err
    assert summary["tables"]["manoeuvre"] == 2


def test_verdicts_follow_the_numbers(selfrep, tmp_path):
    """p. 48's 0.05 m is the stage-1 (3-module) body's; p. 54 reads it as stage 2's."""
    near = manoeuvre_log(tmp_path / "near", "forward", dx=0.05, turn_deg=0.0, modules=3)
    far = manoeuvre_log(tmp_path / "far", "forward", dx=0.3, turn_deg=0.0, modules=3)
    four = manoeuvre_log(tmp_path / "four", "forward", dx=0.05, turn_deg=0.0, modules=4)
    _, _, at_thesis = evaluate(selfrep, tmp_path / "r1", near, four)
    _, _, six_times = evaluate(selfrep, tmp_path / "r2", far)
    assert claim(at_thesis, "forward")["verdict"] == "reproduced"
    assert claim(at_thesis, "forward_stage2")["verdict"] == "reproduced"
    assert claim(six_times, "forward")["verdict"] == "not reproduced"
    assert claim(six_times, "forward_stage2")["verdict"] == "not evaluated"  # no 4-module run
    assert "6.00×" in claim(six_times, "forward")["reason"]
    # A claim with no runs is listed, never dropped.
    assert claim(six_times, "generations")["verdict"] == "not evaluated"


def test_mse_curve_and_free_run_verdict(selfrep, tmp_path):
    holds = train_cpg_log(tmp_path / "holds", holds=True)
    fades = train_cpg_log(tmp_path / "fades", holds=False)
    code, err, summary = evaluate(selfrep, tmp_path / "r", holds, fades)
    assert code == 0, err
    rows = pd.read_csv(tmp_path / "r" / "tables" / "train_cpg.csv").set_index("run")
    assert bool(rows.loc[str(holds), "holds_the_trained_wave"]) is True
    assert bool(rows.loc[str(fades), "holds_the_trained_wave"]) is False
    assert rows.loc[str(holds), "mse_reduction"] == pytest.approx(1e8, rel=1e-6)
    assert claim(summary, "wave_travelling")["verdict"] == "partly"  # one of two runs holds
    assert (tmp_path / "r" / "figures" / "fig5_1_mse.png").is_file()


def test_a_log_cut_off_by_a_crash_is_evaluated_with_a_warning(selfrep, tmp_path):
    run = manoeuvre_log(tmp_path / "whole", "forward", dx=0.1, turn_deg=0.0)
    data = (run / "log.mcap").read_bytes()
    cut = tmp_path / "cut"
    cut.mkdir()
    (cut / "log.mcap").write_bytes(data[: len(data) - 200])  # no footer, no summary
    code, _, err = selfrep("evaluate", str(cut), "--out", str(tmp_path / "r"))
    assert code == 0, err
    summary = json.loads((tmp_path / "r" / "summary.json").read_text())
    assert summary["cut_off"] and "evaluated from what it holds" in summary["cut_off"][0]
    assert summary["tables"]["manoeuvre"] == 1


def test_bad_paths_are_one_line_and_exit_2_and_others_still_count(selfrep, tmp_path):
    empty = tmp_path / "empty"
    empty.mkdir()
    fake = tmp_path / "fake"
    fake.mkdir()
    (fake / "log.mcap").write_text("not an mcap file")
    for path, message in ((empty, "holds no log.mcap"), (tmp_path / "none", "does not exist")):
        code, _, err = selfrep("evaluate", str(path), "--out", str(tmp_path / "x"))
        assert code == 2 and message in err and len(err.strip().splitlines()) == 1, err
    code, _, err = selfrep("evaluate", str(fake), "--out", str(tmp_path / "y"))
    assert code == 2 and "is not an MCAP file" in err and len(err.strip().splitlines()) == 1
    good = manoeuvre_log(tmp_path / "good", "forward", dx=0.1, turn_deg=0.0)
    code, _, err = selfrep("evaluate", str(fake), str(good), "--out", str(tmp_path / "z"))
    assert code == 0, err
    summary = json.loads((tmp_path / "z" / "summary.json").read_text())
    assert len(summary["skipped"]) == 1 and "not an MCAP file" in summary["skipped"][0]


def test_the_report_reads_the_real_runs_of_other_commands(tiny_run):
    from selfrep_cli.analysis.evaluation import EXTRACTORS
    from selfrep_cli.record import read_log

    contents = read_log(tiny_run / "log.mcap")
    rows = EXTRACTORS["train-cpg"]["train_cpg"](contents, tiny_run)
    assert rows[0]["epochs"] == 5 and rows[0]["final_mse"] < rows[0]["initial_mse"]
    mse = judge_claims({"train_cpg": pd.DataFrame(rows)}).set_index("claim").loc["mse"]
    assert mse["verdict"] == "thesis gives no number"  # a curve: judged on our criterion
    assert mse["reason"].startswith(("meets our criterion", "misses our criterion"))


def test_the_results_file_holds_the_reports_claims_table(selfrep, tmp_path):
    run = manoeuvre_log(tmp_path / "fwd", "forward", dx=0.1, turn_deg=0.0)
    results = tmp_path / "docs" / "results.md"
    code, _, err = selfrep("evaluate", str(run), "--out", str(tmp_path / "r"), f"results={results}")
    assert code == 0, err

    def rows(path: Path) -> list[str]:
        return [line for line in path.read_text().splitlines() if line.startswith("| ")]

    assert rows(results) == rows(tmp_path / "r" / "REPRODUCTION.md")
    assert "revision" in results.read_text()


def _verdict(tables: dict, key: str) -> tuple[str, str]:
    row = judge_claims({k: pd.DataFrame(v) for k, v in tables.items()}).set_index("claim").loc[key]
    return row["verdict"], row["reason"]


def test_every_verdict_word_follows_from_its_rows():
    """A small table in, the verdict out: each verdict word from the rows that give it."""
    from selfrep_cli.analysis.verdicts import VERDICTS

    ours = {"friction": "lateral", "given_genome": False, "feedback": "commanded",
            "lag_periods": "1/N", "trained_lag": 0.0, "behaviour": "forward",
            "modules": 3}  # fmt: skip

    def forward(metres: list[float]) -> dict:
        rows = [
            {**ours, "run": f"r{k}", "displacement_per_100_iterations_m": m}
            for k, m in enumerate(metres)
        ]
        return {"manoeuvre": rows}

    seen = {
        _verdict(forward([0.05, 0.055, 0.048]), "forward")[0],  # within ±25 %
        _verdict(forward([0.08, 0.09, 0.085]), "forward")[0],  # within 2×
        _verdict(forward([0.5, 0.6, 0.4]), "forward")[0],  # 10×
    }
    assert seen == {"reproduced", "partly", "not reproduced"}
    vision = {"vision": [{"run": "v", "width_px": 128, "threshold": "below_background",
                          "accuracy_module_vs_rest": 0.99}]}  # fmt: skip
    verdict, reason = _verdict(vision, "vision")
    assert verdict == "thesis gives no number" and reason.startswith("meets our criterion")
    vision["vision"][0]["accuracy_module_vs_rest"] = 0.5
    assert _verdict(vision, "vision")[1].startswith("misses our criterion")
    colony = {"replicate": [{"run": f"c{k}", "stages": 4, "generations": 3, "organisms_at_end": 8,
               "all_three_modules": True, "identical_genomes": True, "doublings_s": "1, 2, 3",
               "organism_taken_for_module": 0.0, "homing_longest_s": 10.0, "homing_gave_up": 0}
              for k in range(2)]}  # fmt: skip
    verdict, reason = _verdict(colony, "colony")
    assert verdict == "beyond the thesis" and "meets our criterion" in reason
    evolve = {"evolve": [{"run": "e", "behaviour": "forward",
                          "evolved_progress_per_100_iterations_m": 0.3,
                          "start_progress_per_100_iterations_m": 0.1}]}  # fmt: skip
    verdict, reason = _verdict(evolve, "evolution")
    assert verdict == "in-sample" and "evolved on" in reason
    assert _verdict({}, "evolution")[0] == "not evaluated"
    mlp = {"compare": [{"run": "m", "network": "mlp", "dataset": "mixture",
                        "verdict": "fixed_point", "fixed_at_limit": False}]}  # fmt: skip
    verdict, reason = _verdict(mlp, "mlp")
    assert verdict == "partly" and "linear" in reason
    assert set(VERDICTS) == seen | {"thesis gives no number", "beyond the thesis", "in-sample",
                                    "not evaluated"}  # fmt: skip


def test_a_claim_that_differs_names_the_cause_its_isolating_runs_measured():
    """The stage-length ratio with and without the fixed-step runs that isolate the lag rule:
    with them its reason says what they showed; without, the ratio alone."""
    ours = {"friction": "lateral", "given_genome": False, "feedback": "commanded",
            "trained_lag": 0.0, "behaviour": "forward"}  # fmt: skip

    def walk(modules: int, metres: float, lag: str) -> dict:
        return {**ours, "run": f"{modules}-{lag}", "modules": modules, "lag_periods": lag,
                "displacement_per_100_iterations_m": metres}  # fmt: skip

    lag_rule = [walk(4, 0.25, "1/N"), walk(6, 1.3, "1/N")]
    verdict, reason = _verdict({"manoeuvre": lag_rule}, "length")
    assert verdict == "not reproduced" and reason == "ours is 2.60× the thesis's"
    fixed = [walk(4, 0.25, "0.33333333"), walk(6, 0.1, "0.33333333")]
    verdict, reason = _verdict({"manoeuvre": lag_rule + fixed}, "length")
    assert verdict == "not reproduced"
    assert reason.startswith("ours is 2.60× the thesis's; at a fixed phase step the ratio is 0.40×")


ABSOLUTE = re.compile(r"(?<![\w.~])/(?:work|home|tmp|root|usr|var|opt|mnt|Users)/")


def test_no_report_or_doc_names_a_directory_of_the_machine(selfrep, tmp_path, monkeypatch):
    """REPRODUCTION.md names its runs relative to itself (a reproduction keeps its runs
    beside it), docs/results.md its report relative to the repository; and nothing the
    repository ships names a path of the machine that wrote it."""
    monkeypatch.chdir(tmp_path)
    report = tmp_path / "runs" / "reproduction" / "r"
    run = manoeuvre_log(report / "runs" / "fwd", "forward", dx=0.05, turn_deg=0.0, modules=3)
    code, _, err = selfrep("evaluate", str(run), "--report", str(report), "results=results.md")
    assert code == 0, err
    written = (report / "REPRODUCTION.md").read_text() + (tmp_path / "results.md").read_text()
    assert not ABSOLUTE.search(written), ABSOLUTE.search(written)
    assert "`runs/fwd`" in written and "runs/reproduction/r/REPRODUCTION.md" in written
    root = Path(__file__).resolve().parents[1]
    shipped = [root / "README.md", *root.glob("docs/*.md"), *root.glob("bench/*.md")]
    named = {p.name: m.group(0) for p in shipped if (m := ABSOLUTE.search(p.read_text()))}
    assert not named, f"paths of a machine in shipped files: {named}"


def test_the_report_gives_the_jobs_wall_time_from_the_makefiles_stamps(selfrep, tmp_path):
    """Each job's stamps hold the second it began and ended (overlapping under JOBS=2): the
    report's wall time runs from the first start to the last end, beside the sum; an empty
    stamp (an older Makefile's) is left out, not read as zero."""
    report = tmp_path / "repro"
    done = report / "done"
    done.mkdir(parents=True)
    for job, began, ended in (("evolve", 1000, 1060), ("colony", 1010, 1300)):
        (done / f"{job}.began").write_text(f"{began}\n")
        (done / job).write_text(f"{ended}\n")
    (done / "vision.began").write_text("1005\n")
    (done / "vision").write_text("")
    run = manoeuvre_log(report / "runs" / "fwd", "forward", dx=0.05, turn_deg=0.0)
    code, _, err = selfrep("evaluate", str(run), "--report", str(report))
    assert code == 0, err
    timing = json.loads((report / "summary.json").read_text())["timing"]
    assert timing["reproduction_wall_s"] == 300 and timing["sum_of_jobs_s"] == 350
    assert list(timing["jobs"]) == ["evolve", "colony"]
    assert timing["jobs"]["colony"] == {"began_s": 10, "wall_s": 290}
    text = (report / "REPRODUCTION.md").read_text()
    assert "Wall time: 5.0 min" in text and "the longest, `colony`, 4.8 min" in text


def test_two_reproductions_are_compared_claim_by_claim(tmp_path, capsys):
    """`python -m bench.same_report A B`: 0 when every claim has the same verdict and
    number, 1 naming the claims that differ, 2 on a directory that is not a reproduction."""
    from bench.same_report import main as same_report

    def repro(name: str, ours: str) -> Path:
        tables = tmp_path / name / "tables"
        tables.mkdir(parents=True)
        pd.DataFrame(
            [
                {"claim": "forward", "ours": ours, "verdict": "not reproduced"},
                {"claim": "colony", "ours": "8, 8", "verdict": "beyond the thesis"},
            ]
        ).to_csv(tables / "claims.csv", index=False)
        return tmp_path / name

    a, b, c = repro("a", "0.227 m"), repro("b", "0.227 m"), repro("c", "0.230 m")
    assert same_report([str(a), str(b)]) == 0
    assert "2 with the same verdict and number" in capsys.readouterr().out
    assert same_report([str(a), str(c)]) == 1
    out = capsys.readouterr().out
    assert "forward: ours '0.227 m' against '0.230 m'" in out and "colony" not in out
    assert same_report([str(a), str(tmp_path)]) == 2
    assert "no tables/claims.csv" in capsys.readouterr().err
