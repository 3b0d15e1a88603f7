"""pgt report: tables and plots rebuilt from per-episode records."""

from __future__ import annotations

import pytest

from pushgraspthrow.errors import ConfigError
from pushgraspthrow.files import write_jsonl
from pushgraspthrow.report import BEGIN, END, report


def _episode(row: str, success: bool, pushes: int, failure: str | None = None) -> dict:
    return {"row": row, "success": success, "pushes": pushes, "grasps": 1, "actions": pushes + 1, "failure": failure}


def test_report_rebuilds_the_blocks_and_keeps_the_prose(tmp_path) -> None:
    results = tmp_path / "results"
    write_jsonl(results / "task1" / "task1_sac_seed0.jsonl",
                [_episode("task1-01", True, 1), _episode("task1-01", False, 5, "push_budget_exhausted"),
                 _episode("task1-02", True, 2)])
    write_jsonl(results / "task1" / "task1_random_seed0.jsonl",
                [_episode("task1-01", False, 5, "push_budget_exhausted")] * 2 + [_episode("task1-02", True, 3)])
    write_jsonl(results / "task3" / "task3_sac_seed0.jsonl",
                [_episode("task3", True, 1), _episode("task3", False, 1, "throw_miss")])
    md = tmp_path / "RESULTS.md"
    md.write_text(f"# Results\n\nprose before\n\n{BEGIN.format('task1')}\nstale table\n{END}\n\nprose after\n")
    tables, plots = report(results, md)
    text = md.read_text()
    assert "stale table" not in text and "prose before" in text and "prose after" in text
    assert "| task1-01 | 50.0% | 4.00 | 0.0% | 6.00 |" in text  # sac: 1 of 2, (2 + 6) / 2 actions
    assert "| paper (real robot) | 94.0% | 2.66 | - | - |" in text
    assert BEGIN.format("task3") in text and "| sac | 2 | 50.0% | 1.00 | 2.00 | 0 | 0 | 0 | 1 | 88.0%, 1.8 |" in text
    assert set(tables) == {"task1", "task3"} and all(p.is_file() for p in plots)
    assert report(results, md)[0] == tables and md.read_text() == text  # idempotent


def test_report_without_records_is_a_clear_error(tmp_path) -> None:
    with pytest.raises(ConfigError, match="no results folder"):
        report(tmp_path / "none", tmp_path / "R.md")
    (tmp_path / "empty").mkdir()
    with pytest.raises(ConfigError, match="no evaluation records"):
        report(tmp_path / "empty", tmp_path / "R.md")
