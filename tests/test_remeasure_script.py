"""benchmarks/remeasure_push.sh: every command it runs is one `pgt eval` accepts, each once."""

from __future__ import annotations

import os
import shlex
import shutil
import subprocess
from pathlib import Path

import pytest

from pushgraspthrow.cli import build_parser

ROOT = Path(__file__).resolve().parents[1]
SCRIPT = ROOT / "benchmarks" / "remeasure_push.sh"
needs_taskset = pytest.mark.skipif(shutil.which("taskset") is None, reason="the script pins its lanes with taskset")


def _fake_pgt(tmp_path: Path, fail_on: str = "") -> tuple[dict, Path]:
    """An environment whose `pgt` only appends its arguments to a file (and fails on ``fail_on``)."""
    fake = tmp_path / "bin"
    fake.mkdir()
    fail = f'case "$*" in *"{fail_on}"*) exit 3;; esac\n' if fail_on else ""
    (fake / "pgt").write_text(f'#!/bin/sh\necho "$@" >> "$PGT_CALLS"\n{fail}')
    (fake / "pgt").chmod(0o755)
    calls = tmp_path / "calls.txt"
    return {**os.environ, "PATH": f"{fake}:{os.environ['PATH']}", "PGT_CALLS": str(calls)}, calls


@needs_taskset
def test_the_remeasure_script_measures_every_shipped_policy_and_baseline_once(tmp_path: Path) -> None:
    env, calls = _fake_pgt(tmp_path)
    script = ["bash", str(SCRIPT), str(tmp_path / "log")]
    subprocess.run(script, cwd=tmp_path, env=env, check=True, capture_output=True)
    commands = [shlex.split(line) for line in calls.read_text().splitlines()]
    subprocess.run(script, cwd=tmp_path, env=env, check=True, capture_output=True)  # resumed: all done
    assert calls.read_text().splitlines()[len(commands) :] == ["report"]
    assert commands[-1] == ["report"]
    measured = set()
    for argv in commands[:-1]:
        args = build_parser().parse_args(argv)  # exits (SystemExit) on an option pgt does not have
        assert args.command == "eval" and not args.policy  # the shipped policies and the baselines
        measured |= {(args.suite, algo) for algo in args.algo.split(",")}
    learned = {(s, a) for s in ("task1", "piles", "cubic", "task3") for a in ("sac", "ddpg", "qmap")}
    baselines = {(s, a) for s in ("task1", "piles", "cubic") for a in ("heuristic", "random")}
    piles_throws = {("task3-piles", a) for a in ("heuristic", "qmap")}
    assert measured == learned | baselines | piles_throws | {("task3", "heuristic")}
    paper_threshold = [argv for argv in commands if "--grasp-threshold" in argv]
    assert {argv[argv.index("--algo") + 1] for argv in paper_threshold} == {"sac", "ddpg"}
    assert all("results/task1/grasp_threshold_0.7/paper_mdp" in argv for argv in paper_threshold)
    assert len(list((tmp_path / "log").glob("*.done"))) == len(commands) - 1  # one marker per evaluation, to resume


@needs_taskset
def test_a_failed_command_stops_the_report_after_both_lanes_end(tmp_path: Path) -> None:
    env, calls = _fake_pgt(tmp_path, fail_on="task1 --algo sac --episodes 100")
    done = subprocess.run(["bash", str(SCRIPT), str(tmp_path / "log")], cwd=tmp_path, env=env, capture_output=True)
    called = calls.read_text().splitlines()
    assert done.returncode != 0 and "report" not in called
    assert any(line.startswith("eval cubic --algo random") for line in called)  # the other lane ends the queue
    assert not (tmp_path / "log" / "task1_sac.done").exists()  # so a rerun makes it again


@needs_taskset
def test_two_invocations_share_one_queue(tmp_path: Path) -> None:
    """A lane started later (another core, the same log folder) takes only what no lane has taken."""
    env, calls = _fake_pgt(tmp_path)
    log = tmp_path / "log"
    subprocess.run(["bash", str(SCRIPT), str(log)], cwd=tmp_path, env={**env, "CORES": "0"}, check=True)
    (log / "cubic_random.done").unlink()
    (log / "cubic_random.claim").write_text("999999999\n")  # claimed by a lane that is gone
    first = len(calls.read_text().splitlines())
    subprocess.run(["bash", str(SCRIPT), str(log)], cwd=tmp_path, env={**env, "CORES": "0"}, check=True)
    assert calls.read_text().splitlines()[first:][0].startswith("eval cubic --algo random")
