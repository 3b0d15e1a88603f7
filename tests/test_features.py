"""The networks' reading of the paper's push state (rl/features.py)."""

from __future__ import annotations

import math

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
    """With the CNN features (and normalised hidden layers) the sped-up updates are SB3's own (to float
    rounding: SB3's critic's first layer is split at the action), and the saved policy acts the same."""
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
    same = zip(stock.policy.parameters(), fast.policy.parameters(), strict=True)
    assert all(torch.allclose(a, b, atol=1e-5) for a, b in same)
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

    config = TrainConfig.default("push", algo).replace(net_arch=[16, 16], policy="paper_actor_relative")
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


def _cell(x: float, y: float) -> tuple[int, int]:
    """The 50 x 50 map's cell (row along world x) at (x, y)."""
    from pushgraspthrow.sim.layout import WORKSPACE

    x0, x1, y0, y1 = WORKSPACE
    return int((x - x0) / (x1 - x0) * MAP_SIDE), int((y - y0) / (y1 - y0) * MAP_SIDE)


def test_a_frame_crop_turns_the_scene_into_the_push_frame() -> None:
    """A hot cell 5 cm ahead of the target (+x) lies ahead along a push heading +x, on the right of one
    heading +y; beyond the workspace the crop reads the wall value."""
    from pushgraspthrow.rl.features import FRAME_CELLS, FRAME_HALF, frame_crop

    maps = torch.zeros(2, 1, MAP_SIDE, MAP_SIDE)
    maps[:, 0, _cell(0.504, 0.004)[0], _cell(0.504, 0.004)[1]] = 1.0  # the cell whose centre is (0.504, 0.004)
    target = torch.tensor([[0.454, 0.004], [0.454, 0.004]])
    crop = frame_crop(maps, torch.tensor([0.0]), target, torch.tensor([0.0, math.pi / 2]))
    cell = 2 * FRAME_HALF / FRAME_CELLS

    def at(offset: float) -> int:  # the crop index of a cell centre `offset` metres from its middle
        return int((offset + FRAME_HALF) / cell)

    for i, (along, across) in enumerate([(0.05, 0.0), (0.0, -0.05)]):
        row, col = np.unravel_index(int(crop[i, 0].argmax()), crop.shape[2:])
        assert abs(row - at(along)) <= 1 and abs(col - at(across)) <= 1
    corner = frame_crop(maps[:1], torch.tensor([0.6]), torch.tensor([[0.26, -0.19]]), torch.tensor([0.0]))
    assert corner[0, 0, 0, 0] == pytest.approx(0.6) and corner[0, 0, -1, -1] == pytest.approx(0.0)


def test_the_push_frame_draws_the_push() -> None:
    """A push starting 10 cm behind the target heading at it, 15 cm long: along -1, across 0, length 1.5
    (in 10 cm); its stroke covers the crop's middle column from 10 cm behind to 5 cm past the target."""
    from pushgraspthrow.rl.features import FRAME_CELLS, frame_cells
    from pushgraspthrow.rl.policies import push_frame

    obs = torch.zeros(1, MAP_SIDE * MAP_SIDE + 11)
    obs[0, MAP_SIDE * MAP_SIDE + 5 : MAP_SIDE * MAP_SIDE + 7] = torch.tensor([0.45, 0.05])
    start = [(0.35 - 0.45) / 0.2, 0.05 / 0.2]
    crop, numbers = push_frame(obs, torch.tensor([[*start, 0.0, 0.5]]))
    assert crop.shape == (1, 2, FRAME_CELLS, FRAME_CELLS)  # the grasp map and the stroke, no heightmap
    assert torch.allclose(numbers, torch.tensor([[-1.0, 0.0, 1.5]]), atol=1e-5)
    stroke = crop[0, 1]
    cells = frame_cells()
    middle = int(torch.argmin(cells.abs()))
    on = (cells > -0.09) & (cells < 0.04)
    assert (stroke[on, middle] > 0.5).all() and (stroke[~((cells > -0.11) & (cells < 0.06)), middle] < 0.1).all()
    assert (stroke[:, (cells.abs() > 0.03)] < 0.01).all()


class _FramePushShapes(_PushShapes):
    """Push states with the push count and the heightmap, the target near the middle."""

    observation_space = gym.spaces.Box(-np.inf, np.inf, (MAP_SIDE * MAP_SIDE + 12 + N_HEIGHTS,), np.float32)

    def _obs(self) -> np.ndarray:
        obs = self.np_random.random(self.observation_space.shape, np.float32)
        obs[MAP_SIDE * MAP_SIDE + 5 : MAP_SIDE * MAP_SIDE + 7] = 0.45 + 0.05 * obs[0], 0.05 * obs[1]
        return obs

    def reset(self, *, seed: int | None = None, options: dict | None = None) -> tuple[np.ndarray, dict]:
        super().reset(seed=seed)
        return self._obs(), {}

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict]:
        return self._obs(), float(self.np_random.random()), bool(self.np_random.random() < 0.2), False, {}


@pytest.mark.parametrize("algo", ["sac", "ddpg"])
def test_the_push_frame_policy(algo: str, tmp_path) -> None:
    """The actor reads the paper's state only and, with a zero output layer, starts its push at the
    target; the critic sees the heights near the target, not those far from it; the policy learns,
    saves and loads."""
    from stable_baselines3 import DDPG, SAC

    from pushgraspthrow.rl.policies import POLICIES
    from pushgraspthrow.rl.train import policy_kwargs, speed_up_updates
    from pushgraspthrow.weights import load_sb3

    config = TrainConfig.default("push", algo).replace(net_arch=[16, 16], policy="push_frame", layer_norm=True)
    cls = {"sac": SAC, "ddpg": DDPG}[algo]
    model = cls(POLICIES["push_frame"][algo], _FramePushShapes(), learning_starts=0, batch_size=8, buffer_size=100,
                seed=0, device="cpu", policy_kwargs=policy_kwargs(config))  # fmt: skip
    speed_up_updates(model)
    env = _FramePushShapes()
    obs = torch.as_tensor(np.stack([env.reset(seed=s)[0] for s in range(4)]))
    act = model.actor if algo == "ddpg" else (lambda o: model.actor(o, deterministic=True))
    unseen = obs.clone()
    unseen[:, -N_HEIGHTS - 1] = 0.8  # the push count
    unseen[:, -N_HEIGHTS:] = torch.rand(4, N_HEIGHTS) * 3
    far, near = obs.clone(), obs.clone()
    heights_far = far[:, -N_HEIGHTS:].reshape(4, MAP_SIDE, MAP_SIDE)
    heights_far[:, :, :5] = 2.0  # y < -0.16 m: more than 16 cm from any of these targets
    heights_near = near[:, -N_HEIGHTS:].reshape(4, MAP_SIDE, MAP_SIDE)
    heights_near[:, 22:28, 22:28] = 2.0
    action = torch.zeros(4, 4)
    with torch.no_grad():
        assert torch.equal(act(obs), act(unseen))
        assert torch.equal(model.critic(obs, action)[0], model.critic(far, action)[0])
        assert not torch.allclose(model.critic(obs, action)[0], model.critic(near, action)[0])
        last = model.actor.mu if algo == "sac" else model.actor.mu[-2]
        last.weight.zero_()
        last.bias.zero_()
        target = (obs[:, MAP_SIDE * MAP_SIDE + 5 : MAP_SIDE * MAP_SIDE + 7] - torch.tensor([0.45, 0.0])) / 0.2
        assert torch.allclose(act(obs)[:, :2], target, atol=1e-5)
    before = [p.detach().clone() for p in model.critic.frame_cnn.parameters()]
    model.learn(30)
    assert not all(torch.equal(a, b) for a, b in zip(before, model.critic.frame_cnn.parameters(), strict=True))
    model.save(tmp_path / "m.zip")
    loaded = load_sb3(tmp_path / "m.zip", algo)
    assert type(loaded.policy) is POLICIES["push_frame"][algo]
    o = env.reset(seed=9)[0]
    np.testing.assert_array_equal(loaded.predict(o, deterministic=True)[0], model.predict(o, deterministic=True)[0])


def test_the_critics_push_is_the_one_the_env_makes() -> None:
    from pushgraspthrow.envs.push_grasp import PushGraspEnv
    from pushgraspthrow.rl.policies import paper_push

    env = PushGraspEnv(grasp_net=lambda *args: None)
    actions = np.random.default_rng(1).uniform(-1, 1, (20, 4))
    start, direction, length = paper_push(torch.as_tensor(actions))
    for i, a in enumerate(actions):
        push = env.push_from_action(a)
        np.testing.assert_allclose(start[i].numpy(), push.start[:2], atol=1e-9)
        assert (float(direction[i]), float(length[i])) == pytest.approx((push.direction, push.length), abs=1e-9)
