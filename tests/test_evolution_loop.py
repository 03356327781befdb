"""The evolution loop on a made-up fitness: where every exploring step breaks the start
(scores below it), the next exploring run takes a smaller step (and, in the older form,
refining does); where exploring finds better, every run keeps its own step."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from selfrep_cli.evolution.anneal import annealed
from selfrep_cli.evolution.backends import Evaluation, EvaluationTask
from selfrep_cli.evolution.checkpoint import Best, EvolutionState
from selfrep_cli.evolution.fitness import Fitness, annealed_beta
from selfrep_cli.evolution.library import SubnetTask, Trial
from selfrep_cli.evolution.loop import (
    RESTART_SEED_STEP,
    FreshStarts,
    fresh_starts_taken,
    run_generations,
)
from selfrep_cli.evolution.settings import EvolveSettings
from selfrep_cli.evolution.strategy import CmaStrategy

WEIGHTS = 6
METRICS = {"progress_along_heading_m": 0.0, "heading_change_deg": 0.0, "displacement_m": 0.0}


class _Start:
    def flat_weights(self) -> np.ndarray:
        return np.zeros(WEIGHTS)


class _KnifeEdge:
    """1 at the start; a candidate farther than `edge` from it breaks (0), a nearer one
    improves on it the nearer it is to a point `edge / 2` along the first weight."""

    workers = 1

    def __init__(self, edge: float) -> None:
        self.edge = edge

    def evaluate(self, candidates: list[np.ndarray], phase: int = 0) -> list[Evaluation]:
        goal = np.zeros(WEIGHTS)
        goal[0] = self.edge / 2
        out = []
        for x in candidates:
            if np.linalg.norm(x) > self.edge:
                out.append(Evaluation(0.0, METRICS))
            else:
                out.append(Evaluation(1.0 + self.edge - np.linalg.norm(x - goal), METRICS))
        return out

    def close(self) -> None:
        pass


def _evolve(
    edge: float, settings: EvolveSettings, fresh: FreshStarts | None = None
) -> EvolutionState:
    start = _Start()
    unscored = Best(start.flat_weights(), math.nan, {}, 0)
    strategy = CmaStrategy(start.flat_weights(), settings, seed=3)
    tried = [{"seed": 0}]
    state = EvolutionState("", start, tried, unscored, strategy, unscored)  # type: ignore[arg-type]
    run_generations(state, _KnifeEdge(edge), settings, lambda record: None, fresh)
    return state


class _Fresh:
    """Fresh starts trained at seeds 1, 2, …, each scored by a landscape with its edge at
    `edge` (10: none within reach)."""

    def __init__(self, edge: float) -> None:
        self.edge, self.made = edge, []

    def genome(self, state: EvolutionState) -> tuple[_Start, list[dict]]:
        self.made.append(_Start())
        return self.made[-1], [{"seed": max(a["seed"] for a in state.start_attempts) + 1}]

    def evaluator(self, genome: _Start) -> _KnifeEdge:
        return _KnifeEdge(self.edge)


SETTINGS = EvolveSettings(
    population=6,
    sigma0=0.1,
    generations=6,
    restarts=3,
    refine_generations=4,
    refine_sigma0=0.05,
    refine_starts=1,
    fresh_starts=0,
    fresh_start_after=1,
    backend="serial",
)


# Two shares of six generations: a stall (three generations without a gain) leaves three,
# searched at a tenth of the step.
SHARES = replace(SETTINGS, generations=12, restarts=2, stall_generations=3, stall_sigma_factor=0.1)


def test_a_stalled_run_gives_the_rest_of_its_share_to_a_smaller_step():
    # Six weights at σ 0.1: a candidate lies about 0.25 from the start, past the edge;
    # at σ 0.01, about 0.025, within it.
    state = _evolve(0.05, SHARES)
    first, small, second = state.runs[:3]
    assert first["sigma0"] == SHARES.sigma0 and first["why"] == "first"
    assert small["why"] == "after a stall" and small["first_generation"] == 4
    assert small["sigma0"] == pytest.approx(SHARES.sigma0 * SHARES.stall_sigma_factor)
    assert second["why"] == "scheduled" and second["first_generation"] == 7
    assert second["sigma0"] == SHARES.sigma0
    assert 0 < state.phase_best[0]["generation"] <= SHARES.generations, "exploring beat it"
    assert state.runs[state.best_run]["why"] == "after a stall", "the smaller step found it"
    assert [r["phase"] for r in state.runs] == ["explore"] * 3 + ["refine"]


def test_a_share_begins_as_it_would_without_the_stall_rule():
    """The run that begins the second share draws the same candidates whether or not a
    smaller step ran in the first: a seed whose gain a later share finds keeps it."""
    with_rule = _evolve(0.05, SHARES)
    without = _evolve(0.05, replace(SHARES, stall_generations=0))
    assert [r["why"] for r in without.runs] == ["first", "scheduled", "refine the start"]
    assert with_rule.runs[2]["seed"] == without.runs[1]["seed"]
    second_share = slice(6, 12)
    keys = ("best", "mean", "worst", "sigma")
    assert [[r[k] for k in keys] for r in with_rule.history[second_share]] == [
        [r[k] for k in keys] for r in without.history[second_share]
    ]


def test_without_the_stall_rule_refining_searches_the_start_with_a_smaller_step():
    old = replace(SETTINGS, stall_generations=0, stall_sigma_factor=1.0)
    state = _evolve(0.05, old)
    sigmas = [r["sigma"] for r in state.history]
    exploring, refining = sigmas[: old.generations], sigmas[old.generations :]
    assert all(r["best_so_far"] == state.start_evaluation.fitness for r in state.history[:6])
    assert min(exploring) > 0.05, "exploring keeps its step"
    assert max(refining) < 0.2 * old.refine_sigma0
    assert state.best.generation > old.generations, "the smaller step beat the start"
    assert state.best_run == len(state.runs) - 1 and state.runs[-1]["why"] == "refine the start"


def test_a_start_that_exploring_improves_keeps_every_step():
    state = _evolve(10.0, SETTINGS)  # no edge within reach: exploring improves
    refining = [r["sigma"] for r in state.history[SETTINGS.generations :]]
    assert min(refining) > 0.5 * SETTINGS.refine_sigma0
    explore = [r for r in state.runs if r["phase"] == "explore"]
    assert {r["sigma0"] for r in explore} == {SETTINGS.sigma0}
    assert [r["why"] for r in explore] == ["first", "scheduled", "scheduled"]
    assert [r["first_generation"] for r in explore] == [1, 3, 5]
    seeds = [r["seed"] for r in explore]
    assert seeds == [seeds[0] + k * RESTART_SEED_STEP for k in range(3)], "as before the rule"


def test_a_share_that_ends_at_its_start_hands_exploring_to_a_fresh_start():
    """Every step from the first start breaks it; from the fresh one steps gain: the next
    share explores from the fresh start, which the summary's run record names, and the
    best is found from it. One fresh start at most (`fresh_starts=1`)."""
    made = _Fresh(10.0)
    settings = replace(SETTINGS, fresh_starts=1)
    state = _evolve(0.05, settings, FreshStarts(made.genome, made.evaluator))  # type: ignore[arg-type]
    whys = [r["why"] for r in state.runs]
    assert whys == ["first", "a fresh start", "scheduled", "refine the best"]
    assert state.runs[1]["start_train_seed"] == 1 and state.runs[1]["first_generation"] == 3
    assert state.start is made.made[0] and len(made.made) == 1
    assert state.start_evaluation.generation == 2, "the fresh start is scored where it came"
    assert state.best.generation > 2 and state.best_run >= 1
    assert fresh_starts_taken(state) == 1


def test_a_fresh_start_can_wait_for_several_stalled_shares():
    """`fresh_start_after=2`: the first start keeps a second share (a start that first
    gains late is spared); the fresh one takes the third."""
    made = _Fresh(10.0)
    settings = replace(SETTINGS, fresh_starts=1, fresh_start_after=2)
    state = _evolve(0.05, settings, FreshStarts(made.genome, made.evaluator))  # type: ignore[arg-type]
    whys = [r["why"] for r in state.runs]
    assert whys == ["first", "scheduled", "a fresh start", "refine the best"]
    assert state.runs[2]["first_generation"] == 5 and state.start_evaluation.generation == 4


def test_no_fresh_start_where_the_share_gained_or_none_are_left():
    made = _Fresh(10.0)
    fresh = FreshStarts(made.genome, made.evaluator)  # type: ignore[arg-type]
    gained = _evolve(10.0, replace(SETTINGS, fresh_starts=2), fresh)
    assert "a fresh start" not in [r["why"] for r in gained.runs] and not made.made
    stuck = _Fresh(0.05)  # the fresh starts are knife edges too: two taken, then no more
    again = _evolve(
        0.05, replace(SETTINGS, fresh_starts=2), FreshStarts(stuck.genome, stuck.evaluator)
    )  # type: ignore[arg-type]
    assert [r["why"] for r in again.runs] == [
        "first",
        "a fresh start",
        "a fresh start",
        "refine the start",
    ]
    assert [r["start_train_seed"] for r in again.runs[:3]] == [0, 1, 2]
    unbeaten = _Fresh(0.05)  # nothing beats the last fresh start: the best is its run's
    kept = _evolve(
        0.05,
        replace(SETTINGS, fresh_starts=2, refine_generations=0),
        FreshStarts(unbeaten.genome, unbeaten.evaluator),  # type: ignore[arg-type]
    )
    assert kept.best is kept.start_evaluation and kept.best_run == 2


def test_with_elitism_the_search_stays_by_a_start_every_step_breaks():
    """Every candidate at σ0 0.1 lands past an edge of 0.02 and scores 0: without elitism
    the mean follows the least bad of them away from the start; with pycma's initial
    elitism the start, which scores 1, keeps it near."""
    one_run = replace(SETTINGS, generations=6, restarts=1, refine_generations=0)
    distances = {}
    for elitist in (False, True):
        state = _evolve(0.02, replace(one_run, elitist=elitist))
        assert state.runs[0]["elitist"] is elitist
        distances[elitist] = float(np.linalg.norm(state.strategy.es.mean))
    assert distances[True] < 0.5 * distances[False], distances


class _TwoAims:
    """Exploring scores the first weight, refining the second: the best explored candidate
    need not be the best start for refining (a turn that travels, held on the spot)."""

    workers = 1

    def evaluate(self, candidates: list[np.ndarray], phase: int = 0) -> list[Evaluation]:
        return [Evaluation(1.0 + float(x[phase]), METRICS) for x in candidates]

    def close(self) -> None:
        pass


def _two_aims(settings: EvolveSettings) -> EvolutionState:
    start = _Start()
    unscored = Best(start.flat_weights(), math.nan, {}, 0)
    strategy = CmaStrategy(start.flat_weights(), settings, seed=3)
    state = EvolutionState("", start, [], unscored, strategy, unscored)  # type: ignore[arg-type]
    run_generations(state, _TwoAims(), settings, lambda record: None)
    return state


def test_refining_runs_take_the_exploring_runs_bests_in_turn():
    """`refine_starts=2`: refining's four generations are two runs, the first from the best
    explored candidate, the second from the next exploring run's best; the best under the
    refining fitness over both is kept, and every run's record names where it started."""
    settings = replace(SETTINGS, refine_generations=4)
    one = _two_aims(settings)
    two = _two_aims(replace(settings, refine_starts=2))
    explore = [k for k, r in enumerate(two.runs) if r["phase"] == "explore"]
    by_fitness = sorted(explore, key=lambda k: -two.run_bests[k].fitness)
    first, second = two.runs[len(explore) :]
    assert (first["why"], second["why"]) == ("refine the best", "refine another")
    assert [first["from_run"], second["from_run"]] == by_fitness[:2]
    assert second["first_generation"] == settings.generations + 3
    assert first["start_refine_fitness"] == one.runs[-1]["start_refine_fitness"]
    assert one.history[settings.generations]["best"] == two.history[settings.generations]["best"]
    # Each refining run started from its exploring run's best (refining scores weight 1).
    for refining in (first, second):
        start = two.run_bests[refining["from_run"]].weights
        assert refining["start_refine_fitness"] == 1.0 + float(start[1])
    best_of_first = max(r["best"] for r in two.history[settings.generations : -2])
    assert two.best.fitness >= max(best_of_first, second["start_refine_fitness"])
    assert two.phase_best == one.phase_best, "exploring is the same"


def test_with_one_exploring_run_refining_is_one_run_of_all_its_generations():
    settings = replace(SETTINGS, restarts=1, refine_starts=2)
    state = _two_aims(settings)
    assert [r["why"] for r in state.runs] == ["first", "refine the best"]
    assert len(state.history) == settings.generations + settings.refine_generations


class _Arc:
    """A turn whose start arcs: θ = 3 + x₀ rad with the centre of mass travelling
    0.5 + |x₁| m, scored as `selfrep evolve` scores turns (`turn` exploring, `pivot`
    refining)."""

    workers = 1
    fitnesses = (
        Fitness.for_behaviour("turn", "anticlockwise"),
        Fitness.for_behaviour("pivot", "anticlockwise", refining=True),
    )

    def evaluate(self, candidates: list[np.ndarray], phase: int = 0) -> list[Evaluation]:
        out = []
        for x in candidates:
            metrics = {
                **METRICS,
                "heading_change_deg": math.degrees(3.0 + float(x[0])),
                "displacement_m": 0.5 + abs(float(x[1])),
            }
            out.append(Evaluation(self.fitnesses[phase].score(metrics), metrics))
        return out

    def close(self) -> None:
        pass


def test_annealed_tolerance_runs_from_the_start_travel_to_the_refining_beta():
    assert annealed_beta(0.03, 0.48, 0, 5) == pytest.approx(0.48)
    assert annealed_beta(0.03, 0.48, 2, 5) == pytest.approx(math.sqrt(0.03 * 0.48))
    assert annealed_beta(0.03, 0.48, 4, 5) == pytest.approx(0.03)
    assert annealed_beta(0.03, 0.48, 9, 5) == pytest.approx(0.03), "held after the run"
    assert annealed_beta(0.03, 0.01, 0, 5) == pytest.approx(0.03), "never below its own"


def _refine_the_arc(
    monkeypatch: pytest.MonkeyPatch, settings: EvolveSettings, evaluator: _Arc
) -> tuple[EvolutionState, list[tuple[int, list[float], float]]]:
    """Evolve on the arc, annealing its refining; with what CMA-ES was told at every tell
    (the run's generation, the values, the start's held loss `es.f0`, if elitist)."""
    told: list[tuple[int, list[float], float]] = []
    tell = CmaStrategy.tell

    def recording(self: CmaStrategy, candidates: list[np.ndarray], values: list[float]) -> None:
        told.append((self.generation, list(values), getattr(self.es, "f0", math.nan)))
        tell(self, candidates, values)

    monkeypatch.setattr(CmaStrategy, "tell", recording)
    start = _Start()
    unscored = Best(start.flat_weights(), math.nan, {}, 0)
    strategy = CmaStrategy(start.flat_weights(), settings, seed=3)
    state = EvolutionState("", start, [], unscored, strategy, unscored)  # type: ignore[arg-type]
    run_generations(state, evaluator, settings, lambda record: None, anneal=evaluator.fitnesses[1])
    return state, told


def test_annealing_refining_ranks_at_a_shrinking_tolerance_and_keeps_the_best_by_its_own(
    monkeypatch: pytest.MonkeyPatch,
):
    """Refining under `anneal`: CMA-ES is told each candidate's pivot score at the
    generation's tolerance (the start's travel at the first, the refining β at the last),
    while the best kept is the best under the refining fitness itself."""
    settings = replace(SETTINGS, restarts=1, refine_generations=5)
    evaluator = _Arc()
    refining_fitness = evaluator.fitnesses[1]
    kept: list[Evaluation] = []
    score = evaluator.evaluate

    def scored(candidates: list[np.ndarray], phase: int = 0) -> list[Evaluation]:
        out = score(candidates, phase)
        kept.extend(out if phase == 1 else [])
        return out

    monkeypatch.setattr(evaluator, "evaluate", scored)
    state, told = _refine_the_arc(monkeypatch, settings, evaluator)
    refine = state.runs[-1]
    travel = refine["start_travel_m"]
    assert refine["why"] == "refine the best" and travel >= 0.5
    refining = told[settings.generations :]
    assert [done for done, _, _ in refining] == [0, 1, 2, 3, 4]
    for done, values, _ in refining:
        tolerant = replace(refining_fitness, beta=annealed_beta(0.03, travel, done, 5))
        generation = kept[1 + done * settings.population : 1 + (done + 1) * settings.population]
        assert values == pytest.approx([tolerant.score(e.metrics) for e in generation])
    first, last = refining[0][1], refining[-1][1]
    own = [e.fitness for e in kept[1 : 1 + settings.population]]
    assert min(a / b for a, b in zip(first, own, strict=True)) > 10, "ranked far more tolerantly"
    assert last == pytest.approx([e.fitness for e in kept[-settings.population :]])
    assert state.best.fitness == max(e.fitness for e in kept), "kept by the fitness itself"


def test_only_a_turn_refined_under_pivot_on_one_body_is_annealed():
    turn = Fitness.for_behaviour("turn", "anticlockwise")
    pivot = Fitness.for_behaviour("pivot", "anticlockwise", refining=True)
    stride = Fitness.for_behaviour("stride", "forward", refining=True)
    evolve_task = EvaluationTask(spec=None, base=None, fitnesses=(turn, pivot))  # type: ignore[arg-type]
    assert annealed(evolve_task, SETTINGS) is pivot
    assert annealed(evolve_task, replace(SETTINGS, refine_anneal=False)) is None
    walk = EvaluationTask(spec=None, base=None, fitnesses=(stride, stride))  # type: ignore[arg-type]
    assert annealed(walk, SETTINGS) is None
    bodies = tuple(Trial(m, "anticlockwise", None, 1.0) for m in (3, 5))  # type: ignore[arg-type]
    library = SubnetTask("anticlockwise-2", None, bodies, (turn, pivot))  # type: ignore[arg-type]
    assert annealed(library, SETTINGS) is None, "a library candidate scores its worst body"
    retrained = replace(library, trials=bodies[:1])
    assert annealed(retrained, SETTINGS) is pivot, "one body: its metrics score it again"
    assert annealed_beta(0.03, 0.48, 0, 1) == pytest.approx(0.03), "one generation: its own"


def test_with_elitism_the_start_is_held_at_its_score_at_each_tolerance(
    monkeypatch: pytest.MonkeyPatch,
):
    """pycma's elitism compares each generation's best with the start's loss: annealing,
    that is the start's score at the generation's tolerance (its own travel at the first
    refining generation, the refining β at the last)."""
    settings = replace(SETTINGS, restarts=1, refine_generations=5, elitist=True)
    evaluator = _Arc()
    pivot = evaluator.fitnesses[1]
    state, told = _refine_the_arc(monkeypatch, settings, evaluator)
    held = [f0 for _, _, f0 in told]
    run = state.runs[-1]
    travel = run["start_travel_m"]
    metrics = {"heading_change_deg": run["start_turn_deg"], "displacement_m": travel}
    first, last = held[settings.generations], held[-1]
    assert travel > 10 * pivot.beta
    assert first == pytest.approx(-replace(pivot, beta=travel).score(metrics))
    assert last == pytest.approx(-pivot.score(metrics))
