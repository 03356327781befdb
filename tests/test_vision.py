"""The head camera's recognition of self: segmentation, features, classifier, train-vision."""

from __future__ import annotations

import json
import math
from pathlib import Path

import cv2
import numpy as np
import pytest

from selfrep_cli.errors import UserError
from selfrep_cli.vision.camera import CameraSpec
from selfrep_cli.vision.classifier import GaussianBayes, load_classifier
from selfrep_cli.vision.features import region_features
from selfrep_cli.vision.scenes import SceneMaker
from selfrep_cli.vision.segment import greyscale, largest_region, segment


@pytest.fixture(scope="module")
def maker():
    m = SceneMaker(CameraSpec(), np.random.default_rng(0))
    yield m
    m.close()


def test_segmentation_finds_the_module_in_a_rendered_view(maker):
    for _ in range(5):
        scene = maker.scene("module")
        region = largest_region(segment(greyscale(scene.rgb))).astype(bool)
        iou = (region & scene.truth).sum() / (region | scene.truth).sum()
        assert iou > 0.8


def test_hu_moments_are_invariant_to_rotating_the_image():
    image = np.zeros((200, 200), np.uint8)
    # An irregular triangle: no symmetry, so no Hu moment is a near-zero rounding artefact.
    cv2.fillPoly(image, [np.array([[40, 60], [170, 90], [70, 160]], np.int32)], 1)
    turned = cv2.warpAffine(
        image, cv2.getRotationMatrix2D((100, 100), 37, 1.0), (200, 200), flags=cv2.INTER_NEAREST
    )
    a, b = region_features(image).vector, region_features(turned).vector
    hu = slice(15, 22)  # log-scaled Hu moments
    np.testing.assert_allclose(a[hu][:4], b[hu][:4], rtol=0.03)
    # Compactness is not on this list: a pixel contour's perimeter changes with rotation
    # (0.53 against 0.44 here), one reason it separates the classes less well than moments.


def test_bearing_has_the_right_sign_left_and_right_of_centre():
    cam = CameraSpec(width=64, fov_deg=60)
    assert cam.bearing_of_column(10) > 0 > cam.bearing_of_column(54)
    assert cam.bearing_of_column(32) == 0
    assert cam.bearing_of_column(0) == pytest.approx(math.radians(30))


def test_the_posterior_sums_to_one():
    rng = np.random.default_rng(1)
    x = np.vstack([rng.normal(0, 1, (30, 3)), rng.normal(3, 1, (30, 3))])
    model = GaussianBayes.fit(x, ["a"] * 30 + ["b"] * 30)
    post = model.posterior(rng.normal(1.5, 2, (10, 3)))
    np.testing.assert_allclose(post.sum(axis=1), 1.0)
    assert model.predict(np.array([[0, 0, 0], [3, 3, 3]])) == ["a", "b"]


def test_train_vision_beats_chance_by_a_wide_margin(selfrep, tmp_path: Path):
    out = tmp_path / "vision"
    code, _, err = selfrep("train-vision", "--out", str(out), "vision.scenes_per_class=30")
    assert code == 0, err
    summary = json.loads((out / "summary.json").read_text())
    assert summary["accuracy_5_classes"] > 0.5  # chance is 0.2
    assert summary["bearing_error_deg"]["median"] < 3
    model = load_classifier(out / "classifier.json")
    assert model.classes == sorted(["module", "box", "sphere", "pole", "nothing"])
    for name in ("confusion.png", "samples.png"):
        assert (out / "figures" / name).is_file()


@pytest.mark.parametrize(
    "args, words",
    [
        (["camera.width=0"], "resolution"),
        (["camera.fov_deg=200"], "fov"),
        (["camera.fov_deg=0"], "fov"),
        (["camera.far=1e9"], "far ≤ 100 m"),
    ],
)
def test_bad_camera_values_are_one_line_and_exit_2(selfrep, tmp_path, monkeypatch, args, words):
    monkeypatch.chdir(tmp_path)
    code, _, err = selfrep("train-vision", *args)
    lines = err.strip().splitlines()
    assert code == 2 and len(lines) == 1 and words in lines[0]


def test_an_unreadable_classifier_file_is_a_user_error(tmp_path):
    bad = tmp_path / "classifier.json"
    bad.write_text("{oops")
    with pytest.raises(UserError, match="unreadable"):
        load_classifier(bad)
    with pytest.raises(UserError, match="does not exist"):
        load_classifier(tmp_path / "none.json")


def test_the_head_camera_of_a_built_body_sees_a_module_ahead():
    from selfrep_cli.body import BodyGenotype, ModuleGene, ServoGene
    from selfrep_cli.body.pybullet_quiet import pb
    from selfrep_cli.vision.camera import head_pose, render
    from selfrep_cli.world import FrictionModel, PhysicsSettings, World

    with World(PhysicsSettings(), FrictionModel()) as world:
        body = world.add_body(BodyGenotype.chain(3, ModuleGene(), ServoGene()), heading=0.5)
        spare = world.add_body(
            BodyGenotype.chain(2, ModuleGene(), ServoGene()),
            position=(0.6 * math.cos(0.5), 0.6 * math.sin(0.5)),
            heading=2.0,
        )
        eye, yaw = head_pose(body)
        assert yaw == pytest.approx(0.5, abs=1e-3)
        _, seg = render(world.client, CameraSpec(), eye, yaw)
        assert (seg == spare.body_id).sum() > 20
        assert pb.isConnected(world.client)


@pytest.mark.parametrize(
    "modules, heading, ahead, wider",
    [
        (1, math.pi / 2, 0.6, False),
        (1, 1.0, 0.6, False),
        (3, math.pi / 2, 0.7, True),
        (3, 1.0, 0.7, True),
        (1, math.pi / 2, 2.5, False),
        (3, math.pi / 2, 2.5, True),
    ],
    ids=[
        "module-side-on",
        "module-oblique",
        "chain-side-on",
        "chain-oblique",
        "far-module-side-on",
        "far-chain-side-on",
    ],
)
def test_the_floor_width_tells_a_chain_from_one_module(modules, heading, ahead, wider):
    """Rendered ahead of a level camera on a head's top: one lying module is never wider
    where it meets the floor than 1.4 × its side's diagonal (the replicate default), a
    3-module chain side on or oblique always is; also 2.5 m off, where the region is three
    rows tall and the reading still tells them apart."""
    from selfrep_cli.body import BodyGenotype, ModuleGene, ServoGene
    from selfrep_cli.vision.camera import render
    from selfrep_cli.vision.pipeline import floor_width, look
    from selfrep_cli.world import FrictionModel, PhysicsSettings, World
    from selfrep_cli.world.factory import DispenserSpec, Factory, FactorySettings

    module = ModuleGene()
    camera = CameraSpec()
    with World(PhysicsSettings(), FrictionModel()) as world:
        if modules == 1:
            spare = DispenserSpec(ahead, 0.0, yaw=heading)
            Factory(world, FactorySettings((spare,)), module).restock([])
        else:
            world.add_body(
                BodyGenotype.chain(modules, module, ServoGene()), (ahead, 0.0), heading=heading
            )
        rgb, _ = render(world.client, camera, (0.0, 0.0, 2 * module.radius), 0.0)
    view = look(rgb, camera, "below_background")
    width = floor_width(view.region, camera, lens_height=2 * module.radius)
    widest = 1.4 * math.hypot(module.length, 2 * module.radius)
    assert width is not None
    assert (width > widest) == wider, width


def test_the_floor_width_reads_a_region_between_its_outermost_pixels():
    """Across between the outermost pixels' centres, in depth at the lowest pixel's lower
    edge; a region cut by the side is at least that wide; none when cut by the bottom
    (where it meets the floor is out of view) or not below the horizon."""
    from selfrep_cli.vision.pipeline import floor_width

    camera = CameraSpec()
    region = np.zeros((128, 128), np.uint8)
    region[60:74, 40:60] = 1  # meets the floor 9.5 rows below the horizon
    assert floor_width(region, camera, 0.06) == pytest.approx(19 * 0.06 / 10)
    side = np.zeros_like(region)
    side[60:74, 0:20] = 1
    assert floor_width(side, camera, 0.06) == pytest.approx(19 * 0.06 / 10)
    cut = region.copy()
    cut[60:128, 40:60] = 1
    assert floor_width(cut, camera, 0.06) is None
    far = np.zeros_like(region)
    far[62:66, 40:60] = 1  # 1.5 rows below the horizon
    assert floor_width(far, camera, 0.06) == pytest.approx(19 * 0.06 / 2)
    above = np.zeros_like(region)
    above[50:63, 40:60] = 1
    assert floor_width(above, camera, 0.06) is None


def test_the_eye_reports_a_module_beside_a_larger_thing_it_rejects():
    """A 3-module chain side on 0.6 m ahead and to the right, a module 1 m ahead and to the
    left. Judging the largest region only, the eye sees the chain, too wide for a module,
    and reports nothing; judging the three largest, it reports the module, at its bearing.
    The classifier here calls every region a module, so only the choice is tested."""
    from selfrep_cli.body import BodyGenotype, ModuleGene, ServoGene
    from selfrep_cli.vision.camera import render
    from selfrep_cli.vision.pipeline import Detector
    from selfrep_cli.world import FrictionModel, PhysicsSettings, World
    from selfrep_cli.world.factory import DispenserSpec, Factory, FactorySettings

    class EverythingIsAModule:
        classes = ("module", "nothing")

        def posterior(self, features: np.ndarray) -> np.ndarray:
            return np.tile([1.0, 0.0], (len(features), 1))

    module = ModuleGene()
    camera = CameraSpec()
    left = math.radians(15)
    with World(PhysicsSettings(), FrictionModel()) as world:
        spare = DispenserSpec(math.cos(left), math.sin(left), yaw=math.pi / 2)
        Factory(world, FactorySettings((spare,)), module).restock([])
        world.add_body(BodyGenotype.chain(3, module, ServoGene()), (0.6, -0.1), heading=math.pi / 2)
        rgb, _ = render(world.client, camera, (0.0, 0.0, 2 * module.radius), 0.0)
    one, three = (
        Detector.for_module(EverythingIsAModule(), camera, module, 1.4, regions=n).detect(rgb)
        for n in (1, 3)
    )
    assert not one.seen and one.too_wide
    assert three.seen and not three.too_wide
    assert three.bearing == pytest.approx(left, abs=math.radians(3))


def test_a_module_seen_against_a_far_organism_is_judged_alone():
    """A module 0.6 m ahead, side on, with a 6-module chain 2.5 m off behind it: in the
    picture they touch along the horizon and the thresholded mask holds one region, wider
    on the floor than a module can be. The eye describes its nearest object: the module's
    columns, and a width a module can have."""
    from selfrep_cli.body import BodyGenotype, ModuleGene, ServoGene
    from selfrep_cli.vision.camera import render
    from selfrep_cli.vision.pipeline import floor_width, look
    from selfrep_cli.vision.segment import greyscale, largest_region, segment
    from selfrep_cli.world import FrictionModel, PhysicsSettings, World
    from selfrep_cli.world.factory import DispenserSpec, Factory, FactorySettings

    module = ModuleGene()
    camera = CameraSpec()
    with World(PhysicsSettings(), FrictionModel()) as world:
        factory = Factory(
            world, FactorySettings((DispenserSpec(0.6, 0.0, yaw=math.pi / 2),)), module
        )
        factory.restock([])
        world.add_body(BodyGenotype.chain(6, module, ServoGene()), (2.5, 0.45), heading=math.pi / 2)
        rgb, seg = render(world.client, camera, (0.0, 0.0, 2 * module.radius), 0.0)
    spare_id = next(iter(factory.presented.values())).body_id
    widest = 1.4 * math.hypot(module.length, 2 * module.radius)
    merged = largest_region(segment(greyscale(rgb)))
    assert (merged.astype(bool) & (seg != spare_id) & (seg >= 0)).sum() > 5  # one region
    assert floor_width(merged, camera, 2 * module.radius) > widest
    region = look(rgb, camera, "below_background").region
    spare_cols = np.flatnonzero((seg == spare_id).any(axis=0))
    cols = np.flatnonzero(region.any(axis=0))
    assert abs(cols[0] - spare_cols[0]) <= 1 and abs(cols[-1] - spare_cols[-1]) <= 1
    assert floor_width(region, camera, 2 * module.radius) <= widest


def test_a_classifier_records_the_height_its_scenes_were_rendered_from():
    """Its training scenes are rendered from the lens on top of the head module, so the
    height follows from the module's radius; one trained for another module is refused
    (and the eye's cache, keyed by the same record, trains anew)."""
    from selfrep_cli.body import ModuleGene
    from selfrep_cli.errors import UserError
    from selfrep_cli.vision.classifier import check_made_with
    from selfrep_cli.vision.training import VisionTraining, made_with

    low, high = (
        made_with(CameraSpec(), VisionTraining(), ModuleGene(radius=r)) for r in (0.025, 0.03)
    )
    assert low["camera"]["lens_height"] == 0.05 and high["camera"]["lens_height"] == 0.06

    class Trained:
        made_with = low

    with pytest.raises(UserError, match="was trained with camera="):
        check_made_with(Trained(), high, "classifier.json")


# -- the sibling cue: the lamp on an organism's modules, read as a camera reads it --------


def _spare(client: int, module, x: float, y: float, yaw: float) -> int:
    from selfrep_cli.body.pybullet_quiet import pb

    shape = pb.createVisualShape(
        pb.GEOM_CYLINDER,
        radius=module.radius,
        length=module.length,
        rgbaColor=list(module.colour),
        visualFrameOrientation=pb.getQuaternionFromEuler([0.0, math.pi / 2, 0.0]),
        physicsClientId=client,
    )
    orientation = pb.getQuaternionFromEuler([0.0, 0.0, yaw])
    return pb.createMultiBody(
        0, -1, shape, [x, y, module.radius], orientation, physicsClientId=client
    )


def _lamp_view(bodies, camera=None):
    """Render from the lens at the origin, looking along +x, with `bodies`: (modules, lit,
    x, y, yaw) chains; returns the picture and the body ids."""
    from selfrep_cli.body import BodyGenotype, ModuleGene, ServoGene
    from selfrep_cli.vision.camera import lens_height, render
    from selfrep_cli.vision.lamp import LampSpec
    from selfrep_cli.world import FrictionModel, PhysicsSettings, World

    camera, module = camera or CameraSpec(), ModuleGene()
    lit = LampSpec().lit(module)
    with World(PhysicsSettings(), FrictionModel()) as world:
        ids = []
        for modules, on, x, y, yaw in bodies:
            gene = lit if on else module
            if modules == 1:  # a spare, held as the factory holds one
                ids.append(_spare(world.client, gene, x, y, yaw))
                continue
            body = world.add_body(BodyGenotype.chain(modules, gene, ServoGene()), (x, y), yaw)
            ids.append(body.body_id)
        rgb, seg = render(world.client, camera, (0.0, 0.0, lens_height(module)), 0.0)
    return rgb, seg, ids


def test_a_lit_module_has_the_grey_of_an_unlit_one():
    """The thesis's grey pipeline, and the classifier trained on it, sees the same picture
    whether an organism carries the lamp or not: only hue tells them apart."""
    lit, _, _ = _lamp_view([(3, True, 1.0, 0.1, math.pi / 2)])
    plain, _, _ = _lamp_view([(3, False, 1.0, 0.1, math.pi / 2)])
    assert np.abs(greyscale(lit).astype(int) - greyscale(plain).astype(int)).max() <= 1
    assert not np.array_equal(lit, plain)


def test_the_lamp_is_read_within_its_range_and_not_beyond():
    from selfrep_cli.body import ModuleGene
    from selfrep_cli.vision.camera import lens_height
    from selfrep_cli.vision.lamp import LampSpec

    # A lamp of 2.5 m range (the default reaches past the camera's far plane).
    lamp, camera, h = LampSpec(range_m=2.5), CameraSpec(), lens_height(ModuleGene())
    for distance, read in ((0.6, True), (2.0, True), (3.5, False)):
        rgb, seg, (chain,) = _lamp_view([(3, True, distance, 0.0, math.pi / 2)])
        region = (seg == chain).astype(np.uint8)
        assert region.sum() > 0, distance  # in view
        assert lamp.reads_lit(region, lamp.lit_pixels(rgb), camera, h) == read, distance
        unlit_rgb, _, _ = _lamp_view([(3, False, distance, 0.0, math.pi / 2)])
        assert not lamp.lit_pixels(unlit_rgb).any()  # a spare's colour is no lamp


def test_the_lamp_is_read_only_in_the_field_of_view_and_line_of_sight():
    from selfrep_cli.vision.lamp import LampSpec

    lamp = LampSpec()
    behind, _, _ = _lamp_view([(3, True, -1.0, 0.0, math.pi / 2)])  # bearing 180°
    aside, _, _ = _lamp_view([(3, True, 0.3, 1.0, 0.0)])  # bearing about 73°, out of view
    assert not lamp.lit_pixels(behind).any() and not lamp.lit_pixels(aside).any()
    # A lit chain straight behind an unlit one, end on: the near one hides it.
    rgb, seg, (near, far) = _lamp_view([(3, False, 0.5, 0.0, 0.0), (3, True, 1.5, 0.0, 0.0)])
    assert (seg == near).sum() > 0 and (seg == far).sum() == 0
    assert not lamp.lit_pixels(rgb).any()


def test_the_lamp_eye_passes_over_a_lit_sibling_for_the_spare_beside_it(maker):
    """An organism nearer and larger in the picture than a spare: the eye that reads lamps
    passes over it and calls the spare, whatever the thesis's eye does with the sibling."""
    from selfrep_cli.body import ModuleGene
    from selfrep_cli.vision.lamp import LampSpec
    from selfrep_cli.vision.pipeline import Detector
    from selfrep_cli.vision.training import VisionTraining, train_vision

    camera, module = CameraSpec(), ModuleGene()
    model = train_vision(camera, VisionTraining(scenes_per_class=60), 0, module).model
    rgb, seg, (_, spare) = _lamp_view(
        [(3, True, 0.7, 0.25, math.pi / 2 + 0.3), (1, False, 1.2, -0.2, math.pi / 2)]
    )
    eye = Detector.for_module(model, camera, module, 1.4, regions=3, lamp=LampSpec())
    d = eye.detect(rgb)
    assert d.lit >= 1
    assert d.seen and d.region is not None
    assert (seg[d.region.astype(bool)] == spare).mean() >= 0.5


def test_culling_what_a_camera_cannot_see_leaves_its_picture_as_it_was():
    """A camera renders only what can reach into its view (world/culling.py): among 40
    chains scattered round it, the picture and the mask are the same with the rest hidden,
    from 20 random viewpoints, and every body is shown again afterwards."""
    from selfrep_cli.body import BodyGenotype, ModuleGene, ServoGene
    from selfrep_cli.vision.camera import render
    from selfrep_cli.world import FrictionModel, PhysicsSettings, World
    from selfrep_cli.world.culling import in_view, only_in_view

    rng, camera = np.random.default_rng(1), CameraSpec(width=64, height=64)
    with World(PhysicsSettings(), FrictionModel()) as world:
        for _ in range(40):
            modules = int(rng.integers(3, 7))
            xy = (float(rng.uniform(-7, 7)), float(rng.uniform(-7, 7)))
            world.add_body(BodyGenotype.chain(modules, ModuleGene(), ServoGene()), xy, 1.0)
        hid = 0
        for _ in range(20):
            eye = (float(rng.uniform(-5, 5)), float(rng.uniform(-5, 5)), 0.06)
            yaw = float(rng.uniform(-math.pi, math.pi))
            plain = render(world.client, camera, eye, yaw)
            with only_in_view(world.client, world.visuals(), eye, yaw, camera.fov_deg, camera.far):
                culled = render(world.client, camera, eye, yaw)
            assert np.array_equal(plain[0], culled[0]) and np.array_equal(plain[1], culled[1])
            half = math.radians(camera.fov_deg) / 2
            hid += sum(
                not in_view(v.x, v.y, v.reach, eye, yaw, half, camera.far) for v in world.visuals()
            )
        assert np.array_equal(render(world.client, camera, eye, yaw)[0], plain[0])
        assert hid > 20 * 10  # most of the chains were hidden from most viewpoints
