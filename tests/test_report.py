"""pgt report: tables and plots rebuilt from per-episode records."""

from __future__ import annotations

import json

import pytest

from pushgraspthrow.errors import ConfigError
from pushgraspthrow.files import write_jsonl
from pushgraspthrow.report import BEGIN, END, build_tables, report


def _episode(row: str, success: bool, pushes: int, failure: str | None = None) -> dict:
    return {"row": row, "success": success, "pushes": pushes, "grasps": 1, "actions": pushes + 1, "failure": failure}


def test_report_rebuilds_the_blocks_and_keeps_the_prose(tmp_path) -> None:
    results = tmp_path / "results"
    write_jsonl(
        results / "task1" / "task1_sac_seed0.jsonl",
        [
            _episode("task1-01", True, 1),
            _episode("task1-01", False, 5, "push_budget_exhausted"),
            _episode("task1-02", True, 2),
        ],
    )
    write_jsonl(
        results / "task1" / "task1_random_seed0.jsonl",
        [_episode("task1-01", False, 5, "push_budget_exhausted")] * 2 + [_episode("task1-02", True, 3)],
    )
    write_jsonl(
        results / "task3" / "task3_sac_seed0.jsonl",
        [_episode("task3", True, 1), _episode("task3", False, 1, "throw_miss")],
    )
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


def test_training_table_reads_steps_to_threshold_from_the_curve(tmp_path) -> None:
    from pushgraspthrow.files import write_json
    from pushgraspthrow.report import _runs, training_table

    for name, rates in (("throw_sac_seed0", (0.5, 0.96, 0.9)), ("throw_ddpg_seed0", (0.5, 0.8, 0.9))):
        run = tmp_path / name
        run.mkdir()
        write_json(run / "meta.json", {"seed": 0, "threshold": 0.95, "env_steps": 3000, "wall_s": 180.0})
        rows = [f"{1000 * (i + 1)},{60.0 * (i + 1)},{r},0.0" for i, r in enumerate(rates)]
        (run / "curve.csv").write_text("env_steps,wall_s,success_rate,mean_return\n" + "\n".join(rows) + "\n")
    table = training_table(_runs(tmp_path))
    assert "| throw_sac_seed0 | 0 | 95.0% | 2,000 | 2.0 min | 3,000 | 3.0 min |" in table
    assert "| throw_ddpg_seed0 | 0 | 95.0% | not reached | - | 3,000 | 3.0 min |" in table


def test_seeds_table_gives_each_training_seed_and_their_mean_and_std(tmp_path) -> None:
    from pushgraspthrow.report import build_tables

    results = tmp_path / "results"
    for seed, wins in ((0, 1), (1, 2)):  # task1: 1 of 2, then 2 of 2; piles: one fully visible pile each
        folder = f"sac-residual_seed{seed}"
        write_jsonl(
            results / "task1" / "seeds" / folder / "task1_sac_seed0.jsonl",
            [_episode("task1-01", True, 1), _episode("task1-01", wins == 2, 2 if wins == 2 else 5)],
        )
        write_jsonl(results / "piles" / "seeds" / folder / "piles_sac_seed0.jsonl", [_episode("full", True, seed)])
    write_jsonl(
        results / "task3" / "seeds" / "sac-residual_seed1" / "task3_sac_seed0.jsonl", [_episode("task3", True, 1)]
    )
    table = build_tables(results)["push_seeds"]
    assert "| sac-residual | 0 | 50.0%, 4.00 | 100.0%, 1.00 | - | - | - | - |" in table
    assert "| sac-residual | 1 | 100.0%, 2.50 | 100.0%, 2.00 | - | - | - | 100.0%, 1.00 |" in table
    assert (
        "| **sac-residual: mean +- std** | 2 seeds | 75.0% +- 25.0, 3.25 +- 0.75 | 100.0% +- 0.0, 1.50 +- 0.50 | - | - | - "
        "| 100.0% +- 0.0, 1.00 +- 0.00 |" in table
    )
    assert "task1" not in build_tables(results)  # per-seed records stay out of the shipped policies' tables
    write_jsonl(results / "task1" / "seeds" / "other_seed0" / "task1_sac_seed0.jsonl", [_episode("task1-01", True, 1)])
    table = build_tables(results)["push_seeds"]
    assert "| other | 0 | 100.0%, 2.00 |" in table and "other: mean" not in table  # one seed: no mean row

    from pushgraspthrow.files import write_json
    from pushgraspthrow.report import plot_training

    run = results / "task1" / "training_seeds" / "push_sac-residual_seed1"
    run.mkdir(parents=True)
    write_json(run / "meta.json", {"seed": 1, "threshold": 0.9, "env_steps": 2000, "wall_s": 600.0})
    (run / "curve.csv").write_text(
        "env_steps,wall_s,success_rate,mean_return\n1000,300.0,0.93,0.9\n2000,600.0,1.0,1.0\n"
    )
    assert (
        "| push_sac-residual_seed1 | 1 | 90.0% | 1,000 | 5.0 min | 2,000 | 10.0 min |"
        in build_tables(results)["push_training_seeds"]
    )
    assert plot_training(results, tmp_path).is_file()  # run folders are drawn too


def test_robustness_table_gives_each_perturbations_success_and_drop(tmp_path) -> None:
    results = tmp_path / "results"
    ok, miss = _episode("task1-01", True, 1), _episode("task1-01", False, 5, "push_budget_exhausted")
    write_jsonl(results / "robustness" / "task1_heuristic_nominal_seed0.jsonl", [ok] * 4)
    write_jsonl(results / "robustness" / "task1_heuristic_depth_noise_seed0.jsonl", [ok] * 3 + [miss])
    write_jsonl(results / "robustness" / "task1_heuristic_table_friction_seed0.jsonl", [ok] * 4)
    tables, plots = report(results, tmp_path / "RESULTS.md")
    assert (
        tables["robustness"].splitlines()[2]
        == "| heuristic | task1 | 4 | 100.0% | 75.0% (-25.0) | 100.0% (+0.0) | 25.0 |"
    )
    assert "depth_noise | table_friction | max drop" in tables["robustness"]
    assert tables["robustness"].count("| task1 |") == 1  # a throw policy's rows over task2 come apart:
    write_jsonl(results / "robustness" / "task2_sac_nominal_seed0.jsonl", [{"success": True}] * 2)
    write_jsonl(results / "robustness" / "task2_sac_latency_seed0.jsonl", [{"success": True}, {"success": False}])
    assert "| sac | task2 | 2 | 100.0% |" in build_tables(results)["robustness"]
    assert any(p.name == "robustness.png" for p in plots)


def test_paper_mdp_plot_reads_every_attempts_curve(tmp_path) -> None:
    from pushgraspthrow.report import plot_paper_mdp

    run = tmp_path / "results" / "task1" / "paper_mdp" / "attempt9_sac_seed0"
    run.mkdir(parents=True)
    (run / "curve.csv").write_text("env_steps,wall_s,success_rate,mean_return\n2000,300,0.1,-0.2\n4000,650,0.4,0.1\n")
    for name, scenes in (("random_baseline.json", "old scenes"), ("random_baseline_walls.json", "walls")):
        (run.parent / name).write_text(json.dumps({"scenes": scenes, "success_rate": 0.1}))
    (tmp_path / "plots").mkdir()
    assert plot_paper_mdp(tmp_path / "results", tmp_path / "plots").is_file()
    assert plot_paper_mdp(tmp_path / "nothing", tmp_path / "plots") is None


def test_qmap_plot_reads_every_runs_curve(tmp_path) -> None:
    from pushgraspthrow.report import plot_qmap

    for seed in (0, 1):
        run = tmp_path / "results" / "task1" / "qmap" / f"push_qmap_seed{seed}"
        run.mkdir(parents=True)
        (run / "curve.csv").write_text("env_steps,wall_s,success_rate,mean_return\n2000,240.0,0.9,0.8\n")
    (tmp_path / "plots").mkdir()
    assert plot_qmap(tmp_path / "results", tmp_path / "plots") == tmp_path / "plots" / "qmap_training.png"
    assert (tmp_path / "plots" / "qmap_training.png").stat().st_size > 0
    assert plot_qmap(tmp_path / "nothing", tmp_path / "plots") is None
