"""What is logged of a moving organism: its 3D scene, its pose and its joints."""

from __future__ import annotations

from collections.abc import Callable

from selfrep_cli.behaviour.rollout import Sample
from selfrep_cli.body import BodyGenotype
from selfrep_cli.record.channels import Joints, OrganismPose
from selfrep_cli.record.scene import ModuleShape, SceneRecorder
from selfrep_cli.record.writer import RunLog


def module_shapes(genotype: BodyGenotype) -> list[ModuleShape]:
    return [ModuleShape(m.radius, m.length, m.colour) for m in genotype.modules]


def sample_logger(
    log: RunLog, genotype: BodyGenotype, name: str = "o1"
) -> Callable[[Sample], None]:
    """A per-sample callback for `rollout`: the 3D scene, `/organism/<name>/pose` and
    `/organism/<name>/joints` (the topics replicate writes for each of its organisms)."""
    pose_topic, joints_topic, entity = f"/organism/{name}/pose", f"/organism/{name}/joints", name
    log.json_channel(pose_topic, OrganismPose)
    log.json_channel(joints_topic, Joints)
    scene = SceneRecorder(log, entity, module_shapes(genotype))

    def on_sample(s: Sample) -> None:
        scene.record(s.time, s.positions.tolist(), s.orientations.tolist())
        log.log(pose_topic, OrganismPose(float(s.com[0]), float(s.com[1]), s.heading), s.time)
        log.log(joints_topic, Joints(s.angles.tolist(), s.targets.tolist()), s.time)

    return on_sample
