"""Task 1 results: push policies and baselines on the task1, piles and cubic suites.

Usage:
    python benchmarks/push_results.py [--algos sac ddpg random heuristic] [--suites task1 piles cubic task3]
                                      [--episodes 100] [--seed 0] [--workers 2] [--policy sac=FILE ...]
                                      [--resume]

Every policy plays the same episodes: ``--episodes`` per row (per scenario for task1, per visibility
class for piles, in all for cubic), episode i of a row drawn from seed SEED + i (test seeds; the
training and its evaluations use other seeds). Work is split in chunks over ``--workers``
processes; each finished chunk is written to results/.chunks/ at once (``--resume`` reuses them
after an interruption), records go to results/<suite>/<suite>_<algo>_seed<SEED>.jsonl and the
tables to results/task1_summary.json (merged per suite and policy with earlier runs); prints
markdown tables like the paper's Tables II and III.
"""

from __future__ import annotations

import argparse
import json
import shutil
import time
from datetime import date
from multiprocessing import get_context
from pathlib import Path

import torch
from tqdm import tqdm

from pushgraspthrow.eval.push import evaluate_push, summarize
from pushgraspthrow.files import read_jsonl, write_json, write_jsonl
from pushgraspthrow.paper import PAPER
from pushgraspthrow.provenance import git_revision

CHUNK = 20
CHUNKS = Path("results/.chunks")


def _chunk_file(suite: str, algo: str, seed: int, episodes: int) -> Path:
    return CHUNKS / f"{suite}_{algo}_seed{seed}_n{episodes}.jsonl"


def _job(args: tuple[str, list[str], int, int, dict]) -> None:
    """One chunk of a suite for every policy (the scenes, piles included, are built once)."""
    torch.set_num_threads(1)
    suite, algos, seed, episodes, files = args
    _, records = evaluate_push(suite, algos, episodes, seed, policy_files=files, progress=False)
    for algo in algos:
        write_jsonl(_chunk_file(suite, algo, seed, episodes), records[algo])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--algos", nargs="+", default=["sac", "ddpg", "random", "heuristic"])
    parser.add_argument("--suites", nargs="+", default=["task1", "piles", "cubic"])
    parser.add_argument("--episodes", type=int, default=100)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--policy", action="append", default=[], metavar="ALGO=FILE")
    parser.add_argument("--resume", action="store_true", help="reuse the chunks an interrupted run finished")
    args = parser.parse_args()
    files = dict(item.split("=", 1) for item in args.policy)
    t0 = time.perf_counter()
    if not args.resume:
        shutil.rmtree(CHUNKS, ignore_errors=True)
    jobs = [
        (
            suite,
            [a for a in args.algos if not _chunk_file(suite, a, args.seed + k, n).exists()],
            args.seed + k,
            n,
            files,
        )
        for suite in args.suites
        for k in range(0, args.episodes, CHUNK)
        for n in [min(CHUNK, args.episodes - k)]
    ]
    jobs = [job for job in jobs if job[1]]
    with get_context("spawn").Pool(args.workers) as pool:
        for _ in tqdm(pool.imap_unordered(_job, jobs), total=len(jobs), desc="chunks", unit="chunk"):
            pass
    parts = [
        (suite, algo, read_jsonl(_chunk_file(suite, algo, args.seed + k, min(CHUNK, args.episodes - k))))
        for suite in args.suites
        for algo in args.algos
        for k in range(0, args.episodes, CHUNK)
    ]
    summary = {
        "date": date.today().isoformat(),
        "git": git_revision(),
        "episodes_per_row": args.episodes,
        "seed": args.seed,
        "paper": PAPER,
        "suites": {},
    }
    for suite in args.suites:
        print(f"\n### {suite} ({args.episodes} episodes per row)\n")
        print(
            "| policy | row | success | actions | pushes | out of workspace | inaccurate grasp | push budget | "
            "throw miss |"
        )
        print("|---|---|---|---|---|---|---|---|---|")
        for algo in args.algos:
            records = [r for s, a, recs in parts if s == suite and a == algo for r in recs]
            records.sort(key=lambda r: (r["row"], r["seed"]))
            write_jsonl(Path("results") / suite / f"{suite}_{algo}_seed{args.seed}.jsonl", records)
            rows = {
                row: summarize([r for r in records if r["row"] == row])
                for row in dict.fromkeys(r["row"] for r in records)
            }
            total = summarize(records)
            summary["suites"].setdefault(suite, {})[algo] = {
                **total,
                "rows": rows,
                "episodes_per_row": args.episodes,
                "date": summary["date"],
                "git": summary["git"],
            }
            for row, t in {**rows, "all": total}.items():
                f = t["failures"]
                print(
                    f"| {algo} | {row} | {t['success_rate'] * 100:.1f}% | {t['avg_actions']:.2f} | "
                    f"{t['avg_pushes']:.2f} | {f['target_out_of_workspace']} | {f['inaccurate_grasp']} | "
                    f"{f['push_budget_exhausted']} | {f['throw_miss']} |"
                )
    summary["wall_s"] = round(time.perf_counter() - t0, 1)
    path = Path("results/task1_summary.json")
    if path.exists():  # keep the suites and policies measured by earlier runs
        earlier = json.loads(path.read_text()).get("suites", {})
        summary["suites"] = {
            suite: {**earlier.get(suite, {}), **summary["suites"].get(suite, {})}
            for suite in {**earlier, **summary["suites"]}
        }
    write_json(path, summary)
    print(f"\nwall {summary['wall_s']:.0f} s on {args.workers} processes; summary in results/task1_summary.json")


if __name__ == "__main__":
    main()
