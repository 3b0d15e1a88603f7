"""Push, grasp (lift-and-shake), place and throw behave physically and report structured results."""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import make_skills

from pushgraspthrow.errors import ActionError
from pushgraspthrow.sim.cell import HOME_Q
from pushgraspthrow.sim.primitives import Failure, Primitives
from pushgraspthrow.sim.scenario import BasketSpec, single_object

FAR_BASKET = BasketSpec(pos=(1.3, 0.0))


@pytest.mark.parametrize(
    ("shape", "size"),
    [("box", (0.025, 0.025, 0.025)), ("cylinder", (0.02, 0.06))],  # 5 cm cube; 4 cm x 12 cm cylinder
)
def test_lift_and_shake_holds(shape: str, size: tuple[float, ...]) -> None:
    skills = make_skills(single_object(shape, size))
    result = skills.grasp(0.45, 0.0, 0.4, 0.1)
    assert result.ok, result
    assert result.info["held"] == "target"
    assert skills.cell.held_object() == 0
    assert skills.cell.object_pos(0)[2] > 0.15  # still up after the shake


def test_grasp_on_empty_table_reports_nothing_grasped() -> None:
    skills = make_skills(single_object(xy=(0.3, 0.15)))
    result = skills.grasp(0.55, -0.1, 0.0, 0.1)
    assert not result.ok and result.reason is Failure.NOTHING_GRASPED


def test_grasp_approach_stops_on_landing_on_an_object() -> None:
    """Jaws opened too narrow for the cube come down on its top: the guarded descent stops."""
    skills = make_skills(single_object())
    before = skills.cell.object_pos(0)
    result = skills.grasp(0.45, 0.0, 0.0, 0.035)
    assert not result.ok and result.reason is Failure.BLOCKED
    assert np.linalg.norm(skills.cell.object_pos(0) - before) < 0.005  # not bulldozed


def test_blocked_push_still_returns_home_out_of_the_cameras_view() -> None:
    """A push that lands on an object stops, and the arm still goes home: the next look must not
    see the arm over the workspace (it once stayed there and hid the target)."""
    skills = make_skills(single_object(xy=(0.45, 0.0)))
    result = skills.push([0.45, 0.0, 0.025], 0.0, 0.1)  # comes down on the cube's top
    assert not result.ok and result.reason is Failure.BLOCKED
    assert np.abs(skills.cell.arm_q() - HOME_Q).max() < 0.02


@pytest.mark.parametrize("direction", [0.0, math.pi / 2, -3 * math.pi / 4])
def test_push_moves_a_free_cube_by_the_commanded_length_and_direction(direction: float) -> None:
    skills = make_skills(single_object(xy=(0.45, 0.0)))
    d = np.array([math.cos(direction), math.sin(direction)])
    lead = 0.025 + 0.028 + 0.01  # cube half size + jaw reach ahead of the TCP + 1 cm free travel
    start = np.array([0.45, 0.0]) - d * lead
    before = skills.cell.object_pos(0)
    result = skills.push([start[0], start[1], 0.025], direction, 0.1)
    assert result.ok, result
    moved = skills.cell.object_pos(0)[:2] - before[:2]
    assert np.linalg.norm(moved) == pytest.approx(0.1 - 0.01, abs=0.015)
    heading = math.atan2(moved[1], moved[0])
    assert abs((heading - direction + math.pi) % (2 * math.pi) - math.pi) < math.radians(10)


def test_push_clips_out_of_range_values_and_rejects_nan(cube_skills: Primitives) -> None:
    result = cube_skills.push([0.3, -0.1, -1.0], 0.0, 0.05)  # below the table: clipped to the lowest height
    assert result.ok and result.info["clipped"] == ["z"]
    with pytest.raises(ActionError, match="direction"):
        cube_skills.push([0.3, 0.0, 0.03], float("nan"), 0.1)
    with pytest.raises(ActionError, match="point_xyz"):
        cube_skills.push([0.3, 0.0], 0.0, 0.1)


def test_push_out_of_reach_is_reported_not_raised(cube_skills: Primitives) -> None:
    result = cube_skills.push([1.5, 0.0, 0.03], 0.0, 0.1)
    assert not result.ok and result.reason is Failure.UNREACHABLE


def test_place_puts_the_object_in_a_reachable_basket(cube_skills: Primitives) -> None:
    assert cube_skills.grasp(0.45, 0.0, 0.0, 0.1).ok
    result = cube_skills.place()
    assert result.ok, result
    assert cube_skills.cell.scenario.basket.contains(np.array(result.info["rest_pos"]))


def test_place_and_throw_need_a_held_object(cube_skills: Primitives) -> None:
    assert cube_skills.place().reason is Failure.NOTHING_HELD
    assert cube_skills.throw(-3.0, -1.2, 1.2, 0.6).reason is Failure.NOTHING_HELD


@pytest.fixture(scope="module")
def throw_ready() -> tuple[Primitives, object]:
    """A cube held at the throwing pose aimed at a far basket, and the snapshot of that state."""
    skills = make_skills(single_object(basket=FAR_BASKET))
    assert skills.grasp(0.45, 0.0, 0.0, 0.1).ok
    cell = skills.cell
    start = skills.throw_configuration(-3.0, FAR_BASKET)
    skills.move_joints(start, speed_fraction=0.6, settle=0.2)
    return skills, cell.snapshot()


def _throw(ready, tau: float, t_r: float, latency: float = 0.0):
    skills, snap = ready
    skills.cell.restore(snap)
    return skills.throw(-3.0, -1.2, tau, t_r, latency=latency)


def test_faster_shoulder_swings_throw_farther(throw_ready) -> None:
    distances = [np.hypot(*_throw(throw_ready, tau, tau / 2).info["landing_pos"][:2]) for tau in (1.5, 1.3, 1.15)]
    assert distances[0] < distances[1] < distances[2]
    assert distances[2] > 1.0  # beyond the arm's 0.85 m reach


def test_throw_is_deterministic_and_reports_landing(throw_ready) -> None:
    a, b = _throw(throw_ready, 1.3, 0.65), _throw(throw_ready, 1.3, 0.65)
    assert a.info == b.info
    assert a.ok == a.info["in_basket"]
    assert a.info["error"] == pytest.approx(np.hypot(a.info["rest_pos"][0] - 1.3, a.info["rest_pos"][1]))


def test_release_latency_delays_the_release(throw_ready) -> None:
    early, late = _throw(throw_ready, 1.3, 0.6), _throw(throw_ready, 1.3, 0.6, latency=0.08)
    assert late.info["release_time"] >= early.info["release_time"] + 0.07


@pytest.mark.parametrize(
    ("args", "match"),
    [((-3.0, -1.2, 0.5, 0.2), "exceeds 180 deg/s"), ((-3.0, -1.2, 1.2, 1.3), "t_r"), ((-3.0, -1.2, 3.0, 0.5), "tau")],
)
def test_infeasible_throws_are_rejected_before_moving(throw_ready, args, match: str) -> None:
    skills, snap = throw_ready
    skills.cell.restore(snap)
    q = skills.cell.arm_q()
    result = skills.throw(*args)
    assert result.reason is Failure.INFEASIBLE and match in result.message
    np.testing.assert_array_equal(skills.cell.arm_q(), q)


def test_throw_rejects_nan(throw_ready) -> None:
    with pytest.raises(ActionError, match="tau"):
        throw_ready[0].throw(-3.0, -1.2, float("nan"), 0.5)


def test_release_at_the_start_of_the_swing(throw_ready) -> None:
    result = _throw(throw_ready, 1.3, 0.0)  # t_r = 0 and no latency: the jaws open at once
    assert result.info["release_time"] < 0.1
    assert throw_ready[0].cell.held_object() is None


def test_a_push_stopped_at_a_wall_lifts_clear_before_going_home(cube_skills: Primitives, monkeypatch) -> None:
    """The stopped jaws still touch the wall; the lift must not stop on that contact, or the way
    home starts at table height and sweeps through the scene."""
    heights = []
    go_home = cube_skills.go_home
    monkeypatch.setattr(
        cube_skills, "go_home", lambda: (heights.append(cube_skills.cell.tcp_pose()[0][2]), go_home())[1]
    )
    result = cube_skills.push([0.56, 0.1, 0.025], 0.0, 0.15)  # into the far wall (x = 0.65)
    assert result.reason is Failure.COLLISION
    assert heights and heights[0] > cube_skills.cfg.min_travel_height - 0.01


def test_a_drag_pulls_a_cube_off_the_wall_by_its_top() -> None:
    """A cube 3 mm from the far wall (x = 0.65): no finger fits behind it, but the closed jaws
    pressed on its top (behind its centre) pull it straight back, upright."""
    skills = make_skills(single_object(xy=(0.622, 0.0)))
    before = skills.cell.object_pos(0)
    result = skills.drag(0.637, 0.0, math.pi, 0.08)
    assert result.ok, result
    moved = skills.cell.object_pos(0) - before
    assert -0.08 < moved[0] < -0.05 and abs(moved[1]) < 0.01  # 2-3 cm of slip at most
    assert abs(skills.cell.object_pos(0)[2] - before[2]) < 0.003  # not tipped over
    assert np.abs(skills.cell.arm_q() - HOME_Q).max() < 0.02


def test_a_drag_over_bare_table_reports_nothing_touched_and_rejects_nan(cube_skills: Primitives) -> None:
    result = cube_skills.drag(0.55, -0.12, 0.0, 0.05)
    assert not result.ok and result.reason is Failure.NOTHING_TOUCHED
    with pytest.raises(ActionError, match="drag direction"):
        cube_skills.drag(0.45, 0.0, float("nan"), 0.05)
