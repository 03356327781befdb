"""One organism of a replication run: a body, its brains, and the gait it is running now.

An organism drives its servos every physics step from a `CpgController` running the
composed brain of its current manoeuvre (forward, backward, anticlockwise, clockwise),
dispatched as `manoeuvre` dispatches: a travelling wave from the dispatch order, each
servo a lag of 1/N period (a quarter for two servos) after the one before. Turns at any
length use the forward order (for 3 servos the thesis's turn order 2 → 1 → 3 gives the
unpulsed servos the same phases as forward's 1 → 3 → 2); their brain's head sub-network
holds the bend.

When the gait changes (a new manoeuvre, or a new brain after a dock or a split) the
targets blend from the last ones commanded to the new controller's over `blend_s`
(smoothstep): a new joint ramps in from its docking angle, and no joint's target jumps
by the phase difference between the old dispatch and the new one.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from selfrep_cli.behaviour.controller import CpgController, DispatchPlan
from selfrep_cli.behaviour.manoeuvres import manoeuvre_plan, mirror_lag_periods
from selfrep_cli.body import BuiltBody
from selfrep_cli.brain import Brain, GenomeLibrary


def dispatch_for(manoeuvre: str, servos: int, lag_periods: float, period_ticks: float):
    """The dispatch plan of a manoeuvre for a body of `servos` servos."""
    walk = "backward" if manoeuvre == "backward" else "forward"
    order = manoeuvre_plan(walk, servos).order
    return DispatchPlan(order, lag_periods * period_ticks)


def _smoothstep(u: float) -> float:
    u = 0.0 if u < 0 else 1.0 if u > 1 else u
    return u * u * (3 - 2 * u)


@dataclass
class Organism:
    """`brains` maps "forward", "anticlockwise", "clockwise" to the brain for the current
    body (backward runs the forward brain with the backward dispatch), built from the
    organism's own `library`."""

    name: str
    body: BuiltBody
    brains: dict[str, Brain]
    # Its genome: the networks its brains are built from (copied to each half at fission).
    library: GenomeLibrary | None = None
    generation: int = 1
    tick_steps: int = 24
    lag_periods: float | None = None
    blend_steps: int = 120
    manoeuvre: str = "hold"
    controller: CpgController | None = None
    started: int = 0  # world step at which the controller started
    last_targets: list[float] = field(default_factory=list)
    blend_from: list[float] = field(default_factory=list)
    blend_start: int = -(10**9)

    def __post_init__(self) -> None:
        if not self.last_targets:
            self.last_targets = self.body.joint_angles()

    @property
    def servos(self) -> int:
        return self.body.genotype.servo_count

    @property
    def modules(self) -> int:
        return self.body.module_count

    def _lag(self) -> float:
        return mirror_lag_periods(self.servos, self.lag_periods)

    def run(self, manoeuvre: str, now: int) -> None:
        """Start a manoeuvre at world step `now` (a no-op if it is the one running)."""
        if manoeuvre == self.manoeuvre and self.controller is not None:
            return
        self._start(manoeuvre, now)

    def _start(self, manoeuvre: str, now: int, seed: np.ndarray | None = None) -> None:
        self.manoeuvre = manoeuvre
        self.blend_from, self.blend_start = list(self.last_targets), now
        if manoeuvre == "hold":
            self.controller = None
            return
        brain = self.brains["forward" if manoeuvre == "backward" else manoeuvre]
        plan = dispatch_for(manoeuvre, self.servos, self._lag(), brain.period_ticks())
        window = brain.seed_window()
        if seed is not None and seed.shape == window.shape:
            window = seed
        self.controller = CpgController(brain.numpy_brain(), window, plan, self.tick_steps)
        self.started = now

    def history(self) -> np.ndarray | None:
        """The brain's delay line (taps, servos), oldest first, if a gait is running."""
        if self.controller is None:
            return None
        return np.array(self.controller.history[-self.controller.taps :])

    def regrow(
        self,
        body: BuiltBody,
        brains: dict[str, Brain],
        now: int,
        targets_map: Callable[[list[float]], list[float]],
        history_map: Callable[[list[float]], list[float]],
        manoeuvre: str,
    ) -> None:
        """A rebuilt body (docked or split) and its brains. A walking gait's delay line
        carries on: each existing servo keeps its history (`history_map` places the old
        servos' values on the new body's servos), and the targets blend from the old ones
        (`targets_map`: a new joint starts at its docking angle). After a turn, the walk
        starts from its own seed, since a turn's held servo has no walking history."""
        carried = self.history() if self.manoeuvre in ("forward", "backward") else None
        self.body, self.brains = body, brains
        self.last_targets = targets_map(list(self.last_targets))
        seed = None if carried is None else np.array([history_map(list(r)) for r in carried])
        self._start(manoeuvre, now, seed)

    def targets(self, now: int, sense: Callable[[], list[float]]) -> list[float]:
        """This physics step's servo targets."""
        if self.controller is None:
            new = self.blend_from or self.last_targets
        else:
            new = list(self.controller.control(now - self.started, sense))
        u = (now - self.blend_start) / self.blend_steps if self.blend_steps else 1.0
        if u < 1.0 and len(self.blend_from) == len(new):
            w = _smoothstep(u)
            new = [a + (b - a) * w for a, b in zip(self.blend_from, new, strict=True)]
        return new

    def drive(self, now: int) -> None:
        self.last_targets = self.body.drive(self.targets(now, self.body.joint_angles))
