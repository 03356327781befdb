"""What an evolve run reports in its summary.json: everything but the timing, which the
job measures around it."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from selfrep_cli.behaviour import Rollout, RolloutSpec
from selfrep_cli.evolution.checkpoint import EvolutionState
from selfrep_cli.evolution.fitness import Fitness
from selfrep_cli.evolution.goals import UNITS, goal, metrics_row
from selfrep_cli.evolution.settings import EvolveSettings

THESIS_FITNESS = Fitness.for_behaviour("thesis", "forward")


def evolve_summary(
    spec: RolloutSpec,
    fitnesses: tuple[Fitness, Fitness],
    settings: EvolveSettings,
    state: EvolutionState,
    replays: tuple[Rollout, Rollout],
    verdict: dict[str, Any],
    run_dir: Path,
) -> dict[str, Any]:
    """An evolve run's summary.json (before its timing): the fitness of each phase, the
    strategy and its CMA-ES runs, the start and the evolved genome replayed, the goal."""
    start_replay, best_replay = replays
    fitness = settings.final(fitnesses)
    start_metrics, best_metrics = (
        metrics_row(start_replay.metrics),
        metrics_row(best_replay.metrics),
    )
    return {
        "command": "evolve",
        "behaviour": spec.plan.behaviour,
        "modules": len(spec.genotype.modules),
        "iterations": spec.iterations,
        "fitness": {
            "kind": fitness.kind,
            "formula": fitness.formula,
            "units": UNITS[fitness.kind],
            "alpha": fitness.alpha,
            "beta": fitness.beta,
            "phases": [
                {"phase": p, "kind": f.kind, "formula": f.formula, "beta": f.beta}
                for p, f in zip(("explore", "refine"), fitnesses, strict=True)
            ][: 2 if settings.refine_generations else 1],
            # eq. 4.1 beside, on the same replays (the thesis's fitness, reported only).
            "thesis_start": THESIS_FITNESS.score(start_replay.metrics),
            "thesis_evolved": THESIS_FITNESS.score(best_replay.metrics),
        },
        "strategy": {
            "name": "CMA-ES (pycma)",
            "population": settings.population,
            "sigma0": settings.sigma0,
            "refine_generations": settings.refine_generations,
            "refine_sigma0": settings.refine_sigma0,
            "refine_starts": settings.refine_starts,
            "refine_anneal": settings.refine_anneal,
            "generations": state.generation,
            "start": str(settings.start),
            "weights": int(state.start.flat_weights().size),
            "final_sigma": state.strategy.sigma,
            # Every CMA-ES run (the first, each restart and why, the refining one) and
            # the one whose candidate is the evolved genome (0: the first run).
            "runs": state.runs,
            "best_found_by_run": state.best_run,
        },
        "backend": {
            "name": str(settings.backend),
            "workers": settings.worker_count,
            "ray_address": settings.ray_address,
        },
        "start": {
            "fitness": fitness.score(start_replay.metrics),
            "explore_fitness": state.start_evaluation.fitness,
            "file": "start_genome.json",
            "attempts": state.start_attempts,
            **start_metrics,
        },
        "evolved": {
            "fitness": state.best.fitness,
            "replayed_fitness": fitness.score(best_replay.metrics),
            "generation_found": state.best.generation,
            "file": "genome.json",
            **best_metrics,
        },
        "goal": goal(fitness, start_metrics, best_metrics),
        "evolved_free_run": verdict,
        "run_directory": str(run_dir),
        "files": {
            "genome": "genome.json",
            "start_genome": "start_genome.json",
            "checkpoint": "checkpoint.npz",
            "history": "history.jsonl",
            "generations": "generations.csv",
            "log": "log.mcap",
            "figures": ["figures/fitness.png", "figures/paths.png", "figures/freerun.png"],
        },
    }
