"""The thesis's claims: each one's section, words, the thesis's figure and its judge
(analysis/judges.py), judged from the tables that `evaluation` recomputed from logs by the
rules of analysis/verdicts.py; every thesis number and goal comes from reference.py.
"""

from __future__ import annotations

import pandas as pd

from selfrep_cli import reference
from selfrep_cli.analysis import judges
from selfrep_cli.analysis.verdicts import MISSING, Claim, number_claim, share_claim

STAGE2_M = reference.STAGE2_FORWARD.value
FIXED_M = reference.FIXED_CENTRE_M
TURN_DEG = reference.SHARP_TURN.value

CLAIMS: list[Claim] = [
    Claim(
        "mse",
        "§5.2, fig. 5.1",
        "Levenberg–Marquardt drives the FTDNN's MSE down fast (200 epochs)",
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
        "§5.2, fig. 5.2",
        "… and the eq. 5.1 mixture",
        "by eye",
        judges.held_wave("mixture"),
    ),
    Claim(
        "mlp",
        "§5.2",
        "an MLP settles at the limits ±1 and stops oscillating",
        "by eye",
        share_claim("compare", "fixed_at_limit", "settle at ±1", network="mlp"),
    ),
    Claim(
        "lrn",
        "§5.2, fig. 5.3",
        "a layered recurrent network oscillates at first, then settles",
        "by eye",
        judges.lrn_settles,
    ),
    Claim(
        "forward",
        "§5.2",
        f"the stage-2 (4-module) body covers {STAGE2_M:g} m in 100 iterations",
        f"{STAGE2_M:g} m",
        number_claim(
            "manoeuvre",
            "displacement_per_100_iterations_m",
            reference.STAGE2_FORWARD.value,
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
        f"forward motion is dead straight (drift under {reference.STRAIGHT_DRIFT_SHARE:.0%} of it)",
        "dead straight",
        judges.straight,
    ),
    Claim(
        "turn",
        "§5.3",
        f"anticlockwise turns about {reference.SHARP_TURN.value:g}° in 100 iterations",
        f"{reference.SHARP_TURN.value:g}°",
        number_claim(
            "manoeuvre",
            "turn_per_100_iterations_deg",
            reference.SHARP_TURN.value,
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
        f"an evolved anticlockwise turn, about {reference.SHARP_TURN.value:g}°",
        f"{reference.SHARP_TURN.value:g}°",
        number_claim(
            "evolve",
            "evolved_turn_per_100_iterations_deg",
            reference.SHARP_TURN.value,
            "°",
            behaviour="anticlockwise",
        ),
    ),
    Claim(
        "turn_com",
        "§5.3",
        f"the centre of mass stays nearly fixed while turning (under {FIXED_M:g} m)",
        "nearly fixed",
        judges.turn_com,
    ),
    Claim(
        "mirror",
        "§5.3",
        "backward and clockwise are the mirror manoeuvres of forward and anticlockwise",
        "described",
        judges.mirror_manoeuvres,
    ),
    Claim(
        "length",
        "§5.4, fig. 5.6",
        "stage 4 (6 modules) covers about twice stage 2 (4 modules)",
        f"{reference.LENGTH_RATIO.value:g}×",
        judges.length_ratio(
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
        f"{reference.LENGTH_RATIO.value:g}×",
        judges.length_ratio(
            "stage_rollouts", "distance_per_100_iterations_m", "stage", 2, 4, growth="compose"
        ),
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
        "abstract",
        "self-replication leads to exponential growth: 1 → 2 → 4 → 8 in a world laid out by rule",
        "described",
        judges.colony(3),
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
