"""benchmarks/remeasure_push.sh: every command it runs is one `pgt eval` accepts, on files that exist."""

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
    """An environment whose `pgt` only appends its arguments to a file (and fails on ``fail_on``);
    its `pgt train` leaves an empty model.zip in --out."""
    fake = tmp_path / "bin"
    fake.mkdir()
    fail = f'case "$*" in *"{fail_on}"*) exit 3;; esac\n' if fail_on else ""
    train = (
        'if [ "$1" = train ]; then while [ $# -gt 0 ]; do [ "$1" = --out ] && mkdir -p "$2" && '
        'touch "$2/model.zip"; shift; done; fi\n'
    )  # a training run leaves its model behind
    (fake / "pgt").write_text(f'#!/bin/sh\necho "$@" >> "$PGT_CALLS"\n{fail}{train}')
    (fake / "pgt").chmod(0o755)
    calls = tmp_path / "calls.txt"
    return {**os.environ, "PATH": f"{fake}:{os.environ['PATH']}", "PGT_CALLS": str(calls)}, calls


@needs_taskset
def test_the_remeasure_script_runs_valid_pgt_commands_on_existing_policies_once(tmp_path: Path) -> None:
    env, calls = _fake_pgt(tmp_path)
    script = ["bash", str(SCRIPT), str(tmp_path / "log")]
    subprocess.run(script, cwd=tmp_path, env=env, check=True, capture_output=True)
    commands = [shlex.split(line) for line in calls.read_text().splitlines()]
    subprocess.run(script, cwd=tmp_path, env=env, check=True, capture_output=True)  # resumed: all done
    assert calls.read_text().splitlines()[len(commands) :] == ["report"]
    assert commands[-1] == ["report"]
    suites, trained = set(), set()
    for argv in commands[:-1]:
        args = build_parser().parse_args(argv)  # exits (SystemExit) on an option pgt does not have
        if args.command == "train":  # a training seed's weights, rebuilt from its recorded config
            assert (ROOT / args.config).is_file() and Path(args.config).parent.name == Path(args.out).name
            trained.add(args.out)
            continue
        suites.add(args.suite)
        for item in args.policy or []:
            assert str(Path(item.split("=", 1)[1]).parent) in trained, item  # trained before it is evaluated
    assert suites == {"task1", "piles", "cubic", "task3"}
    assert len(trained) == 8  # each seed once, though two lanes evaluate some of them
    evals = [c for c in commands[:-1] if c[0] == "eval"]
    assert len(list((tmp_path / "log").glob("*.done"))) == len(evals)  # one marker per evaluation, to resume


@needs_taskset
def test_a_failed_command_stops_the_report_after_both_lanes_end(tmp_path: Path) -> None:
    env, calls = _fake_pgt(tmp_path, fail_on="task1 --algo heuristic,sac,ddpg")
    done = subprocess.run(["bash", str(SCRIPT), str(tmp_path / "log")], cwd=tmp_path, env=env, capture_output=True)
    called = calls.read_text().splitlines()
    assert done.returncode != 0 and "report" not in called
    assert any(line.startswith("eval task3") and "--seed 100" in line for line in called)  # the other lane's last
    assert not (tmp_path / "log" / "task1.done").exists()  # so a rerun makes it again
