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
def test_the_household_throw_policy_reads_the_informed_state_and_throws_household_objects(algo: str) -> None:
    from pushgraspthrow.policies.throw import pipeline_thrower, shipped_throw_path
    from pushgraspthrow.weights import load_sb3

    path = shipped_throw_path(algo, "informed")
    meta = json.loads(path.with_suffix(".json").read_text())
    assert meta["algo"] == algo and meta["config"]["env_kwargs"]["objects"] == "household"
    assert meta["config"]["env_kwargs"]["state"] == "informed" and meta["git"]
    assert load_sb3(path, algo).observation_space.shape == (16,)  # the paper's 10 numbers and 6 measured
    assert pipeline_thrower(algo).state == "informed" and pipeline_thrower("kernel").state == "paper"
    settings = {"objects": "household", "grasp_offset": 0.01, "grasp_turn_deg": 15, "state": "informed"}
    report = evaluate_task2([algo, "kernel"], episodes=30, seed=500, throw_env=settings)
    learned, kernel = (r["success_rate"] for r in report["results"])
    assert learned >= 0.85 and learned > kernel + 0.2


@pytest.mark.parametrize("algo", ["sac", "ddpg"])
def test_shipped_push_policy_acts_in_the_paper_mdp_with_no_rule_inside(algo: str) -> None:
    import numpy as np

    from pushgraspthrow.envs.push_grasp import PushGraspEnv
    from pushgraspthrow.eval.push import policy_env_config
    from pushgraspthrow.policies.push import VisibleTargetResidual, make_push_policy

    meta = json.loads(shipped_path("push", algo).with_suffix(".json").read_text())
    assert meta["algo"] == algo and meta["env_id"] == "pushgraspthrow/PushGrasp-v0" and meta["git"]
    assert meta["env_steps"] > 0 and meta["wall_s"] > 0 and meta["curve"]
    config = policy_env_config(algo)  # the training run's env, read back from the provenance, on the full arm
    assert (config.state, config.action, config.sim) == ("paper", "paper", "full")
    env = PushGraspEnv(config)
    policy = make_push_policy(algo, env)
    assert not isinstance(policy, VisibleTargetResidual)  # no rule's proposal to correct: its own pushes
    actions = []
    for seed in (1, 2):
        obs, _ = env.reset(seed=seed)
        actions.append(policy(obs))
        assert actions[-1].shape == (4,) and np.all(np.abs(actions[-1]) <= 1) and np.isfinite(actions[-1]).all()
    assert np.abs(actions[0] - actions[1]).max() > 1e-3  # it reads the scene: other scenes, other pushes


#: The training run each shipped paper-MDP push policy comes from (RESULTS.md, "From scratch in the paper's MDP").
SHIPPED_PUSH_RUNS = {"sac": "attempt10_sac_pushframe_seed0", "ddpg": "attempt10_ddpg_pushframe_seed0"}


@pytest.mark.parametrize("algo", ["sac", "ddpg"])
def test_the_shipped_push_policy_is_the_training_run_results_md_reports(algo: str) -> None:
    """The shipped weights are the recorded run's, with its config, and the digest recorded with the run
    (``provenance.policy_sha256``) of the weights shipped (its best evaluation, or a kept snapshot of it)
    is the shipped file's, at an evaluation of its curve."""
    from pathlib import Path

    import yaml

    from pushgraspthrow.provenance import policy_sha256
    from pushgraspthrow.rl.train import RESCHEDULABLE

    record = Path(__file__).resolve().parents[1] / "results/task1/paper_mdp" / SHIPPED_PUSH_RUNS[algo]
    shipped = shipped_path("push", algo)
    meta = json.loads(shipped.with_suffix(".json").read_text())
    recorded = yaml.safe_load((record / "config.yaml").read_text())
    assert {k: v for k, v in meta["config"].items() if k not in RESCHEDULABLE} == {
        k: v for k, v in recorded.items() if k not in RESCHEDULABLE
    }
    progress = json.loads((record / "progress.json").read_text())
    weights = meta["shipped_weights"]
    if weights["file"].startswith("snapshots/"):
        kept = progress["snapshots"][Path(weights["file"]).name]
        digest, steps = kept["snapshot_policy_sha256"], kept["snapshot_env_steps"]
    else:
        digest, steps = progress["best_policy_sha256"], progress["best_env_steps"]
    assert policy_sha256(shipped) == meta["policy_sha256"] == digest
    at_steps = [row for row in meta["curve"] if row["env_steps"] == steps]
    assert weights["env_steps"] == steps and at_steps and weights["eval"]["success_rate"] == at_steps[0]["success_rate"]


def test_the_shipped_push_value_map_scores_the_candidates_on_the_full_arm() -> None:
    """The shipped qmap acts in the candidates configuration it trained in, on the full arm, with its own
    pick among the 12288 candidates, drags among them (no rule inside), and is the run its record names."""
    from pathlib import Path

    import yaml

    from pushgraspthrow.envs.push_grasp import PushGraspEnv
    from pushgraspthrow.eval.push import policy_env_config
    from pushgraspthrow.policies.push import make_push_policy
    from pushgraspthrow.provenance import policy_sha256
    from pushgraspthrow.pushing.candidates import n_candidates

    shipped = shipped_path("push", "qmap")
    meta = json.loads(shipped.with_suffix(".json").read_text())
    assert meta["algo"] == "qmap" and meta["env_id"] == "pushgraspthrow/PushGrasp-v0" and meta["git"]
    config = policy_env_config("qmap")
    assert (config.state, config.action, config.sim) == ("candidates", "candidates", "full")
    env = PushGraspEnv(config)
    policy = make_push_policy("qmap", env)
    actions = [int(policy(env.reset(seed=seed)[0])) for seed in (1, 2)]
    assert config.drags and env.action_space.n == n_candidates(True)
    assert all(0 <= a < n_candidates(True) for a in actions) and actions[0] != actions[1]
    record = Path(__file__).resolve().parents[1] / "results/task1/qmap/push_qmap-drags_seed0"
    assert meta["config"] == yaml.safe_load((record / "config.yaml").read_text())
    progress = json.loads((record / "progress.json").read_text())
    assert meta["shipped_weights"]["file"] == "model.zip"  # the run's final weights
    assert policy_sha256(shipped) == meta["policy_sha256"] == progress["checkpoint_policy_sha256"]
