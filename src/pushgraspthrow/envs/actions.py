"""The one action contract of every env: finite numbers of the right count, clipped to [-1, 1]."""

from __future__ import annotations

from typing import Any

import numpy as np

from pushgraspthrow.errors import ActionError
from pushgraspthrow.sim.primitives import finite_vector


def clip_action(action: Any, size: int, env: str) -> tuple[np.ndarray, bool]:
    """``action`` as ``size`` floats clipped to [-1, 1], and whether clipping changed it (the envs
    report that as ``info["action_clipped"]``). A wrong shape, NaN or inf raise ``ActionError``."""
    a = finite_vector(action, size, f"{env} action")
    clipped = np.clip(a, -1.0, 1.0)
    return clipped, bool((clipped != a).any())


def discrete_action(action: Any, n: int, env: str) -> int:
    """``action`` as an index in ``0 .. n - 1`` (a Python or numpy integer, or one in an array of one, as
    SB3's ``predict`` returns it); anything else raises ``ActionError``."""
    a = np.asarray(action)
    if a.size != 1 or not np.issubdtype(a.dtype, np.integer) or not 0 <= int(a.reshape(-1)[0]) < n:
        raise ActionError(f"{env} action: expected an integer in 0..{n - 1}, got {action!r}")
    return int(a.reshape(-1)[0])


def outcome_info(info: dict[str, Any], clipped: bool) -> dict[str, Any]:
    """``info`` with ``action_clipped`` and SB3's and rl-zoo's ``is_success`` (= ``success``)."""
    info["action_clipped"] = clipped
    info["is_success"] = bool(info.get("success", False))
    return info
