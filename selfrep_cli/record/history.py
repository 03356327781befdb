"""A colony's history as data: typed lifecycle events, and what they add up to.

The scene and the rules emit what happens as messages (`{time_s, organism, event, ...}`);
`lifecycle_event` turns the ones that make a colony's history (born, a change of state, a
dock, a fission, a homing given up, a stage out of time, a stage ended) into typed events
(`record/channels.py`), each logged on a channel of its own (`LIFECYCLE_TOPICS`).
`ColonyHistory.from_events` then gives, from those events alone, everything the reports
ask of a colony: who lived and with how many modules, the states over time, the population
and when it doubled, the lineage, how long each homing took, and the per-stage table. The
job's summary and figures (from the events as they are emitted), `evaluate` (from the log)
and the PettingZoo env read the same history, so a figure cannot disagree with a table.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from selfrep_cli.behaviour import lineage
from selfrep_cli.record.channels import (
    Born,
    Docked,
    GaveUp,
    OutOfTime,
    Split,
    StageEnded,
    StateChanged,
    from_message,
)
from selfrep_cli.record.reader import LogContents

Lifecycle = Born | StateChanged | Docked | Split | GaveUp | OutOfTime | StageEnded

# Each typed event's channel, and the message kind it is made from.
LIFECYCLE_TOPICS: dict[type, str] = {
    Born: "/colony/born",
    StateChanged: "/colony/state",
    Docked: "/colony/docked",
    Split: "/colony/split",
    GaveUp: "/colony/gave_up",
    OutOfTime: "/colony/out_of_time",
    StageEnded: "/colony/stage",
}
_KINDS: dict[str, type] = {
    "born": Born,
    "state": StateChanged,
    "docked": Docked,
    "split": Split,
    "gave up homing": GaveUp,
    "budget exhausted": OutOfTime,
    "stage ended": StageEnded,
}


def lifecycle_event(message: dict[str, Any]) -> Lifecycle | None:
    """The typed event of an emitted message, or None for a note (detected, lost, …)."""
    kind = _KINDS.get(message["event"])
    if kind is None:
        return None
    fields = {k: v for k, v in message.items() if k != "event"}
    if kind is Docked:
        fields["head_x"], fields["head_y"] = fields.pop("head_xy")
    if kind is Split:
        fields["front"], fields["rear"] = fields.pop("into")
    if kind is Born:
        fields["parent"] = lineage.parent_of(message["organism"]) or ""
    return kind(**fields)


@dataclass
class ColonyHistory:
    """Everything a colony's lifecycle events say, by organism and over time."""

    end_s: float
    born: dict[str, Born] = field(default_factory=dict)
    states: dict[str, list[tuple[float, float, str]]] = field(default_factory=dict)
    docks: list[Docked] = field(default_factory=list)
    splits: list[Split] = field(default_factory=list)
    gave_up: list[GaveUp] = field(default_factory=list)
    out_of_time: list[OutOfTime] = field(default_factory=list)
    stages: list[StageEnded] = field(default_factory=list)
    modules: dict[str, int] = field(default_factory=dict)  # the living, and their modules
    homings: list[float] = field(default_factory=list)  # s from homing to dock, per dock
    entered_home: int = 0  # scans that ended with a module seen

    @classmethod
    def from_events(cls, events: Iterable[Lifecycle], end_s: float) -> ColonyHistory:
        history = cls(end_s)
        current: dict[str, tuple[float, str]] = {}
        homing_since: dict[str, float] = {}
        for e in sorted(events, key=lambda e: e.time_s):  # stable: emission order kept
            name = e.organism
            if isinstance(e, Born):
                history.born[name] = e
                history.modules[name] = e.modules
            elif isinstance(e, StateChanged):
                if name in current:
                    t0, s0 = current[name]
                    history.states.setdefault(name, []).append((t0, e.time_s, s0))
                current[name] = (e.time_s, e.state)
                if e.state == "home":
                    history.entered_home += 1
                    homing_since.setdefault(name, e.time_s)
                else:
                    homing_since.pop(name, None)
            elif isinstance(e, Docked):
                history.docks.append(e)
                history.modules[name] = e.modules
                if name in homing_since:
                    history.homings.append(e.time_s - homing_since.pop(name))
            elif isinstance(e, Split):
                history.splits.append(e)
                history.modules.pop(name, None)
                if name in current:  # the parent ends at its fission
                    t0, s0 = current.pop(name)
                    history.states.setdefault(name, []).append((t0, e.time_s, s0))
            elif isinstance(e, GaveUp):
                history.gave_up.append(e)
            elif isinstance(e, OutOfTime):
                history.out_of_time.append(e)
            elif isinstance(e, StageEnded):
                history.stages.append(e)
        for name, (t0, s0) in current.items():
            history.states.setdefault(name, []).append((t0, end_s, s0))
        return history

    @property
    def failed(self) -> bool:
        return bool(self.out_of_time)

    def marks(self) -> list[tuple[str, float, str]]:
        """Docks and fissions on the timeline: (organism, time, "docked" | "split")."""
        docks = [(d.organism, d.time_s, "docked") for d in self.docks]
        return sorted(docks + [(s.organism, s.time_s, "split") for s in self.splits], key=_t)

    def population(self) -> tuple[np.ndarray, np.ndarray]:
        """Organisms alive over simulated time: one more at every fission."""
        times, counts, alive = [0.0], [1], 1
        for s in self.splits:
            alive += 1
            times.append(s.time_s)
            counts.append(alive)
        return np.array([*times, self.end_s]), np.array([*counts, alive])

    def doubling_times(self) -> list[float]:
        """When the colony first held 2, 4, 8 … organisms (simulated s)."""
        alive, target, times = 1, 2, []
        for s in self.splits:
            alive += 1
            if alive == target:
                times.append(s.time_s)
                target *= 2
        return times

    def lineage(self) -> dict[str, dict[str, Any]]:
        """Every organism's parent, birth time and children."""
        tree = {
            n: {"parent": b.parent or None, "born_s": b.time_s, "children": []}
            for n, b in self.born.items()
        }
        for name, node in tree.items():
            if node["parent"] in tree:
                tree[node["parent"]]["children"].append(name)
        return tree

    def homing_times(self) -> dict[str, Any]:
        """How long each homing that ended in a dock took, from when homing began (a scan
        in between starts it again): the margin `replication.home_give_up_s` keeps above
        the homings that succeed."""
        took = self.homings
        return {
            "count": len(took),
            "median_s": float(np.median(took)) if took else None,
            "longest_s": max(took) if took else None,
            "gave_up": len(self.gave_up),
        }

    def stage_table(self) -> list[dict[str, Any]]:
        """Every finished stage of every organism, in the order they ended."""
        rows = []
        for s in self.stages:
            row = {k: v for k, v in s.__dict__.items() if k != "time_s"}
            rows.append(row)
        return rows


def history_of(log: LogContents) -> ColonyHistory:
    """A replicate log's history, read back from its lifecycle channels (in the order they
    were written), up to its last event."""
    topics = {topic: kind for kind, topic in LIFECYCLE_TOPICS.items()}
    events = [from_message(topics[m.topic], m.data) for m in log.messages if m.topic in topics]
    return ColonyHistory.from_events(events, max((e.time_s for e in events), default=0.0))


def _t(mark: tuple[str, float, str]) -> float:
    return mark[1]
