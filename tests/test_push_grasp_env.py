"""PushGrasp-v0 (Task 1), its scenario suites and the push baselines."""

from __future__ import annotations

import math
import warnings

import gymnasium as gym
import numpy as np
import pytest

import pushgraspthrow  # registers the envs
from pushgraspthrow.envs.config import preset
from pushgraspthrow.envs.push_grasp import GRASP_THRESHOLD, PushGraspEnv, improvement_reward
from pushgraspthrow.errors import ActionError, ConfigError
from pushgraspthrow.eval.push import NO_PROVENANCE_ENV, policy_env_config, run_episode, summarize, with_robust_grasp
from pushgraspthrow.eval.suites import jitter, sample_pile, shipped_task1_dir, task1_scenarios
from pushgraspthrow.grasping.analytic import JawFitScorer
from pushgraspthrow.grasping.first_look import CLEAR_GRASP_THRESHOLD
from pushgraspthrow.policies.push import HeuristicPush, RandomPush
from pushgraspthrow.pushing.push import Push
from pushgraspthrow.sim.scenario import Scenario


def _env(**kwargs) -> PushGraspEnv:
    return PushGraspEnv(grasp_net=JawFitScorer(), **kwargs)


@pytest.mark.slow
@pytest.mark.parametrize(
    "config",
    [
        {"state": "paper", "action": "paper"},
        {"state": "crop", "action": "target"},
        {"state": "crop", "action": "residual"},
    ],
)
def test_env_passes_gymnasium_and_sb3_checks(config: dict) -> None:
    from gymnasium.utils.env_checker import check_env
    from stable_baselines3.common.env_checker import check_env as sb3_check_env

    env = _env(**config)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(env, skip_render_check=True)
        sb3_check_env(env, warn=True)
    expected = {"paper": 2511, "target": 523, "residual": 528}[config["action"]]
    assert env.observation_space.shape == (expected,)


def test_registered_env_uses_the_paper_state_by_default() -> None:
    env = gym.make("pushgraspthrow/PushGrasp-v0", grasp_net=JawFitScorer())
    assert env.observation_space.shape == (2511,) and env.action_space.shape == (4,)


def test_same_seed_same_episode() -> None:
    def rollout() -> list:
        env = _env(state="crop", action="target")
        obs, _ = env.reset(seed=3)
        out = [obs]
        for a in ([0.2, -0.5, 0.1, 0.3], [-0.7, 0.4, -0.2, 0.0]):
            obs, reward, terminated, truncated, _ = env.step(np.array(a, np.float32))
            out += [obs, reward]
            if terminated or truncated:
                break
        return out

    first, second = rollout(), rollout()
    for a, b in zip(first, second):
        np.testing.assert_array_equal(a, b)


def test_scenes_names_the_training_distribution() -> None:
    """``scenes="piles"`` draws seeded piles of 10 household objects, ``"cubic"`` (the default)
    boxed-in cubes; an unknown name is a ConfigError that lists the valid ones."""
    env = _env(state="crop", action="residual", scenes="piles")
    env.reset(seed=5)
    pile = env.cell.scenario
    assert len(pile.objects) == 10 and pile.name.startswith("pile-")
    env.reset(seed=5)
    assert env.cell.scenario == pile
    env = _env(state="crop", action="residual")
    env.reset(seed=5)
    assert all(o.shape == "box" for o in env.cell.scenario.objects)
    with pytest.raises(ConfigError, match="scenes: expected one of .*mixed"):
        _env(scenes="heaps")


def test_bad_actions_are_named() -> None:
    env = _env()
    with pytest.raises(ConfigError, match="reset"):
        env.step(np.zeros(4))
    env.reset(seed=0)
    with pytest.raises(ActionError, match="finite"):
        env.step(np.array([np.nan, 0, 0, 0]))
    with pytest.raises(ActionError, match="expected 4 numbers, got 3"):
        env.step(np.zeros(3))
    with pytest.raises(ConfigError, match="state"):
        _env(state="pixels")


def test_out_of_range_actions_are_clipped_and_said_so() -> None:
    env = _env()
    runs = []
    for action in ([1e6, -50.0, 1.5, 0.2], [1.0, -1.0, 1.0, 0.2]):
        obs, _ = env.reset(seed=2)
        obs, reward, terminated, truncated, info = env.step(np.array(action))
        runs.append((obs, reward, info["action_clipped"], info["is_success"] == info["success"]))
    np.testing.assert_array_equal(runs[0][0], runs[1][0])
    assert runs[0][1] == runs[1][1]
    assert [r[2:] for r in runs] == [(True, True), (False, True)]


def test_reward_terms_sum_to_the_reward() -> None:
    env = _env(action_penalty=0.2)
    env.reset(seed=2)
    for action in ([0.9, 0.9, 0.5, 0.0], [-0.3, 0.1, 0.0, 0.5], [0.0, 0.0, 0.0, 0.0]):
        _, reward, terminated, truncated, info = env.step(np.array(action))
        assert math.isclose(sum(info["reward_terms"].values()), reward, abs_tol=1e-12)
        assert info["reward_terms"]["action_penalty"] == pytest.approx(-0.2 * np.mean(np.square(action)))
        if terminated or truncated:
            break


def test_paper_reward() -> None:
    assert improvement_reward(1.0) == pytest.approx(1.0)
    assert improvement_reward(0.9) == pytest.approx(0.9 * math.exp(-10) + 0.1 * math.exp(-0.2))
    assert improvement_reward(0.2) < 0.01  # far from graspable: hardly any credit


@pytest.mark.parametrize("action", ["paper", "target", "residual"])
def test_push_parametrisation_round_trip(action: str) -> None:
    env = _env(action=action)
    env.reset(seed=1)
    centre, angle, size = env.view.anchor, 0.7, 0.1
    if action == "residual":  # within reach of the rule's proposal
        base = env.view.proposal
        centre, angle, size = base.start - np.array([0.045, -0.035, 0.0]), base.direction + 0.2, base.length - 0.01
    z = env.view.proposal.start[2] if action == "residual" else 0.025  # the residual keeps the proposal's height
    point = np.array([centre[0] + 0.05, centre[1] - 0.04, z])
    push = env.push_from_action(env.action_from_push(Push(point, angle, size)))
    np.testing.assert_allclose(push.start, point, atol=1e-6)
    assert math.remainder(push.direction - angle, 2 * math.pi) == pytest.approx(0.0, abs=1e-6)
    assert push.length == pytest.approx(size, abs=1e-6)


def test_residual_zero_action_is_the_rules_push() -> None:
    from pushgraspthrow.pushing.singulation import heuristic_push

    env = _env(state="crop", action="residual")
    obs, _ = env.reset(seed=2)
    rule = heuristic_push(env.view)
    point, direction, length = rule.start, rule.direction, rule.length
    push = env.push_from_action(np.zeros(4))
    np.testing.assert_array_equal(push.start, point)
    # the residual action's pushes are 2-20 cm long: a longer proposal (here 21 cm) is made at 20 cm
    assert length > 0.2 and (push.direction, push.length, push.drag) == pytest.approx((direction, 0.2, rule.drag))
    np.testing.assert_allclose(
        obs[-5:], [*(point[:2] - env.view.anchor[:2]), math.cos(direction), math.sin(direction), length], atol=1e-6
    )
    np.testing.assert_array_equal(HeuristicPush(env)(obs), np.zeros(4, np.float32))
    push = env.push_from_action(np.ones(4))  # full-scale corrections: 1.5 cm, 22.5 deg, 2 cm
    np.testing.assert_allclose(push.start[:2] - point[:2], [0.015, 0.015], atol=1e-9)
    assert math.remainder(push.direction - direction, 2 * math.pi) == pytest.approx(math.pi / 8)
    assert push.length == pytest.approx(min(length + 0.02, 0.2))


def test_action_penalty_costs_mean_squared_action() -> None:
    rewards = []
    for penalty in (0.0, 0.2):
        env = _env(state="crop", action="residual", action_penalty=penalty)
        env.reset(seed=2)
        rewards.append(env.step(np.array([0.5, -0.5, 0.0, 1.0], np.float32))[1])
    assert rewards[0] - rewards[1] == pytest.approx(0.2 * np.mean([0.25, 0.25, 0.0, 1.0]))
    with pytest.raises(ConfigError, match="action_penalty"):
        _env(action_penalty=-1.0)


def test_task1_scenarios_are_novel_and_start_ungraspable() -> None:
    scenarios = task1_scenarios()
    assert len(scenarios) == 10 and len({s.name for s in scenarios}) == 10
    env = _env()
    for s in scenarios:
        env.reset(options={"scenario": s})
        assert env.view.target.visible and env.view.quality < 0.7, s.name
    for s in scenarios:  # the shipped files are these scenarios
        assert Scenario.load(shipped_task1_dir() / f"{s.name}.json").to_dict() == s.to_dict()


def test_jitter_is_small_and_seeded() -> None:
    s = task1_scenarios()[4]
    a, b = jitter(s, np.random.default_rng(7)), jitter(s, np.random.default_rng(7))
    assert a.to_dict() == b.to_dict()
    moved = np.array([o.pos for o in a.objects]) - np.array([o.pos for o in s.objects])
    assert np.abs(moved).max() <= 0.003 + 1e-9 and np.abs(moved).max() > 0


def test_heuristic_singulates_a_tee() -> None:
    env = _env(state="crop", action="residual")
    with pytest.raises(ConfigError, match="residual"):
        HeuristicPush(_env(state="crop", action="target"))  # it could not ask for a drag there
    steps = []
    record = run_episode(env, HeuristicPush(env), task1_scenarios()[1], on_step=lambda *step: steps.append(step))
    assert record["success"] and 1 <= record["pushes"] <= 3 and record["actions"] == record["pushes"] + 1
    # on_step sees each view the policy acted on, with the push made from it (a step may grasp after it)
    assert len(steps) == record["pushes"] and all(push is not None and push.length > 0 for _, push in steps)
    assert round(steps[0][0].target.visibility, 3) == record["start_visibility"]
    assert record["grasp_failure"] is None and record["grasp_quality"] > env.grasp_threshold
    assert 0.0 < record["grasp_width"] and record["grasp_visibility"] > 0.9


def test_an_episode_record_says_why_its_grasp_failed(monkeypatch) -> None:
    """A grasp the primitive reports ``blocked``: the episode fails as an inaccurate grasp, and its
    record keeps the grasp (rating, opening) and the primitive's reason; one that holds another
    object than the target is ``other_object``."""
    from pushgraspthrow.sim.primitives import Failure, PrimitiveResult

    env = _env(state="crop", action="residual")
    for result, why in ((PrimitiveResult(False, Failure.BLOCKED), "blocked"), (PrimitiveResult(True), "other_object")):
        monkeypatch.setattr(env, "execute_grasp", lambda grasp, result=result: (result, False))
        record = run_episode(env, HeuristicPush(env), task1_scenarios()[1], seed=0)
        assert record["failure"] == "inaccurate_grasp" and record["grasp_failure"] == why
        assert record["grasp_quality"] > env.grasp_threshold and record["grasp_width"] > 0.0


@pytest.mark.parametrize("scene, away", [(2, (-1.0, 0.0)), (3, (-math.sqrt(0.5), -math.sqrt(0.5)))])
def test_the_rule_drags_a_target_off_the_wall_and_grasps_it(monkeypatch, scene: int, away: tuple) -> None:
    """Task 1 #3 (target flush against the far wall, cubes flush beside it) and #4 (in the far
    corner): the residual env executes the rule's drag, which pulls the target away from the
    walls (carrying the neighbours in its way), and the target becomes graspable (evaluation
    settings: the grasp network and the jaw check)."""
    from pushgraspthrow.sim.primitives import Primitives

    drags = []
    drag = Primitives.drag
    monkeypatch.setattr(Primitives, "drag", lambda self, *a: (drags.append(a), drag(self, *a))[1])
    env = PushGraspEnv(state="crop", action="residual", jaw_check=True)
    record = run_episode(env, HeuristicPush(env), task1_scenarios()[scene], seed=0)
    assert record["success"] and drags and record["pushes"] <= 2, (record, drags)
    direction = drags[0][2]
    assert math.cos(direction) * away[0] + math.sin(direction) * away[1] > 0.9  # away from the walls


def test_hidden_target_is_reported_and_the_pile_is_pushed() -> None:
    pile = sample_pile(np.random.default_rng([0, 2]), "hidden")
    env = _env(state="crop", action="target")
    env.reset(options={"scenario": pile})
    assert env.view.quality == 0.0
    seen = env.view.heightmap.height > 0.01
    centroid = env.view.heightmap.grid.to_world(np.argwhere(seen).mean(axis=0))
    if not env.view.target.visible:
        np.testing.assert_allclose(env.view.anchor[:2], centroid, atol=1e-9)
    record = run_episode(env, RandomPush(env), pile)
    assert record["pushes"] >= 1
    table = summarize([record, {**record, "success": True, "failure": None}])
    assert table["success_rate"] == pytest.approx(0.5 if not record["success"] else 1.0)


def test_unstable_physics_ends_the_episode_with_a_named_failure(monkeypatch) -> None:
    from pushgraspthrow.errors import SimulationError

    env = _env(state="crop", action="target")
    env.reset(seed=0)

    def explode(*args, **kwargs):
        raise SimulationError("simulation unstable at t=1.000s")

    monkeypatch.setattr(env.skills, "push", explode)
    obs, reward, terminated, truncated, info = env.step(np.zeros(4, np.float32))
    assert terminated and not truncated and reward == -0.1
    assert info["failure"] == "unstable_simulation" and "unstable" in info["error"]
    assert env.observation_space.contains(obs)


def test_paper_configuration_grasps_on_the_network_alone_and_evaluations_check_the_jaws() -> None:
    from pushgraspthrow.eval.push import BASELINE_ENV

    assert PushGraspEnv().config == preset("paper") and not preset("paper").jaw_check  # the paper's rule
    assert all(policy_env_config(a).jaw_check for a in ("sac", "ddpg", *BASELINE_ENV))


def test_a_training_runs_model_is_evaluated_in_the_env_it_was_trained_in(tmp_path) -> None:
    """``--policy sac=runs/X/model.zip`` (or its checkpoint) reads the run's config.yaml: a residual
    policy gets the residual action, not the default one."""
    import shutil
    from pathlib import Path

    configs = Path(pushgraspthrow.__file__).parent / "rl" / "configs"
    shutil.copy(configs / "push_sac-residual-mixed.yaml", tmp_path / "config.yaml")
    (tmp_path / "checkpoint").mkdir()
    evaluated = with_robust_grasp(preset("evaluated"))  # every evaluation's grasp withstands the arm's error
    for model in (tmp_path / "model.zip", tmp_path / "checkpoint" / "model.zip"):
        assert policy_env_config("sac", model) == evaluated.replace(state="crop", action="residual")
    elsewhere = policy_env_config("sac", tmp_path / "elsewhere" / "x" / "model.zip")
    assert elsewhere == with_robust_grasp(NO_PROVENANCE_ENV)
    assert NO_PROVENANCE_ENV.grasp_threshold == CLEAR_GRASP_THRESHOLD
    shutil.copy(configs / "push_sac.yaml", tmp_path / "config.yaml")  # trained in the fast simulator
    assert policy_env_config("sac", tmp_path / "model.zip") == evaluated.replace(
        state="paper", action="paper", beta="network", time_in_state=True, heightmap_in_state=True
    )  # on the arm, with the push count and heightmap its critic reads (the observation's shape)


def test_jaw_checked_evaluations_grasp_at_the_calibrated_threshold_unless_the_policy_names_one(tmp_path) -> None:
    """A run whose config names its grasp threshold keeps it; without the jaw check the env's own
    (the paper's 0.7) stands; ``grasp_threshold=`` overrides both, and a bad one is refused."""
    import yaml

    from pushgraspthrow.eval.push import evaluate_push
    from pushgraspthrow.rl.config import TrainConfig

    assert 0.0 < CLEAR_GRASP_THRESHOLD < GRASP_THRESHOLD
    assert all(policy_env_config(a).grasp_threshold == CLEAR_GRASP_THRESHOLD for a in ("sac", "heuristic"))
    base = TrainConfig.default("push", "sac").to_dict()
    for kwargs, expected in (
        ({"jaw_check": True, "grasp_threshold": 0.5}, 0.5),
        ({"jaw_check": False}, GRASP_THRESHOLD),
    ):
        (tmp_path / "config.yaml").write_text(yaml.safe_dump({**base, "env_kwargs": kwargs}))
        assert policy_env_config("sac", tmp_path / "model.zip").grasp_threshold == expected
    assert PushGraspEnv(policy_env_config("heuristic")).grasp_threshold == CLEAR_GRASP_THRESHOLD
    report, _ = evaluate_push("cubic", ["heuristic"], 1, 0, progress=False, grasp_threshold=0.7)
    assert report["results"][0]["env"]["grasp_threshold"] == 0.7
    for bad in (0.0, 1.0, float("nan")):
        with pytest.raises(ConfigError, match="--grasp-threshold"):
            evaluate_push("cubic", ["heuristic"], 1, 0, progress=False, grasp_threshold=bad)


def test_the_rules_lookahead_keeps_the_papers_margin_below_a_lower_grasp_threshold() -> None:
    """At ``grasp_threshold=0.2`` a look rated 0.5 is grasped, but a drag whose *predicted* view
    rates 0.5 is not taken for one that makes the target graspable: predictions keep 0.7."""
    import dataclasses

    env = PushGraspEnv(grasp_threshold=0.2)
    env.reset(seed=0)
    net, rated = env.grasp_net, {"q": 0.5}
    env.grasp_net = lambda h, m: dataclasses.replace(net(h, m), quality=np.where(m, rated["q"], 0.0).astype(np.float32))
    view = env.look()
    assert view.quality == pytest.approx(0.5) and view.quality > env.grasp_threshold  # a look: grasp
    assert not view.graspable(view.heightmap, view.target.mask)  # a prediction: not yet
    rated["q"] = 0.8
    assert view.graspable(view.heightmap, view.target.mask)


def test_a_learned_residual_corrects_the_rules_pushes_only_while_the_target_is_fully_visible(tmp_path) -> None:
    """``residual_scope="visible"`` (the evaluations' default): the policy's correction of a push
    on a fully visible target; the zero correction (the rule's own move) on a covered or hidden
    one, and of a drag."""
    from types import SimpleNamespace

    from pushgraspthrow.policies.push import VisibleTargetResidual, make_push_policy

    env = SimpleNamespace(view=None, action_space=SimpleNamespace(shape=(4,)))
    policy = VisibleTargetResidual(lambda obs: np.full(4, 0.5, np.float32), env)
    for visible, visibility, drag, expected in (
        (True, 1.0, False, 0.5),
        (True, 0.6, False, 0.0),
        (False, 0.0, False, 0.0),
        (True, 1.0, True, 0.0),
    ):
        env.view = SimpleNamespace(
            target=SimpleNamespace(visible=visible, visibility=visibility), proposal=SimpleNamespace(drag=drag)
        )
        assert (policy(np.zeros(3)) == expected).all()
    from stable_baselines3 import SAC

    residual_env = _env(state="crop", action="residual")
    model = tmp_path / "residual_sac.zip"  # a residual configuration's policy (none is shipped)
    SAC("MlpPolicy", residual_env, buffer_size=1, policy_kwargs={"net_arch": [8]}).save(model)
    assert isinstance(make_push_policy("sac", residual_env, model), VisibleTargetResidual)
    assert not isinstance(make_push_policy("sac", residual_env, model, residual_scope="all"), VisibleTargetResidual)
    with pytest.raises(ConfigError, match="residual scope"):
        make_push_policy("sac", residual_env, model, residual_scope="sometimes")


def test_a_push_that_changes_nothing_is_remembered_as_futile_for_the_episode() -> None:
    """A push over empty table changes nothing the camera sees: the env lists it in
    ``View.futile`` (the rule proposes none like it again); a push that moves the target does
    not; the next episode starts with none."""
    env = _env(state="crop", action="paper")
    tee = task1_scenarios()[1]  # a cluster in the middle of the workspace, its corners empty
    env.reset(seed=0, options={"scenario": tee})
    hm = env.view.heightmap
    corner = hm.grid.to_cell(np.array([[0.28, -0.17], [0.36, -0.13]]))
    assert not (hm.height[corner[0, 0] : corner[1, 0], corner[0, 1] : corner[1, 1]] > 0.005).any()  # empty there
    empty = env.action_from_push(Push(np.array([0.30, -0.15, 0.025]), 0.0, 0.04))
    env.step(empty)
    assert len(env.futile) == 1 and env.view.futile == (env.executed,)
    target = env.view.anchor  # the cubes round it: a push from the back wall toward it moves the first it meets
    _, _, _, _, info = env.step(env.action_from_push(Push(np.array([0.30, target[1], 0.025]), 0.0, 0.15)))
    assert info["push"].ok and max(info["push"].info["displacement"]) > 0.01 and len(env.view.futile) == 1
    env.reset(seed=0, options={"scenario": tee})
    assert env.view.futile == ()


def test_a_drag_that_leaves_the_target_where_it_was_or_a_sweep_that_uncovers_nothing_isfutile() -> None:
    """The jaws slipped on the target: the scene changed (a neighbour moved) but the target did
    not, so the drag is futile; the same drag that moved the target 6 cm, or a push, is not; an
    unfinished push is futile whatever it moved. A sweep or drag of a partly covered target's
    cover is futile where the target's seen share grew by less than ``MIN_UNCOVERED``."""
    from pushgraspthrow.grasping.maps import GraspMaps
    from pushgraspthrow.perception.heightmap import Grid, Heightmap
    from pushgraspthrow.perception.target import TargetDetection
    from pushgraspthrow.pushing.view import View, futile

    grid = Grid()
    xy = grid.to_world(np.indices(grid.shape).transpose(1, 2, 0))

    def view(target: tuple[float, float], neighbour: tuple[float, float], visibility: float = 1.0) -> View:
        masks = [(np.abs(xy[..., 0] - x) < 0.025) & (np.abs(xy[..., 1] - y) < 0.025) for x, y in (target, neighbour)]
        height = np.where(masks[0] | masks[1], 0.05, 0.0)
        hm = Heightmap(height, np.zeros((*grid.shape, 3), np.uint8), np.zeros(grid.shape, bool), grid)
        seen = TargetDetection(visible=True, mask=masks[0], position=np.array([*target, 0.05]), visibility=visibility)
        zeros = np.zeros(grid.shape, np.float32)
        return View(hm, seen, GraspMaps(zeros, zeros, zeros, grid), 0.0, np.array([*target, 0.05]))

    before = view((0.45, 0.0), (0.45, 0.06))
    drag = Push(np.array([0.435, 0.0, 0.05]), 0.0, 0.1, drag=True)
    assert futile(drag, True, before, view((0.455, 0.0), (0.45, 0.10)))
    assert not futile(drag, True, before, view((0.51, 0.0), (0.45, 0.06)))
    push = Push(np.array([0.45, 0.12, 0.025]), -math.pi / 2, 0.05)
    assert not futile(push, True, before, view((0.45, 0.0), (0.45, 0.04)))
    assert futile(push, False, before, view((0.45, 0.0), (0.45, 0.04)))
    assert futile(push, True, before, before)
    # over a partly covered target: a sweep above its top, or a drag pressed off it, that moved
    # the cover but uncovered no more of the target is futile; one that uncovered more is not
    covered = view((0.45, 0.0), (0.45, 0.06), visibility=0.5)
    sweep = Push(np.array([0.43, 0.0, 0.08]), math.pi / 2, 0.1)
    cover_drag = Push(np.array([0.45, 0.05, 0.05]), math.pi / 2, 0.1, drag=True)
    for move in (sweep, cover_drag):
        assert futile(move, True, covered, view((0.45, 0.0), (0.45, 0.10), visibility=0.52))
        assert not futile(move, True, covered, view((0.45, 0.0), (0.45, 0.10), visibility=0.9))
    assert not futile(push, True, covered, view((0.45, 0.0), (0.45, 0.10), visibility=0.52))  # a push beside it


def test_network_beta_tracks_the_networks_target_quality_under_the_jaw_check() -> None:
    """beta="network": the state's quality numbers and the reward follow the network's best target
    quality, as the paper's beta, while the grasp decision stays jaw-checked."""
    grasp_beta, network_beta = (
        PushGraspEnv(jaw_check=True, grasp_threshold=0.1, beta=b, sim="fast") for b in ("grasp", "network")
    )  # the shipped network
    obs_grasp, _ = grasp_beta.reset(seed=1_000_000)
    obs_network, _ = network_beta.reset(seed=1_000_000)
    assert network_beta.view.quality == grasp_beta.view.quality <= 0.1  # the same decision quantity
    assert obs_grasp[-3] == grasp_beta.view.quality
    assert obs_network[-3] == network_beta.view.network_quality > 0.0  # the network rates the boxed-in target
    assert network_beta.view.network_quality >= network_beta.view.quality
    with pytest.raises(ConfigError, match="beta"):
        _env(beta="jaws")


def test_evaluate_reads_the_task_from_the_simulator() -> None:
    env = PushGraspEnv(jaw_check=True, grasp_threshold=0.1)
    env.reset(seed=3)
    assert env.evaluate() == {"target_held": False, "target_in_workspace": True}
    import mujoco

    env.cell.data.qpos[env.cell.object_qpos_adr[env.cell.scenario.target_index]] = 0.9  # x beyond the workspace
    mujoco.mj_forward(env.cell.model, env.cell.data)
    assert env.evaluate()["target_in_workspace"] is False


def test_a_recorded_task1_episode_replays_as_recorded() -> None:
    """The first heuristic record of task1 (RESULTS.md) comes out the same today: what refactoring
    may not change (``benchmarks/replay_records.py`` re-runs any sample of any record file)."""
    import importlib.util
    import json
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    spec = importlib.util.spec_from_file_location("replay_records", root / "benchmarks" / "replay_records.py")
    replay_records = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(replay_records)
    first = json.loads((root / "results" / "task1" / "task1_heuristic_seed0.jsonl").read_text().splitlines()[0])
    assert replay_records.replay("task1", [first], "heuristic") == []
    assert replay_records.replay("task1", [{**first, "pushes": first["pushes"] + 1}], "heuristic")  # it can fail
