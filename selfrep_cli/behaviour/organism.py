"""An organism as the scene keeps it: a name, the body the scene owns, and its mind.

The body is the world's (the scene and the supervisor change it: a dock, a fission); the
mind is the organism's (`behaviour/mind.py`), reached only through its percepts and
actions. The record also keeps the lineage the world knows (its generation) and the last
action, whose intent the rules read (a dock latches only while it scans or homes) and
whose targets the recorder logs.
"""

from __future__ import annotations

from dataclasses import dataclass

from selfrep_cli.behaviour.gait import Gait, Move, Repertoire, repertoire
from selfrep_cli.behaviour.mind import ROLLOUT, Mind
from selfrep_cli.behaviour.percept import Action
from selfrep_cli.body import BuiltBody

__all__ = ["ROLLOUT", "Mind", "Move", "Organism", "Repertoire", "repertoire", "rollout_mind"]


@dataclass
class Organism:
    name: str
    body: BuiltBody
    mind: Mind
    generation: int = 1
    action: Action | None = None  # the last one; None before its first step
    # At rest (finished, its targets still): the scene skips its steps until the world
    # tells it something (a rested organism costs the loop next to nothing).
    resting: bool = False

    @property
    def servos(self) -> int:
        return self.body.genotype.servo_count

    @property
    def modules(self) -> int:
        return self.body.module_count

    @property
    def intent(self) -> str | None:
        return None if self.action is None else self.action.intent

    @property
    def targets(self) -> list[float]:
        """The servo targets it last commanded (zeros before its first step)."""
        return [0.0] * self.servos if self.action is None else list(self.action.targets)


def servo_limits(body: BuiltBody) -> tuple[float, float]:
    """The range the body's servos accept (every servo of a chain has the same)."""
    servo = body.genotype.edges[0].servo
    return (servo.lower, servo.upper)


def rollout_mind(
    body: BuiltBody, moves: Repertoire, manoeuvre: str, tick_steps: int, now: int, **gait
) -> Mind:
    """A mind without a policy, running one of its moves from world step `now`."""
    servos = body.genotype.servo_count
    mind = Mind(Gait(moves, servos, tick_steps, limits=servo_limits(body), **gait))
    mind.memory.manoeuvre = manoeuvre
    mind.gait.follow(manoeuvre, now)
    return mind
