"""The grasp network: data from grasp trials, training (with resume), weights files, shipped net."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import torch

from pushgraspthrow.errors import ConfigError
from pushgraspthrow.eval.suites import task1_scenarios
from pushgraspthrow.grasping.analytic import JawFitScorer
from pushgraspthrow.grasping.dataset import SHARD_SCENES, load_shards, scene_trials, shard_path
from pushgraspthrow.grasping.maps import target_quality
from pushgraspthrow.grasping.network import GGCNN, GraspNet, shipped_weights
from pushgraspthrow.grasping.train import GraspRun, GraspTrainConfig, augment, label_maps
from pushgraspthrow.perception.camera import RayCastCamera
from pushgraspthrow.perception.heightmap import Heightmap, HeightmapBuilder
from pushgraspthrow.perception.target import TargetModel, detect_target
from pushgraspthrow.sim.cell import WorkCell
from pushgraspthrow.sim.primitives import Primitives
from pushgraspthrow.sim.scenario import TARGET_RGBA, ObjectSpec, Scenario


def _heightmap(scenario: Scenario) -> Heightmap:
    cell = WorkCell(scenario)
    frame = RayCastCamera(cell.model, "topdown").render(cell.data)
    return HeightmapBuilder(frame.intrinsics).build(frame)


def _box(yaw: float, xy: tuple[float, float] = (0.45, 0.0)) -> Scenario:
    box = ObjectSpec(
        name="target",
        shape="box",
        size=(0.012, 0.04, 0.02),
        mass=0.05,
        friction=0.7,
        rgba=TARGET_RGBA,
        pos=(*xy, 0.02),
        quat=(math.cos(yaw / 2), 0, 0, math.sin(yaw / 2)),
    )
    return Scenario(objects=[box], target="target")


def _angle_off(a: float, b: float) -> float:
    return abs((a - b + math.pi / 2) % math.pi - math.pi / 2)


@pytest.mark.parametrize("k", range(1, 8))
def test_augmentation_turns_angles_with_the_map(k: int) -> None:
    """Transforming a heightmap and the analytic angle labels with augment() gives the angles
    the scorer finds on the transformed heightmap (the geometry of rows = x, columns = y)."""
    hm = _heightmap(_box(0.4))
    maps = JawFitScorer()(hm)
    r, c = np.unravel_index(np.argmax(maps.quality), maps.quality.shape)
    label = np.zeros((1, 3, *maps.quality.shape), np.float32)
    t = 2 * float(maps.angle[r, c])
    label[0, :, r, c] = [math.cos(t), math.sin(t), 0.5]
    marker = np.zeros((1, *maps.quality.shape), np.float32)
    marker[0, r, c] = 1
    out = augment(
        {
            "angle_width": torch.from_numpy(label),
            "marker": torch.from_numpy(marker),
            "height": torch.from_numpy(hm.height[None].astype(np.float32)),
        },
        k,
    )
    r2, c2 = np.argwhere(out["marker"][0].numpy() > 0)[0]
    cos2, sin2 = out["angle_width"][0, :2, r2, c2].tolist()
    moved = Heightmap(out["height"][0].numpy(), hm.color, hm.filled, hm.grid)
    expected = JawFitScorer()(moved).angle[r2, c2]
    assert _angle_off(0.5 * math.atan2(sin2, cos2), float(expected)) < math.radians(12)


def test_scene_trials_are_deterministic_and_labelled() -> None:
    first, second = scene_trials(10_000_003), scene_trials(10_000_003)
    assert first is not None and second is not None
    np.testing.assert_array_equal(first[0], second[0])
    assert [t["success"] for t in first[1]] == [t["success"] for t in second[1]]
    assert len(first[1]) >= 10 and any(t["success"] for t in first[1]) and not all(t["success"] for t in first[1])


def _synthetic_shard(folder: Path, rng: np.random.Generator) -> None:
    """A shard of boxes with made-up trial outcomes (success on the box, failure beside it)."""
    heights = np.zeros((SHARD_SCENES, 100, 100), np.float32)
    rows = []
    for s in range(SHARD_SCENES):
        r, c = rng.integers(20, 80, size=2)
        heights[s, r - 5 : r + 5, c - 8 : c + 8] = 0.04
        rows += [(s, (r, c), 0.0, 0.08, True), (s, (r + 9, c), 1.0, 0.1, False)]
    np.savez_compressed(
        shard_path(folder, 0),
        heights=heights,
        scene=np.array([x[0] for x in rows], np.int32),
        cell=np.array([x[1] for x in rows], np.int32),
        angle=np.array([x[2] for x in rows], np.float32),
        width=np.array([x[3] for x in rows], np.float32),
        analytic=np.zeros(len(rows), np.float32),
        success=np.array([x[4] for x in rows]),
        seeds=np.arange(SHARD_SCENES),
    )


def test_labels_follow_the_trials(tmp_path: Path) -> None:
    _synthetic_shard(tmp_path, np.random.default_rng(0))
    data = load_shards(tmp_path, 1)
    labels = label_maps(data, background_weight=0.05)
    (r, c), (r2, c2) = data["cell"][0], data["cell"][1]
    assert labels["quality"][0, r, c] == 1 and labels["quality"][0, r2, c2] == 0
    assert labels["q_weight"][0, r, c] == 1 and labels["q_weight"][0, 0, 0] == 0.05
    assert labels["a_weight"][0, r, c] == 1 and labels["a_weight"][0, r2, c2] == 0
    assert labels["angle_width"][0, 0, r, c] == pytest.approx(1.0)  # cos(2 * 0)
    with pytest.raises(ConfigError, match="shards missing"):
        load_shards(tmp_path, 2)


def test_training_resumes_exactly(tmp_path: Path) -> None:
    for folder in ("straight", "resumed"):
        (tmp_path / folder / "data").mkdir(parents=True)
        _synthetic_shard(tmp_path / folder / "data", np.random.default_rng(0))
    cfg = GraspTrainConfig(scenes=SHARD_SCENES, round2_scenes=0, epochs=2, batch_size=8, width=4, workers=1)
    straight = GraspRun(cfg, tmp_path / "straight").run(progress=False)
    GraspRun(GraspTrainConfig(**{**cfg.__dict__, "epochs": 1}), tmp_path / "resumed").run(progress=False)
    resumed = GraspRun(cfg, tmp_path / "resumed").run(resume=True, progress=False)
    for a, b in zip(straight.model.state_dict().values(), resumed.model.state_dict().values()):
        torch.testing.assert_close(a, b)
    assert len(resumed.meta["final"]) and resumed.meta["final"]["epoch"] == 2
    assert (tmp_path / "resumed" / "curve_round1.json").exists() and (tmp_path / "resumed" / "graspnet.json").exists()


def test_weights_file_round_trip_and_bad_files(tmp_path: Path) -> None:
    torch.manual_seed(0)
    net = GraspNet(GGCNN(4), {"seed": 0})
    net.save(tmp_path / "w.pt")
    hm = _heightmap(_box(0.0))
    loaded = GraspNet.load(tmp_path / "w.pt")
    np.testing.assert_array_equal(net(hm).quality, loaded(hm).quality)
    assert loaded.meta == {"seed": 0}
    with pytest.raises(ConfigError, match="no such grasp network weights file"):
        GraspNet.load(tmp_path / "missing.pt")
    (tmp_path / "bad.pt").write_bytes(b"not a torch file")
    with pytest.raises(ConfigError, match=r"bad.pt: not pushgraspthrow grasp network weights \(a corrupt") as err:
        GraspNet.load(tmp_path / "bad.pt")
    assert "weights_only" not in str(err.value)  # torch's advice is not for our users
    torch.save({"something": 1}, tmp_path / "foreign.pt")
    with pytest.raises(ConfigError, match="not pushgraspthrow grasp network weights"):
        GraspNet.load(tmp_path / "foreign.pt")
    bad = Heightmap(np.full((100, 100), np.nan, np.float32), hm.color, hm.filled, hm.grid)
    with pytest.raises(ConfigError, match="NaN"):
        net(bad)
    with pytest.raises(ConfigError, match="divisible by 4"):
        net(Heightmap(np.zeros((99, 100), np.float32), hm.color, hm.filled, hm.grid))


@pytest.fixture(scope="module")
def shipped() -> GraspNet:
    return GraspNet.shipped()


def test_shipped_weights_have_provenance(shipped: GraspNet) -> None:
    assert shipped_weights().stat().st_size < 2_000_000
    for key in ("config", "git", "trials", "command"):
        assert key in shipped.meta


@pytest.mark.parametrize("yaw", [0.0, 0.7, 2.2])
def test_shipped_net_grasps_a_free_box_across_its_short_side(shipped: GraspNet, yaw: float) -> None:
    scenario = _box(yaw, (0.42, 0.05))
    grasp = shipped(_heightmap(scenario)).best()
    assert grasp is not None and grasp.quality > 0.7
    rel = np.array([grasp.x - 0.42, grasp.y - 0.05])
    along_short = rel @ np.array([math.cos(yaw), math.sin(yaw)])
    along_long = rel @ np.array([-math.sin(yaw), math.cos(yaw)])
    assert abs(along_short) < 0.008 and abs(along_long) < 0.03  # on the box, between its long faces
    assert _angle_off(grasp.angle, yaw) < math.radians(25)
    cell = WorkCell(scenario)
    assert Primitives(cell).grasp(grasp.x, grasp.y, grasp.angle, grasp.width).ok


@pytest.mark.parametrize("index", [4, 7, 8, 9])  # tight 3x3, cross, pack of six, eight neighbours
def test_shipped_net_sees_a_boxed_in_target_as_ungraspable(shipped: GraspNet, index: int) -> None:
    scenario = task1_scenarios()[index]
    hm = _heightmap(scenario)
    target = detect_target(hm, TargetModel.for_object(scenario.objects[scenario.target_index]))
    assert target.visible
    assert target_quality(shipped(hm), target.mask) < 0.7  # the paper's rule: push first
