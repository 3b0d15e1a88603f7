"""Task 2 evaluation: same throws for every policy, the DESIGN.md fields, records, bad inputs."""

from __future__ import annotations

import json

import numpy as np
import pytest

from pushgraspthrow.errors import ConfigError, ScenarioError
from pushgraspthrow.eval.task2 import evaluate_task2, load_baskets
from pushgraspthrow.weights import load_sb3


def test_baselines_report_the_design_fields(tmp_path) -> None:
    report = evaluate_task2(["kernel", "ballistic"], episodes=4, seed=0, out_dir=tmp_path)
    for r in report["results"]:
        assert {"suite", "algo", "episodes", "success_rate", "avg_actions", "avg_pushes", "failures", "wall_s"} <= set(
            r
        )
        assert r["episodes"] == 4 and r["failures"]["throw_miss"] == round(4 * (1 - r["success_rate"]))
    assert (tmp_path / "task2_kernel_seed0.jsonl").read_text().count("\n") == 4
    assert (tmp_path / "task2_seed0.png").is_file()
    again = evaluate_task2(["kernel"], episodes=4, seed=0)
    assert again["results"][0]["success_rate"] == report["results"][0]["success_rate"]


def test_scenarios_file_of_baskets(tmp_path) -> None:
    path = tmp_path / "b.json"
    path.write_text(json.dumps({"baskets": [{"pos": [1.2, 0.0]}, {"pos": [1.4, 0.3]}]}))
    baskets = load_baskets(path)
    assert [b.pos for b in baskets] == [(1.2, 0.0), (1.4, 0.3)]
    report = evaluate_task2(["kernel"], episodes=2, seed=0, baskets=baskets, latency=False)
    assert report["suite"] == "task2-no-latency"
    path.write_text(json.dumps({"baskets": [{"pos": [9.0, 0.0]}]}))
    with pytest.raises(ScenarioError, match=r"baskets\[0\]\.pos"):
        load_baskets(path)


def test_missing_or_corrupt_policy_file(tmp_path) -> None:
    with pytest.raises(ConfigError, match="no such policy file"):
        load_sb3(tmp_path / "none.zip", "sac")
    (tmp_path / "bad.zip").write_bytes(b"not a zip")
    with pytest.raises(ConfigError, match="not a readable SAC model"):
        load_sb3(tmp_path / "bad.zip", "sac")


def test_throw_policy_names() -> None:
    from pushgraspthrow.policies.throw import kernel_throw, make_throw_policy

    assert make_throw_policy("kernel") is kernel_throw
    assert not kernel_throw(np.ones(6, np.float32)).any()
    with pytest.raises(ConfigError, match="needs the Throw env"):
        make_throw_policy("ballistic")
    with pytest.raises(ConfigError, match=r"throw policy: expected one of .*'slingshot'"):
        make_throw_policy("slingshot")


def test_suite_names_say_what_departs_from_the_paper() -> None:
    from pushgraspthrow.eval.task2 import task2_suite_name

    assert task2_suite_name(True, {"objects": "cube", "basket_half_size": 0.15}) == "task2"
    assert (
        task2_suite_name(False, {"objects": "household", "basket_half_size": 0.1})
        == "task2-no-latency-household-basket0.10"
    )
    with pytest.raises(ConfigError, match="unknown settings"):
        task2_suite_name(True, {"mass": 1.0})


def test_household_throws_report_each_class(tmp_path) -> None:
    report = evaluate_task2(["kernel"], episodes=6, seed=0, throw_env={"objects": "household"}, out_dir=tmp_path)
    row = report["results"][0]
    assert report["suite"] == "task2-household" and set(row["success_by_object"]) <= {"sponge", "block", "can", "ball"}
    records = [json.loads(line) for line in (tmp_path / "task2-household_kernel_seed0.jsonl").read_text().splitlines()]
    assert len({r["object"] for r in records}) >= 2
    assert (tmp_path / "task2-household_seed0_by_object.png").is_file()
