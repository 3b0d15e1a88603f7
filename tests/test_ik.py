"""Inverse kinematics reaches random reachable poses within 1 mm and 1 degree."""

from __future__ import annotations

import numpy as np

from pushgraspthrow.sim.cell import HOME_Q, WorkCell
from pushgraspthrow.sim.ik import IKSolver, top_down_rotation


def _solver() -> IKSolver:
    cell = WorkCell(None)
    return IKSolver(cell.model, cell.tcp_site, cell.arm_qpos_adr, cell.arm_dof_adr, cell.arm_range)


def _check(ik: IKSolver, pos: np.ndarray, rot: np.ndarray, seed: np.ndarray) -> None:
    res = ik.solve(pos, rot, seed)
    p, r = ik.forward(res.q)  # judge the solution by its own forward kinematics
    assert res.ok
    assert np.linalg.norm(p - pos) < 1e-3
    angle = np.degrees(np.arccos(np.clip((np.trace(rot @ r.T) - 1) / 2, -1, 1)))
    assert angle < 1.0
    assert np.all(res.q >= ik.range[:, 0]) and np.all(res.q <= ik.range[:, 1])


def test_ik_reaches_random_reachable_poses() -> None:
    ik = _solver()
    rng = np.random.default_rng(7)
    checked = 0
    while checked < 60:
        q = rng.uniform([-np.pi, -np.pi, -2.8, -np.pi, -np.pi, -np.pi], [np.pi, 0, 2.8, np.pi, np.pi, np.pi])
        pos, rot = ik.forward(q)
        if pos[2] < 0.05:  # below the table is not reachable in the cell
            continue
        _check(ik, pos, rot, HOME_Q)
        checked += 1


def test_ik_reaches_top_down_grasps_over_the_workspace() -> None:
    ik = _solver()
    rng = np.random.default_rng(8)
    for _ in range(30):
        pos = np.array([rng.uniform(0.25, 0.65), rng.uniform(-0.2, 0.2), rng.uniform(0.025, 0.3)])
        _check(ik, pos, top_down_rotation(rng.uniform(-np.pi, np.pi)), HOME_Q)


def test_ik_is_deterministic() -> None:
    a, b = _solver(), _solver()
    pos, rot = np.array([0.3, 0.4, 0.5]), top_down_rotation(1.0)
    np.testing.assert_array_equal(a.solve(pos, rot, HOME_Q).q, b.solve(pos, rot, HOME_Q).q)
