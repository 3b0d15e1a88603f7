"""Episodes spread over worker processes, with the same records as one process.

Every evaluation numbers its episodes and derives each one's randomness from its own seed, so
splitting them into chunks changes nothing but the wall clock. Workers are spawned (not forked:
MuJoCo and torch state is not fork-safe), or are Ray tasks (``ray=``: a local Ray started on the
spot, or a running cluster's address; each chunk is one task, retried if its worker dies). Work
always runs on single-threaded torch, in this process too: a network's float rounding depends on
its thread count, and a push episode is chaotic enough that one rounding difference changes its
outcome.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from multiprocessing import get_context
from typing import Any, TypeVar

from pushgraspthrow.cluster import RAY_RETRIES, connect_ray, ray_get
from pushgraspthrow.errors import ConfigError

T = TypeVar("T")
CHUNK = 10  #: episodes per work item


def _init_worker() -> None:
    import torch

    torch.set_num_threads(1)


@contextmanager
def _single_threaded_torch() -> Iterator[None]:
    """Run this process's torch on one thread for the duration, as the workers do."""
    import torch

    threads = torch.get_num_threads()
    torch.set_num_threads(1)
    try:
        yield None
    finally:
        torch.set_num_threads(threads)


def map_chunks(
    work: Callable[[Sequence[T]], list[Any]],
    items: Sequence[T],
    workers: int = 1,
    desc: str = "",
    progress: bool = True,
    unit: str = "episode",
    ray: str | None = None,
) -> list[Any]:
    """``work`` applied to consecutive chunks of ``items`` on ``workers`` processes, or as Ray tasks
    with ``ray`` ("local", or a cluster address such as "auto" or "ray://head:10001"); ``work`` must
    be picklable (a module-level function or a ``functools.partial`` of one); results in order."""
    from tqdm import tqdm

    if not isinstance(workers, int) or workers < 1:
        raise ConfigError(f"--workers: expected a positive number, got {workers!r}")
    size = max(1, min(CHUNK, -(-len(items) // workers)))
    chunks = [items[k : k + size] for k in range(0, len(items), size)]
    out: list[Any] = []
    with tqdm(total=len(items), desc=desc, unit=unit, disable=not progress) as bar:
        if ray is not None:
            return _on_ray(work, chunks, ray, bar)
        with (
            get_context("spawn").Pool(workers, initializer=_init_worker) if workers > 1 else _single_threaded_torch()
        ) as pool:
            for part in pool.imap(work, chunks) if pool else map(work, chunks):
                out.extend(part)
                bar.update(len(part))
    return out


def _chunk_task(work: Callable[[Sequence[T]], list[Any]], chunk: Sequence[T]) -> list[Any]:
    _init_worker()
    return work(chunk)


def _on_ray(work: Callable[[Sequence[T]], list[Any]], chunks: list[Sequence[T]], address: str, bar: Any) -> list[Any]:
    import ray

    connect_ray(address)
    task = ray.remote(num_cpus=1, max_retries=RAY_RETRIES)(_chunk_task)
    refs = [task.remote(work, chunk) for chunk in chunks]
    sizes = dict(zip(refs, map(len, chunks)))
    pending = list(refs)
    while pending:
        done, pending = ray.wait(pending, num_returns=1)
        ray_get(done)  # a chunk's error at once
        bar.update(sizes[done[0]])
    return [record for part in ray_get(refs) for record in part]
