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
| ``baskets`` | None | fixed baskets, cycled (instead of the ranges); their size is ``basket_half_size`` |
| ``render_mode`` | None | ``"rgb_array"``: ``render()`` draws the throw |
| ``perturbations`` | None | a ``perturb.Perturbations`` (or its text): the object's ``mass``, ``friction``, release ``latency`` |
| ``objects`` | ``"cube"`` | ``"cube"`` (the paper's) or ``"household"``: a sponge, block, can or ball, drawn per episode |
| ``grasp_offset`` | 0.0 | the grasp lands up to this far [m] off the object's centre along the pads (uniform per episode) |
| ``grasp_turn_deg`` | 0.0 | and turned by up to this much [deg] from across the object's narrower side |
| ``basket_half_size`` | 0.15 | the basket's inner half-width [m] (0.05-0.3): success means resting within this radius of its centre |
| ``object_pool`` | 0 | 0: a new object each episode; N: N objects grasped once, each episode one at random |
| ``state`` | ``"paper"`` | ``"paper"``: the paper's 10 numbers; ``"informed"``: 6 more the robot measured (below) |
| ``reward`` | ``"paper"`` | ``"paper"`` (below) or ``"centred"``: a throw in the basket earns less the farther from its centre it rests |

With the defaults (the paper's configuration) the cube is grasped once, at its middle, and every episode
starts from that hold; any other ``objects``, ``grasp_offset`` or ``grasp_turn_deg`` draws and grasps the
object anew each episode, at a random yaw (or, with ``object_pool=N``, grasps N drawn objects once, from
a generator seeded by N, and starts each episode from one of them: a grasp costs ~0.3 s, a throw
~0.07 s, so a training run uses a pool and an evaluation fresh objects). Household objects come from the piles' classes, sizes, masses
and frictions (``sim.scenario.HOUSEHOLD``); ``info["object"]`` names the class thrown.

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

``state="informed"`` appends, as ``Box((16,), float32)`` (``throwing.held.known_numbers``), what the
robot measured, never the simulator's mass or friction:

| index | meaning | unit |
|---|---|---|
| 10, 11, 12 | the object's footprint half-length, half-width and height in the heightmap it was grasped from | m |
| 13, 14 | the grasp point's offset from that footprint's centre along the pads and along the closing direction | m |
| 15 | the jaw opening the gripper measures while holding it | m |

## Reward
1.0 if the object comes to rest inside the cylinder fitted in the basket (a bounce out is a
miss), else minus the horizontal distance from its rest point to the basket centre.
With ``reward="centred"`` (not the paper's) a throw in the basket earns ``1 - 0.5 (d / r)^2`` instead,
``d`` its rest point's distance from the centre and ``r`` the basket's half-size: the paper's reward
pays every throw in alike, so a policy may aim near the rim, where the hidden release latency's
spread carries some throws out.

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
from dataclasses import dataclass
from typing import Any

import gymnasium as gym
import numpy as np

from pushgraspthrow.envs.actions import clip_action, outcome_info
from pushgraspthrow.errors import ConfigError
from pushgraspthrow.perception.heightmap import topdown_heightmap
from pushgraspthrow.perturb import EpisodePerturbation, Perturbations, active_levels, draw_for_episode
from pushgraspthrow.sim.cell import WorkCell
from pushgraspthrow.sim.primitives import PrimitiveConfig, Primitives
from pushgraspthrow.sim.scenario import BasketSpec, Scenario
from pushgraspthrow.threads import use_one_thread
from pushgraspthrow.throwing.held import (
    HELD_OBJECTS,
    KNOWN_HIGH,
    KNOWN_LOW,
    THROW_STATES,
    HeldObject,
    known_numbers,
    seen_extent,
)
from pushgraspthrow.throwing.kernel import ThrowKernel
from pushgraspthrow.throwing.observation import OBS_HIGH, OBS_LOW, RESIDUAL_SCALE, throw_observation

#: Contact of a drawn object (its time constant twice the 2 ms step, MuJoCo's stiffest advised): landing at
#: ~5 m/s with the scene's default 20 ms a can sank 5 cm into the table and through it.
IMPACT_SOLREF = (0.004, 1.0)


#: The generator stream of an object pool's draws (beside its size).
POOL_STREAM = 0x9001


@dataclass(frozen=True)
class _Hold:
    """An object held at the throwing pose in its own cell: what an episode starts from."""

    held: HeldObject
    cell: WorkCell
    skills: Primitives
    geoms: list[int]
    known: np.ndarray | None
    snapshot: Any
    nominal: tuple[float, np.ndarray, np.ndarray]


#: Throw-v0's rewards: the paper's, and one that pays a throw in the basket more the nearer its centre.
THROW_REWARDS = ("paper", "centred")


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
        perturbations: Perturbations | str | None = None,
        objects: str = "cube",
        grasp_offset: float = 0.0,
        grasp_turn_deg: float = 0.0,
        basket_half_size: float = 0.15,
        state: str = "paper",
        object_pool: int = 0,
        reward: str = "paper",
    ) -> None:
        use_one_thread()
        self.kernel = kernel if isinstance(kernel, ThrowKernel) else ThrowKernel.load(kernel)
        if not (0.0 <= latency[0] <= latency[1] <= 0.5):
            raise ConfigError(f"latency: expected 0 <= low <= high <= 0.5 s, got {latency}")
        if not (0.3 <= basket_distance[0] <= basket_distance[1] <= 2.2):
            raise ConfigError(f"basket_distance: expected 0.3 <= low <= high <= 2.2 m, got {basket_distance}")
        if render_mode not in (None, "rgb_array"):
            raise ConfigError(f"render_mode: expected None or 'rgb_array', got {render_mode!r}")
        _check_held(objects, grasp_offset, grasp_turn_deg, basket_half_size, state)
        if reward not in THROW_REWARDS:
            raise ConfigError(f"reward: expected one of {THROW_REWARDS}, got {reward!r}")
        self.reward_kind = reward
        if not isinstance(object_pool, int) or isinstance(object_pool, bool) or not 0 <= object_pool <= 4096:
            raise ConfigError(f"object_pool: expected a whole number 0-4096, got {object_pool!r}")
        self.objects, self.state = objects, state
        self.grasp_offset, self.grasp_turn = float(grasp_offset), math.radians(grasp_turn_deg)
        self.basket_half_size = float(basket_half_size)
        self.basket_distance, self.basket_azimuth = basket_distance, np.radians(basket_azimuth_deg)
        self.latency_range = latency
        self.scale = np.asarray(residual_scale, dtype=float)
        self.fixed_baskets = baskets
        self.render_mode = render_mode
        self.perturbations = active_levels(perturbations)
        self.perturbation: EpisodePerturbation | None = None
        self.action_space = gym.spaces.Box(-1.0, 1.0, (4,), np.float32)
        low, high = (
            (OBS_LOW, OBS_HIGH) if state == "paper" else (np.r_[OBS_LOW, KNOWN_LOW], np.r_[OBS_HIGH, KNOWN_HIGH])
        )
        self.observation_space = gym.spaces.Box(low, high, dtype=np.float32)

        self.basket = BasketSpec(pos=(1.3, 0.0), half_size=self.basket_half_size)
        self._renderer = None
        self._redraw = objects != "cube" or grasp_offset > 0 or grasp_turn_deg > 0  # a new hold each episode
        paper = self._hold(HeldObject.paper_cube())
        if paper is None:
            raise RuntimeError("Throw-v0 set-up: the cube could not be grasped")  # a model bug, not user input
        self._use(paper)
        pool_rng = np.random.default_rng([object_pool, POOL_STREAM])
        self._pool = [self._hold_drawn(pool_rng) for _ in range(object_pool if self._redraw else 0)]
        self._episode = 0
        self.latency = 0.0

    # ------------------------------------------------------------------ gymnasium API
    def reset(self, *, seed: int | None = None, options: dict | None = None) -> tuple[np.ndarray, dict]:
        super().reset(seed=seed)
        rng = self.np_random
        if self.fixed_baskets is not None:
            fixed = self.fixed_baskets[self._episode % len(self.fixed_baskets)]
            self.basket = BasketSpec(pos=fixed.pos, yaw=fixed.yaw, half_size=self.basket_half_size)
        else:
            r, az = rng.uniform(*self.basket_distance), rng.uniform(*self.basket_azimuth)
            xy = (float(r * math.cos(az)), float(r * math.sin(az)))
            self.basket = BasketSpec(pos=xy, yaw=float(az), half_size=self.basket_half_size)
        self.latency = float(rng.uniform(*self.latency_range))
        self._episode += 1
        if self._pool:
            self._use(self._pool[int(rng.integers(len(self._pool)))])
        elif self._redraw:
            self._use(self._hold_drawn(rng))
        # its own stream of the seed: the basket and latency draws stay as nominal
        p = self.perturbation = draw_for_episode(self.perturbations, seed, rng)
        if p is not None:  # before the restore: a new mass recomputes the model's constants at qpos0
            p.body(self.cell.model, self.cell.data, self.cell.object_bodies[0], self._cube_geoms, self._cube_nominal)
            self.latency = self.latency if p.release_latency is None else p.release_latency
        self.cell.restore(self._held)
        self.cell.move_basket(self.basket)
        self.cell.set_arm_configuration(self.skills.throw_configuration(self.kernel.j_i, self.basket))
        obs = self._observation(tuple(self.kernel.params()), self.cell.object_pos(0))
        return obs, {"basket": self.basket, "latency": self.latency, "object": self.held.kind}

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        a, clipped = clip_action(action, 4, "Throw-v0")
        j_i, j_f, tau, t_r = self.params_from_action(a)
        cell, skills = self.cell, self.skills
        cell.set_arm_configuration(skills.throw_configuration(j_i, self.basket))
        cell.run_for(0.1)  # let the grip settle at the new start pose
        result = skills.throw(j_i, j_f, tau, t_r, latency=self.latency, basket=self.basket)
        rest = np.array(result.info.get("rest_pos", cell.object_pos(0)))
        success = bool(result.ok)
        miss = float(math.hypot(rest[0] - self.basket.pos[0], rest[1] - self.basket.pos[1]))
        reward = self._reward(success, miss)
        info = {
            "success": success,
            "params": (j_i, j_f, tau, t_r),
            "latency": self.latency,
            "basket": self.basket,
            "reason": None if result.reason is None else result.reason.value,
            **result.info,
            "object": self.held.kind,  # the class thrown (the primitive's info names the body)
        }
        return (
            self._observation((j_i, j_f, tau, t_r), rest),
            reward,
            True,
            False,
            outcome_info(info, clipped),
        )

    def _reward(self, success: bool, miss: float) -> float:
        """The throw's reward (module docstring) from its outcome and its rest point's distance ``miss`` [m]."""
        if not success:
            return -miss
        if self.reward_kind == "paper":
            return 1.0
        return 1.0 - 0.5 * min(miss / self.basket_half_size, 1.0) ** 2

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
    def _observation(self, params: tuple[float, float, float, float], obj: np.ndarray) -> np.ndarray:
        paper = throw_observation(params, self.basket, obj)
        return paper if self.state == "paper" else np.r_[paper, self.known].astype(np.float32)

    def _hold(self, held: HeldObject) -> _Hold | None:
        """Build a cell around ``held``, look at it and grasp it (None where the grasp does not hold it)."""
        cell = WorkCell(Scenario(objects=[held.spec], target="target", basket=self.basket, name=f"throw-{held.kind}"))
        m, body = cell.model, cell.object_bodies[0]
        geoms = list(range(m.body_geomadr[body], m.body_geomadr[body] + m.body_geomnum[body]))
        if self._redraw:  # cans and balls land at ~5 m/s: at the scene's 20 ms contact they sank through the table
            m.geom_priority[geoms] = 1
            m.geom_solref[geoms] = IMPACT_SOLREF
        extent = seen_extent(topdown_heightmap(m, cell.data)) if self.state == "informed" else None
        skills = Primitives(cell, PrimitiveConfig(throw_pose=self.kernel.pose))
        g = held.grasp
        if not skills.grasp(g.x, g.y, g.angle, g.width).ok:
            return None
        known = None if extent is None else known_numbers(extent, g, cell.gripper_opening())
        nominal = (float(m.body_mass[body]), m.body_inertia[body].copy(), m.geom_friction[geoms, 0].copy())
        return _Hold(held, cell, skills, geoms, known, cell.snapshot(), nominal)

    def _use(self, hold: _Hold) -> None:
        """Start the episodes from ``hold``."""
        self.held, self.cell, self.skills, self._cube_geoms = hold.held, hold.cell, hold.skills, hold.geoms
        self.known, self._held, self._cube_nominal = hold.known, hold.snapshot, hold.nominal
        if self._renderer is not None:  # it drew another cell's model
            self.close()

    def _hold_drawn(self, rng: np.random.Generator, tries: int = 20) -> _Hold:
        """Draw and grasp an object (redrawn where the grasp does not hold it)."""
        for _ in range(tries):
            hold = self._hold(HeldObject.draw(rng, self.objects, self.grasp_offset, self.grasp_turn))
            if hold is not None:
                return hold
        raise RuntimeError(f"Throw-v0: no {self.objects} object held in {tries} grasps")

    def params_from_action(self, action: Any) -> tuple[float, float, float, float]:
        """Executable (j_i, j_f, tau, t_r) for a residual action (see the module docstring)."""
        return self.kernel.apply_residual(action, self.scale)

    def action_from_params(self, j_i: float, j_f: float, tau: float, t_r: float) -> np.ndarray:
        """The residual action that asks for the given parameters (clipped to [-1, 1])."""
        return self.kernel.residual_for((j_i, j_f, tau, t_r), self.scale)


def _check_held(objects: str, grasp_offset: float, grasp_turn_deg: float, basket_half_size: float, state: str) -> None:
    """Raise a ConfigError naming the first of Throw-v0's object, grasp, basket and state settings out of range."""
    if objects not in HELD_OBJECTS:
        raise ConfigError(f"objects: expected one of {HELD_OBJECTS}, got {objects!r}")
    if not 0.0 <= grasp_offset <= 0.03:
        raise ConfigError(f"grasp_offset: expected 0 to 0.03 m, got {grasp_offset!r}")
    if not 0.0 <= grasp_turn_deg <= 45.0:
        raise ConfigError(f"grasp_turn_deg: expected 0 to 45, got {grasp_turn_deg!r}")
    if not 0.05 <= basket_half_size <= 0.3:
        raise ConfigError(f"basket_half_size: expected 0.05 to 0.3 m, got {basket_half_size!r}")
    if state not in THROW_STATES:
        raise ConfigError(f"state: expected one of {THROW_STATES}, got {state!r}")
