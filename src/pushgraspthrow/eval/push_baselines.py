"""Push baselines for Task 1, working from perception only.

``random``: a uniformly random action. ``heuristic``: the hand-written singulation rule of
:mod:`pushgraspthrow.envs.singulation` (push the neighbour that blocks the least-blocked jaw
axis sideways, out of the jaws' corridor).
"""

from __future__ import annotations

import numpy as np

from pushgraspthrow.envs.push_grasp import PushGraspEnv
from pushgraspthrow.envs.singulation import heuristic_push


class RandomPush:
    """Uniformly random actions, drawn from the env's generator (so a seeded reset fixes them)."""

    def __init__(self, env: PushGraspEnv) -> None:
        self.env = env

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        space = self.env.action_space
        return self.env.np_random.uniform(space.low, space.high).astype(np.float32)


class HeuristicPush:
    """The singulation rule as an ``obs -> action`` policy that reads the env's current view (so it
    works with every state and action configuration)."""

    def __init__(self, env: PushGraspEnv) -> None:
        self.env = env

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        return self.env.action_from_push(heuristic_push(self.env.view))
