"""Task 2 results table: every trained seed's policy and the baselines, with and without latency.

Usage:
    python benchmarks/task2_results.py --runs runs --seeds 0 1 2 --episodes 500 --workers 2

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

from pushgraspthrow.eval.task2 import evaluate_task2
from pushgraspthrow.paper import PAPER
from pushgraspthrow.report import training_table


def keep_training_records(runs: str, configs: list[str], seeds: list[int], out: Path) -> None:
    """Copy each run's config, meta and curve (not its weights) and plot all curves together."""
    import shutil

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 4), constrained_layout=True)
    for i, config in enumerate(configs):
        for seed in seeds:
            run = Path(runs) / f"throw_{config}_seed{seed}"
            if not (run / "meta.json").is_file():  # finished runs only
                continue
            dest = out / run.name
            dest.mkdir(parents=True, exist_ok=True)
            for name in ("config.yaml", "meta.json", "curve.csv"):
                shutil.copyfile(run / name, dest / name)
            rows = [line.split(",") for line in (run / "curve.csv").read_text().splitlines()[1:]]
            ax.plot(
                [int(r[0]) for r in rows],
                [100 * float(r[2]) for r in rows],
                color=f"C{i}",
                alpha=0.8,
                label=config if seed == seeds[0] else None,
            )
    ax.set_xlabel("env steps (one throw each)")
    ax.set_ylabel("success on 100 training-eval throws [%]")
    ax.set_ylim(40, 100)
    ax.grid(alpha=0.3)
    ax.legend()
    ax.set_title("Throw-v0 training curves, one line per seed")
    fig.savefig(out / "curves.png", dpi=100)
    plt.close(fig)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", default="runs")
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    parser.add_argument("--episodes", type=int, default=500)
    parser.add_argument("--out", default="results/task2")
    parser.add_argument(
        "--configs",
        nargs="+",
        default=["sac", "ddpg"],
        help="training configurations (runs/throw_<config>_seed<k>), default sac ddpg",
    )
    parser.add_argument("--workers", type=int, default=1, help="processes per evaluation (same records for any number)")
    args = parser.parse_args()
    rows: dict[tuple[str, bool], list[dict]] = {}
    training: dict[str, list[dict]] = {}
    for latency in (True, False):
        base = evaluate_task2(
            ["kernel", "ballistic"], args.episodes, 0, latency=latency, out_dir=args.out, workers=args.workers
        )
        for r in base["results"]:
            rows[(r["algo"], latency)] = [r]
        for config in args.configs:
            algo = config.split("-")[0]  # a named variant config (throw_sac-<name>.yaml) trains an SAC policy
            for seed in args.seeds:
                run = Path(args.runs) / f"throw_{config}_seed{seed}"
                if not (run / "model.zip").is_file():
                    continue
                rep = evaluate_task2(
                    [algo],
                    args.episodes,
                    0,
                    latency=latency,
                    policy_files={algo: str(run / "model.zip")},
                    out_dir=Path(args.out) / f"{config}_seed{seed}",
                    workers=args.workers,
                )
                rows.setdefault((config, latency), []).append({**rep["results"][0], "training_seed": seed})
                if latency:
                    training.setdefault(config, []).append(json.loads((run / "meta.json").read_text()))
    Path(args.out).mkdir(parents=True, exist_ok=True)
    keep_training_records(args.runs, args.configs, args.seeds, Path(args.out) / "training")
    summary = {
        "episodes": args.episodes,
        "rows": {f"{a}|{'latency' if lat else 'no-latency'}": v for (a, lat), v in rows.items()},
        "training": training,
    }
    (Path(args.out) / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")

    print(
        "| policy | training seeds | success, latency 0-50 ms | success, no latency | median landing error | paper (sim) |"
    )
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
        paper = f"{PAPER['task2'][algo] * 100:.0f}%" if algo in PAPER["task2"] else "-"
        print(f"| {algo} | {seeds} | {fmt(with_lat)} | {fmt(without)} | {err:.1f} cm | {paper} |")
    print()
    runs = [Path(args.runs) / f"throw_{config}_seed{m['seed']}" for config, metas in training.items() for m in metas]
    print(training_table(runs))


if __name__ == "__main__":
    main()
