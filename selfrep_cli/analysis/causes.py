"""The causes we measured, for the claims whose numbers differ from the thesis's: each reads
the experiment that isolates one cause (a sweep of one setting, the rest ours) from the same
tables, and says what it showed. A claim's reason ends with its cause; where the runs that
isolate it are missing, the reason is the ratio alone."""

from __future__ import annotations

from collections.abc import Callable

import pandas as pd

from selfrep_cli.analysis.judges import OURS
from selfrep_cli.analysis.verdicts import rows_of

Cause = Callable[[dict[str, pd.DataFrame]], str | None]
DISTANCE = "displacement_per_100_iterations_m"
TURN = "turn_per_100_iterations_deg"


def _median(tables: dict[str, pd.DataFrame], column: str, **where: object) -> float | None:
    rows = rows_of(tables, "manoeuvre", **where)
    return (
        None if rows is None or column not in rows else float(rows[column].astype(float).median())
    )


def friction_sets_the_distance(tables: dict[str, pd.DataFrame]) -> str | None:
    """The forward walk of 4 modules in each friction world (runs/friction)."""
    ours = {k: v for k, v in OURS.items() if k != "friction"}
    walks = {
        world: _median(tables, DISTANCE, behaviour="forward", modules=4, friction=world, **ours)
        for world in ("lateral", "anisotropic", "isotropic")
    }
    if any(v is None for v in walks.values()):
        return None
    shown = ", ".join(f"{w} {m:.3f} m" for w, m in walks.items())
    return f"the friction model sets the distance (4 modules, per 100 iterations: {shown})"


def pulse_servo_sets_the_turn(tables: dict[str, pd.DataFrame]) -> str | None:
    """The trained anticlockwise turn with the pulse on each servo (runs/pulse-servo)."""
    turns = {
        s: _median(tables, TURN, behaviour="anticlockwise", modules=4, pulse_servo=s, **OURS)
        for s in (1, 2, 3)
    }
    if any(v is None for v in turns.values()):
        return None
    shown = ", ".join(f"servo {s} {t:+.1f}°" for s, t in turns.items())
    return (
        f"where the pulse sits sets the turn, and none of our placings reaches the thesis's "
        f"({shown} per 100 iterations)"
    )


def lag_rule_sets_the_ratio(fixed_step: str) -> Cause:
    """The 6- against the 4-module walk at a fixed phase step (runs/length-fixed-step)."""

    def cause(tables: dict[str, pd.DataFrame]) -> str | None:
        at = {**OURS, "lag_periods": fixed_step}
        four = _median(tables, DISTANCE, behaviour="forward", modules=4, **at)
        six = _median(tables, DISTANCE, behaviour="forward", modules=6, **at)
        if four is None or six is None or four == 0:
            return None
        return (
            f"at a fixed phase step the ratio is {six / four:.2f}×: the dispatch lag of 1/N "
            "period, whose phase step falls with the body's length, makes ours"
        )

    return cause
