"""One episode's concrete perturbation: drawn once at reset, applied at every look, push and grasp."""

from __future__ import annotations

import colorsys
import dataclasses
import math
from dataclasses import dataclass

import mujoco
import numpy as np

from pushgraspthrow.errors import ConfigError
from pushgraspthrow.grasping.maps import Grasp
from pushgraspthrow.perception.camera import CameraIntrinsics, RGBDFrame
from pushgraspthrow.perturb.camera import StructuredLightNoise, pose_error
from pushgraspthrow.perturb.levels import Perturbations
from pushgraspthrow.pushing.push import Push
from pushgraspthrow.sim.primitives import ARM_ERROR_DEG, ARM_ERROR_M
from pushgraspthrow.sim.scenario import CUBE_HALF, Scenario

CALIBRATION_M, CALIBRATION_DEG = 0.01, 1.0  #: extrinsic error per axis at level 1
FOCAL_ERROR, CENTRE_ERROR_PX = 0.01, 2.0  #: intrinsic error at level 1
CONTROL_M, CONTROL_DEG = ARM_ERROR_M, ARM_ERROR_DEG  #: control error std at level 1
NOMINAL_LATENCY = 0.05  #: the release latency's nominal (trained) upper end [s]
#: An episode's perturbation is drawn from (reset seed, this): the episode's own draws stay as nominal.
PERTURBATION_STREAM = 0x5EED


def active_levels(perturbations: object) -> Perturbations | None:
    """An env's ``perturbations=`` argument: the levels if any is on, None for the nominal cell (or none
    given). Text names them as ``--perturb`` does (``"latency,mass=1.5"``: a training config's domain
    randomisation, drawn anew each episode); anything else is a ConfigError."""
    if perturbations is None:
        return None
    if isinstance(perturbations, str):
        perturbations = Perturbations.parse(perturbations)
    if not isinstance(perturbations, Perturbations):
        raise ConfigError(f"perturbations: expected a Perturbations or its text, got {type(perturbations).__name__}")
    return perturbations if perturbations.active else None


def draw_for_episode(
    levels: Perturbations | None, seed: int | None, env_rng: np.random.Generator
) -> EpisodePerturbation | None:
    """The perturbation of an episode reset with ``seed`` (unseeded: from ``env_rng``), None without levels."""
    if levels is None:
        return None
    entropy = [seed, PERTURBATION_STREAM] if seed is not None else int(env_rng.integers(2**63))
    return EpisodePerturbation.draw(levels, np.random.default_rng(entropy))


def _log_uniform(rng: np.random.Generator, level: float) -> float:
    return float(math.exp(rng.uniform(-1, 1) * math.log(level))) if level > 1 else 1.0


@dataclass
class EpisodePerturbation:
    """What is off in this episode, and the generator its per-look and per-move errors come from."""

    levels: Perturbations
    rng: np.random.Generator
    camera_error: np.ndarray  #: believed camera pose = true pose @ this (4x4)
    depth_bias: float
    friction_scale: float
    mass_scale: float
    table_friction_scale: float
    focal_scale: np.ndarray  #: believed fx, fy = true x this
    centre_shift: np.ndarray  #: believed cx, cy = true + this [px]
    release_latency: float | None  #: this episode's gripper release latency [s] (None: the nominal draw)
    unseen_seed: int | None = None  #: the generator seed of this episode's unseen neighbours (None: off)

    @classmethod
    def draw(cls, levels: Perturbations, rng: np.random.Generator) -> EpisodePerturbation:
        """This episode's perturbation at ``levels``: the per-episode draws are made here, in a fixed order."""
        return cls(
            levels=levels,
            rng=rng,
            camera_error=pose_error(rng, CALIBRATION_M * levels.camera_pose, CALIBRATION_DEG * levels.camera_pose),
            depth_bias=StructuredLightNoise(levels.depth_noise).draw_bias(rng),
            friction_scale=_log_uniform(rng, levels.friction),
            mass_scale=_log_uniform(rng, levels.mass),
            table_friction_scale=_log_uniform(rng, levels.table_friction),
            focal_scale=1 + rng.uniform(-1, 1, 2) * FOCAL_ERROR * levels.intrinsics,
            centre_shift=rng.uniform(-1, 1, 2) * CENTRE_ERROR_PX * levels.intrinsics,
            release_latency=float(rng.uniform(0, NOMINAL_LATENCY * (1 + levels.latency))) if levels.latency else None,
            unseen_seed=int(rng.integers(2**32)) if levels.unseen_objects else None,  # drawn last: the others stay
        )

    # ---------------------------------------------------------------- the world
    def scenario(self, scenario: Scenario) -> Scenario:
        """``scenario`` with every object's friction and mass scaled, and its unseen neighbours."""
        if self.unseen_seed is not None:
            scenario = unseen_neighbours(scenario, self.levels.unseen_objects, np.random.default_rng(self.unseen_seed))
        if self.friction_scale == 1.0 and self.mass_scale == 1.0:
            return scenario
        objects = [
            dataclasses.replace(o, friction=o.friction * self.friction_scale, mass=o.mass * self.mass_scale)
            for o in scenario.objects
        ]
        return dataclasses.replace(scenario, objects=objects)

    def model(self, model: mujoco.MjModel) -> None:
        """Scale the table's friction in a freshly built cell's model."""
        if self.table_friction_scale != 1.0:
            model.geom_friction[model.geom("table").id, 0] *= self.table_friction_scale

    def body(
        self,
        model: mujoco.MjModel,
        data: mujoco.MjData,
        body: int,
        geoms: list[int],
        nominal: tuple[float, np.ndarray, np.ndarray],
    ) -> None:
        """Set one object's mass (and inertia, alike) and friction to its ``nominal`` (mass, inertia, geom
        frictions) scaled: for a cell that lives across episodes (Throw-v0's held cube). A changed mass
        recomputes the model's constants (``mj_setConst``, which leaves ``data`` at qpos0): the solver's
        stale inverse weights otherwise threw a 20% heavier cube 11 m."""
        mass, inertia, friction = nominal
        model.geom_friction[geoms, 0] = friction * self.friction_scale
        if model.body_mass[body] != mass * self.mass_scale:
            model.body_mass[body] = mass * self.mass_scale
            model.body_inertia[body] = inertia * self.mass_scale
            mujoco.mj_setConst(model, data)

    # ---------------------------------------------------------------- the camera
    def believed_intrinsics(self, k: CameraIntrinsics) -> CameraIntrinsics:
        """The intrinsics the robot's calibration holds for a camera whose true ones are ``k``."""
        if self.levels.intrinsics == 0:
            return k
        fx, fy = k.fx * self.focal_scale[0], k.fy * self.focal_scale[1]
        cx, cy = k.cx + self.centre_shift[0], k.cy + self.centre_shift[1]
        return dataclasses.replace(k, fx=float(fx), fy=float(fy), cx=float(cx), cy=float(cy))

    def believed_pose(self, true_pose: np.ndarray) -> np.ndarray:
        """The camera pose the robot's calibration holds."""
        return true_pose @ self.camera_error

    def observe(self, frame: RGBDFrame, believed_pose: np.ndarray, believed_k: CameraIntrinsics) -> RGBDFrame:
        """What the robot gets from an ideal ``frame``: the sensor's depth errors, and its calibration."""
        noisy = StructuredLightNoise(self.levels.depth_noise).apply(frame, self.rng, self.depth_bias)
        return dataclasses.replace(noisy, world_from_camera=believed_pose, intrinsics=believed_k)

    # ---------------------------------------------------------------- the arm
    def _control_error(self) -> tuple[np.ndarray, float]:
        """One move's position [m] and angle [rad] error."""
        xy = self.rng.normal(size=2) * CONTROL_M * self.levels.control
        return xy, math.radians(self.rng.normal() * CONTROL_DEG * self.levels.control)

    def push(self, push: Push) -> Push:
        """The push the arm makes when asked for ``push`` (start and direction off by the control error)."""
        if self.levels.control == 0:
            return push
        xy, turn = self._control_error()
        start = np.array([push.start[0] + xy[0], push.start[1] + xy[1], push.start[2]])
        return dataclasses.replace(push, start=start, direction=math.remainder(push.direction + turn, 2 * math.pi))

    def grasp(self, grasp: Grasp) -> Grasp:
        """The grasp the arm makes when asked for ``grasp``."""
        if self.levels.control == 0:
            return grasp
        xy, turn = self._control_error()
        return dataclasses.replace(grasp, x=grasp.x + xy[0], y=grasp.y + xy[1], angle=grasp.angle + turn)


#: Shapes no training scene has, as (shape, half-size ranges [m]), each within a 5 cm cube's footprint:
#: standing cylinders, balls, flat tiles, tall posts.
UNSEEN_SHAPES = (
    ("cylinder", ((0.012, 0.024), (0.015, 0.045))),
    ("sphere", ((0.012, 0.024),)),
    ("box", ((0.018, 0.024), (0.018, 0.024), (0.008, 0.014))),
    ("box", ((0.01, 0.016), (0.01, 0.016), (0.03, 0.045))),
)
TARGET_HUE_CLEARANCE = 0.15  #: an unseen colour's hue stays this far (of a turn) from the target's green


def unseen_neighbours(scenario: Scenario, share: float, rng: np.random.Generator) -> Scenario:
    """``scenario`` with each neighbour, with probability ``share``, given a colour no scene has (hue away
    from the target's green) and, if it is a 5 cm cube, a shape no scene has within its footprint (so
    it touches nothing it did not touch before). The target is as it was."""
    objects = []
    for o in scenario.objects:
        if o.name == scenario.target or rng.random() >= share:
            objects.append(o)
            continue
        hue = (1 / 3 + rng.uniform(TARGET_HUE_CLEARANCE, 1 - TARGET_HUE_CLEARANCE)) % 1.0
        rgba = (*colorsys.hsv_to_rgb(hue, rng.uniform(0.4, 1.0), rng.uniform(0.35, 0.95)), 1.0)
        new = dataclasses.replace(o, rgba=tuple(float(c) for c in rgba))
        if o.shape == "box" and all(abs(h - CUBE_HALF) < 1e-9 for h in o.size):
            shape, ranges = UNSEEN_SHAPES[int(rng.integers(len(UNSEEN_SHAPES)))]
            size = tuple(float(rng.uniform(lo, hi)) for lo, hi in ranges)
            new = dataclasses.replace(new, shape=shape, size=size)
            new = dataclasses.replace(new, pos=(o.pos[0], o.pos[1], new.half_height))
        objects.append(new)
    return dataclasses.replace(scenario, objects=objects)
