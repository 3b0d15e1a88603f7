"""Env steps per second of a training run, read from its TensorBoard log.

Usage:
    python benchmarks/training_throughput.py RUN_DIR [RUN_DIR ...] [--json FILE]

SB3 logs ``time/fps`` every few episodes; its wall time and step give the run's pace. Reported:
``with_updates``: env steps/s from the first log after ``learning_starts`` (gradient steps
running) to the last, evaluations included; ``between_evaluations``: the median pace of the
log-to-log windows, i.e. training alone; ``before_updates``: the pace while the replay buffer
fills (env steps only). A run resumed in several sessions is read session by session (one
event file each) and summed.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np
import yaml
from tensorboard.backend.event_processing.event_accumulator import EventAccumulator


def _log_points(run_dir: Path) -> list[list[tuple[int, float]]]:
    """(env step, wall time) of each ``time/fps`` log, one list per event file (session)."""
    sessions = []
    for events in sorted(run_dir.glob("tb/**/events.out.tfevents.*")):
        acc = EventAccumulator(str(events), size_guidance={"scalars": 0})
        acc.Reload()
        if "time/fps" in acc.Tags()["scalars"]:
            sessions.append([(e.step, e.wall_time) for e in acc.Scalars("time/fps")])
    if not sessions:
        raise SystemExit(f"{run_dir}: no TensorBoard time/fps log under tb/")
    return sessions


def throughput(run_dir: Path) -> dict[str, float | int | str]:
    """The pace of one run (module docstring)."""
    config = yaml.safe_load((run_dir / "config.yaml").read_text())
    starts = int(config.get("learning_starts", 0))
    steps = wall = 0.0
    windows, before_steps, before_wall = [], 0.0, 0.0
    for points in _log_points(run_dir):
        for (s0, t0), (s1, t1) in zip(points, points[1:]):
            if t1 <= t0:
                continue
            if s0 >= starts:
                steps, wall = steps + s1 - s0, wall + t1 - t0
                windows.append((s1 - s0) / (t1 - t0))
            elif s1 <= starts:
                before_steps, before_wall = before_steps + s1 - s0, before_wall + t1 - t0
    last = max(p[-1][0] for p in _log_points(run_dir))
    return {
        "run": run_dir.name,
        "algo": config.get("algo", "?"),
        "n_envs": int(config.get("n_envs", 1)),
        "env_steps_logged": int(last),
        "with_updates": round(steps / wall, 2) if wall else float("nan"),
        "between_evaluations": round(float(np.median(windows)), 2) if windows else float("nan"),
        "before_updates": round(before_steps / before_wall, 2) if before_wall else float("nan"),
        "hours_per_100k_steps": round(1e5 / (steps / wall) / 3600, 1) if wall else float("nan"),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("runs", nargs="+", type=Path, help="training run folders (with config.yaml and tb/)")
    parser.add_argument("--json", type=Path, help="write the numbers here")
    args = parser.parse_args()
    rows = [throughput(run) for run in args.runs]
    for row in rows:
        print(json.dumps(row))
    if args.json:
        args.json.write_text(json.dumps(rows, indent=2) + "\n")


if __name__ == "__main__":
    main()
