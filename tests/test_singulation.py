"""The singulation rule's push starts: where the closed jaws and the palm can come down."""

from __future__ import annotations

import math

import numpy as np

from pushgraspthrow.envs.singulation import PUSH_Z, _free, heuristic_push
from pushgraspthrow.grasping.maps import GraspMaps
from pushgraspthrow.perception.heightmap import Grid, Heightmap
from pushgraspthrow.perception.target import TargetDetection

X = np.array([1.0, 0.0])


def test_start_on_free_table_is_free() -> None:
    assert _free(np.array([0.45, 0.0]), X, np.empty((0, 2)), np.empty((0, 2)))


def test_start_beside_a_low_object_is_free_but_under_the_palm_of_a_tall_one_is_not() -> None:
    start = np.array([0.45, 0.0])
    nearby = np.array([[0.52, 0.0]])  # 7 cm ahead: clear of the jaws (3.8 cm), under the palm (11 cm)
    assert _free(start, X, nearby, np.empty((0, 2)))
    assert not _free(start, X, nearby, tall=nearby)


def test_start_on_an_object_or_outside_the_walls_is_not_free() -> None:
    assert not _free(np.array([0.45, 0.0]), X, np.array([[0.46, 0.005]]), np.empty((0, 2)))
    assert not _free(np.array([0.26, 0.0]), X, np.empty((0, 2)), np.empty((0, 2)))


def test_boxed_in_target_gets_a_push_from_free_table() -> None:
    """A target in a ring of cubes: the rule finds a start outside the ring (further back)."""
    grid = Grid()
    height = np.zeros(grid.shape)
    xy = grid.to_world(np.indices(grid.shape).transpose(1, 2, 0))
    centres = [(0.45 + 0.054 * i, 0.054 * j) for i in (-1, 0, 1) for j in (-1, 0, 1)]
    for cx, cy in centres:
        height[(np.abs(xy[..., 0] - cx) < 0.025) & (np.abs(xy[..., 1] - cy) < 0.025)] = 0.05
    target = (np.abs(xy[..., 0] - 0.45) < 0.025) & (np.abs(xy[..., 1]) < 0.025)
    hm = Heightmap(height, np.zeros((*grid.shape, 3), np.uint8), np.zeros(grid.shape, bool), grid)
    detection = TargetDetection(visible=True, mask=target, position=np.array([0.45, 0.0, 0.05]), visibility=1.0)
    zeros = np.zeros(grid.shape, np.float32)
    from pushgraspthrow.envs.push_grasp import View

    view = View(hm, detection, GraspMaps(zeros, zeros, zeros, grid), 0.0, np.array([0.45, 0.0, 0.05]))
    start, direction, length = heuristic_push(view)
    occupied = grid.to_world(np.argwhere(height > 0.01))
    u = np.array([math.cos(direction), math.sin(direction)])
    assert start[2] == PUSH_Z and _free(start[:2], u, occupied, np.empty((0, 2)))
    assert 0.05 < length <= 0.2
