"""Shipped trained policies (SB3 zip files with a provenance JSON beside each) and their loading."""

from __future__ import annotations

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


def load_sb3(path: str | Path, algo: str) -> Any:
    """Load an SB3 SAC/DDPG model file with a clear error for missing or corrupt files."""
    from stable_baselines3 import DDPG, SAC

    classes = {"sac": SAC, "ddpg": DDPG}
    if algo not in classes:
        raise ConfigError(f"algo: expected one of {sorted(classes)}, got {algo!r}")
    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"{path}: no such policy file")
    try:
        return classes[algo].load(path, device="cpu")
    except (zipfile.BadZipFile, EOFError, KeyError, ValueError, RuntimeError) as err:
        raise ConfigError(f"{path}: not a readable {algo.upper()} model ({type(err).__name__}: {err})") from None


def as_policy(model: Any) -> Policy:
    """A deterministic ``obs -> action`` callable from an SB3 model (or any callable)."""
    if hasattr(model, "predict"):
        return lambda obs: model.predict(obs, deterministic=True)[0]
    if callable(model):
        return model
    raise ConfigError(f"policy: expected an SB3 model or a callable obs -> action, got {type(model).__name__}")
