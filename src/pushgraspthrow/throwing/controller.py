"""A learned (or any) throw policy inside the pipeline: state, residual, throw primitive."""

from __future__ import annotations

import numpy as np

from pushgraspthrow.errors import ConfigError
from pushgraspthrow.sim.primitives import PrimitiveResult, Primitives
from pushgraspthrow.sim.scenario import BasketSpec
from pushgraspthrow.throwing.held import THROW_STATES
from pushgraspthrow.throwing.kernel import ThrowKernel
from pushgraspthrow.throwing.observation import RESIDUAL_SCALE, throw_observation
from pushgraspthrow.weights import Policy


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
