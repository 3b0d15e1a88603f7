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


@pytest.mark.skipif(shutil.which("taskset") is None, reason="the script pins its lanes with taskset")
def test_the_remeasure_script_runs_valid_pgt_commands_on_existing_policies_once(tmp_path: Path) -> None:
    fake = tmp_path / "bin"
    fake.mkdir()
    (fake / "pgt").write_text('#!/bin/sh\necho "$@" >> "$PGT_CALLS"\n')
    (fake / "pgt").chmod(0o755)
    calls = tmp_path / "calls.txt"
    env = {**os.environ, "PATH": f"{fake}:{os.environ['PATH']}", "PGT_CALLS": str(calls)}
    script = ["bash", str(ROOT / "benchmarks" / "remeasure_push.sh"), str(tmp_path / "log")]
    subprocess.run(script, cwd=tmp_path, env=env, check=True, capture_output=True)
    commands = [shlex.split(line) for line in calls.read_text().splitlines()]
    subprocess.run(script, cwd=tmp_path, env=env, check=True, capture_output=True)  # resumed: all done
    assert calls.read_text().splitlines()[len(commands):] == ["report"]
    assert commands[-1] == ["report"]
    suites = set()
    for argv in commands[:-1]:
        args = build_parser().parse_args(argv)  # exits (SystemExit) on an option pgt does not have
        suites.add(args.suite)
        for item in args.policy or []:
            assert (ROOT / item.split("=", 1)[1]).is_file(), item
    assert suites == {"task1", "piles", "cubic", "task3"}
    assert len(list((tmp_path / "log").glob("*.done"))) == len(commands) - 1  # one marker per command, to resume
