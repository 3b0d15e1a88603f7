"""What the throw policy sees (the paper's 10-number throw state) and the scale of its residuals."""

from __future__ import annotations

import math

import numpy as np

from pushgraspthrow.sim.scenario import BasketSpec

#: Default residual scale on (j_i, j_f, tau, t_r): rad, rad, s, s per unit action.
RESIDUAL_SCALE = (0.3, 0.3, 0.3, 0.3)
#: Bounds of the throw state (Throw-v0's observation space).
OBS_LOW = np.array([-2 * np.pi, -2 * np.pi, -3, -3, -1, 0, -6, -6, 0, 0], dtype=np.float32)
OBS_HIGH = np.array([2 * np.pi, 2 * np.pi, 3, 3, 2, 8, 6, 6, 2, 2], dtype=np.float32)


def throw_observation(params: tuple[float, float, float, float], basket: BasketSpec, obj: np.ndarray) -> np.ndarray:
    """The paper's 10-dim throw state for parameters (j_i, j_f, tau, t_r), a basket and the object."""
    j_i, j_f, tau, t_r = params
    g = np.array([basket.pos[0], basket.pos[1], 0.01])
    dx, dy = g[0] - obj[0], g[1] - obj[1]
    obs = np.array([j_i, j_f, *g, math.hypot(dx, dy), dx, dy, t_r, tau], dtype=np.float32)
    return np.clip(obs, OBS_LOW, OBS_HIGH)
