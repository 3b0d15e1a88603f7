"""Grasp results of issue 3: network vs analytic baseline on grasp-isolated and grasp-clutter,
and the network's calibration (reliability of its predicted quality).

Usage:
    python benchmarks/grasp_results.py [--episodes 300] [--seeds 0 1000 2000] [--calibration-scenes 200]
                                       [--workers 2] [--calibration-only]

Per suite and seed, both graspers execute their top grasp on the same scenes (episode i uses scene
seed SEED + i); records go to results/<suite>/, the summary to results/grasp_summary.json. The
calibration executes, on clutter scenes with seeds from 5,000,000 (disjoint from the suites and
from the training data), grasps drawn across the predicted-quality bins; its reliability plot goes
to docs/grasp_reliability.png. Prints markdown tables (mean +- std over seeds).
``--calibration-only`` reruns the calibration and keeps the suites' part of the summary.
"""

from __future__ import annotations

import argparse
import json
import time
from datetime import date
from multiprocessing import get_context
from pathlib import Path

import numpy as np
import torch

from pushgraspthrow.eval.grasping import (
    GRASPERS,
    calibration_trials,
    evaluate_grasping,
    make_grasper,
    plot_reliability,
    reliability,
)
from pushgraspthrow.files import write_json, write_jsonl
from pushgraspthrow.provenance import git_revision

CALIBRATION_SEED = 5_000_000


def _suite_job(job: tuple[str, int, int]) -> dict:
    torch.set_num_threads(1)
    suite, seed, episodes = job
    report, records = evaluate_grasping(suite, list(GRASPERS), episodes, seed, progress=False)
    for algo, recs in records.items():
        write_jsonl(Path("results") / suite / f"{suite}_{algo}_seed{seed}.jsonl", recs)
    return report


def _calibration_job(seeds: list[int]) -> list[dict]:
    torch.set_num_threads(1)
    net = make_grasper("network")
    return [r for s in seeds for r in calibration_trials(s, net)]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=300)
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1000, 2000])
    parser.add_argument("--calibration-scenes", type=int, default=200)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument(
        "--calibration-only",
        action="store_true",
        help="rerun only the calibration; keep the suites' results in the summary",
    )
    args = parser.parse_args()
    t0, revision = time.perf_counter(), git_revision()  # before this run writes into the tree
    jobs = [(suite, seed, args.episodes) for suite in ("grasp-isolated", "grasp-clutter") for seed in args.seeds]
    seeds = list(range(CALIBRATION_SEED, CALIBRATION_SEED + args.calibration_scenes))
    chunks = [seeds[i :: args.workers * 2] for i in range(args.workers * 2)]
    with get_context("spawn").Pool(args.workers) as pool:
        reports = [] if args.calibration_only else pool.map(_suite_job, jobs)
        calibration = [r for part in pool.map(_calibration_job, chunks) for r in part]
    write_jsonl("results/grasp-calibration/network.jsonl", calibration)
    table = reliability(calibration)
    plot_reliability(
        table, Path("docs/grasp_reliability.png"), f"grasp network reliability ({len(calibration)} executed grasps)"
    )
    clear_records = [r for r in calibration if r["jaws_clear"]]
    clear_table = reliability(clear_records)
    plot_reliability(
        clear_table,
        Path("docs/grasp_reliability_jaws_clear.png"),
        f"grasps whose jaws come down clear ({len(clear_records)})",
    )
    q = np.array([r["quality"] for r in calibration])
    ok = np.array([r["success"] for r in calibration])
    clear = np.array([r["jaws_clear"] for r in calibration])
    gated = (q > 0.7) & clear  # what PushGrasp-v0 executes: network quality > 0.7 and the jaws clear
    calib = {
        "trials": len(calibration),
        "success_if_q_gt_0.7": float(ok[q > 0.7].mean()),
        "n_q_gt_0.7": int((q > 0.7).sum()),
        "success_if_q_gt_0.7_and_jaws_clear": float(ok[gated].mean()),
        "n_q_gt_0.7_and_jaws_clear": int(gated.sum()),
        "bins": table,
        "bins_jaws_clear": clear_table,
        "date": date.today().isoformat(),
        "git": revision,
    }
    if args.calibration_only:
        summary = json.loads(Path("results/grasp_summary.json").read_text())
        summary["calibration"] = calib
    else:
        summary = {
            "date": date.today().isoformat(),
            "git": revision,
            "episodes": args.episodes,
            "seeds": args.seeds,
            "wall_s": round(time.perf_counter() - t0, 1),
            "suites": {},
            "calibration": calib,
        }
    print(
        f"| suite | grasper | success (mean +- std over {len(args.seeds)} seeds x {args.episodes}) | "
        "success if q > 0.7 |\n|---|---|---|---|"
    )
    for suite in ("grasp-isolated", "grasp-clutter"):
        for algo in GRASPERS:
            rows = [r for rep in reports if rep["suite"] == suite for r in rep["results"] if r["algo"] == algo]
            if not rows:
                continue
            rates = np.array([r["success_rate"] for r in rows])
            conf = [r["success_if_q_gt_0.7"] for r in rows if r["success_if_q_gt_0.7"] is not None]
            summary["suites"].setdefault(suite, {})[algo] = {
                "mean": float(rates.mean()),
                "std": float(rates.std()),
                "per_seed": rates.tolist(),
                "success_if_q_gt_0.7": float(np.mean(conf)) if conf else None,
            }
            print(
                f"| {suite} | {algo} | {rates.mean() * 100:.1f} +- {rates.std() * 100:.1f}% | "
                f"{np.mean(conf) * 100:.1f}% |"
            )
    print(
        f"\ncalibration: {len(calibration)} grasps, {int((q > 0.7).sum())} with q > 0.7, of which "
        f"{ok[q > 0.7].mean() * 100:.1f}% succeeded; {int(gated.sum())} with q > 0.7 and the jaws clear, of which "
        f"{ok[gated].mean() * 100:.1f}% succeeded"
    )
    print("| predicted quality | grasps | observed success |\n|---|---|---|")
    for b in table:
        observed = "-" if b["success"] is None else f"{b['success'] * 100:.0f}%"
        print(f"| {b['lo']:.1f}-{b['hi']:.1f} | {b['n']} | {observed} |")
    write_json("results/grasp_summary.json", summary)
    print(f"\nwall {time.perf_counter() - t0:.0f} s; summary in results/grasp_summary.json")


if __name__ == "__main__":
    main()
