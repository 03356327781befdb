"""The thesis's claims, each judged from the tables that `evaluation` recomputed from logs.

Verdict rules, the same for every claim of their kind:
- a number the thesis gives: **reproduced** when our median lies within ±25 % of it,
  **partly** within a factor of two, **not reproduced** otherwise;
- a share of runs that should do something (hold a wave, settle at ±1): **reproduced** at
  80 % or more of the runs, **partly** when some do, **not reproduced** when none do;
- a yes/no outcome: reproduced or not;
- a claim whose runs are missing: **not evaluated**, never dropped.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import pandas as pd

REPRODUCED, PARTLY, NOT, MISSING = "reproduced", "partly", "not reproduced", "not evaluated"
NUMBER_TOLERANCE = 0.25
SHARE_REPRODUCED = 0.8


@dataclass(frozen=True)
class Judgement:
    ours: str
    verdict: str
    reason: str
    runs: list[str]
    values: list[float]


@dataclass(frozen=True)
class Claim:
    key: str
    section: str
    text: str
    thesis: str
    judge: Callable[[dict[str, pd.DataFrame]], Judgement | None]


def _runs(n: int) -> str:
    return "1 run" if n == 1 else f"{n} runs"


def _spread(values: list[float], unit: str, digits: int = 3) -> str:
    v = np.asarray(values, dtype=float)
    if len(v) == 1:
        return f"{v[0]:.{digits}g} {unit} (1 run)"
    q1, med, q3 = np.percentile(v, [25, 50, 75])
    return f"{med:.{digits}g} {unit} [{q1:.{digits}g}, {q3:.{digits}g}] over {len(v)} runs"


def judge_number(ours: float, thesis: float) -> tuple[str, str]:
    ratio = ours / thesis if thesis else float("inf")
    if abs(ratio - 1) <= NUMBER_TOLERANCE:
        return REPRODUCED, f"ours is {ratio:.2f}× the thesis's, within ±25 %"
    if 0.5 <= ratio <= 2 and ratio > 0:
        return PARTLY, f"ours is {ratio:.2f}× the thesis's: within a factor of two"
    return NOT, f"ours is {ratio:.2f}× the thesis's"


def judge_share(share: float, what: str) -> tuple[str, str]:
    if share >= SHARE_REPRODUCED:
        return REPRODUCED, f"{share:.0%} of the runs {what}"
    if share > 0:
        return PARTLY, f"only {share:.0%} of the runs {what}"
    return NOT, f"0 % of the runs {what}"


def _rows(tables: dict[str, pd.DataFrame], name: str, **where: object) -> pd.DataFrame | None:
    table = tables.get(name)
    if table is None or table.empty:
        return None
    for key, value in where.items():
        if key not in table:
            return None
        table = table[table[key] == value]
    return table if not table.empty else None


def _number_claim(table: str, column: str, thesis: float, unit: str, **where: object):
    def judge(tables: dict[str, pd.DataFrame]) -> Judgement | None:
        rows = _rows(tables, table, **where)
        if rows is None:
            return None
        values = rows[column].astype(float).tolist()
        verdict, reason = judge_number(float(np.median(values)), thesis)
        return Judgement(_spread(values, unit), verdict, reason, sorted(rows["run"]), values)

    return judge


def _share_claim(table: str, column: str, what: str, **where: object):
    def judge(tables: dict[str, pd.DataFrame]) -> Judgement | None:
        rows = _rows(tables, table, **where)
        if rows is None or column not in rows:
            return None
        flags = rows[column].fillna(False).astype(bool)
        share = float(flags.mean())
        verdict, reason = judge_share(share, what)
        return Judgement(
            f"{share:.0%} of {_runs(len(rows))}", verdict, reason, sorted(set(rows["run"])), [share]
        )

    return judge


def _held_wave(signal: str):
    """Share of train-cpg runs that hold the trained wave, with the Floquet verdicts of
    their attractors beside it (why a wave holds or not)."""
    share = _share_claim(
        "train_cpg", "holds_the_trained_wave", "hold the trained wave", signal=signal
    )

    def judge(tables: dict[str, pd.DataFrame]) -> Judgement | None:
        j = share(tables)
        rows = _rows(tables, "train_cpg", signal=signal)
        if j is None or rows is None or "floquet_verdict" not in rows:
            return j
        counts = rows["floquet_verdict"].value_counts()
        floquet = ", ".join(f"{n} {v}" for v, n in counts.items())
        return Judgement(f"{j.ours}; Floquet: {floquet}", j.verdict, j.reason, j.runs, j.values)

    return judge


def _mse_falls(tables: dict[str, pd.DataFrame]) -> Judgement | None:
    rows = _rows(tables, "train_cpg")
    if rows is None or "mse_reduction" not in rows:
        return None
    values = rows["mse_reduction"].dropna().astype(float).tolist()
    finals = rows["final_mse"].dropna().astype(float).tolist()
    fast = float(np.median(values)) >= 100
    return Judgement(
        f"MSE falls {_spread(values, '×', 2)}; final {np.median(finals):.2g} (scaled units)",
        REPRODUCED if fast else NOT,
        "the MSE falls by more than a hundredfold in its epochs"
        if fast
        else "the MSE falls by less than a hundredfold",
        sorted(rows["run"]),
        values,
    )


def _lrn_settles(tables: dict[str, pd.DataFrame]) -> Judgement | None:
    rows = _rows(tables, "compare", network="lrn")
    if rows is None:
        return None
    settles = rows["verdict"].isin(["fixed_point", "decaying"])
    verdict, reason = judge_share(float(settles.mean()), "settle (fixed point or decaying)")
    sustained = float((rows["verdict"] == "sustained").mean())
    return Judgement(
        f"{settles.mean():.0%} settle, {sustained:.0%} keep oscillating, of {_runs(len(rows))}",
        verdict,
        reason,
        sorted(set(rows["run"])),
        [float(settles.mean())],
    )


TRAINED_4 = {"modules": 4, "friction": "lateral", "given_genome": False, "feedback": "commanded"}


def _mirror_manoeuvres(tables: dict[str, pd.DataFrame]) -> Judgement | None:
    """Opposite senses, each at least half its mirror's size (the turns with the head joint
    bent, the one that steers)."""
    back = _rows(tables, "manoeuvre", behaviour="backward", **TRAINED_4)
    fwd = _rows(tables, "manoeuvre", behaviour="forward", **TRAINED_4)
    cw = _rows(tables, "manoeuvre", behaviour="clockwise", pulse_servo=3, **TRAINED_4)
    acw = _rows(tables, "manoeuvre", behaviour="anticlockwise", pulse_servo=3, **TRAINED_4)
    if back is None or fwd is None or cw is None or acw is None:
        return None
    b = float(back["progress_per_100_iterations_m"].median())
    f = float(fwd["progress_per_100_iterations_m"].median())
    c = float(cw["turn_per_100_iterations_deg"].median())
    a = float(acw["turn_per_100_iterations_deg"].median())
    opposite = b < 0 < f and c < 0 < a
    sizes = [abs(b) / f if f else 0.0, min(abs(c), a) / max(abs(c), a) if a else 0.0]
    ok = opposite and min(sizes) >= 0.5
    runs = sorted(set(back["run"]) | set(fwd["run"]) | set(cw["run"]) | set(acw["run"]))
    return Judgement(
        f"forward {f:+.3f} m against backward {b:+.3f} m; anticlockwise {a:+.1f}° against "
        f"clockwise {c:+.1f}° per 100 iterations",
        REPRODUCED if ok else NOT,
        "each goes the opposite way to its mirror, at least half as far"
        if ok
        else "a manoeuvre goes the wrong way, or much less far than its mirror",
        runs,
        [f, b, a, c],
    )


def _length_ratio(table: str, column: str, key: str, small: int, large: int, **where):
    def judge(tables: dict[str, pd.DataFrame]) -> Judgement | None:
        rows = _rows(tables, table, **where)
        if rows is None or key not in rows:
            return None
        a = rows[rows[key] == small][column].astype(float)
        b = rows[rows[key] == large][column].astype(float)
        if a.empty or b.empty:
            return None
        ratio = float(b.median() / a.median())
        verdict, reason = judge_number(ratio, 2.0)
        return Judgement(
            f"{ratio:.2f}× ({b.median():.3f} m against {a.median():.3f} m)",
            verdict,
            reason,
            sorted(set(rows["run"])),
            [ratio],
        )

    return judge


def _evolution_improves(tables: dict[str, pd.DataFrame]) -> Judgement | None:
    rows = _rows(tables, "evolve", behaviour="forward")
    if rows is None:
        return None
    ratios = (
        (
            rows["evolved_progress_per_100_iterations_m"]
            / rows["start_progress_per_100_iterations_m"]
        )
        .astype(float)
        .tolist()
    )
    better = float(np.mean([r > 1 for r in ratios]))
    verdict, reason = judge_share(better, "go further after evolution than before")
    return Judgement(
        f"evolved / trained distance {_spread(ratios, '×', 3)}",
        verdict,
        reason,
        sorted(rows["run"]),
        ratios,
    )


def _replication(generations: int, organisms: int):
    def judge(tables: dict[str, pd.DataFrame]) -> Judgement | None:
        rows = _rows(tables, "replicate", stages=4, generations=generations)
        if rows is None:
            return None
        ok = (
            (rows["organisms_at_end"] == organisms)
            & rows["all_three_modules"]
            & rows["identical_genomes"]
        )
        verdict, reason = judge_share(
            float(ok.mean()), f"end with {organisms} three-module organisms of identical genome"
        )
        counts = ", ".join(str(int(n)) for n in rows["organisms_at_end"])
        return Judgement(
            f"organisms at the end: {counts} ({_runs(len(rows))})",
            verdict,
            reason,
            sorted(rows["run"]),
            [float(ok.mean())],
        )

    return judge


def _colony(generations: int):
    """The 2^G claim on rule-placed worlds, with the time each doubling took and how often
    the eye took a sibling for a module."""
    base = _replication(generations, 2**generations)

    def judge(tables: dict[str, pd.DataFrame]) -> Judgement | None:
        verdict = base(tables)
        if verdict is None:
            return None
        rows = _rows(tables, "replicate", stages=4, generations=generations)
        doublings = " | ".join(str(d) or "none" for d in rows["doublings_s"])
        siblings = [float(v) for v in rows["organism_taken_for_module"].dropna()]
        eye = _spread(siblings, "of the views with one", 2) if siblings else "no data"
        longest = rows["homing_longest_s"].dropna()
        homing = (
            f"; the longest homing that docked {longest.max():.0f} s, "
            f"{int(rows['homing_gave_up'].sum())} given up"
            if len(longest)
            else ""
        )
        return Judgement(
            f"{verdict.ours}; 2, 4, 8 organisms first at {doublings} s simulated; "
            f"a sibling taken for a module in {eye}{homing}",
            verdict.verdict,
            verdict.reason,
            verdict.runs,
            verdict.values,
        )

    return judge


def _straight(tables: dict[str, pd.DataFrame]) -> Judgement | None:
    rows = _rows(
        tables,
        "manoeuvre",
        behaviour="forward",
        friction="lateral",
        given_genome=False,
        feedback="commanded",
    )
    if rows is None:
        return None
    flags = rows["drift_share"].astype(float) < 0.05
    verdict, reason = judge_share(float(flags.mean()), "drift less than 5 % of the distance")
    return Judgement(
        f"drift {_spread(rows['drift_share'].astype(float).tolist(), 'of the distance', 2)}",
        verdict,
        reason,
        sorted(rows["run"]),
        rows["drift_share"].astype(float).tolist(),
    )


def _turn_com(tables: dict[str, pd.DataFrame]) -> Judgement | None:
    """Reproduced when the turns keep the centre of mass within 5 cm (medians): partly when
    only the evolved turn does."""
    trained = _rows(
        tables,
        "manoeuvre",
        behaviour="anticlockwise",
        modules=4,
        given_genome=False,
        pulse_servo=3,
        friction="lateral",
        feedback="commanded",
    )
    evolved = _rows(tables, "evolve", behaviour="anticlockwise")
    if trained is None and evolved is None:
        return None
    medians, runs, values = {}, [], []
    for name, rows, column in (
        ("trained", trained, "com_travel_m"),
        ("evolved", evolved, "evolved_com_travel_m"),
    ):
        if rows is not None:
            v = rows[column].astype(float)
            medians[name] = float(v.median())
            runs += list(rows["run"])
            values += v.tolist()
    ours = ", ".join(f"{name} turn {m:.3f} m" for name, m in medians.items())
    fixed = {name: m < 0.05 for name, m in medians.items()}
    if all(fixed.values()):
        verdict, reason = REPRODUCED, "every turn keeps its centre of mass within 5 cm"
    elif fixed.get("evolved"):
        verdict, reason = PARTLY, "the evolved turn does; the trained turn walks an arc"
    else:
        verdict, reason = NOT, "the centre of mass travels more than 5 cm in every turn (median)"
    return Judgement(ours, verdict, reason, sorted(set(runs)), values)


def _vision(tables: dict[str, pd.DataFrame]) -> Judgement | None:
    rows = _rows(tables, "vision", width_px=128, threshold="below_background")
    if rows is None:
        return None
    values = rows["accuracy_module_vs_rest"].astype(float).tolist()
    good = float(np.median(values)) >= 0.95
    return Judgement(
        f"held-out accuracy {_spread(values, '', 3)}",
        REPRODUCED if good else NOT,
        "at least the 0.95 the project set (the thesis gives no number)"
        if good
        else "under the 0.95 the project set",
        sorted(rows["run"]),
        values,
    )


CLAIMS: list[Claim] = [
    Claim(
        "mse",
        "§5.2, fig. 5.1",
        "Levenberg–Marquardt drives the FTDNN's MSE down fast (200 epochs)",
        "a curve, no number",
        _mse_falls,
    ),
    Claim(
        "wave_travelling",
        "§5.2, fig. 5.2",
        "closed loop, the FTDNN reproduces the travelling CPG wave",
        "by eye",
        _held_wave("travelling"),
    ),
    Claim(
        "wave_mixture",
        "§5.2, fig. 5.2",
        "… and the eq. 5.1 mixture",
        "by eye",
        _held_wave("mixture"),
    ),
    Claim(
        "mlp",
        "§5.2",
        "an MLP settles at the limits ±1 and stops oscillating",
        "by eye",
        _share_claim("compare", "fixed_at_limit", "settle at ±1", network="mlp"),
    ),
    Claim(
        "lrn",
        "§5.2, fig. 5.3",
        "a layered recurrent network oscillates at first, then settles",
        "by eye",
        _lrn_settles,
    ),
    Claim(
        "forward",
        "§5.2",
        "the stage-2 (4-module) body covers 0.05 m in 100 iterations",
        "0.05 m",
        _number_claim(
            "manoeuvre",
            "displacement_per_100_iterations_m",
            0.05,
            "m",
            behaviour="forward",
            modules=4,
            friction="lateral",
            given_genome=False,
        ),
    ),
    Claim(
        "straight",
        "§5.2",
        "forward motion is dead straight (drift under 5 % of the distance)",
        "dead straight",
        _straight,
    ),
    Claim(
        "turn",
        "§5.3",
        "anticlockwise turns about 30° in 100 iterations",
        "30°",
        _number_claim(
            "manoeuvre",
            "turn_per_100_iterations_deg",
            30.0,
            "°",
            behaviour="anticlockwise",
            modules=4,
            friction="lateral",
            given_genome=False,
            pulse_servo=3,
        ),
    ),
    Claim(
        "turn_evolved",
        "§4.2 (turn by evolution)",
        "an evolved anticlockwise turn, about 30°",
        "30°",
        _number_claim(
            "evolve", "evolved_turn_per_100_iterations_deg", 30.0, "°", behaviour="anticlockwise"
        ),
    ),
    Claim(
        "turn_com",
        "§5.3",
        "the centre of mass stays nearly fixed while turning (under 5 cm)",
        "nearly fixed",
        _turn_com,
    ),
    Claim(
        "mirror",
        "§5.3",
        "backward and clockwise are the mirror manoeuvres of forward and anticlockwise",
        "described",
        _mirror_manoeuvres,
    ),
    Claim(
        "length",
        "§5.4, fig. 5.6",
        "stage 4 (6 modules) covers about twice stage 2 (4 modules)",
        "2×",
        _length_ratio(
            "manoeuvre",
            "displacement_per_100_iterations_m",
            "modules",
            4,
            6,
            behaviour="forward",
            friction="lateral",
            given_genome=False,
        ),
    ),
    Claim(
        "length_replicate",
        "§5.4, fig. 5.6",
        "… measured on replicate's composed brains",
        "2×",
        _length_ratio(
            "stage_rollouts", "distance_per_100_iterations_m", "stage", 2, 4, growth="compose"
        ),
    ),
    Claim(
        "evolution",
        "§3.4, §4.2, eq. 4.1",
        "evolution tunes the trained network to go further",
        "no number",
        _evolution_improves,
    ),
    Claim(
        "vision",
        "§3.2",
        "the Gaussian classifier recognises a spare module (module against the rest)",
        "no number",
        _vision,
    ),
    Claim(
        "replication",
        "§4.2, stages 1–4",
        "the organism grows from 3 to 6 modules and splits into two copies with the same genome",
        "described (fig. 4.8–4.14)",
        _replication(1, 2),
    ),
    Claim(
        "generations",
        "§4.2",
        "the copies replicate again: 1 → 2 → 4",
        "described",
        _replication(2, 4),
    ),
    Claim(
        "colony",
        "abstract",
        "self-replication leads to exponential growth: 1 → 2 → 4 → 8 in a world laid out by rule",
        "described",
        _colony(3),
    ),
]


def judge_claims(tables: dict[str, pd.DataFrame]) -> pd.DataFrame:
    rows = []
    for claim in CLAIMS:
        j = claim.judge(tables)
        rows.append(
            {
                "claim": claim.key,
                "section": claim.section,
                "text": claim.text,
                "thesis": claim.thesis,
                "ours": j.ours if j else "—",
                "verdict": j.verdict if j else MISSING,
                "reason": j.reason if j else "no run of this kind was given",
                "runs": j.runs if j else [],
            }
        )
    return pd.DataFrame(rows)
