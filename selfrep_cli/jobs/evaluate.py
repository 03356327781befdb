"""`selfrep evaluate`: the thesis's evaluation rebuilt from runs' logs, with a reproduction
report that puts every claim beside what we measured, and the runs it came from.

It reads each run's `log.mcap` through `record` (a log cut off by a crash is read record
by record, with a warning saying how far it got), recomputes the metrics in `analysis`
from the logged channels, writes a tidy CSV per table, the figures and REPRODUCTION.md.
"""

from __future__ import annotations

import json
import os
import time
from collections import Counter
from pathlib import Path
from typing import Any

import pandas as pd
from omegaconf import DictConfig

from selfrep_cli.analysis.claims import CLAIMS, MISSING, judge_claims
from selfrep_cli.analysis.evaluation import EXTRACTORS, run_command
from selfrep_cli.analysis.figures import (
    plot_report_evolution,
    plot_report_length,
    plot_report_manoeuvres,
    plot_report_mse,
    plot_report_networks,
)
from selfrep_cli.analysis.job_times import job_times
from selfrep_cli.analysis.judges import OURS
from selfrep_cli.analysis.report import write_report, write_results
from selfrep_cli.errors import UserError
from selfrep_cli.jobs.run import discard_unstarted_run, start_run
from selfrep_cli.record import read_log
from selfrep_cli.record.files import write_json
from selfrep_cli.terminal import console

COMMAND = "evaluate"
RUNS = Path("runs")
LATEST = RUNS / "reproduction" / "latest"


def _logs_under(path: Path) -> list[Path]:
    if path.is_file():
        return [path] if path.suffix == ".mcap" else []
    return sorted(p for p in path.rglob("log.mcap") if not p.name.startswith("log.interrupted"))


def default_runs() -> list[Path]:
    """The latest reproduction's runs, or else the newest run of each command under runs/."""
    if (LATEST / "runs").is_dir():
        return [LATEST / "runs"]
    newest = []
    for command in sorted(EXTRACTORS):
        stamps = sorted(p for p in (RUNS / command).glob("*") if p.is_dir())
        if stamps:
            newest.append(stamps[-1])
    return newest


def parse(cfg: DictConfig) -> list[Path]:
    """Every log to read; UserError if none of the given paths holds one."""
    given = [Path(p) for p in cfg.runs] or default_runs()
    if not given:
        raise UserError("no runs to evaluate: give run directories, or run some jobs first")
    logs, problems = [], []
    for path in given:
        if not path.exists():
            problems.append(f"{path} does not exist")
            continue
        found = _logs_under(path)
        if not found:
            problems.append(
                f"{path} holds no log.mcap" if path.is_dir() else f"{path} is not a log"
            )
        logs += found
    if not logs:
        raise UserError("; ".join(problems))
    for problem in problems:
        console.print(f"[yellow]skipped[/yellow]: {problem}")
    return logs


def read_runs(logs: list[Path]) -> tuple[dict[str, pd.DataFrame], list[str], list[str]]:
    """Every readable log's rows, table by table; what was skipped and what was cut off."""
    rows: dict[str, list[dict[str, Any]]] = {}
    skipped, warnings = [], []
    for path in logs:
        try:
            contents = read_log(path)
        except UserError as exc:
            skipped.append(str(exc))
            continue
        command = run_command(contents)
        if command not in EXTRACTORS:
            if command != COMMAND:
                skipped.append(f"{path}: a {command or 'unknown'} run has nothing to evaluate")
            continue
        try:  # messages are decoded as the extractors read them
            extracted = {
                t: extract(contents, path.parent) for t, extract in EXTRACTORS[command].items()
            }
        except UserError as exc:
            skipped.append(f"{path}: {exc}")
            continue
        if not contents.complete:
            warnings.append(f"{path}: {contents.problem}; evaluated from what it holds")
        for table, found in extracted.items():
            rows.setdefault(table, []).extend(found)
    tables = {name: pd.DataFrame(r) for name, r in rows.items() if r}
    for name, table in tables.items():
        if "config" in table:  # the same experiment run twice counts once
            tables[name] = table.drop_duplicates("config").reset_index(drop=True)
    return tables, skipped, warnings


def _figures(out: Path, tables: dict[str, pd.DataFrame]) -> list[str]:
    figures = out / "figures"
    made = []

    def table(name: str, **where: Any) -> pd.DataFrame:
        t = tables.get(name, pd.DataFrame())
        for key, value in where.items():
            if t.empty or key not in t:
                return pd.DataFrame()
            t = t[t[key] == value]
        return t

    if not (curves := table("mse_curves")).empty:
        made.append(plot_report_mse(curves, figures / "fig5_1_mse.png").name)
    moves = table("manoeuvre", modules=4, **OURS)  # ours: not the other readings' runs
    if not moves.empty:
        moves = moves[(moves.behaviour.isin(["forward", "backward"])) | (moves.pulse_servo == 3)]
        made.append(plot_report_manoeuvres(moves, figures / "fig5_4_manoeuvres.png").name)
    length = table("manoeuvre", behaviour="forward", **OURS)
    stages = table("stage_rollouts", growth="compose")
    if not length.empty or not stages.empty:
        made.append(plot_report_length(length, stages, figures / "fig5_6_length.png").name)
    if not (compare := table("compare")).empty:
        made.append(plot_report_networks(compare, figures / "fig5_3_networks.png").name)
    if not (evolution := table("evolve_curves")).empty:
        made.append(plot_report_evolution(evolution, figures / "evolution.png").name)
    return made


def _point_latest(out: Path) -> None:
    """runs/reproduction/latest → this report, when it sits under runs/reproduction/."""
    out = out.resolve()
    parent = (RUNS / "reproduction").resolve()
    if out.parent != parent:
        return
    link = parent / "latest"
    if link.is_symlink() or not link.exists():
        link.unlink(missing_ok=True)
        os.symlink(out.name, link)


def main(cfg: DictConfig) -> dict[str, Any]:
    """The Hydra task of `selfrep evaluate`."""
    out, logs = start_run(parse, cfg)
    clock = time.perf_counter()
    tables, skipped, warnings = read_runs(logs)
    for message in skipped:
        console.print(f"[yellow]skipped[/yellow]: {message}")
    for message in warnings:
        console.print(f"[yellow]warning[/yellow]: {message}")
    if not tables:
        discard_unstarted_run(out)
        raise UserError("none of the runs could be evaluated: " + "; ".join(skipped or ["no rows"]))
    (out / "tables").mkdir(exist_ok=True)
    for name, table in tables.items():
        table.to_csv(out / "tables" / f"{name}.csv", index=False)
    claims = judge_claims(tables)
    claims.to_csv(out / "tables" / "claims.csv", index=False)
    times = job_times(out)  # the jobs' stamps, where make ran them into this directory
    write_report(out / "REPRODUCTION.md", claims, tables, quick=cfg.quick, times=times)
    if cfg.results:  # the repository's copy (docs/results.md), from this report
        write_results(Path(cfg.results), claims, out / "REPRODUCTION.md", times)
    figures = _figures(out, tables)
    _point_latest(out)
    summary = {
        "command": COMMAND,
        "logs": len(logs),
        "skipped": skipped,
        "cut_off": warnings,
        "tables": {name: len(t) for name, t in tables.items()},
        "verdicts": dict(Counter(claims["verdict"])),
        "claims": json.loads(claims.to_json(orient="records")),
        "figures": [f"figures/{f}" for f in figures],
        "report": "REPRODUCTION.md",
        "run_directory": str(out),
        "timing": {"evaluate_s": round(time.perf_counter() - clock, 1)}
        | (times.as_dict() if times else {}),
    }
    write_json(out / "summary.json", summary)
    evaluated = [c for c in summary["claims"] if c["verdict"] != MISSING]
    console.print(
        f"{len(logs)} logs, {len(evaluated)} of {len(CLAIMS)} claims evaluated: "
        + ", ".join(f"{n} {v}" for v, n in Counter(claims["verdict"]).most_common())
    )
    console.print(f"report: {out / 'REPRODUCTION.md'}")
    return summary
