"""The one action contract of every env: finite numbers of the right count, clipped to [-1, 1]."""

from __future__ import annotations

from typing import Any

import numpy as np

from pushgraspthrow.errors import ActionError


def clip_action(action: Any, size: int, env: str) -> tuple[np.ndarray, bool]:
    """``action`` as ``size`` floats clipped to [-1, 1], and whether clipping changed it (the envs
    report that as ``info["action_clipped"]``). A wrong shape, NaN or inf raise ``ActionError``."""
    try:
        a = np.asarray(action, dtype=np.float64).reshape(-1)
    except (TypeError, ValueError):
        raise ActionError(f"{env} action: expected {size} numbers, got {action!r}") from None
    if a.shape != (size,):
        raise ActionError(f"{env} action: expected {size} numbers, got {a.size}")
    if not np.isfinite(a).all():
        raise ActionError(f"{env} action: expected finite numbers (others are clipped to [-1, 1]), got {a.tolist()}")
    clipped = np.clip(a, -1.0, 1.0)
    return clipped, bool((clipped != a).any())


def outcome_info(info: dict[str, Any], clipped: bool) -> dict[str, Any]:
    """``info`` with ``action_clipped`` and SB3's and rl-zoo's ``is_success`` (= ``success``)."""
    info["action_clipped"] = clipped
    info["is_success"] = bool(info.get("success", False))
    return info
