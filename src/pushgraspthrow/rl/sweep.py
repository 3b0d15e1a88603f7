"""Several seeds of one training configuration, one after another here or side by side on Ray."""

from __future__ import annotations

from pathlib import Path

from pushgraspthrow.cluster import RAY_RETRIES, connect_ray, ray_get
from pushgraspthrow.rl.config import TrainConfig
from pushgraspthrow.rl.train import Run


def train_or_resume(config: TrainConfig, out: str | Path) -> str:
    """Train ``config`` into ``out``, continuing its checkpoint where one exists (a sweep that was
    interrupted, or a Ray task retried after its worker died, goes on from there)."""
    out = Path(out)
    Run(config, out).train(resume=(out / "checkpoint" / "model.zip").is_file(), progress_bar=False)
    return str(out)


def sweep(config: TrainConfig, seeds: list[int], out_root: str | Path, name: str, ray: str | None = None) -> list[Path]:
    """One run per seed in ``out_root/<name>_seed<S>`` (``ray``: as Ray tasks, one core each)."""
    jobs = [(config.replace(seed=seed), Path(out_root) / f"{name}_seed{seed}") for seed in seeds]
    if ray is None:
        return [Path(train_or_resume(cfg, out)) for cfg, out in jobs]
    import ray as ray_

    connect_ray(ray)
    task = ray_.remote(num_cpus=1, max_retries=RAY_RETRIES)(train_or_resume)
    return [Path(p) for p in ray_get([task.remote(cfg, str(out)) for cfg, out in jobs])]
