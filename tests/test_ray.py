"""Evaluations on Ray give the plain run's records, episode for episode, also after a worker dies."""

from __future__ import annotations

import importlib.util
import os
from functools import partial
from pathlib import Path

import pytest

pytestmark = pytest.mark.skipif(importlib.util.find_spec("ray") is None, reason="Ray is not installed (.[ray])")


@pytest.fixture(scope="module")
def local_ray():
    import sys

    import ray

    ray.cloudpickle.register_pickle_by_value(sys.modules[__name__])  # the workers cannot import this test file
    try:
        ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    except Exception as err:  # a machine that cannot run Ray at all (no shared memory, no local ports)
        pytest.skip(f"Ray cannot start here: {err}")
    yield "local"
    ray.shutdown()


def test_task2_on_ray_gives_the_plain_records(local_ray, tmp_path) -> None:
    from pushgraspthrow.eval.task2 import evaluate_task2

    plain = evaluate_task2(["kernel"], 6, 0, out_dir=tmp_path / "plain")
    on_ray = evaluate_task2(["kernel"], 6, 0, out_dir=tmp_path / "ray", ray=local_ray)
    assert (tmp_path / "plain" / "task2_kernel_seed0.jsonl").read_text() == (
        tmp_path / "ray" / "task2_kernel_seed0.jsonl"
    ).read_text()
    assert plain["results"][0]["success_rate"] == on_ray["results"][0]["success_rate"]


def test_task1_on_ray_gives_the_plain_records(local_ray) -> None:
    from pushgraspthrow.eval.push import evaluate_push
    from pushgraspthrow.eval.suites import task1_scenarios

    tee = [s for s in task1_scenarios() if "tee" in s.name]
    _, plain = evaluate_push("task1", ["heuristic"], 3, 0, tee, progress=False)
    _, on_ray = evaluate_push("task1", ["heuristic"], 3, 0, tee, progress=False, ray=local_ray)
    assert plain == on_ray and len(plain["heuristic"]) == 3


def _dies_once(marker: Path, chunk: list[int]) -> list[int]:
    """Kills its worker process the first time it sees chunk 0 (Ray retries the chunk)."""
    if chunk[0] == 0 and not marker.exists():
        marker.write_text("died")
        os._exit(1)
    return [2 * x for x in chunk]


def test_a_chunk_whose_worker_dies_is_retried(local_ray, tmp_path) -> None:
    from pushgraspthrow.eval.parallel import map_chunks

    marker = tmp_path / "died"
    assert map_chunks(partial(_dies_once, marker), list(range(25)), progress=False, ray=local_ray) == [
        2 * x for x in range(25)
    ]
    assert marker.exists()


def test_a_pgt_error_in_a_task_is_the_local_one(local_ray) -> None:
    from pushgraspthrow.errors import ConfigError
    from pushgraspthrow.eval.task2 import evaluate_task2

    with pytest.raises(ConfigError, match="no such policy file"):
        evaluate_task2(["sac"], 2, 0, policy_files={"sac": "missing.zip"}, ray=local_ray)


def test_a_two_seed_sweep_runs_on_ray_and_resumes(local_ray, tmp_path) -> None:
    import json

    import yaml

    from pushgraspthrow.cli import main
    from pushgraspthrow.rl.config import TrainConfig

    tiny = TrainConfig.default("throw", "ddpg").replace(
        learning_starts=10, batch_size=16, eval_every=30, eval_episodes=2, checkpoint_every=30, net_arch=[16, 16]
    )
    (tmp_path / "tiny.yaml").write_text(yaml.safe_dump(tiny.to_dict()))

    def sweep(steps: int) -> list[dict]:
        assert (
            main(
                [
                    "train",
                    "throw",
                    "--config",
                    str(tmp_path / "tiny.yaml"),
                    "--steps",
                    str(steps),
                    "--seeds",
                    "0,1",
                    "--ray",
                    "--out",
                    str(tmp_path),
                ]
            )
            == 0
        )
        return [json.loads((tmp_path / f"throw_ddpg_seed{s}" / "meta.json").read_text()) for s in (0, 1)]

    first = sweep(30)
    assert [m["seed"] for m in first] == [0, 1] and [m["env_steps"] for m in first] == [30, 30]
    assert first[0]["policy_sha256"] != first[1]["policy_sha256"]
    assert [m["env_steps"] for m in sweep(40)] == [40, 40]  # both runs went on from their checkpoints
