"""The shipped throw policies load, carry their provenance, and throw better than the bare kernel."""

from __future__ import annotations

import json

import pytest

from pushgraspthrow.eval.task2 import evaluate_task2
from pushgraspthrow.weights import shipped_path


@pytest.mark.parametrize("algo", ["sac", "ddpg"])
def test_shipped_throw_policy_beats_the_kernel(algo: str) -> None:
    path = shipped_path("throw", algo)
    meta = json.loads(path.with_suffix(".json").read_text())
    assert meta["algo"] == algo and meta["env_id"] == "pushgraspthrow/Throw-v0" and meta["git"]
    report = evaluate_task2([algo, "kernel"], episodes=30, seed=500)
    learned, kernel = (r["success_rate"] for r in report["results"])
    assert learned >= 0.85 and learned > kernel


@pytest.mark.parametrize("algo", ["sac", "ddpg"])
def test_shipped_push_policy_loads_with_its_env_and_acts(algo: str) -> None:
    import numpy as np

    from pushgraspthrow.envs.config import preset
    from pushgraspthrow.envs.push_grasp import PushGraspEnv
    from pushgraspthrow.eval.push import policy_env_config
    from pushgraspthrow.policies.push import make_push_policy

    meta = json.loads(shipped_path("push", algo).with_suffix(".json").read_text())
    assert meta["algo"] == algo and meta["env_id"] == "pushgraspthrow/PushGrasp-v0" and meta["git"]
    assert meta["env_steps"] > 0 and meta["wall_s"] > 0 and meta["curve"]
    config = policy_env_config(algo)
    # crop, residual, jaw-checked from the provenance; the evaluations' calibrated threshold
    assert config == preset("evaluated").replace(state="crop", action="residual")
    env = PushGraspEnv(config)
    obs, _ = env.reset(seed=1)
    action = make_push_policy(algo, env, residual_scope="all")(obs)  # the correction even of a drag
    assert action.shape == (4,) and np.all(np.abs(action) <= 1) and np.isfinite(action).all()
    assert np.abs(action).max() > 0  # trained: not the rule's zero correction everywhere


def test_the_shipped_sac_push_policy_is_the_training_seed_results_md_reports() -> None:
    """RESULTS.md reads the shipped SAC's records as those of mixed-scene training seed 0: same config, same
    weights (the digest of the run's policy tensors, recorded with the run)."""
    from pathlib import Path

    import yaml

    from pushgraspthrow.provenance import policy_sha256

    seed_run = Path(__file__).resolve().parents[1] / "results/task1/training_seeds/push_sac-residual-mixed_seed0"
    shipped = shipped_path("push", "sac")
    assert json.loads(shipped.with_suffix(".json").read_text())["config"] == yaml.safe_load(
        (seed_run / "config.yaml").read_text()
    )
    assert policy_sha256(shipped) == json.loads((seed_run / "meta.json").read_text())["policy_sha256"]
    assert policy_sha256(shipped) != policy_sha256(shipped_path("push", "ddpg"))
