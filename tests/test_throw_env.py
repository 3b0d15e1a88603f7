"""Throw-v0: Gymnasium/SB3 API conformance, the paper's MDP, determinism and bad actions."""

from __future__ import annotations

import warnings

import gymnasium as gym
import numpy as np
import pytest

import pushgraspthrow  # noqa: F401  (registers the env ids)
from pushgraspthrow.envs.throw import ThrowEnv
from pushgraspthrow.errors import ActionError, ConfigError
from pushgraspthrow.perturb import Perturbations
from pushgraspthrow.sim.cell import JOINT_SPEED_LIMIT
from pushgraspthrow.sim.scenario import BasketSpec
from pushgraspthrow.sim.trajectory import MIN_JERK_PEAK


@pytest.fixture(scope="module")
def env() -> ThrowEnv:
    return gym.make("pushgraspthrow/Throw-v0").unwrapped


def test_check_env_passes_without_warnings(env: ThrowEnv) -> None:
    from gymnasium.utils.env_checker import check_env
    from stable_baselines3.common.env_checker import check_env as sb3_check_env

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(env)
        sb3_check_env(env)


def test_observation_is_the_papers_state(env: ThrowEnv) -> None:
    obs, info = env.reset(seed=3)
    k, b = env.kernel, info["basket"]
    assert obs.shape == (10,) and obs.dtype == np.float32
    np.testing.assert_allclose(obs[[0, 1, 8, 9]], [k.j_i, k.j_f, k.t_r, k.tau], atol=1e-5)
    np.testing.assert_allclose(obs[2:4], b.pos, atol=1e-5)
    assert obs[5] == pytest.approx(np.hypot(obs[6], obs[7]), abs=1e-5)
    assert 1.0 <= b.distance <= 1.6  # beyond the 0.85 m reach


def test_one_throw_per_episode_and_reward(env: ThrowEnv) -> None:
    env.reset(seed=4)
    obs, reward, terminated, truncated, info = env.step(np.zeros(4, dtype=np.float32))
    assert terminated and not truncated
    rest, b = np.array(info["rest_pos"]), info["basket"]
    distance = np.hypot(rest[0] - b.pos[0], rest[1] - b.pos[1])
    assert reward == (1.0 if info["success"] else pytest.approx(-distance))
    assert info["success"] == b.contains(rest)
    assert obs[5] == pytest.approx(distance, abs=1e-4)  # dist now measured from where it came to rest


def test_the_centred_reward_pays_a_throw_in_by_how_near_the_centre_it_rests() -> None:
    # the same throws under both rewards: the outcome is the same, only a success's reward differs
    paper, centred = ThrowEnv(), ThrowEnv(reward="centred")
    seen = set()
    for seed in range(6):
        outcomes = []
        for env in (paper, centred):
            env.reset(seed=seed)
            _, reward, _, _, info = env.step(np.array([0.0, 0.0, 0.0, 0.1 * seed - 0.2], np.float32))
            rest, b = np.array(info["rest_pos"]), info["basket"]
            outcomes.append((reward, info["success"], np.hypot(rest[0] - b.pos[0], rest[1] - b.pos[1])))
        (r_paper, ok, d), (r_centred, ok_centred, d_centred) = outcomes
        assert ok == ok_centred and d == pytest.approx(d_centred)
        if ok:
            assert r_paper == 1.0 and r_centred == pytest.approx(1.0 - 0.5 * min(d / 0.15, 1.0) ** 2)
        else:
            assert r_paper == r_centred == pytest.approx(-d)
        seen.add(ok)
    assert seen == {True, False}  # both branches were played


def test_same_seed_same_episode(env: ThrowEnv) -> None:
    a = np.array([0.2, -0.1, 0.3, 0.1], dtype=np.float32)
    runs = []
    for _ in range(2):
        obs, _ = env.reset(seed=11)
        runs.append((obs, *env.step(a)[:2]))
    np.testing.assert_array_equal(runs[0][0], runs[1][0])
    np.testing.assert_array_equal(runs[0][1], runs[1][1])
    assert runs[0][2] == runs[1][2]


def test_actions_map_to_executable_throws(env: ThrowEnv) -> None:
    env.reset(seed=0)
    j_i, j_f, tau, t_r = env.params_from_action([-1.0, 1.0, -1.0, 1.0])  # widest swing, shortest time
    assert MIN_JERK_PEAK * abs(j_f - j_i) / tau <= JOINT_SPEED_LIMIT + 1e-9
    assert 0.0 <= t_r < tau
    assert env.params_from_action([5.0, 0, 0, 0]) == env.params_from_action([1.0, 0, 0, 0])  # clipped
    with pytest.raises(ActionError, match="finite"):
        env.step(np.array([np.nan, 0, 0, 0], dtype=np.float32))
    with pytest.raises(ActionError, match="4 numbers"):
        env.step(np.zeros(3, dtype=np.float32))
    env.reset(seed=0)
    info = env.step(np.array([1e6, -50.0, 1.5, 0.0]))[4]
    assert info["action_clipped"] and info["params"] == env.params_from_action([1.0, -1.0, 1.0, 0.0])
    assert info["is_success"] == info["success"]
    env.reset(seed=0)
    assert not env.step(np.zeros(4))[4]["action_clipped"]


def test_fixed_baskets_and_config_errors() -> None:
    baskets = [BasketSpec(pos=(1.2, 0.1)), BasketSpec(pos=(1.5, -0.2))]
    env = ThrowEnv(baskets=baskets, latency=(0.0, 0.0))
    seen = [env.reset(seed=i)[1]["basket"].pos for i in range(3)]
    assert seen == [(1.2, 0.1), (1.5, -0.2), (1.2, 0.1)]
    with pytest.raises(ConfigError, match="latency"):
        ThrowEnv(latency=(0.2, 0.1))


def test_rgb_array_rendering() -> None:
    env = ThrowEnv(render_mode="rgb_array")
    env.reset(seed=0)
    frame = env.render()
    assert frame.shape == (360, 480, 3) and frame.dtype == np.uint8 and frame.std() > 5
    env.close()
    assert ThrowEnv().render() is None


def test_the_physical_basket_moves_with_each_episode(env: ThrowEnv) -> None:
    # The basket's walls and floor must stand where the goal says, not where the cell was built.
    m, d = env.cell.model, env.cell.data
    for seed in (1, 2):
        env.reset(seed=seed)
        floor = d.geom_xpos[m.geom("basket_floor").id]
        np.testing.assert_allclose(floor[:2], env.basket.pos, atol=1e-9)
        wall = d.geom_xpos[m.geom("basket_wall0").id][:2] - env.basket.pos  # the far wall, along the yaw
        assert wall @ [np.cos(env.basket.yaw), np.sin(env.basket.yaw)] == pytest.approx(0.155, abs=1e-6)
        env.cell.reset()  # a plain reset keeps the last pose
        np.testing.assert_allclose(d.geom_xpos[m.geom("basket_floor").id][:2], env.basket.pos, atol=1e-9)


def test_registrations_declare_the_envs_time_limits() -> None:
    from pushgraspthrow.envs.config import preset

    max_pushes = preset("paper").max_pushes
    limits = {
        env_id: gym.spec(f"pushgraspthrow/{env_id}").max_episode_steps
        for env_id in ("Throw-v0", "PushGrasp-v0", "PushGraspThrow-v0")
    }
    assert limits == {"Throw-v0": 1, "PushGrasp-v0": max_pushes, "PushGraspThrow-v0": 5}


def test_sb3_logs_the_success_rate() -> None:
    from stable_baselines3 import SAC

    model = SAC("MlpPolicy", gym.make("pushgraspthrow/Throw-v0"), learning_starts=100, seed=0, device="cpu")
    model.learn(8)
    assert len(model.ep_success_buffer) == 8  # read from info["is_success"], as rollout/success_rate


def test_household_objects_are_drawn_grasped_and_named() -> None:
    env = ThrowEnv(objects="household", grasp_offset=0.01, grasp_turn_deg=15)
    kinds, shapes = set(), set()
    for seed in range(8):
        _, info = env.reset(seed=seed)
        kinds.add(info["object"])
        shapes.add(int(env.cell.model.geom_type[env._cube_geoms[0]]))
        assert env.cell.object_pos(0)[2] > 0.2  # held up at the throwing pose, not left on the table
    assert len(kinds) >= 3 and len(shapes) >= 2
    _, info = env.reset(seed=3)
    again = ThrowEnv(objects="household", grasp_offset=0.01, grasp_turn_deg=15)
    _, info_again = again.reset(seed=3)
    assert info_again["object"] == info["object"] and env.held == again.held  # seeded


def test_informed_state_holds_what_the_robot_measured_only() -> None:
    env = ThrowEnv(objects="cube", grasp_turn_deg=10, state="informed")
    obs, _ = env.reset(seed=0)
    assert obs.shape == (16,) and env.observation_space.contains(obs)
    half_long, half_short, height, along, across, opening = obs[10:]
    assert abs(half_long - 0.025) < 0.006 and abs(half_short - 0.025) < 0.006 and abs(height - 0.05) < 0.005
    assert abs(along) < 0.006 and abs(across) < 0.006 and 0.04 < opening < 0.06  # held at its middle
    heavier = ThrowEnv(objects="cube", grasp_turn_deg=10, state="informed", perturbations=Perturbations(mass=2.0))
    assert np.array_equal(heavier.reset(seed=0)[0], obs)  # the simulator's mass is not in the state
    offset = ThrowEnv(objects="cube", grasp_offset=0.015, state="informed")
    alongs = [offset.reset(seed=s)[0][13] for s in range(6)]
    assert max(abs(a) for a in alongs) > 0.005  # an off-centre grasp shows in the state


def test_basket_half_size_sets_what_counts_as_in() -> None:
    env = ThrowEnv(basket_half_size=0.1)
    env.reset(seed=0)
    assert env.basket.half_size == 0.1
    inside = np.array([env.basket.pos[0] + 0.09, env.basket.pos[1], 0.02])
    assert env.basket.contains(inside) and not env.basket.contains(inside + [0.02, 0, 0])


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"objects": "anvils"}, "objects"),
        ({"grasp_offset": 0.2}, "grasp_offset"),
        ({"grasp_turn_deg": -1}, "grasp_turn_deg"),
        ({"basket_half_size": 0.01}, "basket_half_size"),
        ({"state": "oracle"}, "state"),
        ({"reward": "dense"}, "reward"),
    ],
)
def test_bad_held_object_settings(kwargs: dict, match: str) -> None:
    with pytest.raises(ConfigError, match=match):
        ThrowEnv(**kwargs)


def test_an_object_pool_is_grasped_once_and_seeded() -> None:
    env = ThrowEnv(objects="household", object_pool=4)
    held = [h.held for h in env._pool]
    assert held == [h.held for h in ThrowEnv(objects="household", object_pool=4)._pool]
    starts = set()
    for seed in range(12):
        env.reset(seed=seed)
        assert env.held in held
        starts.add(held.index(env.held))
    assert len(starts) >= 3
    assert ThrowEnv(object_pool=8)._pool == []  # the paper's cube is held once anyway
    with pytest.raises(ConfigError, match="object_pool"):
        ThrowEnv(objects="household", object_pool=-1)
