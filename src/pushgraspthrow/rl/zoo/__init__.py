"""rl-baselines3-zoo hyperparameters for the package's env ids, made from its own training configs.

``python -m rl_zoo3.train --algo sac --env pushgraspthrow/Throw-v0 --gym-packages pushgraspthrow
--conf-file pushgraspthrow.rl.zoo.sac`` (``ddpg``: ``pushgraspthrow.rl.zoo.ddpg``) trains with the
hyperparameters of ``rl/configs/<task>_<algo>.yaml``: the paper's SAC/DDPG settings and a replay buffer
that fits in memory (rl-zoo's default of 1e6 transitions of the 2511-number push state is ~20 GB).
"""

from __future__ import annotations

from typing import Any

from pushgraspthrow.rl.config import TrainConfig
from pushgraspthrow.rl.features import FEATURES, NormReLU
from pushgraspthrow.rl.policies import POLICIES

#: The env ids rl-zoo gets hyperparameters for, by the task whose shipped config they come from.
TASKS = {"pushgraspthrow/Throw-v0": "throw", "pushgraspthrow/PushGrasp-v0": "push"}


def zoo_hyperparams(config: TrainConfig) -> dict[str, Any]:
    """One env's entry of an rl-zoo hyperparameter file, from a training config."""
    entry: dict[str, Any] = {
        "n_timesteps": config.total_timesteps,
        "policy": POLICIES[config.policy][config.algo],
        "learning_rate": config.learning_rate,
        "buffer_size": config.buffer_size,
        "batch_size": config.batch_size,
        "gamma": config.gamma,
        "tau": config.tau,
        "train_freq": config.train_freq,
        "gradient_steps": config.gradient_steps,
        "learning_starts": config.learning_starts,
        "env_kwargs": dict(config.env_kwargs),
        "policy_kwargs": {"net_arch": list(config.net_arch)},
        "replay_buffer_kwargs": {"handle_timeout_termination": config.bootstrap_truncation},
    }
    extractor = FEATURES[config.features]
    if extractor is not None:
        entry["policy_kwargs"]["features_extractor_class"] = extractor
    if config.layer_norm:
        entry["policy_kwargs"]["activation_fn"] = NormReLU
    if config.algo == "sac":
        entry.update(ent_coef=config.ent_coef, target_update_interval=config.target_update_interval)
    else:
        entry.update(noise_type="normal", noise_std=config.action_noise_sigma)
    return entry


def hyperparams_for(algo: str) -> dict[str, dict[str, Any]]:
    """rl-zoo's ``hyperparams`` dict for ``algo`` (one entry per env id)."""
    return {env_id: zoo_hyperparams(TrainConfig.default(task, algo)) for env_id, task in TASKS.items()}
