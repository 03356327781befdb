"""The data contract of selfrep's own JSON channels: one dataclass per channel.

A writer logs an instance (`RunLog.log` turns it into the message), the channel's JSON
schema is generated from the dataclass (`json_schema`; Foxglove shows its title as the
schema name), and `evaluate` reads each message back into the same dataclass
(`LogContents.read`). A field added here is written, described and read in one place.
"""

from __future__ import annotations

import dataclasses
import inspect
import types
import typing
from dataclasses import dataclass, field
from typing import Any, TypeVar

T = TypeVar("T")
JsonSchema = dict[str, Any]


@dataclass(frozen=True)
class TrainLoss:
    """Mean squared error after an epoch, in the network's scaled units."""

    epoch: int
    train_mse: float
    val_mse: float | None = None


@dataclass(frozen=True)
class ServoAngles:
    """One angle per servo, in radians, at a control step."""

    step: int
    angles: list[float]


@dataclass(frozen=True)
class OrganismPose:
    """Centre of mass in the ground plane (m) and heading (rad, tail to head, anticlockwise
    from +x)."""

    x: float
    y: float
    heading: float


@dataclass(frozen=True)
class Joints:
    """Measured angle and commanded target of every servo (rad), head first."""

    angle: list[float]
    target: list[float]


@dataclass(frozen=True)
class CompareResult:
    """One network × dataset × seed of compare-lrn-mlp: how its free run ended."""

    network: str
    dataset: str
    seed: int
    verdict: str
    train_mse: float | None = None
    fixed_point: list[float] | None = None
    matches_target: bool = False
    amplitude_ratio: float | None = None
    period_error: float | None = None
    saturated_fraction: float | None = None
    wave_saturated_fraction: float | None = None
    fixed_at_limit: bool = False
    early_mse_rad2: float | None = None
    within_limit: bool | None = None
    stability: str | None = None
    distance_m: float | None = None


@dataclass(frozen=True)
class CompareTrace:
    """One step of a network's closed-loop free run beside the training wave (rad, one
    value per servo)."""

    network: str
    dataset: str
    step: int
    target: list[float]
    generated: list[float]


@dataclass(frozen=True)
class VisionSample:
    """One held-out rendered scene: true and predicted class, posterior, bearing."""

    label: str
    predicted: str
    posterior: dict[str, float]
    bearing: float | None = None
    bearing_estimate: float | None = None
    distance: float | None = None
    iou: float | None = None


@dataclass(frozen=True)
class EvolveGeneration:
    """One CMA-ES generation: fitness of its candidates (best, mean, spread), the best so
    far, the step size σ, and how fast its rollouts ran."""

    generation: int
    best: float
    mean: float
    sigma: float
    std: float | None = None
    worst: float | None = None
    best_so_far: float | None = None
    evaluations: int | None = None
    evaluations_per_s: float | None = None
    best_progress_m: float | None = None
    best_heading_change_deg: float | None = None
    best_displacement_m: float | None = None
    phase: int = 0  # 0 exploring, 1 refining


@dataclass(frozen=True)
class EvolveResult:
    """The starting and the evolved genome measured by the same rollout, and the fitness
    they scored."""

    behaviour: str
    start: dict[str, Any]
    evolved: dict[str, Any]
    fitness_kind: str | None = None
    generations: int | None = None
    evolved_free_run: str | None = None
    # Both genomes on rollouts they were not evolved on (servo noise, other seeds): medians.
    out_of_sample: dict[str, Any] = field(default_factory=dict)


@dataclass(frozen=True)
class ReplicationEvent:
    """Something that happened to an organism (born, scan started, detected, homing,
    avoiding, lost, touched, docked, grown, waiting to split, split, rests, budget
    exhausted), at simulated time_s, with its details beside (`details` is written flat)."""

    time_s: float
    event: str
    organism: str | None = None
    details: dict[str, Any] = field(default_factory=dict)

    def to_message(self) -> dict[str, Any]:
        return {
            "time_s": self.time_s,
            "organism": self.organism,
            "event": self.event,
            **self.details,
        }

    @classmethod
    def from_message(cls, message: dict[str, Any]) -> ReplicationEvent:
        rest = {k: v for k, v in message.items() if k not in ("time_s", "organism", "event")}
        return cls(message["time_s"], message["event"], message.get("organism"), rest)


# -- a colony's lifecycle (record/history.py makes them from what the scene emits) -------


@dataclass(frozen=True)
class Born:
    """An organism appears: the first one, or a half of its parent's fission."""

    time_s: float
    organism: str
    generation: int
    modules: int
    parent: str = ""  # empty for the first organism


@dataclass(frozen=True)
class StateChanged:
    """An organism's intent changed: scan, home, split, depart, done (with why it rests)."""

    time_s: float
    organism: str
    state: str
    reason: str = ""


@dataclass(frozen=True)
class Docked:
    """A spare module latched on at an organism's head; its body now has `modules`."""

    time_s: float
    organism: str
    spare: str
    modules: int
    head_x: float
    head_y: float


@dataclass(frozen=True)
class Split:
    """An organism's body let go at its middle servo: `front` kept the head."""

    time_s: float
    organism: str
    front: str
    rear: str


@dataclass(frozen=True)
class GaveUp:
    """An organism gave up homing on a target it had not docked after `after_s`."""

    time_s: float
    organism: str
    after_s: float


@dataclass(frozen=True)
class OutOfTime:
    """An organism's stage ran past its time budget: the run fails."""

    time_s: float
    organism: str
    stage: int
    state: str


@dataclass(frozen=True)
class StageEnded:
    """One organism's stage, finished by a dock or a fission: when, how long, how far it
    walked, and what it did (scan turns, snapshots judged, a module seen)."""

    time_s: float
    organism: str
    generation: int
    stage: int
    modules: int
    ended_by: str
    started_s: float
    simulated_s: float
    walked_m: float
    scan_turns: int
    snapshots: int
    seen: int


@dataclass(frozen=True)
class VisionSnapshot:
    """One snapshot of an organism's head camera during replication: what its eye decided,
    and, from the recorder's observer (for the accuracy report only), what was really in
    view."""

    organism: str
    seen: bool
    truth_in_view: bool
    time_s: float = 0.0
    sensing: str = "camera"
    posterior_module: float | None = None
    bearing_deg: float | None = None
    size: float = 0.0
    too_wide: bool = False
    avoid: int = 0
    parallax: list[float] | None = None
    truth_bearing_deg: float | None = None
    # The region judged lay mostly on a presented module (None: no region was judged).
    region_on_module: bool | None = None
    truth_other_m: float | None = None
    truth_pixels: int = 0
    truth_distance_m: float | None = None
    # Another organism covered at least a few pixels of the image (camera sensing only).
    truth_organism_in_view: bool = False
    lit: int = 0  # regions the eye read as lit by an organism's lamp (the sibling cue)
    pictured: bool = True  # its picture and truth image are in the log (pictures_for)
    state: str = ""  # what the organism was doing when it looked (scan, home, …)


@dataclass(frozen=True)
class LampReading:
    """The sibling cue at one snapshot: how many of the regions judged the eye read as lit
    by an organism's lamp (and so passed over), as the organism's eye read it."""

    organism: str
    time_s: float
    lit: int


@dataclass(frozen=True)
class StageRollout:
    """One replication stage's brains alone on their body for 100 iterations from rest
    (manoeuvre's rollout): forward distance and turn per 100 iterations."""

    growth: str
    stage: int
    distance_per_100_iterations_m: float
    modules: int | None = None
    forward_lateral_drift_m: float | None = None
    turn_per_100_iterations_deg: float | None = None
    turn_com_travel_m: float | None = None
    scan_360_s: float | None = None  # a full scan at this turn (simulated s; None: no turn)
    composition: dict[str, list[str]] = field(default_factory=dict)


# -- the machinery ------------------------------------------------------------------------

_JSON_TYPES = {int: "integer", float: "number", str: "string", bool: "boolean"}


def _schema_of_type(kind: Any) -> dict[str, Any]:
    """One JSON type per field, as every viewer's parser takes (Lichtblick's drops a whole
    channel at a type array such as ["number", "null"]): an optional field has its value's
    type, and a message leaves the field out when it has no value (`to_message`)."""
    origin, args = typing.get_origin(kind), typing.get_args(kind)
    if origin in (typing.Union, types.UnionType):
        inner = [a for a in args if a is not type(None)]
        if len(inner) != 1:
            raise TypeError(f"a channel field has one type (or none): {kind}")
        return _schema_of_type(inner[0])
    if origin is list:
        return {"type": "array", "items": _schema_of_type(args[0]) if args else {}}
    if origin is dict or kind is dict:
        return {"type": "object"}
    if kind in _JSON_TYPES:
        return {"type": _JSON_TYPES[kind]}
    return {}


def json_schema(cls: type) -> JsonSchema:
    """The JSON schema of a channel's dataclass: its fields, their types, the required
    ones (those without a default)."""
    hints = typing.get_type_hints(cls)
    fields = dataclasses.fields(cls)
    properties = {f.name: _schema_of_type(hints[f.name]) for f in fields if f.name != "details"}
    required = [
        f.name
        for f in fields
        if f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING
    ]
    schema = {
        "title": f"selfrep.{cls.__name__}",
        "description": " ".join(inspect.getdoc(cls).split()),
        "type": "object",
        "properties": properties,
        "required": required,
    }
    if any(f.name == "details" for f in fields):
        schema["additionalProperties"] = True
    return schema


_FIELD_NAMES: dict[type, tuple[str, ...]] = {}


def _plain(value: Any) -> Any:
    """`value` with every dataclass in it turned into a dict. Unlike `dataclasses.asdict`,
    it copies nothing else: a message is encoded as soon as it is made, and the deep copy
    of every list of floats cost more per sample than the physics step it logs."""
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        kind = type(value)
        names = _FIELD_NAMES.get(kind)
        if names is None:
            names = _FIELD_NAMES[kind] = tuple(f.name for f in dataclasses.fields(kind))
        return {name: _plain(getattr(value, name)) for name in names}
    if isinstance(value, (list, tuple)):
        if all(isinstance(v, (int, float, str, bool)) or v is None for v in value):
            return value
        return [_plain(v) for v in value]
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    return value


def to_message(record: Any) -> dict[str, Any]:
    """The JSON message of a channel's dataclass instance; a field without a value (None)
    is left out, and reads back as its default (`from_message`)."""
    message = record.to_message() if hasattr(record, "to_message") else _plain(record)
    return {k: v for k, v in message.items() if v is not None}


def from_message(cls: type[T], message: dict[str, Any]) -> T:
    """A message read back into its channel's dataclass (keys it does not know are
    dropped: a log written by a later version still reads)."""
    if hasattr(cls, "from_message"):
        return cls.from_message(message)  # type: ignore[attr-defined]
    names = {f.name for f in dataclasses.fields(cls)}
    return cls(**{k: v for k, v in message.items() if k in names})
