"""Push baselines for Task 1, working from perception only.

``random``: a uniformly random action. ``heuristic``: the hand-written singulation rule of
:mod:`pushgraspthrow.pushing.singulation` (push the neighbour that blocks the least-blocked jaw
axis sideways, out of the jaws' corridor).
"""

from __future__ import annotations

import numpy as np

from pushgraspthrow.envs.push_grasp import PushGraspEnv
from pushgraspthrow.errors import ConfigError


class RandomPush:
    """Uniformly random actions, drawn from the env's generator (so a seeded reset fixes them)."""

    def __init__(self, env: PushGraspEnv) -> None:
        self.env = env

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        space = self.env.action_space
        return self.env.np_random.uniform(space.low, space.high).astype(np.float32)


class HeuristicPush:
    """The singulation rule as an ``obs -> action`` policy: the action for the push the env's rule
    proposed at its last look (``View.proposal``, so it works with every state configuration). It
    needs ``action="residual"``, where the env makes that proposal and whose zero action is exactly
    it: the other action configurations cannot ask for its drags."""

    def __init__(self, env: PushGraspEnv) -> None:
        if env.action_kind != "residual":
            raise ConfigError(
                f"the heuristic push policy acts through action='residual', got action={env.action_kind!r}"
            )
        self.env = env

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        return self.env.action_from_push(self.env.view.proposal)  # the rule's push, made when the env looked
