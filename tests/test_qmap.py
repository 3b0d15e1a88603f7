"""The learned push-value map: its candidate pushes, its image, its network's symmetry, its training and loading."""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest
import torch

from pushgraspthrow.envs.config import PushGraspConfig
from pushgraspthrow.errors import ActionError, ConfigError
from pushgraspthrow.grasping.maps import max_pool
from pushgraspthrow.pushing import candidates as C
from pushgraspthrow.rl.qmap import PushValueMap
from pushgraspthrow.sim.scenario import draw_cubic

CANDIDATES = dict(state="candidates", action="candidates", sim="fast", jaw_check=True, grasp_threshold=0.1)


@pytest.fixture(scope="module")
def env():
    e = gym.make("pushgraspthrow/PushGrasp-v0", **CANDIDATES).unwrapped
    e.reset(seed=0, options={"scenario": draw_cubic(np.random.default_rng(3))})
    return e


@pytest.mark.parametrize("drags", [False, True])
def test_a_candidate_index_names_direction_kind_and_start(drags) -> None:
    kinds = C.n_kinds(drags)
    index = ((5 * kinds + 1) * C.GRID + 3) * C.GRID + 12
    assert C.candidate(index, drags) == (5, 1, 3, 12)
    for i in range(0, C.n_candidates(drags), 97):
        d, k, row, col = C.candidate(i, drags)
        assert ((d * kinds + k) * C.GRID + row) * C.GRID + col == i
    with pytest.raises(ValueError, match=f"outside 0..{C.n_candidates(drags) - 1}"):
        C.candidate(C.n_candidates(drags), drags)
    assert C.n_candidates(False) == 8192 and C.n_candidates(True) == 12288


def test_candidate_pushes_span_the_target_in_every_direction(env) -> None:
    view = env.view
    centre = C.image_centre(view)
    assert np.abs(centre - view.anchor[:2]).max() <= C.CELL / 2 + 1e-9  # the map corner nearest the target
    first, last = C.candidate_push(0, view), C.candidate_push(C.n_candidates(False) - 1, view)
    assert first.start[:2] == pytest.approx(centre - 7.5 * C.PITCH)
    assert first.direction == 0.0 and first.length == C.PUSH_LENGTH and first.start[2] == pytest.approx(0.025)
    assert last.start[:2] == pytest.approx(centre + 7.5 * C.PITCH)
    assert last.direction == pytest.approx(math.remainder(15 * math.pi / 8, 2 * math.pi))
    assert last.start[2] > view.target.height  # the second kind sweeps over the target's top
    assert not first.drag and not last.drag


def test_a_drag_candidate_presses_on_what_the_map_shows_under_its_start(env) -> None:
    view, grid = env.view, env.view.heightmap.grid
    on_target = C.candidate_push(
        ((0 * 3 + 2) * C.GRID + 7) * C.GRID + 7, view, drags=True
    )  # kind 2, next to the centre
    assert on_target.drag and on_target.direction == 0.0 and on_target.length == C.PUSH_LENGTH
    assert on_target.start[:2] == pytest.approx(C.image_centre(view) - 0.5 * C.PITCH)
    assert on_target.start[2] == pytest.approx(view.heightmap.height[tuple(grid.clipped_cell(on_target.start[:2]))])
    assert on_target.start[2] > 0.04  # the 5 cm target's top
    pushes = [C.candidate_push(((4 * 3 + k) * C.GRID + 7) * C.GRID + 7, view, drags=True) for k in range(2)]
    assert [p.drag for p in pushes] == [False, False] and pushes[0].start[2] == pytest.approx(0.025)


def test_an_env_with_drags_offers_them_and_makes_them(env) -> None:
    dragging = gym.make("pushgraspthrow/PushGrasp-v0", **CANDIDATES, drags=True).unwrapped
    assert dragging.action_space.n == 12288 and dragging.observation_space == env.observation_space
    dragging.reset(seed=0, options={"scenario": draw_cubic(np.random.default_rng(3))})
    index = ((0 * 3 + 2) * C.GRID + 7) * C.GRID + 7
    assert dragging.push_from_action(np.int64(index)).drag
    before = dragging.cell.object_pos(dragging.cell.scenario.target_index)
    _, _, _, _, info = dragging.step(index)
    moved = dragging.cell.object_pos(dragging.cell.scenario.target_index) - before
    assert moved[0] > 0.03  # the target, pressed on its top, came along (direction 0: +x)
    with pytest.raises(ConfigError, match="drags: only with action 'candidates'"):
        PushGraspConfig(drags=True)


def test_the_image_shows_heights_target_quality_workspace_and_budget(env) -> None:
    obs = env._observation()
    assert obs.shape == env.observation_space.shape == (5, C.CROP, C.CROP) and obs.dtype == np.uint8
    r, c = C.crop_origin(env.view)
    heights = np.pad(np.clip(max_pool(env.view.heightmap.height) * 1000, 0, 255), C.CROP)  # off the map: 0
    window = heights[r + C.CROP : r + 2 * C.CROP, c + C.CROP : c + 2 * C.CROP]
    assert np.array_equal(obs[0], np.rint(window).astype(np.uint8)) and obs[0].max() >= 45  # 5 cm cubes
    assert obs[1, C.GRID - 2 : C.GRID + 2, C.GRID - 2 : C.GRID + 2].min() == 255  # the target at the centre
    assert obs[1].sum() < 255 * 100  # and nothing else is it
    inside = np.zeros((C.CROP, C.CROP), bool)
    rows, cols = np.arange(r, r + C.CROP), np.arange(c, c + C.CROP)
    inside[np.ix_((rows >= 0) & (rows < 50), (cols >= 0) & (cols < 50))] = True
    assert np.array_equal(obs[3] == 255, inside) and not obs[3][~inside].any()
    assert not obs[4].any()  # no push made yet


@pytest.mark.parametrize("kinds", [2, 3])
def test_a_quarter_turn_of_the_scene_turns_the_value_map(kinds) -> None:
    torch.manual_seed(0)
    net = PushValueMap(8, kinds)
    x = torch.randint(0, 256, (2, len(C.CHANNELS), C.CROP, C.CROP), dtype=torch.uint8)
    with torch.no_grad():
        q = net(x).reshape(2, C.DIRECTIONS, net.kinds, C.GRID, C.GRID)
        turned = net(torch.rot90(x, 1, dims=(2, 3))).reshape(q.shape)  # the scene turned by +90 deg
    expected = torch.rot90(torch.roll(q, 4, dims=1), 1, dims=(3, 4))  # direction d -> d + 4, starts turned with it
    assert torch.allclose(turned, expected, atol=1e-5)
    assert not torch.allclose(q[:, 0], q[:, 1], atol=1e-3)  # and the directions differ


@pytest.mark.parametrize("kinds", [2, 3])
def test_the_chosen_values_are_the_full_maps(kinds) -> None:
    net = PushValueMap(8, kinds)
    x = torch.randint(0, 256, (5, len(C.CHANNELS), C.CROP, C.CROP), dtype=torch.uint8)
    actions = torch.tensor([[0], [net.block - 1], [net.block], [net.block * 3 - 5], [net.block * 4 - 1]])
    with torch.no_grad():
        assert torch.allclose(net.chosen(x, actions), torch.gather(net(x), 1, actions), atol=1e-6)


@pytest.mark.parametrize("action", [0.5, -1, 8192, np.array([1, 2]), float("nan"), "3"])
def test_a_bad_candidate_index_is_a_one_line_error(env, action) -> None:
    with pytest.raises(ActionError, match=r"expected an integer in 0\.\.8191"):
        env.step(action)


def test_candidates_state_and_action_go_together() -> None:
    with pytest.raises(ConfigError, match="go together"):
        PushGraspConfig(state="candidates")
    with pytest.raises(ConfigError, match="time_in_state"):
        PushGraspConfig(state="candidates", action="candidates", time_in_state=True)


def test_a_training_pile_is_settled_and_ungraspable() -> None:
    from pushgraspthrow.scenes import _graspable_at_first_look, sample_training_pile

    a, b = (sample_training_pile(np.random.default_rng(7)) for _ in range(2))
    assert a == b and a.name in ("pile-full", "pile-partial", "pile-hidden")
    assert not _graspable_at_first_look(a)


def _tiny_qmap(steps: int):
    from pushgraspthrow.rl.config import TrainConfig

    base = TrainConfig.default("push", "qmap")
    return base.replace(
        total_timesteps=steps, learning_starts=8, batch_size=4, eval_every=steps, eval_episodes=1,
        checkpoint_every=12, qmap_width=8, buffer_size=64, env_kwargs={**base.env_kwargs, "scenes": "cubic"},
    )  # fmt: skip


def test_the_push_value_map_trains_resumes_and_acts_where_it_was_trained(tmp_path) -> None:
    from pushgraspthrow.eval.push import policy_env_config
    from pushgraspthrow.policies.push import make_push_policy
    from pushgraspthrow.rl.train import Run
    from pushgraspthrow.weights import load_sb3

    out = tmp_path / "run"
    Run(_tiny_qmap(12), out).train(progress_bar=False)
    before = load_sb3(out / "model.zip", "qmap").q_net.state_dict()
    model = Run(_tiny_qmap(24), out).train(resume=True, progress_bar=False)
    assert model.num_timesteps == 24 and model.replay_buffer.size() == 24  # nothing lost across the resume
    after = model.q_net.state_dict()
    assert any(not torch.equal(before[k], after[k]) for k in before)  # it learned on
    config = policy_env_config("qmap", out / "model.zip")
    assert (config.state, config.action, config.sim) == ("candidates", "candidates", "full")
    e = gym.make("pushgraspthrow/PushGrasp-v0", **{**config.to_dict(), "sim": "fast"}).unwrapped
    obs, _ = e.reset(seed=1)
    policy = make_push_policy("qmap", e, out / "model.zip")
    action = policy(obs)
    assert 0 <= int(action) < e.action_space.n and int(policy(obs)) == int(action)  # greedy: the same push
    e.step(action)
    with pytest.raises(ConfigError, match="a QMAP model, not SAC"):
        load_sb3(out / "model.zip", "sac")
    with pytest.raises(ConfigError, match="observations"):
        load_sb3(out / "model.zip", "qmap", gym.make("pushgraspthrow/PushGrasp-v0", sim="fast").unwrapped)
