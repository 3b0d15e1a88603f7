"""A learned (or any) throw policy inside the pipeline: state, residual, throw primitive."""

from __future__ import annotations

import numpy as np

from pushgraspthrow.sim.primitives import PrimitiveResult, Primitives
from pushgraspthrow.sim.scenario import BasketSpec
from pushgraspthrow.throwing.kernel import ThrowKernel
from pushgraspthrow.throwing.observation import RESIDUAL_SCALE, throw_observation
from pushgraspthrow.weights import Policy


class ThrowController:
    """Throws the held object at a basket with a residual policy on the kernel, as in Throw-v0.

    Args:
        policy: ``obs -> action`` (the Throw-v0 state and residual action).
        kernel: the kernel the policy was trained on (default: the shipped one).
        scale: residual scale (Throw-v0's default).
    """

    def __init__(
        self,
        policy: Policy,
        kernel: ThrowKernel | None = None,
        scale: tuple[float, float, float, float] = RESIDUAL_SCALE,
    ) -> None:
        self.policy, self.kernel, self.scale = policy, kernel or ThrowKernel.load(), np.asarray(scale)

    def throw(self, skills: Primitives, basket: BasketSpec, latency: float = 0.0) -> PrimitiveResult:
        """Carry the held object to the kernel's start pose, ask the policy, and throw."""
        cell, k = skills.cell, self.kernel
        held = cell.held_object()
        if held is None:
            return skills.throw(*k.params(), basket=basket)  # reports NOTHING_HELD
        skills.move_joints(skills.throw_configuration(k.j_i, basket), speed_fraction=0.6, settle=0.2)
        obs = throw_observation(tuple(k.params()), basket, cell.object_pos(held))
        params = k.apply_residual(self.policy(obs), self.scale)
        result = skills.throw(*params, latency=latency, basket=basket)
        result.info["params"] = params
        return result
