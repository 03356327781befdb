"""How fast a short chain can turn on the spot under any open-loop sine gait: a bound on
what a network trained on a sine wave and tuned by evolution could start from, measured
because the library's 3-module turn stays far from a 60 s scan (docs/evolution.md).

Not part of `make bench` (it measures gaits, not speed; a few minutes a body):
`.venv/bin/python -m bench.turn_bound [MODULES ...]` (default 3) writes bench/TURN_BOUND.md.
Each servo runs its own sine (amplitude, phase, offset; the servo clips what passes its
range), all at one period: the library's own (`signal.period`, which every network of a
composed brain shares) or one the search picks (6 to 60 ticks); and once more with each
wave kept within the servo's range, as a network's training wave must be. CMA-ES (pycma)
searches them under `pivot` (a turn kept while the centre of mass stays within 3 cm) in
replicate's default world, 100 iterations from rest, a few restarts; the table keeps each
setting's best turn with the centre of mass under 5 cm.
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass
from datetime import UTC, datetime
from pathlib import Path

import cma
import numpy as np
from hydra import compose, initialize_config_dir

from selfrep_cli.behaviour import RolloutSpec, manoeuvre_plan, rollout
from selfrep_cli.brain.ftdnn import FtdnnTopology
from selfrep_cli.config.parse import chain_genotype, parse_world
from selfrep_cli.config.schema import register
from selfrep_cli.evolution.fitness import Fitness
from selfrep_cli.record.metadata import environment, git_revision
from selfrep_cli.world import World

ROOT = Path(__file__).resolve().parents[1]
ITERATIONS = 100
RESTARTS, POPULATION, GENERATIONS = 3, 12, 25
SHORTEST, LONGEST = 6.0, 60.0  # ticks, when the search picks the period
ON_THE_SPOT_M = 0.05


@dataclass(frozen=True)
class SineGait:
    """A brain that holds one sine per servo exactly (x[t+1] = 2cos(ω)(x[t] − o) −
    (x[t−1] − o) + o), seeded at each servo's own amplitude, phase and offset."""

    amplitude: tuple[float, ...]
    phase: tuple[float, ...]
    offset: tuple[float, ...]
    period: float
    taps: int = 3

    def numpy_brain(self):
        c, o = 2 * math.cos(2 * math.pi / self.period), np.array(self.offset)
        return lambda window: o + c * (window[:, 0] - o) - (window[:, 1] - o)

    def seed_window(self) -> np.ndarray:
        omega = 2 * math.pi / self.period
        return np.array(
            [
                [
                    o + a * math.sin(p - omega * t)
                    for a, p, o in zip(self.amplitude, self.phase, self.offset, strict=True)
                ]
                for t in range(self.taps)
            ]
        )

    def period_ticks(self) -> float:
        return self.period

    @property
    def topology(self) -> FtdnnTopology:
        return FtdnnTopology(len(self.amplitude), delays=self.taps - 1)


def decode(
    x: np.ndarray, servos: int, limit: float, period: float | None, inside: bool
) -> SineGait:
    """Unbounded search coordinates → a gait (tanh squashes): offsets inside the servo
    range and amplitudes up to it (the servo clips the rest), or, `inside`, amplitudes
    that keep each wave within the range, as a training wave must (`WaveSpec`)."""
    squash = np.tanh(x)
    offset = tuple(float(limit * v) for v in squash[2 * servos - 1 : 3 * servos - 1])
    room = [limit - abs(o) if inside else limit for o in offset]
    amplitude = tuple(float(r * (1 + v) / 2) for r, v in zip(room, squash[:servos], strict=True))
    phase = (0.0, *(float(v) for v in x[servos : 2 * servos - 1]))
    if period is None:
        period = SHORTEST + (LONGEST - SHORTEST) * (1 + float(squash[-1])) / 2
    return SineGait(amplitude, phase, offset, period)


def search(
    spec: RolloutSpec, world: World, period: float | None, limit: float, inside: bool
) -> dict:
    """The best turn on the spot found over the restarts, as measured."""
    servos = spec.genotype.servo_count
    pivot = Fitness.for_behaviour("pivot", "anticlockwise", refining=True)

    def measure(x: np.ndarray) -> dict:
        return rollout(spec, decode(x, servos, limit, period, inside), world=world).metrics

    def score(x: np.ndarray) -> float:  # either sense counts: a mirror turns the other way
        m = measure(x)
        return -abs(pivot.score(m))

    found = []
    for restart in range(RESTARTS):
        start = np.random.default_rng(restart).normal(0, 1, 3 * servos - (period is not None))
        options = {"popsize": POPULATION, "maxiter": GENERATIONS, "verbose": -9}
        es = cma.CMAEvolutionStrategy(start, 1.0, {**options, "seed": restart + 1})
        while not es.stop():
            xs = es.ask()
            es.tell(xs, [score(x) for x in xs])
        m = measure(es.result.xbest)
        gait = decode(es.result.xbest, servos, limit, period, inside)
        found.append((abs(m["heading_change_deg"]), m["displacement_m"], gait))
        print(f"  restart {restart}: {found[-1][0]:.1f}°, {100 * found[-1][1]:.1f} cm", flush=True)
    spot = [f for f in found if f[1] < ON_THE_SPOT_M] or found
    turn, travel, gait = max(spot, key=lambda f: f[0])
    return {"turn_deg": turn, "travel_m": travel, "gait": gait}


def main(bodies: list[int]) -> None:
    register()
    with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base=None):
        cfg = compose(config_name="replicate")
    physics, friction = parse_world(cfg)
    tick = round(cfg.controller.tick / physics.dt)
    own = float(cfg.signal.period)
    rows = []
    with World(physics, friction) as world:
        for modules in bodies:
            genotype = chain_genotype(cfg, modules)
            limit = genotype.edges[0].servo.upper
            plan = manoeuvre_plan("forward", genotype.servo_count)
            spec = RolloutSpec(
                genotype, physics, friction, plan, 0.0, tick, ITERATIONS, sample_every=tick
            )
            for period, inside in ((own, False), (None, False), (None, True)):
                print(f"{modules} modules, period {period or 'searched'}", flush=True)
                best = search(spec, world, period, limit, inside)
                scan = 360.0 / best["turn_deg"] * ITERATIONS * tick * physics.dt
                rows.append((modules, period, inside, best, scan))
    lines = [
        "# How fast an ideal sine gait turns a short chain on the spot",
        "",
        f"Written by `python -m bench.turn_bound {' '.join(map(str, bodies))}` (generated: do "
        f"not edit). Run: date {datetime.now(UTC):%Y-%m-%d %H:%M} UTC, revision "
        f"{git_revision()}, " + ", ".join(f"{k} {v}" for k, v in environment().items()),
        "",
        f"CMA-ES over each servo's sine (amplitude, phase, offset) at one period, "
        f"{RESTARTS} restarts of {POPULATION} × {GENERATIONS} rollouts, {ITERATIONS} "
        f"iterations each; the best with the centre of mass under {100 * ON_THE_SPOT_M:.0f} cm.",
        "",
        "| modules | period (ticks) | waves | turn per 100 iterations | travel | 360° scan "
        "| amplitudes; offsets (rad) |",
        "|---|---|---|---|---|---|---|",
    ]
    for modules, period, inside, best, scan in rows:
        g = best["gait"]
        shape = f"{', '.join(f'{a:.2f}' for a in g.amplitude)}; "
        shape += ", ".join(f"{o:+.2f}" for o in g.offset)
        which = f"{g.period:.1f}" + ("" if period else " (searched)")
        lines.append(
            f"| {modules} | {which} | {'within the range' if inside else 'clipped by the servo'} "
            f"| {best['turn_deg']:.1f}° | {100 * best['travel_m']:.1f} cm "
            f"| {scan:.0f} s | {shape} |"
        )
    (ROOT / "bench" / "TURN_BOUND.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main([int(a) for a in sys.argv[1:]] or [3])
