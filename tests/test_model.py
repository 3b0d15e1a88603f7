"""The cell compiles, steps stably, and the robot model matches the UR5e's published data."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from pushgraspthrow.errors import ConfigError
from pushgraspthrow.scenes import sample_cubic
from pushgraspthrow.sim.cell import ARM, GRIPPER, MAX_OPENING, CellConfig, WorkCell
from pushgraspthrow.sim.layout import FLOOR_Z, TABLE, TABLE_THICKNESS, WALL_HEIGHT, WALL_THICKNESS, WORKSPACE
from pushgraspthrow.sim.scenario import sample_basket

DH_D = [0.1625, 0, 0, 0.1333, 0.0997, 0.0996]
DH_A = [0, -0.425, -0.3922, 0, 0, 0]
DH_ALPHA = [np.pi / 2, 0, 0, np.pi / 2, -np.pi / 2, 0]


def dh_flange(q: np.ndarray) -> np.ndarray:
    """Flange pose from the UR5e DH table, with the base turned by 180 deg about z."""
    t = np.diag([-1.0, -1.0, 1.0, 1.0])
    for qi, d, a, alpha in zip(q, DH_D, DH_A, DH_ALPHA):
        ct, st, ca, sa = np.cos(qi), np.sin(qi), np.cos(alpha), np.sin(alpha)
        t = t @ np.array(
            [[ct, -st * ca, st * sa, a * ct], [st, ct * ca, -ct * sa, a * st], [0, sa, ca, d], [0, 0, 0, 1]]
        )
    return t


@pytest.mark.parametrize("with_objects", [False, True])
def test_scene_steps_one_second_without_warnings(with_objects: bool) -> None:
    rng = np.random.default_rng(0)
    scenario = sample_cubic(rng, basket=sample_basket(rng, "near"), n_distractors=3) if with_objects else None
    cell = WorkCell(scenario)
    start = cell.object_positions()
    cell.run_for(1.0)
    assert all(cell.data.warning[i].number == 0 for i in range(len(cell.data.warning)))
    if with_objects:  # resting objects stay put
        assert np.abs(cell.object_positions() - start).max() < 0.005


def test_forward_kinematics_matches_dh_table() -> None:
    cell = WorkCell(None)
    flange = cell.model.site(ARM + "attachment_site").id
    rng = np.random.default_rng(0)
    for _ in range(20):
        q = rng.uniform(-np.pi, np.pi, 6)
        cell.data.qpos[cell.arm_qpos_adr] = q
        mujoco.mj_kinematics(cell.model, cell.data)
        expected = dh_flange(q)
        np.testing.assert_allclose(cell.data.site_xpos[flange], expected[:3, 3], atol=1e-6)
        np.testing.assert_allclose(cell.data.site_xmat[flange].reshape(3, 3), expected[:3, :3], atol=1e-6)


def test_link_masses_and_limits_match_published_values() -> None:
    m = WorkCell(None).model
    links = ["shoulder_link", "upper_arm_link", "forearm_link", "wrist_1_link", "wrist_2_link", "wrist_3_link"]
    np.testing.assert_allclose([m.body(ARM + n).mass[0] for n in links], [3.761, 8.058, 2.846, 1.37, 1.3, 0.365])
    torque = [m.jnt_actfrcrange[m.joint(ARM + n).id, 1] for n in ("shoulder_pan", "shoulder_lift", "elbow", "wrist_1")]
    assert torque == [150, 150, 150, 28]
    assert m.joint(ARM + "elbow").range.tolist() == pytest.approx([-np.pi, np.pi], abs=1e-4)


def test_workspace_constants_match_scene_walls() -> None:
    m = WorkCell(None).model
    x0, x1, y0, y1 = WORKSPACE

    def inner(name: str, axis: int, sign: int) -> float:
        g = m.geom(name)
        return float(m.body("workspace").pos[axis] + g.pos[axis] + sign * g.size[axis])

    assert inner("wall_back", 0, +1) == pytest.approx(x0)
    assert inner("wall_front", 0, -1) == pytest.approx(x1)
    assert inner("wall_right", 1, +1) == pytest.approx(y0)
    assert inner("wall_left", 1, -1) == pytest.approx(y1)
    assert 2 * m.geom("wall_back").size[2] == pytest.approx(WALL_HEIGHT)
    for wall, axis in (("wall_back", 0), ("wall_front", 0), ("wall_left", 1), ("wall_right", 1)):
        assert 2 * m.geom(wall).size[axis] == pytest.approx(WALL_THICKNESS)
    assert m.geom("floor").pos[2] == pytest.approx(FLOOR_Z)
    table = m.geom("table")
    assert (table.pos[0] - table.size[0], table.pos[0] + table.size[0]) == pytest.approx(TABLE[:2])
    assert 2 * table.size[2] == pytest.approx(TABLE_THICKNESS)


def test_gripper_stroke_and_force_limits() -> None:
    cell = WorkCell(None)
    cell.run_for(0.2)
    assert cell.gripper_opening() == pytest.approx(MAX_OPENING, abs=1e-3)
    cell.set_gripper_opening(0.0)
    cell.run_for(1.2)  # 140 mm at 150 mm/s
    assert cell.gripper_opening() == pytest.approx(0.0, abs=2e-3)
    cell.grip_force = 125.0
    assert cell.model.actuator(GRIPPER + "gripper").forcerange.tolist() == [-125.0, 125.0]
    with pytest.raises(ConfigError, match="grip_force"):
        cell.grip_force = 200.0
    with pytest.raises(ConfigError, match="grip_force"):
        CellConfig(grip_force=5.0)


def test_settle_waits_until_a_sliding_cube_is_at_rest_and_not_at_all_when_all_is_still() -> None:
    from pushgraspthrow.sim.scenario import single_object

    cell = WorkCell(single_object(xy=(0.40, 0.0)))
    cell.run_for(0.3)
    assert cell.settle() == 0.0
    cell.data.qvel[cell.object_dof_adr[0]] = 0.3  # sliding toward +x at 30 cm/s
    assert cell.object_speeds()[0] == pytest.approx(0.3)
    waited = cell.settle()
    assert 0.0 < waited < 1.0 and cell.object_speeds().max() <= 0.01


def test_settle_gives_up_after_max_seconds_while_a_ball_still_rolls() -> None:
    from pushgraspthrow.sim.scenario import single_object

    cell = WorkCell(single_object("sphere", (0.03,), xy=(0.40, 0.0)))
    cell.data.qvel[cell.object_dof_adr[0]] = 0.3
    assert cell.settle(max_seconds=0.2) == pytest.approx(0.2)


@pytest.mark.parametrize("shape, size", [("sphere", (0.03,)), ("cylinder", (0.03, 0.04))])
def test_a_rolling_ball_or_can_comes_to_rest_on_the_table(shape: str, size: tuple[float, ...]) -> None:
    """Rolling friction (``ROLLING_FRICTION``): without it MuJoCo's ball rolls on at constant speed."""
    from pushgraspthrow.sim.scenario import single_object

    cell = WorkCell(single_object(shape, size, xy=(0.40, 0.0)))
    if shape == "cylinder":  # lying on its side, its axis along y, so that it rolls along x
        q = cell.object_qpos_adr[0]
        cell.data.qpos[q + 2], cell.data.qpos[q + 3 : q + 7] = 0.03, [np.sqrt(0.5), np.sqrt(0.5), 0.0, 0.0]
    cell.data.qvel[cell.object_dof_adr[0]] = 0.1
    start = cell.object_pos(0)
    cell.run_for(2.0)
    assert cell.object_speeds()[0] < 0.002
    assert 0.01 < cell.object_pos(0)[0] - start[0] < 0.1  # it rolled, and stopped within 10 cm
