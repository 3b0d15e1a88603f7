"""Throw policies for Task 2: each maps a Throw-v0 observation to an action (the residual on the
taught kernel).

``sac`` / ``ddpg``: SB3 models (shipped as ``policies/throw_<algo>.zip``, learned in the paper's configuration,
and ``policies/throw_<algo>-household.zip``, learned on household objects with the informed state: the
pipeline's; or given files); ``kernel``:
the taught kernel as it is (the zero residual); ``ballistic``: the projectile-motion baseline
:class:`BallisticThrower`.

The ballistic baseline keeps the kernel's start and end angles, times the release for the swing's peak
speed (its midpoint), and picks the duration tau whose predicted release state (forward kinematics of the
throwing pose, tool speed from the shoulder's angular speed) flies, without drag, to the basket centre.
It uses the expected release latency and two constants of the robot, calibrated once by
:meth:`BallisticThrower.calibrate` from kernel throws at a fixed calibration basket (1.3 m straight
ahead): the jaws' opening delay and the ratio of the real to the kinematic release speed (servo
overshoot, object offset from the TCP).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from pushgraspthrow.errors import ConfigError
from pushgraspthrow.sim.cell import JOINT_SPEED_LIMIT
from pushgraspthrow.sim.primitives import SHOULDER
from pushgraspthrow.sim.scenario import BasketSpec
from pushgraspthrow.sim.trajectory import MIN_JERK_PEAK, min_jerk
from pushgraspthrow.throwing.controller import PIPELINE_THROW, ThrowController, shipped_throw_path, shipped_thrower
from pushgraspthrow.weights import Policy, as_policy, load_sb3

if TYPE_CHECKING:
    from pushgraspthrow.envs.throw import ThrowEnv

#: Policy names: learned (shipped as policies/throw_<name>.zip) and the two baselines.
LEARNED = ("sac", "ddpg")
POLICIES = (*LEARNED, "kernel", "ballistic")

GRAVITY = 9.81
LANDING_HEIGHT = 0.06  # object centre height when it reaches the basket floor region [m]


def kernel_throw(obs: np.ndarray) -> np.ndarray:
    """The taught kernel as it is: the zero residual, whatever the basket."""
    return np.zeros(4, dtype=np.float32)


def make_throw_policy(
    name: str, env: ThrowEnv | None = None, policy_file: str | Path | None = None, state: str | None = None
) -> Policy:
    """The ``obs -> action`` callable for a throw policy name; ``ballistic`` needs the (unwrapped)
    Throw env it calibrates on, a learned name reads ``policy_file`` or the shipped weights for ``state``
    (default: the env's, else the paper's)."""
    if name == "kernel":
        return kernel_throw
    if name == "ballistic":
        if env is None:
            raise ConfigError("the ballistic throw policy needs the Throw env it calibrates on")
        return BallisticThrower(env)
    if name in LEARNED:
        state = state or (env.state if env is not None else "paper")
        return as_policy(load_sb3(policy_file or shipped_throw_path(name, state), name, env))
    raise ConfigError(f"throw policy: expected one of {POLICIES}, got {name!r}")


def pipeline_thrower(name: str = PIPELINE_THROW, env: ThrowEnv | None = None) -> ThrowController:
    """The throw of the pipeline (PushGraspThrow-v0, ``pgt demo``) for a throw policy name: a learned one
    with its household weights and the informed state (``throwing.controller.shipped_thrower``), a
    baseline with the paper's; ``env``: the Throw env the ballistic baseline calibrates on."""
    if name in LEARNED:
        return shipped_thrower(name)
    return ThrowController(make_throw_policy(name, env))  # the shipped kernel, the paper's state


class BallisticThrower:
    """Policy ``obs -> action`` for :class:`ThrowEnv` from projectile motion.

    Args:
        env: the (unwrapped) Throw env whose kernel and kinematics are used.
        latency: assumed release latency [s] (default: the middle of the env's range).
    """

    def __init__(self, env: ThrowEnv, latency: float | None = None) -> None:
        self.env = env
        self.latency = float(np.mean(env.latency_range)) if latency is None else latency
        self.opening_delay, self.speed_ratio = 0.0, 1.0
        self.calibrate()

    def calibrate(self, throws: int = 3) -> None:
        """Measure the jaws' opening delay and the release speed ratio from kernel throws."""
        env, k = self.env, self.env.kernel
        basket = BasketSpec(pos=(1.3, 0.0))
        delays, ratios = [], []
        saved = env.latency_range, env.fixed_baskets
        env.latency_range, env.fixed_baskets = (0.0, 0.0), [basket]
        for i in range(throws):
            env.reset(seed=10_000 + i)
            *_, info = env.step(env.action_from_params(k.j_i, k.j_f, k.tau, k.t_r))
            delays.append(info["release_time"] - k.t_r)
            _, v = self._release_state(basket, k.tau, info["release_time"])
            ratios.append(np.linalg.norm(info["release_vel"]) / np.linalg.norm(v))
        env.latency_range, env.fixed_baskets = saved
        self.opening_delay, self.speed_ratio = float(np.mean(delays)), float(np.mean(ratios))

    def _release_state(self, basket: BasketSpec, tau: float, t_release: float) -> tuple[np.ndarray, np.ndarray]:
        """Kinematic tool position and velocity at ``t_release`` into a swing of duration ``tau``."""
        k, skills = self.env.kernel, self.env.skills
        s, ds = min_jerk(t_release / tau)
        q = skills.throw_configuration(k.j_i + (k.j_f - k.j_i) * float(s), basket)
        omega = (k.j_f - k.j_i) * float(ds) / tau
        p, _ = skills.ik.forward(q)
        dq = np.zeros(6)
        dq[SHOULDER] = 1e-5
        return p, (skills.ik.forward(q + dq)[0] - p) / 1e-5 * omega

    def landing_point(self, basket: BasketSpec, tau: float) -> np.ndarray:
        """Predicted (x, y) where a release at the swing's peak speed reaches LANDING_HEIGHT."""
        p, v = self._release_state(basket, tau, tau / 2)
        v = v * self.speed_ratio
        disc = v[2] ** 2 + 2 * GRAVITY * (p[2] - LANDING_HEIGHT)
        t = (v[2] + math.sqrt(max(disc, 0.0))) / GRAVITY
        return p[:2] + v[:2] * t

    def solve_tau(self, basket: BasketSpec) -> float:
        """The duration whose predicted landing is closest to the basket centre."""
        k = self.env.kernel
        tau_min = MIN_JERK_PEAK * abs(k.j_f - k.j_i) / JOINT_SPEED_LIMIT * (1 + 1e-6)
        taus = np.linspace(max(tau_min, 0.3), 2.0, 400)
        goal = np.array(basket.pos)
        errors = [np.linalg.norm(self.landing_point(basket, tau) - goal) for tau in taus]
        return float(taus[int(np.argmin(errors))])

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        basket = BasketSpec(pos=(float(obs[2]), float(obs[3])))
        k = self.env.kernel
        tau = self.solve_tau(basket)
        t_r = max(0.0, tau / 2 - self.latency - self.opening_delay)
        return self.env.action_from_params(k.j_i, k.j_f, tau, t_r)
