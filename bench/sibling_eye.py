"""Can one snapshot tell a sibling from a spare module? The measurements behind the colony
eye's limits (docs/physics.md, "The eye among siblings"). Writes bench/SIBLING_EYE.md.

Rendered as the head camera sees them, in the organisms' world: lone spare modules (as
the eye is trained on them, 0.1–3 m, any yaw, partly out of the picture at the edges) and
organisms of 2 to 6 modules, joints anywhere in the servo range, at the same distances.
Each eye is judged on held-out views: how often it calls a module a module, and how often
it calls an organism one. The eyes: the replication eye as it is (Gaussian Bayes on the
§3.2 features over five classes, with and without the floor-width test), the same
classifier given an organism class, and a small neural network on the same features with
that class (the capacity question). Not part of `make bench` (it measures recognition,
not speed; about a minute): `.venv/bin/python -m bench.sibling_eye`.
"""

from __future__ import annotations

import math
import sys
from datetime import UTC, datetime
from pathlib import Path

import numpy as np

from selfrep_cli.body import BodyGenotype, ModuleGene, ServoGene
from selfrep_cli.body.pybullet_quiet import pb
from selfrep_cli.record.metadata import environment, git_revision
from selfrep_cli.vision.camera import CameraSpec, lens_height, render
from selfrep_cli.vision.classifier import GaussianBayes
from selfrep_cli.vision.pipeline import look, width_rules_out
from selfrep_cli.vision.scenes import CLASSES, SceneMaker

HERE = Path(__file__).resolve().parent
VIEWS_PER_CLASS = 600
HELD_OUT = 0.3
SEED = 0
WIDTH_MARGIN = 1.4  # the replicate default (`width_margin`)
BANDS = ((0.0, 1.0), (1.0, 2.0), (2.0, 3.01))


def _organism_view(maker: SceneMaker, rng: np.random.Generator) -> tuple[np.ndarray, float]:
    """An organism of 2–6 modules, joints random in the servo range, its centre of mass
    at a random distance and bearing, any yaw."""
    world, camera = maker.world, maker.camera
    modules = int(rng.integers(2, 7))
    body = world.add_body(BodyGenotype.chain(modules, ModuleGene(), ServoGene()), (0, 0), 0.0)
    c = world.client
    for joint in range(pb.getNumJoints(body.body_id, physicsClientId=c)):
        pb.resetJointState(body.body_id, joint, float(rng.uniform(-0.5, 0.5)), physicsClientId=c)
    half_fov = math.radians(camera.fov_deg) / 2
    distance = float(rng.uniform(maker.min_distance, maker.max_distance))
    bearing = float(rng.uniform(-maker.bearing_share, maker.bearing_share) * half_fov)
    yaw = float(rng.uniform(0, 2 * math.pi))
    position, orientation = pb.getBasePositionAndOrientation(body.body_id, physicsClientId=c)
    offset = np.array(position[:2]) - body.centre_of_mass()[:2]
    turn = np.array([[math.cos(yaw), -math.sin(yaw)], [math.sin(yaw), math.cos(yaw)]])
    spot = distance * np.array([math.cos(bearing), math.sin(bearing)]) + turn @ offset
    _, turned = pb.multiplyTransforms(
        [0, 0, 0], pb.getQuaternionFromEuler([0, 0, yaw]), [0, 0, 0], orientation
    )
    pb.resetBasePositionAndOrientation(
        body.body_id, [spot[0], spot[1], position[2]], turned, physicsClientId=c
    )
    light = (float(rng.uniform(-1, 1)), float(rng.uniform(-1, 1)), float(rng.uniform(1, 3)))
    rgb, _ = render(c, camera, (0.0, 0.0, lens_height(ModuleGene())), 0.0, light)
    world.remove_body(body)
    return rgb, distance


def _views(camera: CameraSpec) -> dict[str, list]:
    rng = np.random.default_rng(SEED)
    maker = SceneMaker(camera, rng, 0.1, 3.0, ModuleGene(), 1.1)
    rows: dict[str, list] = {"features": [], "label": [], "distance": [], "ruled_out": []}
    widest = WIDTH_MARGIN * math.hypot(ModuleGene().length, 2 * ModuleGene().radius)
    try:
        for label in (*CLASSES, "organism"):
            for _ in range(VIEWS_PER_CLASS):
                if label == "organism":
                    rgb, distance = _organism_view(maker, rng)
                else:
                    scene = maker.scene(label)
                    rgb, distance = scene.rgb, scene.distance
                view = look(rgb, camera, "below_background")
                ruled_out = view.region is not None and bool(
                    width_rules_out(view.region, camera, lens_height(ModuleGene()), widest)
                )
                rows["features"].append(view.features)
                rows["label"].append(label)
                rows["distance"].append(np.nan if distance is None else distance)
                rows["ruled_out"].append(ruled_out)
    finally:
        maker.close()
    return rows


def _network_module_share(
    x: np.ndarray, labels: np.ndarray, train: np.ndarray, classes: list[str]
) -> np.ndarray:
    """P(module) from a 2×64 tanh network on standardised features (Adam, 600 epochs)."""
    import torch

    torch.manual_seed(SEED)
    mean, spread = x[train].mean(0), x[train].std(0) + 1e-6
    z = torch.tensor((x - mean) / spread, dtype=torch.float32)
    y = torch.tensor([classes.index(v) for v in labels])
    net = torch.nn.Sequential(
        torch.nn.Linear(x.shape[1], 64),
        torch.nn.Tanh(),
        torch.nn.Linear(64, 64),
        torch.nn.Tanh(),
        torch.nn.Linear(64, len(classes)),
    )
    optimiser = torch.optim.Adam(net.parameters(), 1e-2, weight_decay=1e-4)
    for _ in range(600):
        optimiser.zero_grad()
        torch.nn.functional.cross_entropy(net(z[train]), y[train]).backward()
        optimiser.step()
    with torch.no_grad():
        return torch.softmax(net(z), 1)[:, classes.index("module")].numpy()


def _shares(called: np.ndarray, labels: np.ndarray, distance: np.ndarray, test: np.ndarray):
    row = []
    for label in ("module", "organism"):
        mask = test & (labels == label)
        row.append(called[mask].mean())
        for lo, hi in BANDS:
            band = mask & (distance >= lo) & (distance < hi)
            row.append(called[band].mean())
    return row


def main() -> int:
    # From where the organism's lens is (the head module's top, `lens_height`): the width
    # test reads depth from that height, and from a lower lens a far module rises above
    # the horizon and reads too wide.
    camera = CameraSpec()
    views = _views(camera)
    x = np.array(views["features"])
    labels = np.array(views["label"])
    distance = np.array(views["distance"])
    ruled_out = np.array(views["ruled_out"])
    order = np.random.default_rng(SEED).permutation(len(labels))
    test = np.zeros(len(labels), bool)
    test[order[: round(len(labels) * HELD_OUT)]] = True
    train = ~test
    nothing = ~x.any(axis=1)  # no region at all

    def bayes(classes: tuple[str, ...]) -> np.ndarray:
        keep = train & np.isin(labels, classes)
        model = GaussianBayes.fit(x[keep], list(labels[keep]), ridge=1e-3)
        return model.posterior(x)[:, model.classes.index("module")]

    five, six = bayes(CLASSES), bayes((*CLASSES, "organism"))
    classes = sorted(set(labels))
    network = _network_module_share(x, labels, train, classes)
    eyes = {
        "Gaussian Bayes, 5 classes (the eye today, shape alone)": five >= 0.8,
        "Gaussian Bayes, 5 classes + floor-width test (the eye today)": (five >= 0.8) & ~ruled_out,
        "Gaussian Bayes, + organism class": six >= 0.8,
        "Gaussian Bayes, + organism class + floor-width test": (six >= 0.8) & ~ruled_out,
        "network 2×64, + organism class": network >= 0.8,
        "network 2×64, + organism class + floor-width test": (network >= 0.8) & ~ruled_out,
    }
    bands = [f"{lo:g}–{min(hi, 3):g} m" for lo, hi in BANDS]
    header = ["eye", "module called module", *bands, "organism called module", *bands]
    lines = [
        "# Telling a sibling from a module in one snapshot",
        "",
        "Written by `python -m bench.sibling_eye` (generated: do not edit). "
        f"Run: {datetime.now(UTC):%Y-%m-%d %H:%M} UTC, revision {git_revision()}, "
        + ", ".join(f"{k} {v}" for k, v in environment().items()),
        "",
        f"{VIEWS_PER_CLASS} views a class (module, box, sphere, pole, nothing, organism of 2–6 "
        f"modules), {HELD_OUT:.0%} held out; a module is called when P(module) ≥ 0.8. "
        "Shares of the held-out views.",
        "",
        "| " + " | ".join(header) + " |",
        "|" + "---|" * len(header),
    ]
    for name, called in eyes.items():
        shares = _shares(called & ~nothing, labels, distance, test)
        lines.append(f"| {name} | " + " | ".join(f"{v:.1%}" for v in shares) + " |")
    (HERE / "SIBLING_EYE.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
