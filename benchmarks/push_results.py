"""Task 1 results: push policies and baselines on the task1, piles and cubic suites.

Usage:
    python benchmarks/push_results.py [--algos sac ddpg random heuristic] [--suites task1 piles cubic]
                                      [--episodes 100] [--seed 0] [--workers 2] [--policy sac=FILE ...]

Every policy plays the same episodes: ``--episodes`` per row (per scenario for task1, per visibility
class for piles, in all for cubic), episode i of a row drawn from seed SEED + i (test seeds; the
training and its evaluations use other seeds). Work is split in chunks over ``--workers``
processes; records go to results/<suite>/<suite>_<algo>_seed<SEED>.jsonl and the tables to
results/task1_summary.json; prints markdown tables like the paper's Tables II and III.
"""

from __future__ import annotations

import argparse
import json
import time
from datetime import date
from multiprocessing import get_context
from pathlib import Path

import torch

from pushgraspthrow.eval.push import PAPER, evaluate_push, summarize
from pushgraspthrow.files import write_json, write_jsonl
from pushgraspthrow.rl.train import git_revision

CHUNK = 20


def _job(args: tuple[str, list[str], int, int, dict]) -> list[tuple[str, str, list[dict]]]:
    """One chunk of a suite for every policy (the scenes, piles included, are built once)."""
    torch.set_num_threads(1)
    suite, algos, seed, episodes, files = args
    _, records = evaluate_push(suite, algos, episodes, seed, policy_files=files, progress=False)
    return [(suite, algo, [{**r, "seed": seed + r["episode"] % episodes} for r in records[algo]]) for algo in algos]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--algos", nargs="+", default=["sac", "ddpg", "random", "heuristic"])
    parser.add_argument("--suites", nargs="+", default=["task1", "piles", "cubic"])
    parser.add_argument("--episodes", type=int, default=100)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--policy", action="append", default=[], metavar="ALGO=FILE")
    args = parser.parse_args()
    files = dict(item.split("=", 1) for item in args.policy)
    t0 = time.perf_counter()
    jobs = [(suite, args.algos, args.seed + k, min(CHUNK, args.episodes - k), files)
            for suite in args.suites for k in range(0, args.episodes, CHUNK)]
    with get_context("spawn").Pool(args.workers) as pool:
        parts = [part for job in pool.map(_job, jobs, chunksize=1) for part in job]
    summary = {"date": date.today().isoformat(), "git": git_revision(), "episodes_per_row": args.episodes,
               "seed": args.seed, "paper": PAPER, "suites": {}}
    for suite in args.suites:
        print(f"\n### {suite} ({args.episodes} episodes per row)\n")
        print("| policy | row | success | actions | pushes | out of workspace | inaccurate grasp | push budget |")
        print("|---|---|---|---|---|---|---|---|")
        for algo in args.algos:
            records = [r for s, a, recs in parts if s == suite and a == algo for r in recs]
            records.sort(key=lambda r: (r["row"], r["seed"]))
            write_jsonl(Path("results") / suite / f"{suite}_{algo}_seed{args.seed}.jsonl", records)
            rows = {row: summarize([r for r in records if r["row"] == row])
                    for row in dict.fromkeys(r["row"] for r in records)}
            total = summarize(records)
            summary["suites"].setdefault(suite, {})[algo] = {**total, "rows": rows}
            for row, t in {**rows, "all": total}.items():
                f = t["failures"]
                print(f"| {algo} | {row} | {t['success_rate'] * 100:.1f}% | {t['avg_actions']:.2f} | "
                      f"{t['avg_pushes']:.2f} | {f['target_out_of_workspace']} | {f['inaccurate_grasp']} | "
                      f"{f['push_budget_exhausted']} |")
    summary["wall_s"] = round(time.perf_counter() - t0, 1)
    path = Path("results/task1_summary.json")
    if path.exists():  # keep the suites measured by earlier runs
        earlier = json.loads(path.read_text())
        summary["suites"] = {**earlier.get("suites", {}), **summary["suites"]}
    write_json(path, summary)
    print(f"\nwall {summary['wall_s']:.0f} s on {args.workers} processes; summary in results/task1_summary.json")


if __name__ == "__main__":
    main()
