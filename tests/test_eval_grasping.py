"""Grasp evaluation: both graspers on the same scenes, calibration trials, reliability table."""

from __future__ import annotations

import json

import pytest

from pushgraspthrow.cli import main
from pushgraspthrow.errors import ConfigError
from pushgraspthrow.eval.grasping import calibration_trials, evaluate_grasping, make_grasper, reliability


def test_network_and_analytic_grasp_the_same_scenes() -> None:
    report, records = evaluate_grasping("grasp-isolated", ["network", "analytic"], episodes=3, seed=0, progress=False)
    assert [r["algo"] for r in report["results"]] == ["network", "analytic"]
    for recs in records.values():
        assert [r["seed"] for r in recs] == [0, 1, 2]
        assert all(0.0 <= r["quality"] <= 1.0 for r in recs)
    for summary in report["results"]:
        assert summary["failures"]["inaccurate_grasp"] == sum(not r["success"] for r in records[summary["algo"]])
    with pytest.raises(ConfigError, match="grasp algo"):
        evaluate_grasping("grasp-clutter", ["ggcnn"], episodes=1, seed=0)
    with pytest.raises(ConfigError, match="suite"):
        evaluate_grasping("grasp-everything", ["analytic"], episodes=1, seed=0)


def test_calibration_trials_span_the_quality_range() -> None:
    records = calibration_trials(5_000_000, make_grasper("network"), per_scene=6)
    assert 2 <= len(records) <= 6
    bins = {int(r["quality"] * 10) for r in records}
    assert len(bins) >= len(records) - 1  # one grasp per quality bin (rounding may move one)
    table = reliability(records)
    assert sum(b["n"] for b in table) == len(records) and len(table) == 10


def test_cli_grasp_eval_writes_json_and_records(tmp_path) -> None:
    out = tmp_path / "summary.json"
    assert (
        main(
            [
                "eval",
                "grasp-clutter",
                "--algo",
                "network",
                "--episodes",
                "2",
                "--seed",
                "7",
                "--json",
                str(out),
                "--out",
                str(tmp_path),
            ]
        )
        == 0
    )
    summary = json.loads(out.read_text())
    assert summary["suite"] == "grasp-clutter" and summary["algo"] == "network" and summary["episodes"] == 2
    assert {"success_rate", "avg_actions", "avg_pushes", "failures", "wall_s"} <= set(summary)
    assert (tmp_path / "grasp-clutter_network_seed7.jsonl").exists()
    assert main(["eval", "grasp-clutter", "--weights", str(tmp_path / "missing.pt"), "--episodes", "1"]) == 2
