"""The shipped trained weights (SB3 zip files in ``policies/``, a provenance JSON beside each) and their loading."""

from __future__ import annotations

import json
import zipfile
from collections.abc import Callable
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from pushgraspthrow.errors import ConfigError

Policy = Callable[[np.ndarray], np.ndarray]


def shipped_path(task: str, algo: str) -> Path:
    """Path of the shipped policy file for ``task`` and ``algo`` (may not exist)."""
    return Path(str(resources.files("pushgraspthrow").joinpath("policies", f"{task}_{algo}.zip")))


#: The policy module SB3 writes into a model file, by the algorithm that loads it (DDPG is SB3's TD3).
_POLICY_MODULES = {
    "sac": "stable_baselines3.sac.policies",
    "ddpg": "stable_baselines3.td3.policies",
    "qmap": "pushgraspthrow.rl.qmap",
}


def _saved_algo(path: Path) -> str | None:
    """The algorithm a model file was saved by, from its ``data`` entry (None: cannot tell)."""
    try:
        with zipfile.ZipFile(path) as archive:
            policy_class = json.loads(archive.read("data"))["policy_class"]
            module = policy_class["__module__"]
    except (zipfile.BadZipFile, KeyError, TypeError, ValueError, OSError):
        return None
    if policy_class.get("algo") in _POLICY_MODULES:  # the package's own policies (rl.policies) name it
        return policy_class["algo"]
    return next((algo for algo, name in _POLICY_MODULES.items() if name == module), module)


def load_sb3(path: str | Path, algo: str, env: Any = None) -> Any:
    """Load an SB3 SAC/DDPG model file (or a push-value map's DQN), with a one-line error for a missing,
    corrupt or wrong-kind file; with ``env``, also one where the model's observation or action space is
    not the env's."""
    from stable_baselines3 import DDPG, DQN, SAC

    # A push-value map acts as SB3's DQN does; its double-DQN update (rl.qmap) matters only to training.
    classes = {"sac": SAC, "ddpg": DDPG, "qmap": DQN}
    if algo not in classes:
        raise ConfigError(f"algo: expected one of {sorted(classes)}, got {algo!r}")
    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"{path}: no such policy file")
    saved = _saved_algo(path)
    if saved is not None and saved != algo:
        raise ConfigError(f"{path}: a {saved.upper()} model, not {algo.upper()} (give it as {saved}=FILE)")
    try:
        model = classes[algo].load(path, device="cpu")
    except (zipfile.BadZipFile, EOFError, KeyError, ValueError, RuntimeError, AttributeError) as err:
        raise ConfigError(f"{path}: not a readable {algo.upper()} model ({type(err).__name__}: {err})") from None
    if env is not None:
        _check_spaces(path, model, env)
    return model


def _check_spaces(path: Path, model: Any, env: Any) -> None:
    got = (model.observation_space.shape, _action_size(model.action_space))
    want = (env.observation_space.shape, _action_size(env.action_space))
    if got != want:
        name = getattr(getattr(env, "spec", None), "id", None) or type(env).__name__
        raise ConfigError(
            f"{path}: a model for observations {got[0]} and actions {got[1]}; {name} "
            f"(this configuration) has observations {want[0]} and actions {want[1]}"
        )


def _action_size(space: Any) -> Any:
    """A Box action's shape, a Discrete action's count (what a policy must match)."""
    return int(space.n) if hasattr(space, "n") else space.shape


def as_policy(model: Any) -> Policy:
    """A deterministic ``obs -> action`` callable from an SB3 model (or any callable)."""
    if hasattr(model, "predict"):
        return lambda obs: model.predict(obs, deterministic=True)[0]
    if callable(model):
        return model
    raise ConfigError(f"policy: expected an SB3 model or a callable obs -> action, got {type(model).__name__}")
