"""Task 1 of the paper: push objects apart until the target is graspable, then grasp it.

``pushgraspthrow/PushGrasp-v0``. Every step the robot looks (RGB-D -> heightmap -> target mask
-> grasp-quality map from the grasp network); if the target's best grasp quality exceeds
``grasp_threshold`` (0.7, the paper's rule) it grasps, otherwise it executes the policy's push
and looks again, once nothing in the scene moves any more (``WorkCell.settle``: a ball set
rolling by the push would otherwise be seen where it no longer is). Simulator state is used
only for the reward's success check and the workspace check, never for the policy's observation.

The target's grasp quality is the network's best quality over the cells near the middle of
the target's mask (``grasping.maps.grasp_region``, within ``grasp_core`` of its equivalent radius
of the centroid, default ``grasping.maps.CORE_FRACTION``): the paper's rule (default). With
``jaw_check=True`` (the shipped push policies' training configurations and every ``pgt eval``) only cells
whose grasp (the network's angle and opening there) puts both open fingers down on free table in the
heightmap count (``grasping.maps.jaws_clear``): the check a force-guarded descent makes
physically, done on the image first, so that a neighbour under a finger means "push" rather
than a blocked grasp. Where the network's (generous) opening would land a finger on something,
a snug opening just wider than the target's top view is tried there (``grasping.maps.snug_opening``),
and where that is blocked too, the snug jaws turned to one of the target's squeeze angles (where its
top view is narrowest locally: across a box's faces; the cell keeps the network's rating); a snug
or turned opening must also leave nothing else between the target and either pad.
Such a clear grasp on the target is more reliable than the network rates it, so every ``pgt eval``
grasps at ``grasp_threshold=0.1`` (the ``evaluated`` preset of ``envs.config``, calibrated in RESULTS.md);
what the rule plans on a predicted heightmap (``View.graspable``) still needs the paper's 0.7.

## Configurations
``state="paper"`` (default): the paper's 2511-dim state. ``state="crop"``: a compact state for
CPU training (a 16 x 16 window of the grasp-quality map and of the heightmap, 8 mm cells,
centred on the target, plus the same 11 numbers: 523 floats).
``action="paper"`` (default): push start anywhere in the workspace. ``action="target"``: push
start placed relative to the target (polar offset), which most pushes worth making need.
``action="residual"``: the policy corrects the push that the hand-written singulation rule
(:mod:`pushgraspthrow.pushing.singulation`) proposes for the current view (residual policy
learning: the zero action is the rule's push); the observation then ends with that proposal.
The rule's proposal may be a drag (a target against a wall that no push frees is pressed on its
top and pulled off the wall, :meth:`~pushgraspthrow.sim.primitives.Primitives.drag`); the
correction then shifts, turns and stretches the drag the same way. The rule proposes no push
like one of this episode's that changed nothing seen (fewer than ``MIN_CHANGED_CELLS`` heightmap
cells), that the robot could not finish, a drag that left the target where it was, or a sweep
or drag of what covers a partly covered target that uncovered no more of it (``View.futile``):
from an unchanged view it would propose it again. The other action
configurations make straight pushes only, as in the paper.
``state="candidates"`` with ``action="candidates"`` (beyond the paper, for the learned push-value map
``--algo qmap``): the action is the index of one of 8192 dense candidate pushes around the target and
the state the target-centred image they are placed on (:mod:`pushgraspthrow.pushing.candidates`).
``beta="grasp"`` (default): the reward's beta and the state's last three numbers are the target
quality the grasp decision uses, with ``jaw_check`` the clear grasp's (0 until the target is all but
graspable); ``beta="network"``: the network's best target quality, the paper's beta, which a push
can raise step by step (the same without the jaw check).

## Arguments
``gym.make("pushgraspthrow/PushGrasp-v0", **kwargs)``:

| argument | default | meaning |
|---|---|---|
| ``config`` | ``"paper"`` | a ``PushGraspConfig`` (``envs.config``) or a preset name: ``"paper"``, ``"evaluated"`` |
| ``state`` | ``"paper"`` | ``"paper"`` (2511 numbers), ``"crop"`` (523) or ``"candidates"``: see Observation space |
| ``action`` | ``"paper"`` | ``"paper"``, ``"target"``, ``"residual"`` or ``"candidates"``: see Action space |
| ``scenes`` | ``"cubic"`` | where episodes start: ``"cubic"``, ``"piles"``, ``"mixed"``, ``"training"`` or ``"training-walls"`` (Starting state) |
| ``scenarios`` | None | fixed scenarios, cycled (instead of ``scenes``) |
| ``sampler`` | None | a ``Generator -> Scenario`` callable (instead of ``scenes``) |
| ``max_pushes`` | 5 | push budget of an episode (the paper's 5) |
| ``grasp_threshold`` | 0.7 | grasp when the target's quality exceeds it (the paper's 0.7; ``pgt eval``: 0.1 with ``jaw_check``) |
| ``jaw_check`` | False | only grasps whose open jaws come down on free table count |
| ``beta`` | ``"grasp"`` | the reward's and state's target quality: ``"grasp"`` (the decision's) or ``"network"`` |
| ``grasp_core`` | ``CORE_FRACTION`` | share of the target's radius around its centroid where its grasps count |
| ``action_penalty`` | 0.0 | subtracted ``x mean(a^2)`` on every push |
| ``sim`` | ``"full"`` | ``"full"`` (the UR5e arm) or ``"fast"`` (the gripper alone, for training) |
| ``grasp_net`` | the shipped network | a ``(heightmap, mask) -> GraspMaps`` callable |
| ``primitive_config`` | None | the motion primitives' settings (``sim.primitives.PrimitiveConfig``) |
| ``time_in_state`` | False | the observation ends with the pushes made over ``max_pushes`` |
| ``grasp_error_m``, ``grasp_error_deg`` | 0.0 | with ``jaw_check``: the arm's error (std [m], [deg]) a grasp withstands (``pgt eval``: the arm's) |
| ``drags`` | False | ``action="candidates"`` only: the candidate set has drags too (``pushing.candidates``) |
| ``heightmap_in_state`` | False | then the 50 x 50 heightmap [dm] (for a critic: ``rl.policies`` keeps it from the paper-state actor) |
| ``render_mode`` | None | ``"rgb_array"``: ``render()`` draws the overview camera |
| ``perturbations`` | None | a ``perturb.Perturbations`` or its text (a training config's domain randomisation) |

## Action space
``Box(-1, 1, (4,), float32)``. ``paper``: push start x, y (mapped onto the workspace), push
direction (a * pi), push length ((a + 1) / 2 * 0.2 m). ``target``: the start is the target
centre plus r (cos phi, sin phi) with phi = a0 * pi and r = 3-12 cm (a1), the direction is
phi + pi + a2 * pi (a2 = 0 pushes toward the target), the length 2-15 cm (a3). ``residual``:
the proposed start is shifted by a0, a1 * 1.5 cm along x, y, the direction turned by a2 * 22.5 deg
and the length changed by a3 * 2 cm (kept within 2-20 cm). The push starts 2.5 cm above the table.
Finite values outside [-1, 1] are clipped (``info["action_clipped"]`` says so); NaN/inf or a wrong
count raise ``ActionError`` (``envs.actions``, the same in every env). ``candidates``:
``Discrete(8192)`` (with ``drags``: ``Discrete(12288)``), the candidate's index
(``pushing.candidates.candidate_push``, at its own height, or a drag); anything but an integer in range
raises ``ActionError``. When the target is not visible, "the target" is the centroid of everything seen (the robot pushes the pile and looks again).

## Observation space
``paper``: 2500 grasp qualities (the 50 x 50 map, row-major, rows along world x) followed by 11
numbers; ``crop``: 256 qualities + 256 heights [dm] + the same 11 numbers; ``candidates``: a (5, 32, 32)
uint8 image of heights [mm], target mask, grasp quality, workspace and pushes made
(``pushing.candidates.observation``), nothing else:

| index (from the end) | meaning | unit |
|---|---|---|
| -11 .. -9 | last push start point x, y, z (zeros before the first push) | m |
| -8, -7 | last push direction, length | rad, m |
| -6 .. -4 | target x, y, z (the anchor when it is not visible) | m |
| -3 .. -1 | target grasp quality before the last push, after it, and their difference | - |

With ``action="residual"`` five more numbers follow: the proposed push's start relative to the
target (x, y [m]), the cosine and sine of its direction and its length [m]. With ``time_in_state``
one more ends the observation: the pushes made so far over ``max_pushes`` (the paper's state does not
say how many pushes are left; a critic that cannot tell the last push, whose return ends, from the
first diverges: RESULTS.md, issue #33; ``rl.policies`` keeps it from the paper-state actor). With
``heightmap_in_state`` the heightmap max-pooled to 50 x 50 (row-major like the grasp map, in dm) ends it:
the jaw check that decides a grasp reads the heights, which the paper's grasp map does not show.

## Reward
1.0 for a successful grasp of the target. After a push: if the target's grasp quality
improved, ``0.9 exp(-d^2 / 0.001) + 0.1 exp(-d^2 / 0.05)`` with ``d = 1 - beta`` (beta the new
target quality), else -0.1 (an ineffective push); a failed grasp also gives -0.1.
``action_penalty`` (default 0) subtracts ``action_penalty * mean(a^2)`` on every push: with the
residual action it keeps a learned correction small unless it pays. ``info["reward_terms"]`` holds the
step's reward by term (``push``, ``grasp``, ``target_out_of_workspace``, ``unstable_simulation``, and
``action_penalty``; PushGraspThrow-v0's missed throw: ``throw_miss``); they sum to the reward.

## Starting state
``reset(options={"scenario": s})`` starts from scenario ``s``; otherwise one from ``scenarios``
(cycled) or sampled by ``sampler``, by default the distribution named by ``scenes``: ``"cubic"``
(default; the paper's training scenes, a target cube boxed in by cubes), ``"piles"`` (a pile of
10 household-like objects, target fully / partially visible or hidden with equal odds; ~4 s to
drop and settle), ``"mixed"`` (either, even odds) or ``"training"`` (a cubic scene or a pile settled in
the fast simulator, of whatever visibility it settles into, even odds; ~0.8 s a reset) or ``"training-walls"``
(the same, with 30% of its cubic targets against a wall or in a corner: ``scenes.WALL_SHARES``). Then settled for 0.3 s, arm at home.

## Episode end
Success and the workspace check come from :meth:`PushGraspEnv.evaluate` (the simulator's state: is the
target in the jaws, is it in the workspace), the reward from those outcomes.
``terminated`` when a grasp was executed (``info["success"]``, and SB3's ``info["is_success"]``,
say whether the target is held;
``info["target_grasp"]`` is the grasp, ``info["grasp"]`` the grasp primitive's result, and
``info["grasped"]`` whether the target is in the jaws) or the target left the workspace;
``truncated`` after ``max_pushes`` (5) pushes without a grasp (registered as ``max_episode_steps=5``:
with another ``max_pushes``, pass ``max_episode_steps`` to ``gym.make`` as well).
``info["failure"]`` names the paper's failure class: ``target_out_of_workspace``,
``inaccurate_grasp`` or ``push_budget_exhausted``. Should the physics become unstable during a
step (a :class:`~pushgraspthrow.errors.SimulationError`), the episode terminates with reward
-0.1, ``info["failure"] = "unstable_simulation"`` and the message in ``info["error"]``.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import gymnasium as gym
import numpy as np

from pushgraspthrow.envs.actions import clip_action, discrete_action, outcome_info
from pushgraspthrow.envs.config import PushGraspConfig, preset
from pushgraspthrow.errors import ConfigError, SimulationError
from pushgraspthrow.grasping.first_look import PAPER_GRASP_THRESHOLD, SETTLE_S
from pushgraspthrow.grasping.maps import (
    POLICY_MAP_SIZE,
    Grasp,
    GraspMaps,
    max_pool,
    robust_target_grasp,
    target_grasp,
)
from pushgraspthrow.grasping.network import GraspNet
from pushgraspthrow.perception.camera import calibration_corrects, robot_camera
from pushgraspthrow.perception.heightmap import Heightmap, HeightmapBuilder
from pushgraspthrow.perception.target import TargetDetection, TargetModel, detect_target
from pushgraspthrow.perturb import EpisodePerturbation, Perturbations, active_levels, draw_for_episode
from pushgraspthrow.pushing import candidates
from pushgraspthrow.pushing.push import PUSH_Z, Push
from pushgraspthrow.pushing.singulation import heuristic_push
from pushgraspthrow.pushing.view import View, futile
from pushgraspthrow.scenes import scene_sampler
from pushgraspthrow.sim.cell import WorkCell
from pushgraspthrow.sim.free_gripper import FAST_TIMESTEP, FreeGripperPrimitives
from pushgraspthrow.sim.layout import WORKSPACE, WORKSPACE_CENTRE, in_workspace
from pushgraspthrow.sim.primitives import PrimitiveConfig, PrimitiveResult, Primitives
from pushgraspthrow.sim.scenario import Scenario
from pushgraspthrow.threads import use_one_thread

GRASP_THRESHOLD = PAPER_GRASP_THRESHOLD
CROP = 16  #: crop side in policy-map cells (8 mm)
HEIGHTS = POLICY_MAP_SIZE * POLICY_MAP_SIZE  #: the heightmap of ``heightmap_in_state``, pooled like the grasp map
RESIDUAL = np.array([0.015, 0.015, math.pi / 8, 0.02])  #: full-scale corrections of the residual action
Sampler = Callable[[np.random.Generator], Scenario]


def improvement_reward(beta: float) -> float:
    """The paper's reward for a push that improved the target's grasp quality to ``beta``."""
    d = 1.0 - beta
    return float(0.9 * math.exp(-d * d / 0.001) + 0.1 * math.exp(-d * d / 0.05))


class PushGraspEnv(gym.Env):
    """Push until the target is graspable, then grasp it (see the module docstring)."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 4}

    def __init__(
        self,
        config: PushGraspConfig | str | None = None,
        *,
        scenarios: list[Scenario] | None = None,
        sampler: Sampler | None = None,
        grasp_net: Callable[..., GraspMaps] | None = None,
        primitive_config: PrimitiveConfig | None = None,
        render_mode: str | None = None,
        perturbations: Perturbations | str | None = None,
        **settings: Any,
    ) -> None:
        """``config``: a :class:`~pushgraspthrow.envs.config.PushGraspConfig` or a preset's name
        (default ``"paper"``); ``settings`` change some of its fields (``state="crop"``, ...)."""
        base = preset(config or "paper") if not isinstance(config, PushGraspConfig) else config
        self.config = base.replace(**settings) if settings else base
        if render_mode not in (None, "rgb_array"):
            raise ConfigError(f"render_mode: expected None or 'rgb_array', got {render_mode!r}")
        use_one_thread()
        c = self.config
        self.state_kind, self.action_kind = c.state, c.action
        self.scenarios, self.sampler = scenarios, sampler or scene_sampler(c.scenes)
        self.grasp_net = grasp_net or GraspNet.shipped()
        self.max_pushes, self.grasp_threshold, self.action_penalty = c.max_pushes, c.grasp_threshold, c.action_penalty
        self.jaw_check, self.beta, self.grasp_core, self.sim = c.jaw_check, c.beta, float(c.grasp_core), c.sim
        self.primitive_config = primitive_config
        self.render_mode = render_mode
        self.perturbations = active_levels(perturbations)
        self.perturbation: EpisodePerturbation | None = None  #: this episode's (None: the nominal cell)
        self.action_space = gym.spaces.Box(-1.0, 1.0, (4,), np.float32)
        n_quality = 2500 if c.state == "paper" else CROP * CROP
        n_height = 0 if c.state == "paper" else CROP * CROP
        low = np.concatenate([np.zeros(n_quality + n_height), [-1, -1, 0, -math.pi, 0, -1, -1, 0, 0, 0, -1]])
        high = np.concatenate(
            [np.ones(n_quality), np.full(n_height, 3.0), [1, 1, 0.5, math.pi, 0.3, 1, 1, 0.5, 1, 1, 1]]
        )
        if c.action == "residual":
            low, high = np.concatenate([low, [-0.5, -0.5, -1, -1, 0]]), np.concatenate([high, [0.5, 0.5, 1, 1, 0.3]])
        if c.time_in_state:
            low, high = np.append(low, 0.0), np.append(high, 1.0)
        if c.heightmap_in_state:
            low, high = np.append(low, np.zeros(HEIGHTS)), np.append(high, np.full(HEIGHTS, 3.0))
        low, high = low.astype(np.float32), high.astype(np.float32)
        self.observation_space = gym.spaces.Box(low, high, dtype=np.float32)
        if c.action == "candidates":
            self.action_space = gym.spaces.Discrete(candidates.n_candidates(c.drags))
            shape = (len(candidates.CHANNELS), candidates.CROP, candidates.CROP)
            self.observation_space = gym.spaces.Box(0, 255, shape, np.uint8)
        self.cell: WorkCell | None = None
        self.builder: HeightmapBuilder | None = None
        self.on_look: Callable[[View], Any] | None = None  #: called with every new view (e.g. to draw it)
        self._penalty = 0.0
        self._episode = 0
        self._renderer = None

    # ------------------------------------------------------------------ gymnasium API
    def reset(self, *, seed: int | None = None, options: dict | None = None) -> tuple[np.ndarray, dict]:
        super().reset(seed=seed)
        if options and options.get("scenario") is not None:
            scenario = options["scenario"]
        elif self.scenarios:
            scenario = self.scenarios[self._episode % len(self.scenarios)]
        else:
            scenario = self.sampler(self.np_random)
        self._episode += 1
        self.close_renderer()
        p = self.perturbation = draw_for_episode(self.perturbations, seed, self.np_random)
        if p is not None:
            scenario = p.scenario(scenario)
        fast = self.sim == "fast"
        self.cell = WorkCell(scenario, robot="gripper" if fast else "arm", timestep=FAST_TIMESTEP if fast else None)
        if p is not None:
            p.model(self.cell.model)
        self.cell.run_for(SETTLE_S)
        self.skills = (FreeGripperPrimitives if fast else Primitives)(self.cell, self.primitive_config)
        self.camera = robot_camera(self.cell.model, fast)
        k = self.camera.intrinsics if p is None else p.believed_intrinsics(self.camera.intrinsics)
        corrects = calibration_corrects(fast, p is not None and bool(p.levels.camera))
        if self.builder is None or self.builder.k != k or self.builder.level != corrects:
            self.builder = HeightmapBuilder(k, level=corrects, register=corrects)
        self.target_model = TargetModel.for_object(scenario.objects[scenario.target_index])
        self.pushes = 0
        self.executed: Push | None = None  #: the last push (or drag) made, after clipping
        self.futile: list[Push] = []  #: this episode's futile pushes (``View.futile``)
        self.view = self.look()
        self.q_before = self.q_after = self._beta(self.view)
        return self._observation(), self._info()

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        if self.cell is None:
            raise ConfigError("PushGrasp-v0: call reset() before step()")
        if self.action_kind == "candidates":
            a, clipped = discrete_action(action, int(self.action_space.n), "PushGrasp-v0"), False
        else:
            a, clipped = clip_action(action, 4, "PushGrasp-v0")
        return self._guarded(lambda: self._act(a), clipped)

    def play_push(self, push: Push) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        """One step that makes ``push`` as given, instead of one decoded from an action: otherwise
        exactly :meth:`step` (for scripted pushes, and the same push played in two simulators by
        ``benchmarks/bench_training_sim.py``)."""
        if self.cell is None:
            raise ConfigError("PushGrasp-v0: call reset() before play_push()")
        if not isinstance(push, Push):
            raise ConfigError(f"play_push: expected a pushing.push.Push, got {type(push).__name__}")
        return self._guarded(lambda: self._act(None, push), False)

    def _guarded(self, act: Callable[[], tuple], clipped: bool) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        try:
            obs, reward, terminated, truncated, info = act()
        except SimulationError as err:  # documented: the episode ends, the next reset builds a fresh cell
            obs, reward, terminated, truncated, info = self._end(
                "unstable_simulation", -0.1, terminated=True, failure="unstable_simulation", error=str(err)
            )
        return obs, reward, terminated, truncated, outcome_info(info, clipped)

    def _act(
        self, a: np.ndarray | None, push: Push | None = None
    ) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        """The step of action ``a``, or of ``push`` itself where ``a`` is None."""
        self._penalty = 0.0
        if self.view.quality > self.grasp_threshold:  # graspable from the start: grasp, the action is not needed
            return self._grasp_step()
        if a is not None:
            self._penalty = self.action_penalty * float(np.mean(np.square(a)))
            push = self.push_from_action(a)
        made = push if self.perturbation is None else self.perturbation.push(push)  # off by the control error
        if made.drag:
            result = self.skills.drag(made.start[0], made.start[1], made.direction, made.length)
        else:
            result = self.skills.push(made.start, made.direction, made.length)
        self.pushes += 1
        self.executed = push
        self.q_before = self._beta(self.view)
        self.cell.settle()  # what the push set rolling comes to rest before the camera looks
        view = self._perceive()
        if futile(push, result.ok, self.view, view):
            self.futile.append(push)
        self.view = self._propose(view)
        self.q_after = self._beta(self.view)
        if not self.evaluate()["target_in_workspace"]:
            return self._end(
                "target_out_of_workspace", -0.1, terminated=True, failure="target_out_of_workspace", push=result
            )
        if self.view.quality > self.grasp_threshold:
            return self._grasp_step(push=result)
        reward = improvement_reward(self.q_after) if self.q_after > self.q_before + 1e-6 else -0.1
        if self.pushes >= self.max_pushes:
            return self._end("push", reward, truncated=True, failure="push_budget_exhausted", push=result)
        info = self._info(push=result, reward_terms=self._terms("push", reward))
        return self._observation(), reward - self._penalty, False, False, info

    def render(self) -> np.ndarray | None:
        if self.render_mode != "rgb_array" or self.cell is None:
            return None
        if self._renderer is None:
            from pushgraspthrow.viz import FrameRenderer

            self._renderer = FrameRenderer(self.cell.model, "overview")
        return self._renderer.render(self.cell.data)

    def close_renderer(self) -> None:
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None

    def close(self) -> None:
        self.close_renderer()

    # ------------------------------------------------------------------ perception and actions
    def _beta(self, view: View) -> float:
        """The target quality the reward and the state's last three numbers track (``beta``)."""
        return view.quality if self.beta == "grasp" else view.network_quality

    def _network_quality(self, maps: GraspMaps, target: TargetDetection, quality: float) -> float | None:
        """The network's best target quality: ``quality`` itself without the jaw check; with it, rated
        again jaws unchecked where ``beta="network"`` needs it (None: not tracked)."""
        if not self.jaw_check:
            return quality
        if self.beta != "network":
            return None
        grasp = target_grasp(maps, target.mask, None, self.grasp_core) if target.visible else None
        return 0.0 if grasp is None else grasp.quality

    def _target_grasp(self, maps: GraspMaps, heightmap: Heightmap, mask: np.ndarray) -> Grasp | None:
        return target_grasp(maps, mask, heightmap if self.jaw_check else None, self.grasp_core)

    def _graspable(self, heightmap: Heightmap, mask: np.ndarray) -> bool:
        """Whether the target (``mask``) would be grasped on a predicted ``heightmap``: its grasp
        quality exceeds the threshold, and at least the paper's 0.7 (a prediction is rougher than
        a look, so what the rule plans on it keeps that margin)."""
        grasp = self._target_grasp(self.grasp_net(heightmap, mask), heightmap, mask)
        return grasp is not None and grasp.quality > max(self.grasp_threshold, GRASP_THRESHOLD)

    def look(self) -> View:
        """Perceive the scene: heightmap, target, grasp maps, the target's grasp quality (and
        with the residual action the rule's proposal)."""
        return self._propose(self._perceive())

    def _perceive(self) -> View:
        pose = self.camera.world_from_camera(self.cell.data)
        p = self.perturbation
        if p is not None:
            pose = p.believed_pose(pose)  # the robot's calibration: where it thinks the camera is
        frame = self.camera.render(self.cell.data, self.builder.pixels(pose))
        if p is not None:
            frame = p.observe(frame, pose, self.builder.k)
        heightmap = self.builder.build(frame)
        target = detect_target(heightmap, self.target_model)
        maps = self.grasp_net(heightmap, target.mask)
        if target.visible:
            anchor = target.position
        else:
            seen = np.argwhere(heightmap.height > 0.01)
            xy = heightmap.grid.to_world(seen.mean(axis=0)) if len(seen) else np.array(WORKSPACE_CENTRE)
            anchor = np.array([xy[0], xy[1], 0.0])
        grasp = self._target_grasp(maps, heightmap, target.mask) if target.visible else None
        quality = 0.0 if grasp is None else grasp.quality
        return View(
            heightmap,
            target,
            maps,
            quality,
            np.asarray(anchor, float),
            grasp,
            graspable=self._graspable,
            network_quality=self._network_quality(maps, target, quality),
        )

    def _propose(self, view: View) -> View:
        """``view`` with the rule's proposal (residual action), shown to ``on_look``."""
        view.futile = tuple(self.futile)
        if self.action_kind == "residual":
            view.proposal = heuristic_push(view)
        if self.on_look is not None:
            self.on_look(view)
        return view

    def push_from_action(self, a: np.ndarray) -> Push:
        """The push (start point, direction [rad], length [m]) for a clipped action (module docstring)."""
        if self.action_kind == "candidates":
            return candidates.candidate_push(int(a), self.view, self.config.drags)
        if self.action_kind == "paper":
            x0, x1, y0, y1 = WORKSPACE
            point = np.array([x0 + (a[0] + 1) / 2 * (x1 - x0), y0 + (a[1] + 1) / 2 * (y1 - y0), PUSH_Z])
            return Push(point, float(a[2] * math.pi), float((a[3] + 1) / 2 * 0.2))
        if self.action_kind == "residual":
            base = self.view.proposal
            point = np.array([base.start[0] + a[0] * RESIDUAL[0], base.start[1] + a[1] * RESIDUAL[1], base.start[2]])
            direction = math.remainder(base.direction + a[2] * RESIDUAL[2], 2 * math.pi)
            return Push(point, direction, float(np.clip(base.length + a[3] * RESIDUAL[3], 0.02, 0.2)), base.drag)
        phi, r = float(a[0] * math.pi), 0.03 + (a[1] + 1) / 2 * 0.09
        centre = self.view.anchor
        point = np.array([centre[0] + r * math.cos(phi), centre[1] + r * math.sin(phi), PUSH_Z])
        direction = math.remainder(phi + math.pi + a[2] * math.pi, 2 * math.pi)
        return Push(point, direction, float(0.02 + (a[3] + 1) / 2 * 0.13))

    def action_from_push(self, push: Push) -> np.ndarray:
        """The action that asks for ``push`` (the inverse of :meth:`push_from_action`, clipped to
        [-1, 1]; with the residual action, whether it drags is the proposal's to say)."""
        point, direction, length = push.start, push.direction, push.length
        if self.action_kind == "candidates":
            raise ConfigError("action 'candidates': a push is asked for by its candidate index, not inverted")
        if self.action_kind == "paper":
            x0, x1, y0, y1 = WORKSPACE
            a = [
                2 * (point[0] - x0) / (x1 - x0) - 1,
                2 * (point[1] - y0) / (y1 - y0) - 1,
                direction / math.pi,
                length / 0.1 - 1,
            ]
        elif self.action_kind == "residual":
            base = self.view.proposal
            a = [
                *((np.asarray(point[:2]) - base.start[:2]) / RESIDUAL[:2]),
                math.remainder(direction - base.direction, 2 * math.pi) / RESIDUAL[2],
                (length - base.length) / RESIDUAL[3],
            ]
        else:
            rel = np.asarray(point[:2]) - self.view.anchor[:2]
            phi = math.atan2(rel[1], rel[0])
            a = [
                phi / math.pi,
                (np.linalg.norm(rel) - 0.03) / 0.09 * 2 - 1,
                math.remainder(direction - phi - math.pi, 2 * math.pi) / math.pi,
                (length - 0.02) / 0.13 * 2 - 1,
            ]
        return np.clip(np.array(a, dtype=np.float32), -1.0, 1.0)

    @property
    def last_push(self) -> np.ndarray:
        """The last push's start x, y, z, direction and length (zeros before the first push)."""
        p = self.executed
        return np.zeros(5) if p is None else np.array([*p.start, p.direction, p.length])

    def target_grasp(self) -> Grasp | None:
        """The grasp on the target the arm is sent to: the one the current view rates (see the module
        docstring), or, with ``grasp_error_m`` / ``grasp_error_deg``, the clear grasp above the
        threshold that best withstands that error of the arm (the decision to grasp is the view's)."""
        c, v = self.config, self.view
        if v.grasp is None or not (c.grasp_error_m or c.grasp_error_deg):
            return v.grasp
        robust = robust_target_grasp(
            v.maps,
            v.target.mask,
            v.heightmap,
            c.grasp_error_m,
            math.radians(c.grasp_error_deg),
            self.grasp_core,
            min_quality=self.grasp_threshold,
        )
        return robust or v.grasp

    def execute_grasp(self, grasp: Grasp) -> tuple[PrimitiveResult, bool]:
        """Execute ``grasp`` with the grasp primitive: its result, and whether the target is held."""
        result = self.skills.grasp(grasp.x, grasp.y, grasp.angle, grasp.width)
        return result, bool(result.ok and self.evaluate()["target_held"])

    def evaluate(self) -> dict[str, bool]:
        """What the task counts, from the simulator's state (never the policy's observation): whether
        the target is in the jaws (a grasp succeeded when its primitive finished and this holds) and
        whether it is still in the workspace (an episode that loses it ends)."""
        target = self.cell.scenario.target_index
        pos = self.cell.object_pos(target)
        return {
            "target_held": self.cell.held_object() == target,
            "target_in_workspace": bool(in_workspace(pos[:2]) and pos[2] > -0.01),
        }

    # ------------------------------------------------------------------ internals
    def _grasp_step(self, push: Any = None) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        grasp = self.target_grasp()
        result, ok = self.execute_grasp(grasp if self.perturbation is None else self.perturbation.grasp(grasp))
        return self._end(
            "grasp",
            1.0 if ok else -0.1,
            terminated=True,
            failure=None if ok else "inaccurate_grasp",
            push=push,
            grasp=result,
            target_grasp=grasp,
            grasped=ok,
            success=ok,
        )

    def _terms(self, term: str, value: float) -> dict[str, float]:
        """The step's reward by term (``info["reward_terms"]``): they sum to the reward."""
        return {term: float(value), "action_penalty": -self._penalty}

    def _end(
        self,
        term: str,
        value: float,
        *,
        terminated: bool = False,
        truncated: bool = False,
        failure: str | None,
        success: bool = False,
        **extra: Any,
    ) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        info = self._info(**extra)
        info.update(success=success, failure=failure, reward_terms=self._terms(term, value))
        return self._observation(), float(value) - self._penalty, terminated, truncated, info

    def _info(self, **extra: Any) -> dict[str, Any]:
        return {
            "pushes": self.pushes,
            "target_quality": self.view.quality,
            "target_visible": self.view.target.visible,
            "visibility": self.view.target.visibility,
            "success": False,
            **extra,
        }

    def _observation(self) -> np.ndarray:
        v = self.view
        if self.state_kind == "candidates":
            return candidates.observation(v, self.pushes, self.max_pushes)
        qualities = v.maps.policy_map()
        if self.state_kind == "paper":
            image = qualities.reshape(-1)
        else:
            image = np.concatenate(
                [
                    _crop(qualities, v.anchor, v.heightmap).reshape(-1),
                    _crop(max_pool(v.heightmap.height), v.anchor, v.heightmap).reshape(-1) * 10,
                ]
            )
        numbers = np.concatenate(
            [self.last_push, v.anchor, [self.q_before, self.q_after, self.q_after - self.q_before]]
        )
        if v.proposal is not None:
            p = v.proposal
            numbers = np.concatenate(
                [numbers, p.start[:2] - v.anchor[:2], [math.cos(p.direction), math.sin(p.direction), p.length]]
            )
        if self.config.time_in_state:
            numbers = np.append(numbers, self.pushes / self.max_pushes)
        if self.config.heightmap_in_state:
            numbers = np.append(numbers, max_pool(v.heightmap.height).reshape(-1) * 10)
        obs = np.concatenate([image, numbers]).astype(np.float32)
        return np.clip(obs, self.observation_space.low, self.observation_space.high)


def _crop(image: np.ndarray, centre: np.ndarray, heightmap: Heightmap) -> np.ndarray:
    """A CROP x CROP window of a 50 x 50 map centred on world ``centre`` (zeros outside)."""
    cell = heightmap.grid.to_cell(np.asarray(centre)[:2]) // (heightmap.height.shape[0] // 50)
    padded = np.pad(image, CROP)
    r, c = int(cell[0]) + CROP - CROP // 2, int(cell[1]) + CROP - CROP // 2
    return padded[r : r + CROP, c : c + CROP]
