"""What a replication run logs: every organism in 3D, poses, joints, events and snapshots.

Events go out three ways: every one in words on `/events` (a Log panel), the colony's
lifecycle as typed events on a channel each (`record/history.py`, `/colony/*`: what the
summary, the figures and `evaluate` are computed from), and the notes (detected, lost,
avoiding, touched, grown) structured on `/colony/notes`.

The recorder owns the observer: for each snapshot it takes the organism's percept and
the renderer's `Frame` and writes down the truth beside the verdict (was a spare in view,
where, how near, did the judged region lie on one, how near was another organism). The
truth is for the report only; it never goes back to an organism.
"""

from __future__ import annotations

import colorsys
import math
from collections import Counter
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from selfrep_cli.behaviour.eyes import Frame, nearest_in_view
from selfrep_cli.behaviour.organism import Organism
from selfrep_cli.behaviour.percept import Percept
from selfrep_cli.behaviour.scene import Scene
from selfrep_cli.body import ModuleGene
from selfrep_cli.body.kinematics import heading_of
from selfrep_cli.record.camera import TRUTH_LEVELS, CameraLog, truth_image
from selfrep_cli.record.channels import (
    Joints,
    LampReading,
    OrganismPose,
    ReplicationEvent,
    StageRollout,
    VisionSnapshot,
)
from selfrep_cli.record.events import EventLog, describe
from selfrep_cli.record.history import LIFECYCLE_TOPICS, ColonyHistory, Lifecycle, lifecycle_event
from selfrep_cli.record.organism import module_shapes
from selfrep_cli.record.scene import EntityPose, ModuleShape, PopulationScene
from selfrep_cli.record.writer import RunLog
from selfrep_cli.vision.camera import CameraSpec
from selfrep_cli.world.factory import Factory

NOTES = "/colony/notes"
LAMP = "/vision/lamp"  # the sibling cue, as each organism's eye read it
STAGE_ROLLOUTS = "/replicate/stage_rollout"
# A spare module counts as in view when it covers at least this many pixels.
MIN_TRUE_PIXELS = 4


def _palette(k: int) -> tuple[float, float, float, float]:
    r, g, b = colorsys.hsv_to_rgb((0.58 + 0.27 * k) % 1.0, 0.65, 0.85)
    return (r, g, b, 1.0)


def _yaw_quaternion(yaw: float) -> list[float]:
    return [0.0, 0.0, float(np.sin(yaw / 2)), float(np.cos(yaw / 2))]


def _nearest_spare(factory: Factory, lens: tuple[float, float, float]) -> float | None:
    """Distance from the lens to the nearest presented spare module, if any."""
    distances = [
        math.hypot(spare.position[0] - lens[0], spare.position[1] - lens[1])
        for spare in factory.presented.values()
    ]
    return min(distances) if distances else None


def _nearest_other(scene: Scene, organism: Organism) -> float | None:
    """Distance (m) from this head to the nearest module of another organism."""
    if len(scene.organisms) < 2:
        return None
    head = organism.body.module_poses()[0][0, :2]
    return min(
        float(np.min(np.linalg.norm(o.body.module_poses()[0][:, :2] - head, axis=1)))
        for o in scene.organisms
        if o is not organism
    )


def region_on_spares(spares: np.ndarray, region: np.ndarray | None) -> bool | None:
    """Whether a judged region lies on a spare: half its pixels do (`spares`: a boolean
    image of the spares' pixels). None when no region was judged."""
    return None if region is None else bool(spares[region.astype(bool)].mean() >= 0.5)


def truth_of(scene: Scene, factory: Factory, organism: Organism, mask: np.ndarray) -> np.ndarray:
    """The renderer's mask as a truth image (`TRUTH_LEVELS`): the observer scores a
    snapshot from it, and the log keeps it for judging the picture again."""
    others = [o.body.body_id for o in scene.organisms if o is not organism]
    spares = [s.body_id for s in factory.presented.values()]
    return truth_image(mask, organism.body.body_id, others, spares)


def observe(
    scene: Scene,
    factory: Factory,
    organism: Organism,
    percept: Percept,
    frame: Frame,
    truth_pixels: np.ndarray | None,
) -> dict[str, Any]:
    """The truth of one snapshot, from its truth image (`truth_of`; None for the oracle)
    and the world's positions."""
    view = percept.view
    assert view is not None
    truth = nearest_in_view(factory, frame.lens, frame.yaw, math.radians(frame.fov_deg))
    if truth_pixels is not None:
        spares = truth_pixels == TRUTH_LEVELS["spare"]
        pixels = int(spares.sum())
        in_view = pixels >= MIN_TRUE_PIXELS
        on_module = region_on_spares(spares, frame.region)
        distance = _nearest_spare(factory, frame.lens)
        others = int((truth_pixels == TRUTH_LEVELS["organism"]).sum())
        organism_in_view = others >= MIN_TRUE_PIXELS
    else:  # the oracle: what it sees is the truth
        pixels, in_view, on_module, distance = 0, truth is not None, view.seen or None, None
        organism_in_view = False
    return {
        "truth_in_view": bool(in_view),
        "truth_bearing_deg": None if truth is None else float(np.degrees(truth[0])),
        "region_on_module": on_module,
        "truth_other_m": _nearest_other(scene, organism),
        "truth_pixels": pixels,
        "truth_distance_m": distance,
        "truth_organism_in_view": organism_in_view,
    }


class ReplicationRecorder:
    """Everything replicate logs: scene, poses, joints, events and snapshots."""

    def __init__(
        self,
        log: RunLog,
        module: ModuleGene,
        camera_log: bool,
        camera: CameraSpec,
        picture_every: int = 1,
    ) -> None:
        self.log = log
        # Every snapshot's verdict is logged; its picture and truth image for one snapshot
        # in `picture_every` of each organism's (`pictures_for`: the colony's size).
        self.picture_every, self._looks = picture_every, Counter()
        self.scene = PopulationScene(log)
        self.colours: dict[str, tuple[float, float, float, float]] = {}
        self.known: set[str] = set()
        self.still: set[str] = set()  # resting organisms already sent as they rest
        self.paths: dict[str, list[tuple[float, float]]] = {}
        self.lifecycle: list[Lifecycle] = []
        self.snapshots: list[VisionSnapshot] = []
        self.camera_log = camera_log
        self.spare_shape = [ModuleShape(module.radius, module.length, module.colour)]
        self.event_log = EventLog(log)
        log.json_channel(NOTES, ReplicationEvent)
        for kind, topic in LIFECYCLE_TOPICS.items():
            log.json_channel(topic, kind)
        log.json_channel("/vision/snapshot", VisionSnapshot)
        log.json_channel(LAMP, LampReading)
        self.cameras: dict[str, CameraLog] = {}
        self.camera_spec, self.module = camera, module

    def colour(self, name: str) -> tuple[float, float, float, float]:
        if name not in self.colours:
            self.colours[name] = _palette(len(self.colours))
            self.log.json_channel(f"/organism/{name}/pose", OrganismPose)
            self.log.json_channel(f"/organism/{name}/joints", Joints)
            if self.camera_log:
                self.cameras[name] = CameraLog(
                    self.log, name, self.camera_spec, self.module, truth=True
                )
        return self.colours[name]

    def on_event(self, message: dict[str, Any]) -> None:
        event = ReplicationEvent.from_message(message)
        typed = lifecycle_event(message)
        if typed is None:
            self.log.log(NOTES, event, event.time_s)
        else:
            self.lifecycle.append(typed)
            self.log.log(LIFECYCLE_TOPICS[type(typed)], typed, event.time_s)
        warning = event.event in ("budget exhausted", "lost")
        text = describe(event.event, event.details)
        self.event_log.note(event.time_s, event.organism or "selfrep", text, warning)
        if event.event == "born":
            self.colour(event.organism)

    def log_stage_rollouts(self, rows: list[dict[str, Any]], time_s: float) -> None:
        """Each stage body's walk and turn alone (`stage_walks`), for `evaluate`."""
        self.log.json_channel(STAGE_ROLLOUTS, StageRollout)
        for row in rows:
            self.log.log(STAGE_ROLLOUTS, StageRollout(**row), time_s)

    def history(self, end_s: float) -> ColonyHistory:
        """The colony's history from the lifecycle events logged so far."""
        return ColonyHistory.from_events(self.lifecycle, end_s)

    def look_logger(self, scene: Scene):
        """The scene's `on_look`: the verdict beside the observer's truth, and the image."""

        def on_look(organism: Organism, percept: Percept, frame: Frame) -> None:
            view = percept.view
            assert view is not None
            flow = percept.flow
            factory = scene.rules.factory
            pixels = None if frame.mask is None else truth_of(scene, factory, organism, frame.mask)
            truth = observe(scene, factory, organism, percept, frame, pixels)
            pictured = frame.image is not None and self._pictured(organism.name)
            record = VisionSnapshot(
                organism.name,
                view.seen,
                truth["truth_in_view"],
                scene.time_s,
                view.sensing,
                view.posterior,
                None if view.bearing is None else float(np.degrees(view.bearing)),
                view.size,
                view.too_wide,
                0 if flow is None else flow.avoid,
                None if flow is None else list(flow.parallax),
                truth["truth_bearing_deg"],
                truth["region_on_module"],
                truth["truth_other_m"],
                truth["truth_pixels"],
                truth["truth_distance_m"],
                truth["truth_organism_in_view"],
                view.lit,
                pictured,
                str(organism.intent or ""),
            )
            self.snapshots.append(record)
            self.log.log("/vision/snapshot", record, scene.time_s)
            self.log.log(LAMP, LampReading(organism.name, scene.time_s, view.lit), scene.time_s)
            if pictured:
                self.cameras[organism.name].log_frame(frame.image, scene.time_s, pixels)

        return on_look

    def _pictured(self, name: str) -> bool:
        self._looks[name] += 1
        return (self._looks[name] - 1) % self.picture_every == 0

    def sample(self, scene: Scene) -> None:
        """Every organism that moves, and what appeared or went since the last sample. An
        entity Foxglove has been sent stays as it was until it is sent again or deleted,
        so a resting organism and a presented spare are sent once: at 64 organisms most of
        the colony rests, and the log stays a size a viewer opens."""
        t = scene.time_s
        entities, alive = [], set()
        for o in scene.organisms:
            alive.add(o.name)
            if o.resting and o.name in self.still:
                continue
            if o.resting:
                self.still.add(o.name)
            else:
                self.still.discard(o.name)
            positions, orientations = o.body.module_poses()
            colour = self.colour(o.name)
            entities.append(
                EntityPose(
                    o.name,
                    module_shapes(o.body.genotype),
                    positions.tolist(),
                    orientations.tolist(),
                    colour,
                )
            )
            com = o.body.centre_of_mass()
            heading = heading_of(positions)
            self.paths.setdefault(o.name, []).append((float(com[0]), float(com[1])))
            pose = OrganismPose(float(com[0]), float(com[1]), heading)
            self.log.log(f"/organism/{o.name}/pose", pose, t)
            joints = Joints(o.body.joint_angles(), o.targets)
            self.log.log(f"/organism/{o.name}/joints", joints, t)
        for spare in scene.rules.factory.presented.values():
            alive.add(spare.name)
            if spare.name in self.known:
                continue  # held still by its dispenser: sent once
            orn = _yaw_quaternion(spare.yaw)
            entities.append(EntityPose(spare.name, self.spare_shape, [list(spare.position)], [orn]))
        gone = sorted(self.known - alive)
        self.known = alive
        self.still &= alive
        if entities or gone:
            self.scene.record(t, entities, gone)


def pictures_for(generations: int) -> int:
    """One picture in how many snapshots a colony of `generations` logs: all up to 16
    organisms, then half as many with each doubling (the log's size stays flat)."""
    return 2 ** max(0, generations - 4)


def write_tables(run_dir: Path, history: ColonyHistory, stage_rows: list[dict]) -> pd.DataFrame:
    """`stages.csv` (every finished stage) and `stage_rollouts.csv` (each stage body alone);
    returns the rollouts as a table for the figures."""
    pd.DataFrame(history.stage_table()).to_csv(run_dir / "stages.csv", index=False)
    rollouts = pd.DataFrame(stage_rows)
    rollouts.drop(columns="composition").to_csv(run_dir / "stage_rollouts.csv", index=False)
    return rollouts
