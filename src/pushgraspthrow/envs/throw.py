"""Task 2 of the paper: throw a grasped cube into a basket beyond the arm's reach.

``pushgraspthrow/Throw-v0``: one throw per episode, learned as residuals on a taught kernel.

## Arguments
``gym.make("pushgraspthrow/Throw-v0", **kwargs)``:

| argument | default | meaning |
|---|---|---|
| ``kernel`` | the shipped kernel | a ``ThrowKernel`` or the path of its JSON file |
| ``basket_distance`` | (1.0, 1.6) | range of the basket's distance from the base [m] |
| ``basket_azimuth_deg`` | (-25, 25) | range of its azimuth [deg] |
| ``latency`` | (0.0, 0.05) | range of the gripper's release latency [s], hidden from the policy |
| ``residual_scale`` | (0.3, 0.3, 0.3, 0.3) | full-scale residuals on (j_i [rad], j_f [rad], tau [s], t_r [s]) |
| ``baskets`` | None | fixed baskets, cycled (instead of the ranges) |
| ``render_mode`` | None | ``"rgb_array"``: ``render()`` draws the throw |
| ``perturbations`` | None | a ``perturb.Perturbations``: the cube's ``mass`` and ``friction``, the release ``latency`` |

## Action space
``Box(-1, 1, (4,), float32)``: residuals on the kernel's (j_i, j_f, tau, t_r), scaled by
``residual_scale`` (default 0.3 rad, 0.3 rad, 0.3 s, 0.3 s). Finite values outside [-1, 1] are
clipped (``info["action_clipped"]`` says so); NaN/inf or a wrong count raise ``ActionError``. The resulting swing is made executable: tau is clipped
to [0.3, 2] s and stretched to the fastest swing within the 180 deg/s joint limit, t_r to
[0, tau - 10 ms]; ``info["params"]`` holds what was executed.

## Observation space
``Box((10,), float32)``, the paper's state (proprio, goal, dist, time):

| index | meaning | unit |
|---|---|---|
| 0, 1 | j_i, j_f: shoulder start and end angle | rad |
| 2, 3, 4 | goal: basket centre x, y, z (z = floor top) | m |
| 5, 6, 7 | dist: distance d of the object to the goal and its x, y components (goal - object) | m |
| 8, 9 | time: t_r release time, tau swing duration | s |

At reset, proprio and time are the kernel's and dist is measured from the held cube; after the
throw they are the executed parameters and the distance of the object where it came to rest.

## Reward
1.0 if the object comes to rest inside the cylinder fitted in the basket (a bounce out is a
miss), else minus the horizontal distance from its rest point to the basket centre.

## Starting state
A 5 cm cube held at the throwing pose, aimed at the basket. The basket stands on the table at a
distance uniform in ``basket_distance`` (default 1.0-1.6 m, beyond the 0.85 m reach) and an
azimuth uniform in ``basket_azimuth_deg`` (default -25..25 deg). The gripper-release latency is
uniform in ``latency`` (default 0-50 ms) and hidden from the policy.

## Episode end
``terminated`` after the single throw; never truncated. ``info["success"]`` (and SB3's
``info["is_success"]``) says whether the object is in the basket.
"""

from __future__ import annotations

import math
from typing import Any

import gymnasium as gym
import numpy as np

from pushgraspthrow.envs.actions import clip_action, outcome_info
from pushgraspthrow.errors import ConfigError
from pushgraspthrow.perturb import EpisodePerturbation, Perturbations, active_levels, draw_for_episode
from pushgraspthrow.sim.cell import WorkCell
from pushgraspthrow.sim.primitives import PrimitiveConfig, Primitives
from pushgraspthrow.sim.scenario import BasketSpec, single_object
from pushgraspthrow.threads import use_one_thread
from pushgraspthrow.throwing.kernel import ThrowKernel
from pushgraspthrow.throwing.observation import OBS_HIGH, OBS_LOW, RESIDUAL_SCALE, throw_observation


class ThrowEnv(gym.Env):
    """Throw a held cube into a randomly placed basket (see the module docstring)."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 25}

    def __init__(
        self,
        kernel: ThrowKernel | str | None = None,
        *,
        basket_distance: tuple[float, float] = (1.0, 1.6),
        basket_azimuth_deg: tuple[float, float] = (-25.0, 25.0),
        latency: tuple[float, float] = (0.0, 0.05),
        residual_scale: tuple[float, float, float, float] = RESIDUAL_SCALE,
        baskets: list[BasketSpec] | None = None,
        render_mode: str | None = None,
        perturbations: Perturbations | None = None,
    ) -> None:
        use_one_thread()
        self.kernel = kernel if isinstance(kernel, ThrowKernel) else ThrowKernel.load(kernel)
        if not (0.0 <= latency[0] <= latency[1] <= 0.5):
            raise ConfigError(f"latency: expected 0 <= low <= high <= 0.5 s, got {latency}")
        if not (0.3 <= basket_distance[0] <= basket_distance[1] <= 2.2):
            raise ConfigError(f"basket_distance: expected 0.3 <= low <= high <= 2.2 m, got {basket_distance}")
        if render_mode not in (None, "rgb_array"):
            raise ConfigError(f"render_mode: expected None or 'rgb_array', got {render_mode!r}")
        self.basket_distance, self.basket_azimuth = basket_distance, np.radians(basket_azimuth_deg)
        self.latency_range = latency
        self.scale = np.asarray(residual_scale, dtype=float)
        self.fixed_baskets = baskets
        self.render_mode = render_mode
        self.perturbations = active_levels(perturbations)
        self.perturbation: EpisodePerturbation | None = None
        self.action_space = gym.spaces.Box(-1.0, 1.0, (4,), np.float32)
        self.observation_space = gym.spaces.Box(OBS_LOW, OBS_HIGH, dtype=np.float32)

        start = BasketSpec(pos=(1.3, 0.0))
        self.cell = WorkCell(single_object(basket=start))
        self.skills = Primitives(self.cell, PrimitiveConfig(throw_pose=self.kernel.pose))
        if not self.skills.grasp(0.45, 0.0, 0.0, 0.1).ok:
            raise RuntimeError("Throw-v0 set-up: the cube could not be grasped")  # a model bug, not user input
        self._held = self.cell.snapshot()
        m, cube = self.cell.model, self.cell.object_bodies[0]
        self._cube_geoms = list(range(m.body_geomadr[cube], m.body_geomadr[cube] + m.body_geomnum[cube]))
        self._cube_nominal = (
            float(m.body_mass[cube]),
            m.body_inertia[cube].copy(),
            m.geom_friction[self._cube_geoms, 0].copy(),
        )
        self._episode = 0
        self._renderer = None
        self.basket = start
        self.latency = 0.0

    # ------------------------------------------------------------------ gymnasium API
    def reset(self, *, seed: int | None = None, options: dict | None = None) -> tuple[np.ndarray, dict]:
        super().reset(seed=seed)
        rng = self.np_random
        if self.fixed_baskets is not None:
            self.basket = self.fixed_baskets[self._episode % len(self.fixed_baskets)]
        else:
            r, az = rng.uniform(*self.basket_distance), rng.uniform(*self.basket_azimuth)
            self.basket = BasketSpec(pos=(float(r * math.cos(az)), float(r * math.sin(az))), yaw=float(az))
        self.latency = float(rng.uniform(*self.latency_range))
        self._episode += 1
        self.cell.restore(self._held)
        p = self.perturbation = draw_for_episode(
            self.perturbations, seed, rng
        )  # own stream: basket, latency as nominal
        if p is not None:
            p.body(self.cell.model, self.cell.object_bodies[0], self._cube_geoms, self._cube_nominal)
            self.latency = self.latency if p.release_latency is None else p.release_latency
        self.cell.move_basket(self.basket)
        self.cell.set_arm_configuration(self.skills.throw_configuration(self.kernel.j_i, self.basket))
        k = self.kernel
        obj = self.cell.object_pos(0)
        return throw_observation(tuple(k.params()), self.basket, obj), {"basket": self.basket, "latency": self.latency}

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        a, clipped = clip_action(action, 4, "Throw-v0")
        j_i, j_f, tau, t_r = self.params_from_action(a)
        cell, skills = self.cell, self.skills
        cell.set_arm_configuration(skills.throw_configuration(j_i, self.basket))
        cell.run_for(0.1)  # let the grip settle at the new start pose
        result = skills.throw(j_i, j_f, tau, t_r, latency=self.latency, basket=self.basket)
        rest = np.array(result.info.get("rest_pos", cell.object_pos(0)))
        success = bool(result.ok)
        reward = 1.0 if success else -float(math.hypot(rest[0] - self.basket.pos[0], rest[1] - self.basket.pos[1]))
        info = {
            "success": success,
            "params": (j_i, j_f, tau, t_r),
            "latency": self.latency,
            "basket": self.basket,
            "reason": None if result.reason is None else result.reason.value,
            **result.info,
        }
        return (
            throw_observation((j_i, j_f, tau, t_r), self.basket, rest),
            reward,
            True,
            False,
            outcome_info(info, clipped),
        )

    def render(self) -> np.ndarray | None:
        if self.render_mode != "rgb_array":
            return None
        if self._renderer is None:
            from pushgraspthrow.viz import FrameRenderer

            self._renderer = FrameRenderer(self.cell.model, "overview")
        return self._renderer.render(self.cell.data)

    def close(self) -> None:
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None

    # ------------------------------------------------------------------ helpers
    def params_from_action(self, action: Any) -> tuple[float, float, float, float]:
        """Executable (j_i, j_f, tau, t_r) for a residual action (see the module docstring)."""
        return self.kernel.apply_residual(action, self.scale)

    def action_from_params(self, j_i: float, j_f: float, tau: float, t_r: float) -> np.ndarray:
        """The residual action that asks for the given parameters (clipped to [-1, 1])."""
        return self.kernel.residual_for((j_i, j_f, tau, t_r), self.scale)
