"""The networks' reading of the paper's push state (rl/features.py)."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
import torch

from pushgraspthrow.errors import ConfigError
from pushgraspthrow.rl.config import TrainConfig
from pushgraspthrow.rl.features import MAP_SIDE, N_HEIGHTS, NormReLU, PushStateFeatures, number_scaling


def test_the_numbers_read_in_the_actions_units() -> None:
    """A push asked for by action a is, in the scaled numbers, a itself: the network sees the
    target where the action's start would be at the target."""
    from pushgraspthrow.envs.push_grasp import PushGraspEnv

    env = PushGraspEnv(grasp_net=lambda *args: None)
    offset, scale = number_scaling()
    rng = np.random.default_rng(0)
    for a in rng.uniform(-1, 1, (20, 4)):
        push = env.push_from_action(a)
        last_push = np.array([*push.start, push.direction, push.length])
        scaled = (last_push - offset[:5]) / scale[:5]
        np.testing.assert_allclose(scaled[[0, 1, 3, 4]], a, atol=1e-9)
        target = np.array([push.start[0], push.start[1], 0.025])  # a target there reads as the start
        np.testing.assert_allclose(((target - offset[5:8]) / scale[5:8])[:2], a[:2], atol=1e-9)


def test_features_see_the_map_and_the_numbers() -> None:
    space = gym.spaces.Box(-np.inf, np.inf, (MAP_SIDE * MAP_SIDE + 11,), np.float32)
    torch.manual_seed(0)
    features = PushStateFeatures(space)
    obs = torch.rand(3, space.shape[0])
    out = features(obs)
    assert out.shape == (3, features.features_dim)
    moved_map, moved_number = obs.clone(), obs.clone()
    moved_map[:, 1200] += 1.0
    moved_number[:, -6] += 0.1  # the target's x
    assert not torch.allclose(features(moved_map), out) and not torch.allclose(features(moved_number), out)


def test_features_refuse_another_state() -> None:
    with pytest.raises(ConfigError, match="2511-number push state"):
        PushStateFeatures(gym.spaces.Box(-1, 1, (523,), np.float32))
    with pytest.raises(ConfigError, match="features"):
        TrainConfig.default("push", "sac").replace(features="resnet")


class _PushShapes(gym.Env):
    """Random 2511-number states, the push action's space, a random reward."""

    observation_space = gym.spaces.Box(-np.inf, np.inf, (MAP_SIDE * MAP_SIDE + 11,), np.float32)
    action_space = gym.spaces.Box(-1.0, 1.0, (4,), np.float32)

    def reset(self, *, seed: int | None = None, options: dict | None = None) -> tuple[np.ndarray, dict]:
        super().reset(seed=seed)
        return self.np_random.random(self.observation_space.shape, np.float32), {}

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict]:
        obs = self.np_random.random(self.observation_space.shape, np.float32)
        return obs, float(self.np_random.random()), bool(self.np_random.random() < 0.2), False, {}


@pytest.mark.parametrize(
    ("algo", "layer_norm", "policy"),
    [("sac", True, "MlpPolicy"), ("sac", False, "MlpPolicy"), ("ddpg", False, "MlpPolicy"),
     ("sac", True, "paper_actor_relative"), ("ddpg", True, "paper_actor_relative")],
)  # fmt: skip
def test_cnn_features_train_saved_and_loaded(algo: str, layer_norm: bool, policy: str, tmp_path) -> None:
    """With the CNN features (and normalised hidden layers) the sped-up updates are SB3's own, and the
    saved policy acts the same."""
    from stable_baselines3 import DDPG, SAC

    from pushgraspthrow.rl.features import NormReLU
    from pushgraspthrow.rl.policies import POLICIES
    from pushgraspthrow.rl.train import policy_kwargs, speed_up_updates

    kwargs = policy_kwargs(TrainConfig.default("push", algo).replace(net_arch=[16, 16], layer_norm=layer_norm))
    assert (kwargs.get("activation_fn") is NormReLU) == layer_norm
    cls = {"sac": SAC, "ddpg": DDPG}[algo]

    def trained(fast: bool) -> object:
        model = cls(
            POLICIES[policy][algo],
            _PushShapes(),
            learning_starts=0,
            batch_size=8,
            buffer_size=100,
            seed=0,
            policy_kwargs=kwargs,
            device="cpu",
        )
        if fast:
            speed_up_updates(model)
        before = [p.detach().clone() for p in model.critic.features_extractor.parameters()]
        model.learn(30)
        assert not all(torch.equal(a, b) for a, b in zip(before, model.critic.features_extractor.parameters()))
        return model

    stock, fast = trained(False), trained(True)
    assert all(torch.equal(a, b) for a, b in zip(stock.policy.parameters(), fast.policy.parameters(), strict=True))
    fast.save(tmp_path / "m.zip")
    loaded = cls.load(tmp_path / "m.zip", device="cpu")
    obs = _PushShapes().reset(seed=1)[0]
    np.testing.assert_array_equal(loaded.predict(obs, deterministic=True)[0], fast.predict(obs, deterministic=True)[0])


def test_norm_relu_bounds_what_a_layer_hands_on() -> None:
    x = torch.randn(5, 256) * 1000
    out = NormReLU()(x)
    assert out.shape == x.shape and (out >= 0).all() and out.pow(2).sum(dim=1).max() <= 256 + 1e-3
    assert torch.allclose(NormReLU()(x * 7 + 3), out, atol=1e-4)  # the scale of the input is gone


class _TimedPushShapes(_PushShapes):
    observation_space = gym.spaces.Box(-np.inf, np.inf, (MAP_SIDE * MAP_SIDE + 12,), np.float32)


@pytest.mark.parametrize(
    ("algo", "policy"),
    [
        ("sac", "paper_actor"),
        ("ddpg", "paper_actor"),
        ("sac", "paper_actor_relative"),
        ("ddpg", "paper_actor_relative"),
    ],
)
def test_the_paper_actor_is_blind_to_the_push_count_and_the_critic_is_not(algo: str, policy: str, tmp_path) -> None:
    from stable_baselines3 import DDPG, SAC

    from pushgraspthrow.errors import ConfigError
    from pushgraspthrow.rl.policies import POLICIES
    from pushgraspthrow.rl.train import policy_kwargs
    from pushgraspthrow.weights import load_sb3

    config = TrainConfig.default("push", algo).replace(net_arch=[16, 16], policy=policy)
    cls = {"sac": SAC, "ddpg": DDPG}[algo]
    model = cls(POLICIES[policy][algo], _TimedPushShapes(), buffer_size=10, seed=0, device="cpu",
                policy_kwargs=policy_kwargs(config))  # fmt: skip
    assert model.actor.features_extractor.features_dim + 1 == model.critic.features_extractor.features_dim
    obs = torch.rand(4, MAP_SIDE * MAP_SIDE + 12)
    later = obs.clone()
    later[:, -1] = 0.8  # four pushes made
    with torch.no_grad():
        assert (
            torch.equal(model.actor(obs), model.actor(later))
            if algo == "ddpg"
            else torch.equal(model.actor(obs, deterministic=True), model.actor(later, deterministic=True))
        )
        action = torch.zeros(4, 4)
        assert not torch.allclose(model.critic(obs, action)[0], model.critic(later, action)[0])
    model.save(tmp_path / "m.zip")
    assert type(load_sb3(tmp_path / "m.zip", algo).policy) is POLICIES[policy][algo]
    other = "ddpg" if algo == "sac" else "sac"
    with pytest.raises(ConfigError, match=f"a {algo.upper()} model"):
        load_sb3(tmp_path / "m.zip", other)
    with pytest.raises(ConfigError, match="push_cnn"):
        config.replace(features="flat")


def test_time_in_state_ends_the_observation_with_the_pushes_made() -> None:
    from pushgraspthrow.envs.push_grasp import PushGraspEnv

    env = PushGraspEnv(jaw_check=True, grasp_threshold=0.1, sim="fast", time_in_state=True, beta="network")
    obs, _ = env.reset(seed=2)
    assert obs.shape == (2512,) and obs[-1] == 0.0 and env.observation_space.contains(obs)
    obs, *_ = env.step(np.array([-0.9, -0.9, 0.0, -1.0], np.float32))  # a short push in a corner: no grasp yet
    assert obs[-1] == pytest.approx(1 / 5)


def test_the_relative_critic_sees_the_push_from_the_target() -> None:
    """A push that starts 10 cm behind the target (-x) heading at it reads offset (-0.5, 0) in action
    units and turn 0; the same start heading away reads turn pi."""
    from pushgraspthrow.rl.policies import target_relative

    obs = torch.zeros(2, MAP_SIDE * MAP_SIDE + 11)
    obs[:, MAP_SIDE * MAP_SIDE + 5 : MAP_SIDE * MAP_SIDE + 7] = torch.tensor([0.45, 0.05])  # the target
    start = torch.tensor([(0.35 - 0.45) / 0.2, 0.05 / 0.2])  # 10 cm short of it along x
    actions = torch.stack([torch.cat([start, torch.tensor([0.0, 0.0])]), torch.cat([start, torch.tensor([1.0, 0.0])])])
    rel = target_relative(obs, actions)
    assert torch.allclose(rel[:, :2], torch.tensor([[-0.5, 0.0], [-0.5, 0.0]]), atol=1e-6)
    assert torch.allclose(rel[0, 2:], torch.tensor([1.0, 0.0]), atol=1e-6)
    assert torch.allclose(rel[1, 2:], torch.tensor([-1.0, 0.0]), atol=1e-5)


class _HeightsPushShapes(_PushShapes):
    observation_space = gym.spaces.Box(-np.inf, np.inf, (MAP_SIDE * MAP_SIDE + 12 + N_HEIGHTS,), np.float32)


@pytest.mark.parametrize("algo", ["sac", "ddpg"])
def test_the_paper_actor_is_blind_to_the_heightmap_and_the_critic_is_not(algo: str) -> None:
    from stable_baselines3 import DDPG, SAC

    from pushgraspthrow.rl.policies import POLICIES
    from pushgraspthrow.rl.train import policy_kwargs

    config = TrainConfig.default("push", algo).replace(net_arch=[16, 16])
    cls = {"sac": SAC, "ddpg": DDPG}[algo]
    model = cls(POLICIES[config.policy][algo], _HeightsPushShapes(), buffer_size=10, seed=0, device="cpu",
                policy_kwargs=policy_kwargs(config))  # fmt: skip
    assert model.critic.features_extractor.cnn[1].in_channels == 2  # the heights under the grasp map
    assert model.actor.features_extractor.cnn[1].in_channels == 1
    obs = torch.rand(4, _HeightsPushShapes.observation_space.shape[0])
    other_heights = obs.clone()
    other_heights[:, -N_HEIGHTS:] = torch.rand(4, N_HEIGHTS) * 3
    with torch.no_grad():
        act = model.actor if algo == "ddpg" else lambda o: model.actor(o, deterministic=True)
        assert torch.equal(act(obs), act(other_heights))
        action = torch.zeros(4, 4)
        assert not torch.allclose(model.critic(obs, action)[0], model.critic(other_heights, action)[0])


def test_heightmap_in_state_ends_the_observation_with_the_pooled_heights() -> None:
    from pushgraspthrow.envs.push_grasp import PushGraspEnv
    from pushgraspthrow.grasping.maps import max_pool

    env = PushGraspEnv(
        jaw_check=True, grasp_threshold=0.1, sim="fast", time_in_state=True, heightmap_in_state=True, beta="network"
    )
    obs, _ = env.reset(seed=2)
    assert obs.shape == (2512 + N_HEIGHTS,) and env.observation_space.contains(obs)
    heights = obs[-N_HEIGHTS:].reshape(MAP_SIDE, MAP_SIDE)
    np.testing.assert_allclose(heights, np.clip(max_pool(env.view.heightmap.height) * 10, 0, 3), atol=1e-6)
    assert heights.max() > 0.4  # a 5 cm cube reads 0.5 dm
    assert obs[2511] == 0.0  # the push count stays where time_in_state puts it
