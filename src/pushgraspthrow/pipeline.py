"""The whole system on one scene: look, push until the target is graspable, grasp, then place
the object in a reachable basket or throw it into one beyond reach.

One episode of :class:`~pushgraspthrow.envs.push_grasp_throw.PushGraspThrowEnv` (Task 3; its
perception, grasp network and push-or-grasp rule are those of Task 1's PushGrasp-v0, and its
throw a :class:`~pushgraspthrow.throwing.controller.ThrowController`), logged decision by
decision. The push policy is any ``obs -> action`` callable (a learned SB3 policy via
:func:`~pushgraspthrow.weights.as_policy`, or a baseline).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from pushgraspthrow.envs.push_grasp_throw import PushGraspThrowEnv
from pushgraspthrow.sim.cell import WorkCell
from pushgraspthrow.sim.primitives import PrimitiveResult
from pushgraspthrow.sim.scenario import Scenario
from pushgraspthrow.weights import Policy


@dataclass
class PushRecord:
    """One push decision: what the robot saw and did (qualities: the target's grasp quality that the
    grasp decision reads, ``View.quality``, before and after the push)."""

    quality_before: float
    point: np.ndarray
    direction: float
    length: float
    result: PrimitiveResult
    quality_after: float
    drag: bool = False  #: a drag (pressed on an object's top) rather than a push


@dataclass
class PipelineLog:
    """What happened on one scene."""

    pushes: list[PushRecord] = field(default_factory=list)
    grasp_quality: float = 0.0  #: the target's grasp quality when the robot decided to grasp
    grasp: PrimitiveResult | None = None
    delivery: PrimitiveResult | None = None  #: the place, or the throw for a basket beyond reach
    failure: str | None = None  #: target_out_of_workspace, inaccurate_grasp, push_budget_exhausted, throw_miss
    latency: float = 0.0  #: the gripper-release latency of the throw [s]

    @property
    def success(self) -> bool:
        return self.delivery is not None and self.delivery.ok


def run_pipeline(
    env: PushGraspThrowEnv,
    scenario: Scenario,
    push_policy: Policy,
    seed: int | None = None,
    on_start: Callable[[WorkCell], Any] | None = None,
) -> PipelineLog:
    """Singulate, grasp and deliver the target of ``scenario`` (see the module docstring).

    ``seed`` seeds the episode (the release latency); ``on_start`` is called with the freshly
    built cell (e.g. to attach a video recorder)."""
    obs, _ = env.reset(seed=seed, options={"scenario": scenario})
    if on_start is not None:
        on_start(env.cell)
    log = PipelineLog(latency=env.latency)
    done, info = False, {}
    while not done:
        before = env.view.quality
        obs, _, terminated, truncated, info = env.step(push_policy(obs))
        done = terminated or truncated
        if info.get("push") is not None:
            push = env.executed  # what the env executed (clipped action)
            log.pushes.append(
                PushRecord(
                    before,
                    np.asarray(push.start, float),
                    float(push.direction),
                    float(push.length),
                    info["push"],
                    env.view.quality,  # the look after the push (the env grasps from it if it may)
                    push.drag,
                )
            )
        if info.get("grasp") is not None:
            log.grasp_quality = env.view.quality  # the look the grasp was decided on
            log.grasp = info["grasp"]
    log.delivery, log.failure = info.get("delivery"), info.get("failure")
    return log
