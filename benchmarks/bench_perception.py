"""Speed of perception on one core: ray-cast RGB-D, heightmap, target detection, grasp maps (network, analytic).

Usage:
    python benchmarks/bench_perception.py [--repeats 50] [--json benchmarks/results/perception.json]

Scenes: cubic scenarios (seeds 0-4), camera 320 x 240. Prints a markdown table (median, p90 ms).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import time
from datetime import date
from pathlib import Path

import numpy as np
import torch

from pushgraspthrow.grasping.analytic import JawFitScorer
from pushgraspthrow.grasping.network import GraspNet
from pushgraspthrow.perception.camera import RayCastCamera
from pushgraspthrow.perception.heightmap import HeightmapBuilder
from pushgraspthrow.perception.target import detect_target
from pushgraspthrow.scenes import sample_cubic
from pushgraspthrow.sim.cell import WorkCell


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=50)
    parser.add_argument("--json", default="benchmarks/results/perception.json")
    args = parser.parse_args()
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {sorted(os.sched_getaffinity(0))[0]})
    times: dict[str, list[float]] = {
        "render (ray cast, 320x240)": [],
        "heightmap (RGB-D to 100x100)": [],
        "target detection": [],
        "grasp network (100x100 maps)": [],
        "analytic grasp maps (16 angles)": [],
    }
    scorer = JawFitScorer()
    torch.set_num_threads(1)
    net = GraspNet.shipped()
    for seed in range(5):
        cell = WorkCell(sample_cubic(np.random.default_rng(seed)))
        camera = RayCastCamera(cell.model, "topdown")
        builder = HeightmapBuilder(camera.intrinsics)
        for _ in range(args.repeats // 5):
            t = time.perf_counter()
            frame = camera.render(cell.data)
            times["render (ray cast, 320x240)"].append(time.perf_counter() - t)
            t = time.perf_counter()
            hm = builder.build(frame)
            times["heightmap (RGB-D to 100x100)"].append(time.perf_counter() - t)
            t = time.perf_counter()
            target = detect_target(hm)
            times["target detection"].append(time.perf_counter() - t)
            t = time.perf_counter()
            net(hm)
            times["grasp network (100x100 maps)"].append(time.perf_counter() - t)
            t = time.perf_counter()
            scorer(hm, target.mask)
            times["analytic grasp maps (16 angles)"].append(time.perf_counter() - t)
    rev = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True).stdout.strip()
    out = {
        k: {"median_ms": float(np.median(v) * 1e3), "p90_ms": float(np.percentile(v, 90) * 1e3), "n": len(v)}
        for k, v in times.items()
    }
    out["meta"] = {"date": date.today().isoformat(), "git": rev, "cores": "pinned to 1"}
    Path(args.json).parent.mkdir(parents=True, exist_ok=True)
    Path(args.json).write_text(json.dumps(out, indent=2) + "\n")
    print("| stage | median ms | p90 ms |")
    print("|---|---|---|")
    for k, v in out.items():
        if k != "meta":
            print(f"| {k} | {v['median_ms']:.1f} | {v['p90_ms']:.1f} |")


if __name__ == "__main__":
    main()
