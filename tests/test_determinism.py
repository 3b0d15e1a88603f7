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
