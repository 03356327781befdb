"""Each claim's judge: what in the evaluation's tables a claim is judged on, and how.

A judge takes the tables (`analysis/evaluation.py`) and returns a `Judgement`, or None when
no run of its kind was given; the thesis numbers and goals it compares with come from
reference.py, the verdict words and rules from analysis/verdicts.py.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from selfrep_cli import reference
from selfrep_cli.analysis.verdicts import (
    BEYOND,
    IN_SAMPLE,
    NO_NUMBER,
    NOT,
    PARTLY,
    REPRODUCED,
    Judgement,
    judge_criterion,
    judge_number,
    judge_share,
    rows_of,
    runs_text,
    share_claim,
    spread,
)


def held_wave(signal: str):
    """Share of train-cpg runs that hold the trained wave, with the Floquet verdicts of
    their attractors beside it (why a wave holds or not)."""
    share = share_claim(
        "train_cpg", "holds_the_trained_wave", "hold the trained wave", signal=signal
    )

    def judge(tables: dict[str, pd.DataFrame]) -> Judgement | None:
        j = share(tables)
        rows = rows_of(tables, "train_cpg", signal=signal)
        if j is None or rows is None or "floquet_verdict" not in rows:
            return j
        counts = rows["floquet_verdict"].value_counts()
        floquet = ", ".join(f"{n} {v}" for v, n in counts.items())
        return Judgement(f"{j.ours}; Floquet: {floquet}", j.verdict, j.reason, j.runs, j.values)

    return judge


def mse_falls(tables: dict[str, pd.DataFrame]) -> Judgement | None:
    rows = rows_of(tables, "train_cpg")
    if rows is None or "mse_reduction" not in rows:
        return None
    values = rows["mse_reduction"].dropna().astype(float).tolist()
    finals = rows["final_mse"].dropna().astype(float).tolist()
    fast = float(np.median(values)) >= reference.MSE_FALL
    verdict, reason = judge_criterion(
        NO_NUMBER, fast, f"the MSE falls {reference.MSE_FALL:g}× or more in its epochs (median)"
    )
    return Judgement(
        f"MSE falls {spread(values, '×', 2)}; final {np.median(finals):.2g} (scaled units)",
        verdict,
        reason,
        sorted(rows["run"]),
        values,
    )


def mlp_on_the_mixture(tables: dict[str, pd.DataFrame]) -> Judgement | None:
    """p. 50: on "the same data set" (the eq. 5.1 mixture) the MLP's output "settles to the
    maximum limits of -1 or +1". Reproduced when it settles at ±1; partly when it stops
    oscillating elsewhere; not reproduced when it keeps oscillating."""
    rows = rows_of(tables, "compare", network="mlp", dataset="mixture")
    if rows is None:
        return None
    stops = float((rows["verdict"] != "sustained").mean())
    at_limit = float(rows["fixed_at_limit"].fillna(False).astype(bool).mean())
    ours = f"{stops:.0%} stop oscillating, {at_limit:.0%} at ±1, of {runs_text(len(rows))}"
    if at_limit >= reference.SHARE_REPRODUCED:
        verdict, reason = REPRODUCED, f"{at_limit:.0%} of the runs settle at ±1"
    elif stops >= reference.SHARE_REPRODUCED:
        verdict = PARTLY
        reason = (
            f"{stops:.0%} stop oscillating, but at an interior fixed point, not at ±1: our "
            "MLP's output layer is linear (the FTDNN's, without its delay line), where a "
            "saturating (tansig) output would pin a settled network at ±1, the likely cause"
        )
    else:
        verdict, reason = NOT, f"only {stops:.0%} of the runs stop oscillating"
    return Judgement(ours, verdict, reason, sorted(set(rows["run"])), [stops, at_limit])


def lrn_settles(tables: dict[str, pd.DataFrame]) -> Judgement | None:
    rows = rows_of(tables, "compare", network="lrn")
    if rows is None:
        return None
    settles = rows["verdict"].isin(["fixed_point", "decaying"])
    verdict, reason = judge_share(float(settles.mean()), "settle (fixed point or decaying)")
    sustained = float((rows["verdict"] == "sustained").mean())
    return Judgement(
        f"{settles.mean():.0%} settle, {sustained:.0%} keep oscillating, of {runs_text(len(rows))}",
        verdict,
        reason,
        sorted(set(rows["run"])),
        [float(settles.mean())],
    )


# The project's own runs: a genome trained here, on the lateral-friction world, commanded
# feedback, the dispatch lag that follows the body, trained in phase.
OURS = {
    "friction": "lateral",
    "given_genome": False,
    "feedback": "commanded",
    "lag_periods": "1/N",
    "trained_lag": 0.0,
}
TRAINED_4 = {"modules": 4, **OURS}


def mirror_manoeuvres(tables: dict[str, pd.DataFrame]) -> Judgement | None:
    """Opposite senses, each at least half its mirror's size (the turns with the head joint
    bent, the one that steers)."""
    back = rows_of(tables, "manoeuvre", behaviour="backward", **TRAINED_4)
    fwd = rows_of(tables, "manoeuvre", behaviour="forward", **TRAINED_4)
    cw = rows_of(tables, "manoeuvre", behaviour="clockwise", pulse_servo=3, **TRAINED_4)
    acw = rows_of(tables, "manoeuvre", behaviour="anticlockwise", pulse_servo=3, **TRAINED_4)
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


def length_ratio(table: str, column: str, key: str, small: int, large: int, **where):
    def judge(tables: dict[str, pd.DataFrame]) -> Judgement | None:
        rows = rows_of(tables, table, **where)
        if rows is None or key not in rows:
            return None
        a = rows[rows[key] == small][column].astype(float)
        b = rows[rows[key] == large][column].astype(float)
        if a.empty or b.empty:
            return None
        ratio = float(b.median() / a.median())
        verdict, reason = judge_number(ratio, reference.LENGTH_RATIO.value)
        return Judgement(
            f"{ratio:.2f}× ({b.median():.3f} m against {a.median():.3f} m)",
            verdict,
            reason,
            sorted(set(rows["run"])),
            [ratio],
        )

    return judge


def evolution_improves(tables: dict[str, pd.DataFrame]) -> Judgement | None:
    rows = rows_of(tables, "evolve", behaviour="forward")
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
    _, share = judge_share(better, "go further after evolution than before")
    ours = f"evolved / trained distance {spread(ratios, '×', 3)} in-sample"
    unseen = "unseen_evolved_progress_per_100_iterations_m"
    if unseen not in rows or rows[unseen].isna().all():
        reason = (
            f"{share}, but scored on the rollout each genome was evolved on, keeping the best "
            "from the trained start: more than the start is nearly given (no out-of-sample "
            "rollout in these runs)"
        )
        return Judgement(ours, IN_SAMPLE, reason, sorted(rows["run"]), ratios)
    # The same on rollouts neither genome was evolved on (servo noise: evolution/goals.py).
    unseen_ratios = (rows[unseen] / rows["unseen_start_progress_per_100_iterations_m"]).tolist()
    verdict, reason = judge_share(
        float(np.mean([r > 1 for r in unseen_ratios])),
        "go further after evolution on rollouts they were not evolved on (servo noise)",
    )
    ours += f"; {spread(unseen_ratios, '×', 3)} out-of-sample"
    return Judgement(
        ours, verdict, f"{reason}; in-sample: {share}", sorted(rows["run"]), unseen_ratios
    )


def evolved_clockwise(tables: dict[str, pd.DataFrame]) -> Judgement | None:
    """p. 52: the clockwise turn "by evolution" (limit the network, freeze the weights),
    dispensed 2 → 1 → 3; the thesis gives no number. Our criterion: the evolve goal."""
    rows = rows_of(tables, "evolve", behaviour="clockwise")
    if rows is None:
        return None
    turns = rows["evolved_turn_per_100_iterations_deg"].astype(float)
    travel = rows["evolved_com_travel_m"].astype(float)
    goal_deg, goal_m = reference.EVOLVED_TURN_DEG, reference.EVOLVED_TURN_TRAVEL_M
    met = (turns.abs() >= goal_deg) & (travel < goal_m)
    verdict, reason = judge_criterion(
        NO_NUMBER,
        float(met.mean()) >= reference.SHARE_REPRODUCED,
        f"{goal_deg:g}° per 100 iterations with the centre of mass moving under {goal_m:g} m, "
        f"in {reference.SHARE_REPRODUCED:.0%} of the runs (met in {met.mean():.0%}; in-sample)",
    )
    ours = f"turn {spread(turns.tolist(), '°', 3)}, travel {spread(travel.tolist(), 'm', 2)}"
    return Judgement(ours, verdict, reason, sorted(rows["run"]), turns.tolist())


def replication(generations: int, organisms: int):
    def judge(tables: dict[str, pd.DataFrame]) -> Judgement | None:
        rows = rows_of(tables, "replicate", stages=4, generations=generations)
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
            f"organisms at the end: {counts} ({runs_text(len(rows))})",
            verdict,
            reason,
            sorted(rows["run"]),
            [float(ok.mean())],
        )

    return judge


def colony(generations: int):
    """The 2^G claim on rule-placed worlds, with the time each doubling took and how often
    the eye took a sibling for a module."""
    base = replication(generations, 2**generations)

    def judge(tables: dict[str, pd.DataFrame]) -> Judgement | None:
        verdict = base(tables)
        if verdict is None:
            return None
        rows = rows_of(tables, "replicate", stages=4, generations=generations)
        doublings = " | ".join(str(d) or "none" for d in rows["doublings_s"])
        siblings = [float(v) for v in rows["organism_taken_for_module"].dropna()]
        eye = spread(siblings, "of the views with one", 2) if siblings else "no data"
        longest = rows["homing_longest_s"].dropna()
        homing = (
            f"; the longest homing that docked {longest.max():.0f} s, "
            f"{int(rows['homing_gave_up'].sum())} given up"
            if len(longest)
            else ""
        )
        met = verdict.values[0] >= reference.SHARE_REPRODUCED
        _, reason = judge_criterion(BEYOND, met, verdict.reason)
        return Judgement(
            f"{verdict.ours}; 2, 4, 8 organisms first at {doublings} s simulated; "
            f"a sibling taken for a module in {eye}{homing}",
            BEYOND,
            f"the thesis envisions it (abstract, p. 2) and shows one fission; {reason}",
            verdict.runs,
            verdict.values,
        )

    return judge


def straight(tables: dict[str, pd.DataFrame]) -> Judgement | None:
    rows = rows_of(tables, "manoeuvre", behaviour="forward", **OURS)
    if rows is None:
        return None
    share = reference.STRAIGHT_DRIFT_SHARE
    flags = rows["drift_share"].astype(float) < share
    verdict, reason = judge_share(
        float(flags.mean()), f"drift less than {share:.0%} of the distance"
    )
    return Judgement(
        f"drift {spread(rows['drift_share'].astype(float).tolist(), 'of the distance', 2)}",
        verdict,
        reason,
        sorted(rows["run"]),
        rows["drift_share"].astype(float).tolist(),
    )


def turn_com(tables: dict[str, pd.DataFrame]) -> Judgement | None:
    """Reproduced when the turns keep the centre of mass within 5 cm (medians): partly when
    only the evolved turn does."""
    trained = rows_of(tables, "manoeuvre", behaviour="anticlockwise", pulse_servo=3, **TRAINED_4)
    evolved = rows_of(tables, "evolve", behaviour="anticlockwise")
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
    within = reference.FIXED_CENTRE_M
    fixed = {name: m < within for name, m in medians.items()}
    if all(fixed.values()):
        verdict, reason = REPRODUCED, f"every turn keeps its centre of mass within {within:g} m"
    elif fixed.get("evolved"):
        verdict, reason = PARTLY, "the evolved turn does; the trained turn walks an arc"
    else:
        verdict, reason = NOT, f"the centre of mass travels more than {within:g} m in every turn"
    return Judgement(ours, verdict, reason, sorted(set(runs)), values)


def vision(tables: dict[str, pd.DataFrame]) -> Judgement | None:
    rows = rows_of(tables, "vision", width_px=128, threshold="below_background")
    if rows is None:
        return None
    values = rows["accuracy_module_vs_rest"].astype(float).tolist()
    goal = reference.VISION_GOAL
    good = float(np.median(values)) >= goal
    verdict, reason = judge_criterion(
        NO_NUMBER, good, f"a held-out accuracy of {goal:g} or more, module against the rest"
    )
    return Judgement(
        f"held-out accuracy {spread(values, '', 3)}", verdict, reason, sorted(rows["run"]), values
    )


def turn_reading(rows: pd.DataFrame | None) -> Judgement | None:
    """A reading of p. 53's turn (its trained anticlockwise runs): the turn against the
    thesis's 30°, reported with its centre-of-mass travel, which tells a pivot from an arc."""
    if rows is None or rows.empty:
        return None
    turns = rows["turn_per_100_iterations_deg"].astype(float)
    travel = rows["com_travel_m"].astype(float)
    verdict, reason = judge_number(float(turns.median()), reference.SHARP_TURN.value)
    travels = spread(travel.tolist(), "m", 2)
    ours = f"turn {spread(turns.tolist(), '°', 3)}, centre of mass travels {travels}"
    return Judgement(ours, verdict, reason, sorted(rows["run"]), turns.tolist())


def turn_ours(tables: dict[str, pd.DataFrame]) -> Judgement | None:
    """Ours: the pulse on the head joint, trained in phase, the 1/N dispatch lag."""
    return turn_reading(
        rows_of(tables, "manoeuvre", behaviour="anticlockwise", pulse_servo=3, **TRAINED_4)
    )


def turn_thesis_reading(tables: dict[str, pd.DataFrame]) -> Judgement | None:
    """p. 53 read as written (conf/experiment/turn_thesis_reading.yaml): the pulse on the
    first servo, the network trained on out-of-phase waves, dispatched 2 → 1 → 3 a tick
    apart."""
    rows = rows_of(tables, "manoeuvre", behaviour="anticlockwise", pulse_servo=1, modules=4)
    if rows is None or "trained_lag" not in rows:
        return None
    return turn_reading(rows[rows["trained_lag"].astype(float) > 0])
