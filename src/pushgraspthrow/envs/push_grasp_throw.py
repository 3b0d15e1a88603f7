"""Task 3 of the paper: push until the target is graspable, grasp it, and throw it into a basket
beyond the arm's reach (or place it into a reachable one).

``pushgraspthrow/PushGraspThrow-v0`` is :class:`~pushgraspthrow.envs.push_grasp.PushGraspEnv`
(same observation, actions, push-or-grasp rule and configurations) whose episodes go on after a
successful grasp: the object is delivered to the scenario's basket by a
:class:`~pushgraspthrow.throwing.controller.ThrowController` (default: the shipped DDPG throw
policy learned on household objects, reading the informed state, on the shipped kernel) when the
basket is out of reach, or placed into it otherwise. The push policy is what is learned here; the
throw is part of the environment.

Starting state: like PushGrasp-v0, but the default sampler draws a cubic scene with a basket
beyond reach (1.0-1.6 m, within +-25 deg, see :func:`~pushgraspthrow.sim.scenario.sample_basket`);
a given scenario without a basket is a :class:`~pushgraspthrow.errors.ConfigError`. The
gripper-release latency of each throw is drawn uniformly from ``latency`` (default 0-50 ms, as
in Throw-v0).

Grasp: as PushGrasp-v0, but centred within ``THROW_GRASP_CORE`` (0.35) of the target's equivalent
radius of its middle by default, not PushGrasp-v0's 0.6: the paper-configuration throw policy learned
to throw a cube held at its middle, and a cube held off it flies off course (RESULTS.md, Task 3).

Arguments: PushGrasp-v0's (its defaults, but ``sampler``: the Task 3 scenes above and ``grasp_core``:
``THROW_GRASP_CORE``; ``sim`` must be ``"full"``), and

| argument | default | meaning |
|---|---|---|
| ``thrower`` | ``shipped_thrower()`` | the ``ThrowController`` that throws (kernel and throw policy) |
| ``latency`` | (0.0, 0.05) | range of the gripper's release latency [s] |

Reward and episode end: as PushGrasp-v0, except that the final reward is 1.0 only when the
object comes to rest in the basket; a grasp whose throw (or place) misses gives -0.1 and
``info["failure"] = "throw_miss"``. ``info["delivery"]`` holds the throw or place result.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from pushgraspthrow.envs.config import PushGraspConfig
from pushgraspthrow.envs.push_grasp import PushGraspEnv
from pushgraspthrow.errors import ConfigError
from pushgraspthrow.pushing.view import View
from pushgraspthrow.scenes import sample_task3
from pushgraspthrow.sim.primitives import PrimitiveConfig
from pushgraspthrow.throwing.controller import ThrowController, shipped_thrower
from pushgraspthrow.throwing.held import known_numbers, seen_extent

#: Grasps for a throw are centred closer to the target's middle than PushGrasp-v0's (docstring).
THROW_GRASP_CORE = 0.35


class PushGraspThrowEnv(PushGraspEnv):
    """Singulate, grasp and throw (see the module docstring); keyword arguments as PushGraspEnv."""

    def __init__(
        self,
        config: PushGraspConfig | str | None = None,
        *,
        thrower: ThrowController | None = None,
        latency: tuple[float, float] = (0.0, 0.05),
        **kwargs: Any,
    ) -> None:
        if not 0.0 <= latency[0] <= latency[1] <= 0.5:
            raise ConfigError(f"latency: expected 0 <= low <= high <= 0.5 s, got {latency}")
        self.thrower = thrower or shipped_thrower()
        kwargs.setdefault("sampler", sample_task3)
        kwargs.setdefault("grasp_core", THROW_GRASP_CORE)
        kwargs.setdefault("primitive_config", PrimitiveConfig(throw_pose=self.thrower.kernel.pose))
        super().__init__(config, **kwargs)
        if self.config.sim != "full":
            raise ConfigError("PushGraspThrow-v0: sim: only 'full' (the fast simulator's free gripper cannot throw)")
        self.latency_range = latency
        self.latency = 0.0

    def reset(self, *, seed: int | None = None, options: dict | None = None) -> tuple[np.ndarray, dict]:
        obs, info = super().reset(seed=seed, options=options)
        if self.cell.scenario.basket is None:
            raise ConfigError("PushGraspThrow-v0: the scenario has no basket (add a 'basket' entry)")
        self.latency = float(self.np_random.uniform(*self.latency_range))
        if self.perturbation is not None and self.perturbation.release_latency is not None:
            self.latency = self.perturbation.release_latency
        return obs, {**info, "latency": self.latency}

    def _known(self, seen: View) -> np.ndarray:
        """The informed throw state's measurements: the target's footprint and height in the heightmap the
        grasp was planned on, where the grasp lands on it, and the jaw opening now that it is held."""
        extent = seen_extent(seen.heightmap, seen.target.mask)
        return known_numbers(extent, seen.grasp, self.cell.gripper_opening())

    def _grasp_step(self, push: Any = None) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        seen = self.view  # what the grasp is planned on: what the robot knows of the object it will hold
        obs, reward, terminated, truncated, info = super()._grasp_step(push)
        if not info["success"]:
            return obs, reward, terminated, truncated, info
        basket = self.cell.scenario.basket
        if basket.reachable:
            delivery = self.skills.place(basket)
        else:
            known = self._known(seen) if self.thrower.state == "informed" else None
            delivery = self.thrower.throw(self.skills, basket, latency=self.latency, known=known)
        info.update(delivery=delivery, latency=self.latency)
        if not delivery.ok:
            info.update(success=False, failure="throw_miss", reward_terms={"throw_miss": -0.1})
            return obs, -0.1, terminated, truncated, info
        return obs, reward, terminated, truncated, info
