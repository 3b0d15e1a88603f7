"""Push policies for Task 1: each maps an observation (and, for a baseline that needs it, the env's
read-only view of its last look, ``env.view``) to an action.

``sac`` / ``ddpg``: SB3 models (shipped as ``policies/push_<algo>.zip``, learned from scratch in the paper's
MDP, with the env configuration they were trained in, or given files); ``qmap``: the learned push-value map
(:mod:`pushgraspthrow.rl.qmap`, a DQN over dense candidate pushes, learned from scratch, acting through
``action="candidates"``); ``random``: a uniformly random
action; ``heuristic``: the hand-written singulation rule of :mod:`pushgraspthrow.pushing.singulation` (push
the neighbour that blocks the least-blocked jaw axis sideways, out of the jaws' corridor), acting through
the residual action.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from pushgraspthrow.errors import ConfigError
from pushgraspthrow.pushing.view import PARTLY_HIDDEN
from pushgraspthrow.weights import Policy, as_policy, load_sb3, shipped_path

if TYPE_CHECKING:
    from pushgraspthrow.envs.push_grasp import PushGraspEnv

LEARNED = ("sac", "ddpg", "qmap")
POLICIES = (*LEARNED, "random", "heuristic")
#: Where a policy trained in a residual configuration (none is shipped) corrects the rule: ``visible``,
#: only while the target is fully visible and the rule proposes a straight push (elsewhere the zero
#: correction, i.e. the rule's own push or drag: a drag out is the one the rule checked on its
#: prediction, and the cubic-trained residuals learned on fully visible cubic targets before the rule
#: dragged; every residual result in RESULTS.md is measured in this scope), or ``all``, everywhere.
RESIDUAL_SCOPES = ("visible", "all")


class VisibleTargetResidual:
    """A residual push policy whose correction applies only to the rule's straight pushes while the
    target is fully visible (seen >= ``pushing.view.PARTLY_HIDDEN`` of its top); on a covered or
    hidden target, and to a drag, it returns the zero correction, so the rule's move is made as it
    stands."""

    def __init__(self, policy: Policy, env: PushGraspEnv) -> None:
        self.policy, self.env, self.fully_visible = policy, env, PARTLY_HIDDEN

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        target, proposal = self.env.view.target, self.env.view.proposal
        if target.visible and target.visibility >= self.fully_visible and not proposal.drag:
            return self.policy(obs)
        return np.zeros(self.env.action_space.shape, np.float32)


def check_residual_scope(residual_scope: str) -> None:
    """Raise a ConfigError unless ``residual_scope`` is one of ``RESIDUAL_SCOPES``."""
    if residual_scope not in RESIDUAL_SCOPES:
        raise ConfigError(f"residual scope: expected one of {RESIDUAL_SCOPES}, got {residual_scope!r}")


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


def make_push_policy(
    name: str, env: PushGraspEnv, policy_file: str | Path | None = None, residual_scope: str = "visible"
) -> Policy:
    """The ``obs -> action`` callable for a push policy name (``random`` draws from the env's
    generator); a learned policy in the residual action corrects the rule within ``residual_scope``."""
    if name == "random":
        return RandomPush(env)
    if name == "heuristic":
        return HeuristicPush(env)
    check_residual_scope(residual_scope)
    if name in LEARNED:
        policy = as_policy(load_sb3(policy_file or shipped_path("push", name), name, env))
        if env.action_kind == "residual" and residual_scope == "visible":
            return VisibleTargetResidual(policy, env)
        return policy
    raise ConfigError(f"push policy: expected one of {POLICIES}, got {name!r}")
