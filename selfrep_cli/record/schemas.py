"""JSON schemas of selfrep's own channels (Foxglove shows their titles as schema names)."""

from __future__ import annotations

from typing import Any

JsonSchema = dict[str, Any]

TRAIN_LOSS: JsonSchema = {
    "title": "selfrep.TrainLoss",
    "description": "Mean squared error after an epoch, in the network's scaled units.",
    "type": "object",
    "properties": {
        "epoch": {"type": "integer"},
        "train_mse": {"type": "number"},
        "val_mse": {"type": ["number", "null"]},
    },
    "required": ["epoch", "train_mse"],
}

SERVO_ANGLES: JsonSchema = {
    "title": "selfrep.ServoAngles",
    "description": "One angle per servo, in radians, at a control step.",
    "type": "object",
    "properties": {
        "step": {"type": "integer"},
        "angles": {"type": "array", "items": {"type": "number"}},
    },
    "required": ["step", "angles"],
}
