"""The analytic jaw-fit grasp scorer and grasp maps (issue 3 groundwork)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pushgraspthrow.grasping.analytic import JawFitScorer, _runs
from pushgraspthrow.grasping.maps import POLICY_MAP_SIZE, target_quality
from pushgraspthrow.perception.camera import RayCastCamera
from pushgraspthrow.perception.heightmap import HeightmapBuilder
from pushgraspthrow.perception.target import detect_target
from pushgraspthrow.scenes import sample_cubic
from pushgraspthrow.sim.cell import WorkCell
from pushgraspthrow.sim.layout import WORKSPACE
from pushgraspthrow.sim.primitives import Primitives
from pushgraspthrow.sim.scenario import TARGET_RGBA, ObjectSpec, Scenario


def _heightmap(scenario: Scenario):
    cell = WorkCell(scenario)
    frame = RayCastCamera(cell.model, "topdown").render(cell.data)
    return HeightmapBuilder(frame.intrinsics).build(frame)


def test_runs_along_rows() -> None:
    occ = np.array([[0, 1, 1, 0, 0, 0, 1, 1, 1, 0, 0, 0]], bool)
    start, end, before, after = _runs(occ)
    assert (start[0, 1], end[0, 1], before[0, 1], after[0, 1]) == (1, 2, 1, 3)
    assert (start[0, 7], end[0, 7], before[0, 7], after[0, 7]) == (6, 8, 3, 3)


@pytest.mark.parametrize("yaw", [0.0, 0.5, 2.5])
def test_thin_box_is_grasped_at_its_centre_across_its_short_side(yaw: float) -> None:
    box = ObjectSpec(
        name="target",
        shape="box",
        size=(0.01, 0.04, 0.02),
        mass=0.05,
        friction=0.7,
        rgba=TARGET_RGBA,
        pos=(0.45, 0.0, 0.02),
        quat=(math.cos(yaw / 2), 0, 0, math.sin(yaw / 2)),
    )
    grasp = JawFitScorer()(_heightmap(Scenario(objects=[box], target="target"))).best()
    assert grasp is not None and grasp.quality > 0.9
    assert math.hypot(grasp.x - 0.45, grasp.y) < 0.012
    off = abs((grasp.angle - yaw + math.pi / 2) % math.pi - math.pi / 2)
    assert off < math.radians(25)  # within about one angle bin of the short axis
    assert 0.04 <= grasp.width <= 0.08


@pytest.mark.parametrize("seed", range(6))
def test_boxed_in_target_is_not_graspable(seed: int) -> None:
    hm = _heightmap(sample_cubic(np.random.default_rng(seed), n_distractors=1))
    target = detect_target(hm)
    maps = JawFitScorer()(hm, target.mask)
    assert target_quality(maps, target.mask) < 0.7  # below the paper's grasp threshold: push first
    assert maps.best() is not None  # the free cube stays graspable
    assert maps.policy_map().shape == (POLICY_MAP_SIZE, POLICY_MAP_SIZE)


@pytest.mark.parametrize("xy", [(0.62, 0.0), (0.28, 0.05), (0.45, -0.165), (0.57, 0.12)])
def test_fingers_stay_off_the_walls(xy: tuple[float, float]) -> None:
    """A box near a wall (or in a corner) is grasped with both fingers inside the workspace."""
    box = ObjectSpec(
        name="target",
        shape="box",
        size=(0.022, 0.03, 0.03),
        mass=0.05,
        friction=0.7,
        rgba=TARGET_RGBA,
        pos=(*xy, 0.03),
        quat=(math.cos(0.3), 0, 0, math.sin(0.3)),
    )
    scorer = JawFitScorer()
    grasp = scorer(_heightmap(Scenario(objects=[box], target="target"))).best()
    assert grasp is not None
    reach = grasp.width / 2 + scorer.finger_space - scorer.jaw_margin  # jaw centre to a finger's outer face
    ends = np.array([grasp.x, grasp.y]) + np.outer([-1, 1], [math.cos(grasp.angle), math.sin(grasp.angle)]) * reach
    x0, x1, y0, y1 = WORKSPACE
    assert (ends[:, 0] > x0).all() and (ends[:, 0] < x1).all() and (ends[:, 1] > y0).all() and (ends[:, 1] < y1).all()
    assert (
        Primitives(WorkCell(Scenario(objects=[box], target="target")))
        .grasp(grasp.x, grasp.y, grasp.angle, grasp.width)
        .ok
    )
