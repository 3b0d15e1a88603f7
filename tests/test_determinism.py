"""Same seed, same scenario, same trajectory."""

from __future__ import annotations

import numpy as np

from pushgraspthrow.envs.push_grasp_throw import PushGraspThrowEnv
from pushgraspthrow.grasping.analytic import JawFitScorer
from pushgraspthrow.pipeline import run_pipeline
from pushgraspthrow.policies.push import HeuristicPush
from pushgraspthrow.scenes import sample_cubic
from pushgraspthrow.sim.scenario import sample_basket


def _episode(seed: int) -> tuple[np.ndarray, list]:
    rng = np.random.default_rng(seed)
    scenario = sample_cubic(rng, basket=sample_basket(rng, "near"))
    env = PushGraspThrowEnv(state="crop", action="residual", grasp_net=JawFitScorer(), max_pushes=2)
    trace: list[np.ndarray] = []

    def record(cell) -> None:
        cell.recorder = lambda c: trace.append(c.data.qpos.copy())
        cell.record_fps = 10

    log = run_pipeline(env, scenario, HeuristicPush(env), seed=seed, on_start=record)
    return np.array(trace), [str(p.result) for p in log.pushes] + [str(log.grasp), str(log.delivery)]


def test_same_seed_gives_the_same_trajectory() -> None:
    (a, pa), (b, pb) = _episode(3), _episode(3)
    assert len(a) > 50 and pa == pb
    np.testing.assert_array_equal(a, b)


def test_the_pipeline_log_names_the_quality_the_grasp_decision_reads() -> None:
    """As ``pgt demo`` prints it (its scene, the shipped SAC): each push's quality after is the next one's
    before, one rating throughout (the jaw-checked ``View.quality``, not the reward's beta, the network's
    unchecked rating), and the grasp is made on the last look's, above the threshold."""
    from pushgraspthrow.eval.push import policy_env_config
    from pushgraspthrow.policies.push import make_push_policy

    rng = np.random.default_rng(15)
    scenario = sample_cubic(rng, basket=sample_basket(rng, "near"))
    env = PushGraspThrowEnv(policy_env_config("sac"))
    log = run_pipeline(env, scenario, make_push_policy("sac", env), seed=15)
    assert len(log.pushes) > 1 and log.grasp is not None
    for done, following in zip(log.pushes, log.pushes[1:]):
        assert done.quality_after == following.quality_before
    assert all(p.quality_before <= env.grasp_threshold for p in log.pushes)  # it pushed because it could not grasp
    assert log.grasp_quality == log.pushes[-1].quality_after > env.grasp_threshold
