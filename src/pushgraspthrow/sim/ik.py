"""Inverse kinematics of the tool centre point by damped least squares on a scratch MjData.

The solver never touches the simulation's own state: it runs forward kinematics on a private
``MjData`` of the same model. Restarts draw from the solver's own seeded generator, so results
are deterministic.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np


@dataclass
class IKResult:
    """Joint solution and its residual errors (position [m], orientation [rad])."""

    q: np.ndarray
    ok: bool
    pos_error: float
    rot_error: float


def top_down_rotation(yaw: float) -> np.ndarray:
    """Tool rotation pointing straight down with the jaws closing along world (cos yaw, sin yaw, 0)."""
    c, s = np.cos(yaw), np.sin(yaw)
    return np.array([[c, s, 0.0], [s, -c, 0.0], [0.0, 0.0, -1.0]])


class IKSolver:
    """Damped-least-squares IK for one site over a set of hinge joints.

    Args:
        model: the compiled model.
        site: id of the controlled site (the TCP).
        qpos_adr, dof_adr: qpos and dof addresses of the controlled joints.
        joint_range: (n, 2) joint limits [rad].
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        site: int,
        qpos_adr: np.ndarray,
        dof_adr: np.ndarray,
        joint_range: np.ndarray,
        seed: int = 0,
    ) -> None:
        self.model, self.site = model, site
        self.qpos_adr, self.dof_adr, self.range = qpos_adr, dof_adr, joint_range
        self.data = mujoco.MjData(model)
        self._jacp = np.zeros((3, model.nv))
        self._jacr = np.zeros((3, model.nv))
        self._rng = np.random.default_rng(seed)

    def forward(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Site position and rotation matrix at joint configuration ``q``."""
        self.data.qpos[self.qpos_adr] = q
        mujoco.mj_kinematics(self.model, self.data)
        return self.data.site_xpos[self.site].copy(), self.data.site_xmat[self.site].reshape(3, 3).copy()

    def _errors(self, q: np.ndarray, pos: np.ndarray, rot: np.ndarray) -> np.ndarray:
        p, r = self.forward(q)
        # orientation error as a rotation vector in the world frame: log(rot * r^T)
        er = rot @ r.T
        angle = np.arccos(np.clip((np.trace(er) - 1) / 2, -1.0, 1.0))
        axis = np.array([er[2, 1] - er[1, 2], er[0, 2] - er[2, 0], er[1, 0] - er[0, 1]])
        n = np.linalg.norm(axis)
        if n < 1e-9:
            rotvec = np.zeros(3) if angle < 1e-6 else _axis_of_half_turn(er) * angle
        else:
            rotvec = axis / n * angle
        return np.concatenate([pos - p, rotvec])

    def solve(
        self,
        pos: np.ndarray,
        rot: np.ndarray,
        q_seed: np.ndarray,
        *,
        pos_tol: float = 2e-4,
        rot_tol: float = 2e-3,
        max_iters: int = 150,
        restarts: int = 12,
    ) -> IKResult:
        """Joint configuration placing the site at ``pos`` with rotation ``rot``, near ``q_seed``."""
        best = None
        for attempt in range(restarts + 1):
            q0 = q_seed if attempt == 0 else self._random_seed(q_seed, attempt)
            res = self._solve_from(np.array(q0, dtype=float), pos, rot, pos_tol, rot_tol, max_iters)
            if res.ok:
                return res
            if best is None or res.pos_error + 0.1 * res.rot_error < best.pos_error + 0.1 * best.rot_error:
                best = res
        return best

    def _random_seed(self, q_seed: np.ndarray, attempt: int) -> np.ndarray:
        # first near the seed (keeps the arm's branch), then anywhere within +-pi of it
        spread = 0.4 * attempt if attempt <= 2 else np.pi
        q = q_seed + self._rng.uniform(-spread, spread, size=len(q_seed))
        return np.clip(q, self.range[:, 0], self.range[:, 1])

    def _solve_from(
        self, q: np.ndarray, pos: np.ndarray, rot: np.ndarray, pos_tol: float, rot_tol: float, max_iters: int
    ) -> IKResult:
        damping = 1e-3
        for _ in range(max_iters):
            e = self._errors(q, pos, rot)
            if np.linalg.norm(e[:3]) < pos_tol and np.linalg.norm(e[3:]) < rot_tol:
                break
            mujoco.mj_comPos(self.model, self.data)
            mujoco.mj_jacSite(self.model, self.data, self._jacp, self._jacr, self.site)
            jac = np.vstack([self._jacp[:, self.dof_adr], self._jacr[:, self.dof_adr]])
            dq = jac.T @ np.linalg.solve(jac @ jac.T + damping * np.eye(6), e)
            step = np.linalg.norm(dq)
            if step > 0.5:  # trust region: keeps the iteration on the seed's branch
                dq *= 0.5 / step
            q = np.clip(q + dq, self.range[:, 0], self.range[:, 1])
        e = self._errors(q, pos, rot)
        pe, re = float(np.linalg.norm(e[:3])), float(np.linalg.norm(e[3:]))
        return IKResult(q=q, ok=pe < pos_tol and re < rot_tol, pos_error=pe, rot_error=re)


def _axis_of_half_turn(r: np.ndarray) -> np.ndarray:
    # For a rotation by pi, R = 2 a a^T - I: the axis is the column of R + I with the largest norm.
    b = r + np.eye(3)
    col = b[:, int(np.argmax(np.linalg.norm(b, axis=0)))]
    return col / np.linalg.norm(col)
