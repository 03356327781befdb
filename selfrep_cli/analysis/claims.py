"""The thesis's claims: each one's section, words, the thesis's figure and its judge
(analysis/judges.py), judged from the tables that `evaluation` recomputed from logs by the
rules of analysis/verdicts.py; every thesis number and goal comes from reference.py.
"""

from __future__ import annotations

import pandas as pd

from selfrep_cli import reference
from selfrep_cli.analysis import causes, judges
from selfrep_cli.analysis.verdicts import MISSING, REPRODUCED, Claim, Judgement, number_claim

STAGE2_M = reference.STAGE2_FORWARD.value
FIXED_M = reference.FIXED_CENTRE_M
TURN_DEG = reference.SHARP_TURN.value
# The dispatch lag of conf/experiment/fig5_6_length_fixed_step.yaml, as its runs record it.
FIXED_STEP = "0.33333333"

CLAIMS: list[Claim] = [
    Claim(
        "mse",
        "§5.2, p. 48, fig. 5.1",
        "the FTDNN's training is fast (200 epochs)",
        "a curve, no number",
        judges.mse_falls,
    ),
    Claim(
        "wave_travelling",
        "§5.2, fig. 5.2",
        "closed loop, the FTDNN reproduces the travelling CPG wave",
        "by eye",
        judges.held_wave("travelling"),
    ),
    Claim(
        "wave_mixture",
        "§5.2, p. 49, fig. 5.2",
        "… and the eq. 5.1 mixture",
        "by eye",
        judges.held_wave("mixture"),
    ),
    Claim(
        "mlp",
        "§5.2, p. 50",
        "on the same data set (the eq. 5.1 mixture) an MLP settles at the limits ±1",
        "by eye",
        judges.mlp_on_the_mixture,
    ),
    Claim(
        "lrn",
        "§5.2, p. 50, fig. 5.3",
        "a layered recurrent network oscillates at first, then settles",
        "by eye",
        judges.lrn_settles,
    ),
    Claim(
        "forward",
        "§5.2, p. 48",
        f"the stage-1 (3-module) body moves {STAGE2_M:g} m in 100 iterations",
        f"{STAGE2_M:g} m",
        number_claim(
            "manoeuvre",
            "displacement_per_100_iterations_m",
            STAGE2_M,
            "m",
            behaviour="forward",
            modules=3,
            **judges.OURS,
        ),
        causes.friction_sets_the_distance,
    ),
    Claim(
        "forward_stage2",
        "§5.4, p. 54",
        f"… read from p. 54 (stage 4's 0.1 m doubles stage 2's): 4 modules, {STAGE2_M:g} m",
        f"{STAGE2_M:g} m",
        number_claim(
            "manoeuvre",
            "displacement_per_100_iterations_m",
            STAGE2_M,
            "m",
            behaviour="forward",
            modules=4,
            **judges.OURS,
        ),
        causes.friction_sets_the_distance,
    ),
    Claim(
        "straight",
        "§5.2, p. 48–49",
        f"the locomotion is dead straight (drift under {reference.STRAIGHT_DRIFT_SHARE:.0%} of it)",
        "dead straight",
        judges.straight,
    ),
    Claim(
        "turn",
        "§5.3, p. 53",
        f"a sharp {TURN_DEG:g}° anticlockwise turn in 100 iterations (ours: head pulse, in phase)",
        f"{TURN_DEG:g}°",
        judges.turn_ours,
        causes.pulse_servo_sets_the_turn,
    ),
    Claim(
        "turn_thesis_reading",
        "§5.3, p. 53",
        "… read as written: pulse on servo 1, out-of-phase waves, dispatched 2 → 1 → 3",
        f"{TURN_DEG:g}°",
        judges.turn_thesis_reading,
    ),
    Claim(
        "turn_evolved",
        "§5.3, p. 52",
        "the clockwise turn by evolution (limit the network, freeze its weights)",
        "no number",
        judges.evolved_clockwise,
    ),
    Claim(
        "turn_com",
        "§5.3, p. 53",
        f"the centre of mass stays at the same point while turning (under {FIXED_M:g} m)",
        "the same point",
        judges.turn_com,
    ),
    Claim(
        "mirror",
        "§5.3, p. 52",
        "backward and clockwise are the mirror manoeuvres of forward and anticlockwise",
        "described",
        judges.mirror_manoeuvres,
    ),
    Claim(
        "length",
        "§5.4, p. 54, fig. 5.6",
        "stage 4 (6 modules) covers almost double stage 2 (4 modules); ours: lag 1/N period",
        f"{reference.LENGTH_RATIO.value:g}×",
        judges.length_ratio(
            "manoeuvre",
            "displacement_per_100_iterations_m",
            "modules",
            4,
            6,
            behaviour="forward",
            **judges.OURS,
        ),
        causes.lag_rule_sets_the_ratio(FIXED_STEP),
    ),
    Claim(
        "length_fixed_step",
        "§5.4, p. 54, fig. 5.6",
        "… at a fixed phase step (every body dispatched 1/3 of a period apart)",
        f"{reference.LENGTH_RATIO.value:g}×",
        judges.length_ratio(
            "manoeuvre",
            "displacement_per_100_iterations_m",
            "modules",
            4,
            6,
            behaviour="forward",
            **{**judges.OURS, "lag_periods": FIXED_STEP},
        ),
    ),
    Claim(
        "length_replicate",
        "§5.4, fig. 5.6",
        "… measured on replicate's composed brains",
        f"{reference.LENGTH_RATIO.value:g}×",
        judges.length_ratio(
            "stage_rollouts", "distance_per_100_iterations_m", "stage", 2, 4, growth="compose"
        ),
        causes.lag_rule_sets_the_ratio(FIXED_STEP),  # replicate dispatches at 1/N too
    ),
    Claim(
        "evolution",
        "§3.4, §4.2, eq. 4.1",
        "evolution tunes the trained network to go further",
        "no number",
        judges.evolution_improves,
    ),
    Claim(
        "vision",
        "§3.2",
        "the Gaussian classifier recognises a spare module (module against the rest)",
        "no number",
        judges.vision,
    ),
    Claim(
        "replication",
        "§4.2, stages 1–4",
        "the organism grows from 3 to 6 modules and splits into two copies with the same genome",
        "described (fig. 4.8–4.14)",
        judges.replication(1, 2),
    ),
    Claim(
        "generations",
        "§4.2",
        "the copies replicate again: 1 → 2 → 4",
        "described",
        judges.replication(2, 4),
    ),
    Claim(
        "colony",
        "abstract, p. 2",
        "self-replication leads to exponential growth (a vision): 1 → 8 in a world laid by rule",
        "envisioned",
        judges.colony(3),
    ),
]


def judge_claims(tables: dict[str, pd.DataFrame]) -> pd.DataFrame:
    rows = []
    for claim in CLAIMS:
        try:
            j = claim.judge(tables)
        except KeyError as missing:  # runs of its kind, logged without a column it reads
            j = Judgement("—", MISSING, f"its runs' tables hold no {missing}", [], [])
        cause = claim.cause(tables) if j and claim.cause and j.verdict != REPRODUCED else None
        rows.append(
            {
                "claim": claim.key,
                "section": claim.section,
                "text": claim.text,
                "thesis": claim.thesis,
                "ours": j.ours if j else "—",
                "verdict": j.verdict if j else MISSING,
                "reason": (f"{j.reason}; {cause}" if cause else j.reason)
                if j
                else "no run of this kind was given",
                "runs": j.runs if j else [],
            }
        )
    return pd.DataFrame(rows)
