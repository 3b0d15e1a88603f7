"""Task 3: PushGraspThrow-v0 and the task3 suite; evaluations with several workers give the same records."""

from __future__ import annotations

import json

import gymnasium as gym
import numpy as np
import pytest

import pushgraspthrow  # noqa: F401  (registers the envs)
from pushgraspthrow.envs.push_grasp_throw import PushGraspThrowEnv
from pushgraspthrow.errors import ConfigError
from pushgraspthrow.eval.push import evaluate_push, run_episode
from pushgraspthrow.eval.suites import suite_episodes
from pushgraspthrow.grasping.analytic import JawFitScorer
from pushgraspthrow.policies.push import HeuristicPush
from pushgraspthrow.sim.scenario import sample_basket, single_object


def test_task3_suite_puts_the_basket_beyond_reach() -> None:
    episodes = suite_episodes("task3", 3, 0)
    assert [seed for _, seed, _ in episodes] == [0, 1, 2]
    assert all(s.basket is not None and not s.basket.reachable for _, _, s in episodes)
    assert suite_episodes("task3", 3, 0)[2][2].to_dict() == episodes[2][2].to_dict()  # seeded


def test_a_grasped_target_is_thrown_and_the_outcome_recorded() -> None:
    env = gym.make(
        "pushgraspthrow/PushGraspThrow-v0", state="crop", action="residual", grasp_net=JawFitScorer()
    ).unwrapped
    scenario = single_object(basket=sample_basket(np.random.default_rng(1), "far"))
    record = run_episode(env, HeuristicPush(env), scenario, seed=4)
    assert record["pushes"] == 0 and record["grasps"] == 1  # a lone cube is grasped at once
    assert 0.0 <= record["latency"] <= 0.05 and record["basket_distance"] > 0.85
    assert record["success"] == (record["failure"] is None)
    assert record["failure"] in (None, "throw_miss") and np.isfinite(record["throw_error"])
    assert record["success"] == (record["throw_error"] < 0.2)  # in the basket means close to its centre
    assert record["grasp_failure"] is None  # held, whether or not the throw then missed


def test_a_scenario_without_basket_is_refused() -> None:
    env = PushGraspThrowEnv(state="crop", action="target", grasp_net=JawFitScorer())
    with pytest.raises(ConfigError, match="basket"):
        env.reset(options={"scenario": single_object()})
    with pytest.raises(ConfigError, match="latency"):
        PushGraspThrowEnv(latency=(0.1, 0.0))


def test_a_throw_is_grasped_closer_to_the_middle_than_a_grasp_alone() -> None:
    """PushGraspThrow-v0 centres its grasps within 0.35 of the target's equivalent radius, PushGrasp-v0
    within 0.6: the smaller region lies inside the larger; a fraction outside (0, 1] is refused."""
    from pushgraspthrow.envs.push_grasp import PushGraspEnv
    from pushgraspthrow.envs.push_grasp_throw import THROW_GRASP_CORE
    from pushgraspthrow.grasping.maps import CORE_FRACTION, grasp_region

    assert PushGraspThrowEnv(grasp_net=JawFitScorer()).grasp_core == THROW_GRASP_CORE == 0.35
    assert PushGraspEnv(grasp_net=JawFitScorer()).grasp_core == CORE_FRACTION == 0.6
    mask = np.zeros((40, 40), bool)
    mask[10:30, 5:35] = True
    near, wide = grasp_region(mask, THROW_GRASP_CORE), grasp_region(mask, CORE_FRACTION)
    assert near.any() and (near <= wide).all() and wide.sum() > 2 * near.sum()
    with pytest.raises(ConfigError, match="grasp_core"):
        PushGraspEnv(grasp_net=JawFitScorer(), grasp_core=0.0)


@pytest.mark.slow
def test_records_do_not_depend_on_the_number_of_workers() -> None:
    one = evaluate_push("cubic", ["random"], 3, 7, progress=False)[1]["random"]
    two = evaluate_push("cubic", ["random"], 3, 7, progress=False, workers=2)[1]["random"]
    assert one == two and [r["seed"] for r in one] == [7, 8, 9]


@pytest.mark.slow
def test_grasp_and_throw_records_do_not_depend_on_the_number_of_workers() -> None:
    from pushgraspthrow.eval.grasping import evaluate_grasping
    from pushgraspthrow.eval.task2 import evaluate_task2

    one = evaluate_grasping("grasp-isolated", ["analytic"], 2, 3, progress=False)
    two = evaluate_grasping("grasp-isolated", ["analytic"], 2, 3, progress=False, workers=2)
    assert one[1] == two[1] and one[0]["results"][0]["success_rate"] == two[0]["results"][0]["success_rate"]
    throws = [
        evaluate_task2(["kernel"], 3, 11, workers=w, out_dir=None)["results"][0]["landing_error_mean"] for w in (1, 2)
    ]
    assert throws[0] == throws[1]


def _torch_threads(items: list[int]) -> list[int]:
    import torch

    return [torch.get_num_threads() for _ in items]


def test_in_process_evaluation_runs_single_threaded_torch_like_the_workers() -> None:
    # A network's rounding depends on torch's thread count, and that flips push episodes: records
    # made on one core and on two must be made with the same count.
    import torch

    from pushgraspthrow.eval.parallel import map_chunks

    before = torch.get_num_threads()
    torch.set_num_threads(2)
    try:
        assert map_chunks(_torch_threads, [0, 1, 2], workers=1, progress=False) == [1, 1, 1]
        assert torch.get_num_threads() == 2  # the caller's setting is restored
    finally:
        torch.set_num_threads(before)


def test_a_suite_episodes_scene_is_drawn_from_its_row_and_seed_alone() -> None:
    from pushgraspthrow.eval.suites import suite_plan, suite_rows, suite_scenario
    from pushgraspthrow.scenes import VISIBILITY_CLASSES, sample_cubic

    assert suite_rows("piles") == list(VISIBILITY_CLASSES) and len(suite_rows("task1")) == 10
    assert suite_plan("cubic", 2, 5) == [("cubic", 5), ("cubic", 6)]
    assert [row for row, _ in suite_plan("task1", 2, 0)][:3] == [suite_rows("task1")[0]] * 2 + [suite_rows("task1")[1]]
    assert suite_scenario("cubic", "cubic", 5).to_dict() == sample_cubic(np.random.default_rng(5)).to_dict()
    row, seed = suite_plan("task3", 3, 0)[2]
    assert suite_scenario("task3", row, seed).to_dict() == suite_episodes("task3", 3, 0)[2][2].to_dict()
    with pytest.raises(ConfigError, match="row"):
        suite_scenario("piles", "cubic", 0)
    with pytest.raises(ConfigError, match="suite"):
        suite_plan("tetris", 1, 0)


def test_task3_piles_are_task1_piles_with_a_basket_beyond_reach(tmp_path) -> None:
    from pushgraspthrow.eval.suites import suite_rows, suite_scenario
    from pushgraspthrow.report import build_tables

    assert suite_rows("task3-piles") == suite_rows("piles")
    pile, thrown = suite_scenario("piles", "partial", 3), suite_scenario("task3-piles", "partial", 3)
    assert thrown.to_dict()["objects"] == pile.to_dict()["objects"]
    assert thrown.basket is not None and not thrown.basket.reachable
    record = {"row": "full", "success": True, "pushes": 1, "grasps": 1, "actions": 2, "failure": None}
    for suite in ("piles", "task3-piles"):
        (tmp_path / suite).mkdir()
        (tmp_path / suite / f"{suite}_heuristic_seed0.jsonl").write_text(json.dumps(record) + "\n")
    table = build_tables(tmp_path)["task3_piles"]
    assert "| heuristic | 100.0%, 2.00 actions (1) |" in table and table.rstrip().endswith("100.0% / - / - |")


def test_an_informed_thrower_gets_what_the_robot_measured_of_the_grasped_target() -> None:
    from pushgraspthrow.throwing.controller import ThrowController

    seen = []

    def policy(obs: np.ndarray) -> np.ndarray:
        seen.append(obs)
        return np.zeros(4, np.float32)

    thrower = ThrowController(policy, state="informed")
    env = PushGraspThrowEnv(state="crop", action="residual", grasp_net=JawFitScorer(), thrower=thrower)
    scenario = single_object(basket=sample_basket(np.random.default_rng(1), "far"))
    record = run_episode(env, HeuristicPush(env), scenario, seed=4)
    assert record["grasps"] == 1 and len(seen) == 1 and seen[0].shape == (16,)
    half_long, half_short, height, along, across, opening = seen[0][10:]
    assert abs(half_long - 0.025) < 0.006 and abs(half_short - 0.025) < 0.006 and abs(height - 0.05) < 0.006
    assert abs(along) < 0.015 and abs(across) < 0.015 and 0.04 < opening < 0.06
    with pytest.raises(ConfigError, match="measurements"):
        thrower.throw(env.skills, scenario.basket)
    with pytest.raises(ConfigError, match="throw state"):
        ThrowController(policy, state="oracle")
