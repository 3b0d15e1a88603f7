"""rl-baselines3-zoo: the shipped hyperparameters mirror the training configs, and its recipe trains."""

from __future__ import annotations

import importlib.util
import subprocess
import sys

import pytest

from pushgraspthrow.rl.config import TrainConfig
from pushgraspthrow.rl.zoo import ddpg, sac


def test_zoo_hyperparameters_are_the_training_configs() -> None:
    push_sac = TrainConfig.default("push", "sac")
    entry = sac.hyperparams["pushgraspthrow/PushGrasp-v0"]
    assert entry["env_kwargs"] == push_sac.env_kwargs and entry["buffer_size"] == push_sac.buffer_size == 100_000
    from pushgraspthrow.rl.features import NormReLU, PushStateFeatures

    assert entry["policy_kwargs"] == {
        "net_arch": [256, 256],
        "features_extractor_class": PushStateFeatures,
        "activation_fn": NormReLU,
    }
    assert entry["batch_size"] == 256 and entry["learning_starts"] == push_sac.learning_starts
    assert entry["replay_buffer_kwargs"] == {"handle_timeout_termination": False}  # the paper's 5-push end
    assert (
        ddpg.hyperparams["pushgraspthrow/Throw-v0"]["noise_std"]
        == TrainConfig.default("throw", "ddpg").action_noise_sigma
    )
    assert set(sac.hyperparams) == set(ddpg.hyperparams) == {"pushgraspthrow/Throw-v0", "pushgraspthrow/PushGrasp-v0"}


@pytest.mark.slow
@pytest.mark.skipif(importlib.util.find_spec("rl_zoo3") is None, reason="rl_zoo3 is not installed")
def test_the_readmes_rl_zoo_recipe_trains_and_logs_the_success_rate(tmp_path) -> None:
    done = subprocess.run(
        [
            sys.executable,
            "-m",
            "rl_zoo3.train",
            "--algo",
            "sac",
            "--env",
            "pushgraspthrow/Throw-v0",
            "--gym-packages",
            "pushgraspthrow",
            "--conf-file",
            "pushgraspthrow.rl.zoo.sac",
            "-n",
            "40",
            "--log-folder",
            str(tmp_path),
            "--seed",
            "0",
            "-params",
            "learning_starts:20",
        ],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert done.returncode == 0, done.stderr[-2000:]
    assert "success_rate" in done.stdout
