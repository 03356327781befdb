"""What an evolution reached: the evolved genome, and the goal of its behaviour judged on
the replayed rollouts (the thresholds are in `selfrep_cli.reference`)."""

from __future__ import annotations

from typing import Any

from selfrep_cli import reference
from selfrep_cli.brain import Genome
from selfrep_cli.evolution.checkpoint import EvolutionState
from selfrep_cli.evolution.fitness import TURNS, Fitness
from selfrep_cli.evolution.settings import StrategySettings

METRICS = (
    "progress_per_100_iterations_m",
    "displacement_per_100_iterations_m",
    "lateral_drift_m",
    "heading_change_per_100_iterations_deg",
    "displacement_m",
    "straightness",
)
UNITS = {
    "thesis": "m²",
    "signed": "m²",
    "turn": "rad",
    "spin": "rad",
    "pivot": "rad",
    "stride": "m",
}


def metrics_row(metrics: dict[str, float]) -> dict[str, float]:
    return {k: metrics[k] for k in METRICS}


def evolved_genome(
    state: EvolutionState, fitness: Fitness, strategy: StrategySettings, seed: int
) -> Genome:
    """The best weights found, as a genome that says how it was evolved (and, for a turn,
    in which dispatch: `selfrep evolve` turns the 4-module body in the thesis's 2 → 1 → 3,
    `GenomeLibrary.turn_order`)."""
    turning = fitness.kind in TURNS
    training = {
        **state.start.training,
        **({"turn_order": "thesis"} if turning else {}),
        "evolved": {
            "strategy": "CMA-ES (pycma)",
            "fitness": fitness.kind,
            "formula": fitness.formula,
            "alpha": fitness.alpha,
            "beta": fitness.beta,
            "fitness_value": state.best.fitness,
            "start_fitness": state.start_evaluation.fitness,
            "generation_found": state.best.generation,
            "generations": state.generation,
            "population": strategy.population,
            "sigma0": strategy.sigma0,
            "seed": seed,
        },
    }
    return state.start.with_flat_weights(state.best.weights, training)


def goal(fitness: Fitness, start: dict[str, float], best: dict[str, float]) -> dict[str, Any]:
    """The behaviour's goal, judged on the replayed rollouts."""
    if fitness.kind in ("turn", "spin", "pivot"):
        turn = fitness.direction * best["heading_change_per_100_iterations_deg"]
        travel = best["displacement_per_100_iterations_m"]
        return {
            "goal": f"≥ {reference.EVOLVED_TURN_DEG:g}° per 100 iterations with the centre of "
            f"mass moving < {reference.EVOLVED_TURN_TRAVEL_M * 100:g} cm in them",
            "turn_per_100_iterations_deg": turn,
            "centre_of_mass_travel_per_100_iterations_m": travel,
            "met": bool(
                turn >= reference.EVOLVED_TURN_DEG and travel < reference.EVOLVED_TURN_TRAVEL_M
            ),
        }
    d = fitness.direction
    ratio = (
        best["progress_per_100_iterations_m"] / start["progress_per_100_iterations_m"]
        if d * start["progress_per_100_iterations_m"] > 0
        else None
    )
    drift_share = abs(best["lateral_drift_m"]) / max(abs(best["displacement_m"]), 1e-9)
    return {
        "goal": f"≥ {reference.EVOLVED_WALK_RATIO:g}× the starting genome's distance per 100 "
        f"iterations, drift < {reference.EVOLVED_WALK_DRIFT_SHARE * 100:g} % of it",
        "distance_ratio": ratio,
        "drift_share": drift_share,
        "met": bool(
            ratio is not None
            and ratio >= reference.EVOLVED_WALK_RATIO
            and drift_share < reference.EVOLVED_WALK_DRIFT_SHARE
        ),
    }


def library_goal(stages: list[dict[str, Any]]) -> dict[str, Any]:
    """`selfrep evolve --library`'s goal over its stage bodies (each `trained` and
    `evolved`): a scan within `LIBRARY_SCAN_S` on the spot, and no walk shorter."""
    scan, travel = reference.LIBRARY_SCAN_S, reference.EVOLVED_TURN_TRAVEL_M
    return {
        "goal": f"every stage body turns 360° in ≤ {scan:g} s simulated with its centre of "
        f"mass moving < {travel * 100:g} cm per 100 iterations, and walks at least as far as "
        "with the trained library",
        "met": all(
            s["evolved"]["scan_360_s"] is not None
            and s["evolved"]["scan_360_s"] <= scan
            and s["evolved"]["turn_com_travel_per_100_iterations_m"] < travel
            and s["evolved"]["forward_per_100_iterations_m"]
            >= s["trained"]["forward_per_100_iterations_m"]
            for s in stages
        ),
    }


# Rollouts an evolved genome was not evolved on: the servos off their targets by this much
# (σ, rad, drawn every control tick; world/faults.py), at these noise seeds.
UNSEEN_SERVO_NOISE_RAD = 0.01
UNSEEN_SEEDS = (1, 2, 3)


def out_of_sample(spec: Any, start: Genome, evolved: Genome) -> dict[str, Any]:
    """Both genomes on rollouts they were not evolved on (evolution scores, and keeps, the
    best on one noise-free rollout, so beating the start there is nearly given): the median
    of each metric over `UNSEEN_SEEDS` with servo noise."""
    from dataclasses import replace
    from statistics import median

    from selfrep_cli.behaviour import rollout

    scored: dict[str, Any] = {
        "servo_noise_rad": UNSEEN_SERVO_NOISE_RAD,
        "seeds": list(UNSEEN_SEEDS),
    }
    for name, genome in (("start", start), ("evolved", evolved)):
        runs = [
            rollout(replace(spec, servo_noise_rad=UNSEEN_SERVO_NOISE_RAD, noise_seed=seed), genome)
            for seed in UNSEEN_SEEDS
        ]
        scored[name] = {k: median(r.metrics[k] for r in runs) for k in METRICS}
    return scored
