"""The shipped throw policies load, carry their provenance, and throw better than the bare kernel."""

from __future__ import annotations

import json

import pytest

from pushgraspthrow.eval.task2 import evaluate_task2
from pushgraspthrow.policies import shipped_path


@pytest.mark.parametrize("algo", ["sac", "ddpg"])
def test_shipped_throw_policy_beats_the_kernel(algo: str) -> None:
    path = shipped_path("throw", algo)
    meta = json.loads(path.with_suffix(".json").read_text())
    assert meta["algo"] == algo and meta["env_id"] == "pushgraspthrow/Throw-v0" and meta["git"]
    report = evaluate_task2([algo, "kernel"], episodes=30, seed=500)
    learned, kernel = (r["success_rate"] for r in report["results"])
    assert learned >= 0.85 and learned > kernel
