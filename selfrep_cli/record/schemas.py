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

ORGANISM_POSE: JsonSchema = {
    "title": "selfrep.OrganismPose",
    "description": "Centre of mass in the ground plane (m) and heading (rad, tail to head, "
    "anticlockwise from +x).",
    "type": "object",
    "properties": {
        "x": {"type": "number"},
        "y": {"type": "number"},
        "heading": {"type": "number"},
    },
    "required": ["x", "y", "heading"],
}

JOINTS: JsonSchema = {
    "title": "selfrep.Joints",
    "description": "Measured angle and commanded target of every servo (rad), head first.",
    "type": "object",
    "properties": {
        "angle": {"type": "array", "items": {"type": "number"}},
        "target": {"type": "array", "items": {"type": "number"}},
    },
    "required": ["angle", "target"],
}

COMPARE_RESULT: JsonSchema = {
    "title": "selfrep.CompareResult",
    "description": "One network × dataset × seed of compare-lrn-mlp: how its free run ended.",
    "type": "object",
    "properties": {
        "network": {"type": "string"},
        "dataset": {"type": "string"},
        "seed": {"type": "integer"},
        "verdict": {"type": "string"},
        "matches_target": {"type": "boolean"},
        "amplitude_ratio": {"type": ["number", "null"]},
        "period_error": {"type": ["number", "null"]},
        "saturated_fraction": {"type": ["number", "null"]},
        "wave_saturated_fraction": {"type": "number"},
        "fixed_at_limit": {"type": "boolean"},
        "early_mse_rad2": {"type": ["number", "null"]},
        "distance_m": {"type": ["number", "null"]},
    },
    "required": ["network", "dataset", "seed", "verdict"],
}

COMPARE_TRACE: JsonSchema = {
    "title": "selfrep.CompareTrace",
    "description": "One step of a network's closed-loop free run beside the training wave "
    "(rad, one value per servo).",
    "type": "object",
    "properties": {
        "network": {"type": "string"},
        "dataset": {"type": "string"},
        "step": {"type": "integer"},
        "target": {"type": "array", "items": {"type": "number"}},
        "generated": {"type": "array", "items": {"type": "number"}},
    },
    "required": ["network", "dataset", "step", "target", "generated"],
}

VISION_SAMPLE: JsonSchema = {
    "title": "selfrep.VisionSample",
    "description": "One held-out rendered scene: true and predicted class, posterior, bearing.",
    "type": "object",
    "properties": {
        "label": {"type": "string"},
        "predicted": {"type": "string"},
        "posterior": {"type": "object"},
        "bearing": {"type": ["number", "null"]},
        "bearing_estimate": {"type": ["number", "null"]},
        "distance": {"type": ["number", "null"]},
        "iou": {"type": ["number", "null"]},
    },
    "required": ["label", "predicted", "posterior"],
}

EVOLVE_GENERATION: JsonSchema = {
    "title": "selfrep.EvolveGeneration",
    "description": "One CMA-ES generation: fitness of its candidates (best, mean, spread), "
    "the best so far, the step size σ, and how fast its rollouts ran.",
    "type": "object",
    "properties": {
        "generation": {"type": "integer"},
        "best": {"type": "number"},
        "mean": {"type": "number"},
        "std": {"type": "number"},
        "worst": {"type": "number"},
        "best_so_far": {"type": "number"},
        "sigma": {"type": "number"},
        "evaluations": {"type": "integer"},
        "evaluations_per_s": {"type": ["number", "null"]},
        "best_progress_m": {"type": "number"},
        "best_heading_change_deg": {"type": "number"},
        "best_displacement_m": {"type": "number"},
    },
    "required": ["generation", "best", "mean", "sigma"],
}

REPLICATION_EVENT: JsonSchema = {
    "title": "selfrep.ReplicationEvent",
    "description": "Something that happened to an organism (born, scan started, detected, "
    "homing, avoiding, lost, touched, docked, grown, waiting to split, split, rests, budget "
    "exhausted), "
    "at simulated time_s, with its details.",
    "type": "object",
    "properties": {
        "time_s": {"type": "number"},
        "organism": {"type": ["string", "null"]},
        "event": {"type": "string"},
    },
    "required": ["time_s", "event"],
}

VISION_SNAPSHOT: JsonSchema = {
    "title": "selfrep.VisionSnapshot",
    "description": "One snapshot of an organism's head camera during replication: what the "
    "classifier decided, and (for the accuracy report only) whether a spare module was "
    "really in view.",
    "type": "object",
    "properties": {
        "organism": {"type": "string"},
        "sensing": {"type": "string"},
        "seen": {"type": "boolean"},
        "posterior_module": {"type": ["number", "null"]},
        "bearing_deg": {"type": ["number", "null"]},
        "size": {"type": "number"},
        "truth_in_view": {"type": "boolean"},
        "truth_bearing_deg": {"type": ["number", "null"]},
        "region_on_module": {"type": ["boolean", "null"]},
        "too_wide": {"type": "boolean"},
        "correct": {"type": "boolean"},
        "avoid": {"type": "integer"},
        "parallax": {"type": ["array", "null"], "items": {"type": "number"}},
        "truth_other_m": {"type": ["number", "null"]},
        "truth_pixels": {"type": "integer"},
        "truth_distance_m": {"type": ["number", "null"]},
    },
    "required": ["organism", "seen", "truth_in_view"],
}

STAGE_ROLLOUT: JsonSchema = {
    "title": "selfrep.StageRollout",
    "description": "One replication stage's brains alone on their body for 100 iterations "
    "from rest (manoeuvre's rollout): forward distance and turn per 100 iterations.",
    "type": "object",
    "properties": {
        "growth": {"type": "string"},
        "stage": {"type": "integer"},
        "modules": {"type": "integer"},
        "distance_per_100_iterations_m": {"type": "number"},
        "turn_per_100_iterations_deg": {"type": "number"},
        "composition": {"type": "object"},
    },
    "required": ["growth", "stage", "distance_per_100_iterations_m"],
}

EVOLVE_RESULT: JsonSchema = {
    "title": "selfrep.EvolveResult",
    "description": "The starting and the evolved genome measured by the same rollout, and the "
    "fitness they scored.",
    "type": "object",
    "properties": {
        "behaviour": {"type": "string"},
        "fitness_kind": {"type": "string"},
        "start": {"type": "object"},
        "evolved": {"type": "object"},
        "generations": {"type": "integer"},
        "evolved_free_run": {"type": "string"},
    },
    "required": ["behaviour", "start", "evolved"],
}
