"""Joining a Ray cluster for evaluations and training sweeps (the optional ``.[ray]`` extra)."""

from __future__ import annotations

from typing import Any

from pushgraspthrow.errors import ConfigError, PgtError

#: Ray's retries of a task whose worker process died: an evaluation chunk gives the same records
#: again, a training run resumes from its last checkpoint.
RAY_RETRIES = 3


def connect_ray(address: str) -> None:
    """Join the Ray cluster at ``address`` ("local": start one on this machine; "auto" or
    "ray://HEAD:10001": a running cluster), unless this process is connected already."""
    try:
        import ray
    except ImportError:
        raise ConfigError("--ray needs Ray: pip install -e '.[ray]'") from None
    if not ray.is_initialized():
        ray.init(address=None if address == "local" else address, include_dashboard=False, log_to_driver=False)


def ray_get(refs: Any) -> Any:
    """``ray.get``, with a task's own :class:`~pushgraspthrow.errors.PgtError` raised as it would be
    here (one line), not wrapped in Ray's traceback."""
    import ray

    try:
        return ray.get(refs)
    except ray.exceptions.RayTaskError as err:
        if isinstance(err.cause, PgtError):
            raise err.cause from None
        raise
