"""A learned (or any) throw policy inside the pipeline: state, residual, throw primitive."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from pushgraspthrow.errors import ConfigError
from pushgraspthrow.sim.primitives import PrimitiveResult, Primitives
from pushgraspthrow.sim.scenario import BasketSpec
from pushgraspthrow.throwing.held import THROW_STATES
from pushgraspthrow.throwing.kernel import ThrowKernel
from pushgraspthrow.throwing.observation import RESIDUAL_SCALE, throw_observation
from pushgraspthrow.weights import Policy, as_policy, load_sb3, shipped_path


class ThrowController:
    """Throws the held object at a basket with a residual policy on the kernel, as in Throw-v0.

    Args:
        policy: ``obs -> action`` (the Throw-v0 state and residual action).
        kernel: the kernel the policy was trained on (default: the shipped one).
        scale: residual scale (Throw-v0's default).
        state: the Throw-v0 state the policy reads: ``"paper"`` (10 numbers) or ``"informed"`` (16: the
            caller passes what the robot measured of the held object, ``throwing.held.known_numbers``).
    """

    def __init__(
        self,
        policy: Policy,
        kernel: ThrowKernel | None = None,
        scale: tuple[float, float, float, float] = RESIDUAL_SCALE,
        state: str = "paper",
    ) -> None:
        if state not in THROW_STATES:
            raise ConfigError(f"throw state: expected one of {THROW_STATES}, got {state!r}")
        self.policy, self.kernel, self.scale = policy, kernel or ThrowKernel.load(), np.asarray(scale)
        self.state = state

    def throw(
        self, skills: Primitives, basket: BasketSpec, latency: float = 0.0, known: np.ndarray | None = None
    ) -> PrimitiveResult:
        """Carry the held object to the kernel's start pose, ask the policy, and throw (``known``: the
        informed state's measurements of the held object, required for it)."""
        if self.state == "informed" and known is None:
            raise ConfigError("an informed throw policy needs the measurements of the held object (known=)")
        cell, k = skills.cell, self.kernel
        held = cell.held_object()
        if held is None:
            return skills.throw(*k.params(), basket=basket)  # reports NOTHING_HELD
        skills.move_joints(skills.throw_configuration(k.j_i, basket), speed_fraction=0.6, settle=0.2)
        obs = throw_observation(tuple(k.params()), basket, cell.object_pos(held))
        if self.state == "informed":
            obs = np.r_[obs, known].astype(np.float32)
        params = k.apply_residual(self.policy(obs), self.scale)
        result = skills.throw(*params, latency=latency, basket=basket)
        result.info["params"] = params
        return result


#: The shipped weights of a learned throw policy by the Throw-v0 state it reads: the paper's 10 numbers
#: (trained on the paper's cube held at its middle) or the informed state (trained on household objects
#: held where the grasp landed; issue #39).
SHIPPED_BY_STATE = {"paper": "{algo}", "informed": "{algo}-household"}


def shipped_throw_path(algo: str, state: str = "paper") -> Path:
    """The shipped weights of learned throw policy ``algo`` for Throw-v0 state ``state``."""
    if state not in SHIPPED_BY_STATE:
        raise ConfigError(f"throw state: expected one of {tuple(SHIPPED_BY_STATE)}, got {state!r}")
    return shipped_path("throw", SHIPPED_BY_STATE[state].format(algo=algo))


#: The pipeline's throw policy: of the two learned on household objects, the one that landed more of them
#: (RESULTS.md, issue #39: DDPG 96.0%, SAC 94.0% of 500 fresh household throws; both 100% of cubes).
PIPELINE_THROW = "ddpg"


def shipped_thrower(algo: str = PIPELINE_THROW) -> ThrowController:
    """Learned throw policy ``algo`` (``sac``, ``ddpg``) with its shipped household weights, reading the
    informed state, on the shipped kernel: the pipeline's throw."""
    return ThrowController(as_policy(load_sb3(shipped_throw_path(algo, "informed"), algo)), state="informed")
