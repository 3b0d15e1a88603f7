"""One compute thread per process: what every env and worker sets for itself.

On a 2-core machine running two envs and a learner, a second BLAS thread doubled the ray-cast and
heightmap time under load and a second torch thread made SB3 gradient steps 13x slower (the
threads of one process fight the other processes for the same cores).
"""

from __future__ import annotations


def use_one_thread() -> None:
    """Limit BLAS/OpenMP (through threadpoolctl) and torch's intra-op pool to one thread."""
    import torch
    from threadpoolctl import threadpool_limits

    threadpool_limits(limits=1)
    if torch.get_num_threads() != 1:
        torch.set_num_threads(1)
