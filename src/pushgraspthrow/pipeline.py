"""The whole system on one scene: look, push until the target is graspable, grasp, then place
the object in a reachable basket or throw it into one beyond reach.

Perception, the grasp network and the push-or-grasp rule are those of
:class:`~pushgraspthrow.envs.push_grasp.PushGraspEnv` (one piece of code for Task 1 and the
pipeline); the push policy is any ``obs -> action`` callable (a learned SB3 policy via
:func:`~pushgraspthrow.policies.as_policy`, or a baseline), the throw a
:class:`~pushgraspthrow.throwing.controller.ThrowController`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from pushgraspthrow.envs.push_grasp import PushGraspEnv
from pushgraspthrow.policies import Policy
from pushgraspthrow.sim.cell import WorkCell
from pushgraspthrow.sim.primitives import PrimitiveResult
from pushgraspthrow.sim.scenario import Scenario
from pushgraspthrow.throwing.controller import ThrowController


@dataclass
class PushRecord:
    """One push decision: what the robot saw and did."""

    quality_before: float
    point: np.ndarray
    direction: float
    length: float
    result: PrimitiveResult
    quality_after: float


@dataclass
class PipelineLog:
    """What happened on one scene."""

    pushes: list[PushRecord] = field(default_factory=list)
    grasp_quality: float = 0.0  #: the target's grasp quality when the robot decided to grasp
    grasp: PrimitiveResult | None = None
    delivery: PrimitiveResult | None = None  #: the place, or the throw for a basket beyond reach
    failure: str | None = None  #: target_out_of_workspace, inaccurate_grasp, push_budget_exhausted, throw_miss

    @property
    def success(self) -> bool:
        return self.delivery is not None and self.delivery.ok


def run_pipeline(env: PushGraspEnv, scenario: Scenario, push_policy: Policy, thrower: ThrowController | None = None,
                 latency: float = 0.0, on_start: Callable[[WorkCell], Any] | None = None) -> PipelineLog:
    """Singulate, grasp and deliver the target of ``scenario`` (see the module docstring).

    ``on_start`` is called with the freshly built cell (e.g. to attach a video recorder)."""
    obs, _ = env.reset(options={"scenario": scenario})
    if on_start is not None:
        on_start(env.cell)
    log = PipelineLog()
    done, info = False, {}
    while not done:
        before = env.view.quality
        obs, _, terminated, truncated, info = env.step(push_policy(obs))
        done = terminated or truncated
        if info.get("push") is not None:
            x, y, z, direction, length = env.last_push  # what the env executed (clipped action)
            log.pushes.append(PushRecord(before, np.array([x, y, z]), float(direction), float(length), info["push"],
                                         env.q_after))
        if info.get("grasp") is not None:
            log.grasp_quality = env.q_after if info.get("push") is not None else before
            log.grasp = info["grasp"]
    log.failure = info.get("failure")
    if not info.get("success"):
        return log
    basket = scenario.basket
    if basket is None:
        return log
    if basket.reachable or thrower is None:
        log.delivery = env.skills.place(basket)
    else:
        log.delivery = thrower.throw(env.skills, basket, latency=latency)
    if not log.delivery.ok:
        log.failure = "throw_miss"
    return log
