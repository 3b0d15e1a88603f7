"""Scenario sampling is seeded and valid; scenario files round-trip; malformed files get clear errors."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from pushgraspthrow.errors import ScenarioError
from pushgraspthrow.grasping.analytic import JawFitScorer
from pushgraspthrow.grasping.maps import target_quality
from pushgraspthrow.perception.camera import RayCastCamera
from pushgraspthrow.perception.heightmap import HeightmapBuilder
from pushgraspthrow.perception.target import detect_target
from pushgraspthrow.scenes import sample_cubic
from pushgraspthrow.sim.cell import WorkCell
from pushgraspthrow.sim.layout import UR5E_REACH, in_workspace
from pushgraspthrow.sim.scenario import BasketSpec, Scenario, sample_basket


def test_same_seed_same_scenario() -> None:
    a = sample_cubic(np.random.default_rng(5), basket=sample_basket(np.random.default_rng(6), "far"))
    b = sample_cubic(np.random.default_rng(5), basket=sample_basket(np.random.default_rng(6), "far"))
    assert a.to_dict() == b.to_dict()
    assert a.to_dict() != sample_cubic(np.random.default_rng(4)).to_dict()


@pytest.mark.parametrize("seed", range(8))
def test_cubic_scenarios_start_ungraspable_and_inside_the_workspace(seed: int) -> None:
    scenario = sample_cubic(np.random.default_rng(seed))
    positions = np.array([o.pos for o in scenario.objects])
    assert all(in_workspace(p, margin=0.02) for p in positions)
    gaps = np.linalg.norm(positions[:, None, :2] - positions[None, :, :2], axis=-1) + np.eye(len(positions))
    assert gaps.min() > 0.05  # 5 cm cubes do not overlap
    cell = WorkCell(scenario)
    cell.run_for(0.3)
    camera = RayCastCamera(cell.model, "topdown")
    heightmap = HeightmapBuilder(camera.intrinsics).build(camera.render(cell.data))
    target = detect_target(heightmap)
    assert target_quality(JawFitScorer()(heightmap, target.mask), target.mask) < 0.7  # no jaw fits the target


def test_basket_placement_near_is_reachable_far_is_not() -> None:
    rng = np.random.default_rng(0)
    for _ in range(50):
        near, far = sample_basket(rng, "near"), sample_basket(rng, "far")
        assert near.reachable and near.distance < UR5E_REACH
        assert not far.reachable and far.distance > UR5E_REACH
    with pytest.raises(ScenarioError, match="reach"):
        sample_basket(rng, "medium")


def test_scenario_file_round_trip(tmp_path) -> None:
    scenario = sample_cubic(np.random.default_rng(2), basket=BasketSpec(pos=(0.2, -0.5), yaw=0.3))
    path = tmp_path / "s.json"
    scenario.save(path)
    loaded = Scenario.load(path)
    assert loaded.to_dict() == scenario.to_dict()
    assert loaded.target == "target" and loaded.basket.yaw == 0.3


def _valid() -> dict:
    return sample_cubic(np.random.default_rng(0), basket=BasketSpec(pos=(0.3, -0.5))).to_dict()


def _broken(mutate) -> dict:
    data = _valid()
    mutate(data)
    return data


@pytest.mark.parametrize(
    ("mutate", "expected"),
    [
        (lambda d: d.pop("objects"), r"objects: missing"),
        (lambda d: d.update(objects=[]), r"objects: expected a non-empty list"),
        (lambda d: d["objects"][1].update(shape="cone"), r"objects\[1\]\.shape: expected one of"),
        (lambda d: d["objects"][2].update(size=[0.02, 0.02]), r"objects\[2\]\.size: a box takes 3"),
        (lambda d: d["objects"][0].update(size=[0.02, -0.02, 0.02]), r"size: a box takes 3 half-size\(s\) in"),
        (lambda d: d["objects"][0].update(mass=-1), r"mass: expected kilograms"),
        (lambda d: d["objects"][0].update(mass="heavy"), r"objects\[0\]\.mass: expected a finite number"),
        (lambda d: d["objects"][0].update(pos=[0.4, 0.0, float("nan")]), r"objects\[0\]\.pos\[2\]: expected a finite"),
        (lambda d: d["objects"][0].pop("pos"), r"objects\[0\]\.pos: missing"),
        (lambda d: d["objects"][0].update(colour=[1, 0, 0]), r"objects\[0\]: unknown field\(s\) \['colour'\]"),
        (lambda d: d["objects"][1].update(name="target"), r"names must be unique"),
        (lambda d: d.update(target="banana"), r"target: expected the name of one of the objects"),
        (lambda d: d.update(version=7), r"version must be 1"),
        (lambda d: d["basket"].update(pos=[9.0, 0.0]), r"basket\.pos: expected \(x, y\) on the table"),
        (lambda d: d["basket"].update(height=0), r"basket\.height"),
    ],
)
def test_malformed_scenarios_name_the_field(tmp_path, mutate, expected: str) -> None:
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(_broken(mutate)))
    with pytest.raises(ScenarioError, match=expected) as info:
        Scenario.load(path)
    assert str(path) in str(info.value)


def test_unreadable_scenario_files(tmp_path) -> None:
    with pytest.raises(ScenarioError, match="no such scenario file"):
        Scenario.load(tmp_path / "missing.json")
    (tmp_path / "bad.json").write_text("{not json")
    with pytest.raises(ScenarioError, match="not valid JSON"):
        Scenario.load(tmp_path / "bad.json")
    (tmp_path / "list.json").write_text("[1, 2]")
    with pytest.raises(ScenarioError, match="expected a JSON object"):
        Scenario.load(tmp_path / "list.json")


def test_cubic_clusters_lie_anywhere_inside_the_walls_without_touching() -> None:
    from pushgraspthrow.sim.layout import WORKSPACE
    from pushgraspthrow.sim.scenario import _cubes_touch, draw_cubic

    x0, x1, y0, y1 = WORKSPACE
    wall_gaps, neighbours = [], []
    for seed in range(300):
        objects = draw_cubic(np.random.default_rng(seed), n_distractors=0).objects
        cubes = [(np.array(o.pos[:2]), 2 * math.atan2(o.quat[3], o.quat[0])) for o in objects]
        for xy, yaw in cubes:
            reach = 0.025 * (abs(math.cos(yaw)) + abs(math.sin(yaw)))
            assert x0 + reach <= xy[0] <= x1 - reach and y0 + reach <= xy[1] <= y1 - reach
        assert not any(_cubes_touch(*a, *b, clearance=0.0) for i, a in enumerate(cubes) for b in cubes[i + 1 :])
        target = cubes[0][0]
        wall_gaps.append(min(target[0] - x0, x1 - target[0], target[1] - y0, y1 - target[1]))
        neighbours.append(len(cubes) - 1)
    assert min(wall_gaps) < 0.04  # flush against a wall (the old 11 cm margin never was)
    assert max(neighbours) >= 7 and min(neighbours) <= 2  # a full ring, and a wall taking a neighbour's place


@pytest.mark.parametrize("wall", ["side", "corner"])
def test_a_cubic_target_against_a_wall_sits_square_and_flush(wall: str) -> None:
    from pushgraspthrow.sim.layout import WORKSPACE
    from pushgraspthrow.sim.scenario import CUBE_HALF, draw_cubic

    rng = np.random.default_rng(4)
    for _ in range(10):
        scenario = draw_cubic(rng, wall=wall)
        target = scenario.objects[scenario.target_index]
        x, y = target.pos[:2]
        gaps = np.array([x - WORKSPACE[0], WORKSPACE[1] - x, y - WORKSPACE[2], WORKSPACE[3] - y]) - CUBE_HALF
        assert (gaps < 0.008).sum() == (1 if wall == "side" else 2) and gaps.min() > 0.0  # flush, not through
        settled = WorkCell(scenario, robot="gripper")
        settled.run_for(0.3)
        assert all(in_workspace(p[:2]) for p in settled.object_positions())
    with pytest.raises(ScenarioError, match="wall: expected one of"):
        draw_cubic(rng, wall="ceiling")
