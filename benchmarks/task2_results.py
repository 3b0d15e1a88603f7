"""Task 2 results table: every trained seed's policy and the baselines, with and without latency.

Usage:
    python benchmarks/task2_results.py --runs runs --seeds 0 1 2 --episodes 500 --configs sac ddpg sac-lowent

For each training configuration and seed it evaluates ``runs/throw_<config>_seed<k>/model.zip`` on the
same ``--episodes`` test throws (episode seeds 0 .. episodes-1, never used in training), with the
release latency randomised and without it; the kernel and ballistic baselines run on the same
throws. Prints a markdown table (mean +- std over training seeds) and writes the raw summaries to
``results/task2/summary.json`` and per-throw records to ``results/task2/``.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from pushgraspthrow.eval.task2 import PAPER_SIM, evaluate_task2


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", default="runs")
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    parser.add_argument("--episodes", type=int, default=500)
    parser.add_argument("--out", default="results/task2")
    parser.add_argument("--configs", nargs="+", default=["sac", "ddpg"],
                        help="training configurations (runs/throw_<config>_seed<k>), e.g. sac ddpg sac-lowent")
    args = parser.parse_args()
    rows: dict[tuple[str, bool], list[dict]] = {}
    training: dict[str, list[dict]] = {}
    for latency in (True, False):
        base = evaluate_task2(["kernel", "ballistic"], args.episodes, 0, latency=latency, out_dir=args.out)
        for r in base["results"]:
            rows[(r["algo"], latency)] = [r]
        for config in args.configs:
            algo = config.split("-")[0]  # a named variant such as sac-lowent is an SAC policy
            for seed in args.seeds:
                run = Path(args.runs) / f"throw_{config}_seed{seed}"
                if not (run / "model.zip").is_file():
                    continue
                rep = evaluate_task2([algo], args.episodes, 0, latency=latency,
                                     policy_files={algo: str(run / "model.zip")},
                                     out_dir=Path(args.out) / f"{config}_seed{seed}")
                rows.setdefault((config, latency), []).append({**rep["results"][0], "training_seed": seed})
                if latency:
                    training.setdefault(config, []).append(json.loads((run / "meta.json").read_text()))
    Path(args.out).mkdir(parents=True, exist_ok=True)
    summary = {"episodes": args.episodes, "rows": {f"{a}|{'latency' if lat else 'no-latency'}": v
                                                   for (a, lat), v in rows.items()}, "training": training}
    (Path(args.out) / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")

    print("| policy | training seeds | success, latency 0-50 ms | success, no latency | median landing error | paper (sim) |")
    print("|---|---|---|---|---|---|")
    for algo in (*args.configs, "ballistic", "kernel"):
        with_lat, without = rows.get((algo, True), []), rows.get((algo, False), [])
        if not with_lat:
            continue

        def fmt(rs: list[dict]) -> str:
            s = np.array([r["success_rate"] for r in rs]) * 100
            return f"{s.mean():.1f} +- {s.std():.1f}%" if len(s) > 1 else f"{s[0]:.1f}%"

        err = np.median([r["landing_error_median"] for r in with_lat]) * 100
        seeds = len(with_lat) if algo in args.configs else "-"
        paper = f"{PAPER_SIM[algo] * 100:.0f}%" if algo in PAPER_SIM else "-"
        print(f"| {algo} | {seeds} | {fmt(with_lat)} | {fmt(without)} | {err:.1f} cm | {paper} |")
    print()
    print("| algo | seed | env steps to 95% (training eval) | wall clock to 95% | total env steps | total wall |")
    print("|---|---|---|---|---|---|")
    for algo, metas in training.items():
        for m in metas:
            hit = m["steps_to_threshold"]
            wall_hit = "-"
            csv_path = Path(args.runs) / f"throw_{algo}_seed{m['seed']}" / "curve.csv"  # algo: the config name
            if hit is not None and csv_path.is_file():
                for line in csv_path.read_text().splitlines()[1:]:
                    steps, wall, *_ = line.split(",")
                    if int(steps) == hit:
                        wall_hit = f"{float(wall) / 60:.1f} min"
            print(f"| {algo} | {m['seed']} | {hit if hit is not None else 'not reached'} | {wall_hit} | "
                  f"{m['env_steps']} | {m['wall_s'] / 60:.1f} min |")


if __name__ == "__main__":
    main()
