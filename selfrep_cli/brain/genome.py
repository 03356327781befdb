"""The genome file: one portable JSON document that holds a trained brain.

It carries everything a later command needs to run the controller without retraining:
the topology, the weights, the input/output scaling, the servo range and the signal the
network was trained on. JSON keeps it readable and diffable; Python writes floats with
`repr`, so weights round-trip bit for bit.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from selfrep_cli.brain.ftdnn import FtdnnTopology, NumpyFtdnn
from selfrep_cli.brain.lrn import LrnTopology, NumpyLrn, lrn_weight_shapes
from selfrep_cli.brain.scaling import MinMaxScaling
from selfrep_cli.errors import UserError
from selfrep_cli.signals import fundamental_period, generate, wave_from_dict

if TYPE_CHECKING:  # torch is imported only where a genome is trained
    from selfrep_cli.brain.ftdnn_torch import FocusedTDNN
    from selfrep_cli.brain.lrn_torch import LayeredRecurrent

FORMAT = "selfrep-genome"
VERSION = 1
# "mlp" is the FTDNN with no delays: current angles in, next angles out (thesis §5.2).
KINDS = ("ftdnn", "mlp", "lrn")
Topology = FtdnnTopology | LrnTopology


@dataclass
class Genome:
    kind: str
    topology: Topology
    weights: dict[str, np.ndarray]
    scaling: MinMaxScaling
    servo_limit: float
    signal: dict[str, Any] = field(default_factory=dict)
    training: dict[str, Any] = field(default_factory=dict)

    @classmethod
    def from_model(
        cls,
        model: FocusedTDNN | LayeredRecurrent,
        scaling: MinMaxScaling,
        servo_limit: float,
        signal: dict[str, Any],
        training: dict[str, Any],
    ) -> Genome:
        if isinstance(model.topology, LrnTopology):
            kind = "lrn"
        else:
            kind = "mlp" if model.topology.delays == 0 else "ftdnn"
        return cls(kind, model.topology, model.weights(), scaling, servo_limit, signal, training)

    def numpy_brain(self) -> NumpyFtdnn | NumpyLrn:
        """A fresh controller-rate brain (an LRN's hidden state starts at zero)."""
        if self.kind == "lrn":
            return NumpyLrn(self.topology, self.weights, self.scaling)
        return NumpyFtdnn(self.topology, self.weights, self.scaling)

    def mirrored(self) -> Genome:
        """The network whose every output is the negation of this one's on negated inputs:
        g(x) = −f(−x). For a tanh layer that is the same weights with both biases negated,
        and the scaling's range mirrored (so the scaled values simply change sign). A
        clockwise genome is the mirror of an anticlockwise one, exactly, without training.
        """
        if self.kind == "lrn":
            raise ValueError("mirroring is defined here for the feedforward networks")
        weights = {**self.weights, "b1": -self.weights["b1"], "b2": -self.weights["b2"]}
        scaling = MinMaxScaling(lo=-self.scaling.hi, hi=-self.scaling.lo)
        signal = {**self.signal, "mirror": not self.signal.get("mirror", False)}
        if "name" in signal:
            signal["name"] = f"mirror of {self.signal['name']}"
        training = {**self.training, "mirrored_from": self.signal.get("name")}
        return Genome(
            self.kind, self.topology, weights, scaling, self.servo_limit, signal, training
        )

    def seed_window(self) -> np.ndarray:
        """The first `delays + 1` samples of the noise-free training wave: how a controller
        running this genome starts its delay line."""
        wave = replace(wave_from_dict(self.signal), noise=0.0)
        return generate(wave, self.topology.delays + 1)

    def period_ticks(self) -> float:
        """The period of the training wave, in control ticks."""
        return fundamental_period(wave_from_dict(self.signal))

    def flat_weights(self) -> np.ndarray:
        """Every weight in one vector, in the sorted order of the weight names: what an
        evolution strategy searches over."""
        return np.concatenate(
            [np.asarray(self.weights[k], float).ravel() for k in sorted(self.weights)]
        )

    def with_flat_weights(self, vector: np.ndarray, training: dict[str, Any]) -> Genome:
        """The same network, scaling and signal with `vector`'s weights (see flat_weights)."""
        vector = np.asarray(vector, dtype=float)
        size = sum(np.asarray(w).size for w in self.weights.values())
        if vector.shape != (size,):
            raise ValueError(f"{vector.shape} weights for a genome with {size}")
        weights, at = {}, 0
        for name in sorted(self.weights):
            shape = np.asarray(self.weights[name]).shape
            n = int(np.prod(shape))
            weights[name] = vector[at : at + n].reshape(shape).copy()
            at += n
        return Genome(
            self.kind,
            self.topology,
            weights,
            self.scaling,
            self.servo_limit,
            dict(self.signal),
            training,
        )

    def torch_model(self) -> FocusedTDNN | LayeredRecurrent:
        import torch

        from selfrep_cli.brain.ftdnn_torch import FocusedTDNN
        from selfrep_cli.brain.lrn_torch import LayeredRecurrent

        model_type = LayeredRecurrent if self.kind == "lrn" else FocusedTDNN
        model = model_type(self.topology).to(torch.float64)
        model.load_weights(self.weights)
        return model

    def to_dict(self) -> dict[str, Any]:
        return {
            "format": FORMAT,
            "version": VERSION,
            "kind": self.kind,
            "topology": self.topology.as_dict(),
            "weights": {k: np.asarray(v).tolist() for k, v in self.weights.items()},
            "scaling": {"lo": self.scaling.lo.tolist(), "hi": self.scaling.hi.tolist()},
            "servo_limit": self.servo_limit,
            "signal": self.signal,
            "training": self.training,
        }

    def save(self, path: Path) -> None:
        path.write_text(json.dumps(self.to_dict(), indent=1) + "\n")


def genome_from_dict(doc: dict[str, Any]) -> Genome:
    """Build a Genome from its JSON document; KeyError/ValueError mean a malformed file."""
    if doc.get("format") != FORMAT:
        raise ValueError(f"not a {FORMAT} file")
    if doc.get("version") != VERSION:
        raise ValueError(f"genome version {doc.get('version')} is not {VERSION}")
    if doc["kind"] not in KINDS:
        raise ValueError(f"unknown network kind {doc['kind']!r}")
    sizes = {k: int(v) for k, v in doc["topology"].items()}
    weights = {k: np.asarray(v, dtype=float) for k, v in doc["weights"].items()}
    if doc["kind"] == "lrn":
        topology: Topology = LrnTopology(**sizes)
        expected = lrn_weight_shapes(topology)
    else:
        topology = FtdnnTopology(**sizes)
        if (doc["kind"] == "mlp") != (topology.delays == 0):
            raise ValueError("an mlp genome has no delays, an ftdnn genome has some")
        expected = {
            "W1": (topology.hidden, topology.inputs),
            "b1": (topology.hidden,),
            "W2": (topology.servos, topology.hidden),
            "b2": (topology.servos,),
        }
    for name, shape in expected.items():
        if weights[name].shape != shape:
            raise ValueError(f"weight {name} has shape {weights[name].shape}, expected {shape}")
        if not np.all(np.isfinite(weights[name])):
            raise ValueError(f"weight {name} holds NaN or infinite values")
    scaling = MinMaxScaling(
        lo=np.asarray(doc["scaling"]["lo"], dtype=float),
        hi=np.asarray(doc["scaling"]["hi"], dtype=float),
    )
    if scaling.lo.shape != (topology.servos,) or scaling.hi.shape != (topology.servos,):
        raise ValueError("scaling does not have one range per servo")
    if not (np.all(np.isfinite(scaling.lo)) and np.all(scaling.hi >= scaling.lo)):
        raise ValueError("scaling ranges must be finite with hi ≥ lo")
    return Genome(
        kind=doc["kind"],
        topology=topology,
        weights=weights,
        scaling=scaling,
        servo_limit=float(doc["servo_limit"]),
        signal=dict(doc.get("signal", {})),
        training=dict(doc.get("training", {})),
    )


def load_genome(path: str | Path) -> Genome:
    """Read a genome file; any problem with it is a UserError that names the file."""
    path = Path(path)
    try:
        doc = json.loads(path.read_text())
    except FileNotFoundError:
        raise UserError(f"genome file {path} does not exist") from None
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise UserError(f"genome file {path} is not readable JSON: {exc}") from None
    try:
        return genome_from_dict(doc)
    except (KeyError, TypeError, ValueError, AttributeError) as exc:
        raise UserError(f"genome file {path} is malformed: {exc}") from None


def check_made_for(genome: Genome, expected: dict[str, Any], where: str) -> None:
    """Refuse a genome trained to drive another body or at another control tick than the
    run's, naming the first difference (a genome that records none is taken as it is: a
    train-cpg genome knows no body)."""
    made_for = genome.training.get("made_for")
    if not made_for:
        return
    for key, value in expected.items():
        if key in made_for and made_for[key] != value:
            raise UserError(
                f"genome {where} was trained for {key}={made_for[key]}; this run has "
                f"{key}={value} (train one for this body, or set it to match)"
            )
