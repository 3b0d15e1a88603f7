"""Reliability of the grasp the push-grasp pipeline executes on the target, per predicted quality.

Usage:
    python benchmarks/target_grasp_calibration.py [--episodes 100] [--seed 6000000] [--workers 2]

The rule (the ``heuristic`` push policy, jaw-checked env) runs ``--episodes`` episodes on each of
the cubic scenes and the three piles classes, with scene seeds from ``--seed`` (6,000,000: used by
nothing else; evaluation uses 0-199, development 10,100-10,339). The episodes run at the paper's
threshold 0.7, so their looks span the qualities below it. At every look where the target has a
grasp whose jaws come down clear (``View.grasp``: the one PushGrasp-v0 executes once its quality is
over the threshold), that grasp is executed from a snapshot of the state, the outcome recorded, and
the state restored; the episode then goes on as the rule plays it. Each record keeps how far the
jaws turned from the network's angle (``Grasp.turn``), and the summary rates turned grasps apart.

Writes ``results/target-grasp-calibration/records.jsonl`` and the summary ``summary.json`` beside
it, and ``docs/target_grasp_reliability.png``; prints the reliability table and the lowest
threshold (of 0.1, 0.2, ..., 0.7) above which every 0.1-wide bin succeeded at least 90% of the time.
"""

from __future__ import annotations

import argparse
import time
from datetime import date
from pathlib import Path

import numpy as np

from pushgraspthrow.eval.grasping import plot_reliability, reliability
from pushgraspthrow.eval.parallel import map_chunks
from pushgraspthrow.eval.push import grasp_failure, make_env, policy_env_config
from pushgraspthrow.eval.suites import suite_scenario
from pushgraspthrow.files import write_json, write_jsonl
from pushgraspthrow.policies.push import make_push_policy
from pushgraspthrow.provenance import git_revision
from pushgraspthrow.pushing.view import View
from pushgraspthrow.scenes import VISIBILITY_CLASSES
from pushgraspthrow.sim.primitives import PrimitiveResult

KINDS = ("cubic", *VISIBILITY_CLASSES)
OUT = Path("results/target-grasp-calibration")
BIN_BAR = 0.9  #: every bin above the reported threshold succeeded at least this often


def _record(
    kind: str, seed: int, look: int, view: View, result: PrimitiveResult, success: bool, executed: bool
) -> dict:
    return {
        "kind": kind,
        "seed": seed,
        "look": look,
        "visibility": round(view.target.visibility, 3),
        "quality": round(view.grasp.quality, 4),
        "turn": round(view.grasp.turn, 4),
        "success": success,
        "executed": executed,
        "reason": grasp_failure(result, success),
    }


def _episodes(items: list[tuple[str, int]]) -> list[list[dict]]:
    """Run the rule on each ``(kind, seed)``; at every look with a clear target grasp, try it.
    The records of each episode, in order."""
    episodes, envs = [], {}
    for kind, seed in items:
        suite = "cubic" if kind == "cubic" else "piles"  # a kind is a row of its suite
        if suite not in envs:
            env = make_env(suite, policy_env_config("heuristic").replace(grasp_threshold=0.7))
            envs[suite] = env, make_push_policy("heuristic", env)
        env, policy = envs[suite]
        obs, _ = env.reset(seed=seed, options={"scenario": suite_scenario(suite, kind, seed)})
        done, look, records = False, 0, []
        while not done:
            view = env.view
            if view.grasp is not None and view.quality <= env.grasp_threshold:  # over it, the env grasps
                snapshot = env.cell.snapshot()
                result, held = env.execute_grasp(view.grasp)
                env.cell.restore(snapshot)
                records.append(_record(kind, seed, look, view, result, held, executed=False))
            obs, _, terminated, truncated, info = env.step(policy(obs))
            look += "push" in info  # a push makes a new look; the env may grasp at it in the same step
            done = terminated or truncated
            if "grasp" in info:  # the env's own grasp, on the view it saw last
                records.append(_record(kind, seed, look, env.view, info["grasp"], info["success"], executed=True))
        episodes.append(records)
    return episodes


def lowest_threshold(table: list[dict]) -> float | None:
    """The lowest of 0.1, ..., 0.7 above which every non-empty 0.1-wide bin succeeded >= BIN_BAR."""
    for t in np.round(np.arange(0.1, 0.75, 0.1), 1):
        if all(b["success"] >= BIN_BAR for b in table if b["lo"] >= t - 1e-9 and b["n"]):
            return float(t)
    return None


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=100, help="episodes per kind (cubic, full, partial, hidden)")
    parser.add_argument("--seed", type=int, default=6_000_000)
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()
    t0 = time.perf_counter()
    items = [(k, s) for k in KINDS for s in range(args.seed, args.seed + args.episodes)]
    records = [r for episode in map_chunks(_episodes, items, args.workers, "episodes") for r in episode]
    write_jsonl(OUT / "records.jsonl", records)
    table = reliability(records)
    seen = reliability([r for r in records if r["visibility"] >= 0.95])
    turned = [r for r in records if r["turn"]]
    turned_success = float(np.mean([r["success"] for r in turned] or [np.nan]))
    threshold = lowest_threshold(table)
    plot_reliability(
        table,
        Path("docs/target_grasp_reliability.png"),
        f"clear target grasps along the rule's episodes ({len(records)})",
        thresholds=(0.7,) if threshold is None else (0.7, threshold),
    )
    per_kind = {
        k: {
            "n": sum(r["kind"] == k for r in records),
            "success": float(np.mean([r["success"] for r in records if r["kind"] == k] or [np.nan])),
        }
        for k in KINDS
    }
    write_json(
        OUT / "summary.json",
        {
            "episodes_per_kind": args.episodes,
            "seed": args.seed,
            "grasps": len(records),
            "bins": table,
            "bins_fully_seen": seen,
            "per_kind": per_kind,
            "turned": {"n": len(turned), "success": turned_success, "bins": reliability(turned)},
            "lowest_threshold": threshold,
            "bin_bar": BIN_BAR,
            "wall_s": round(time.perf_counter() - t0, 1),
            "date": date.today().isoformat(),
            "git": git_revision(),
        },
    )
    print(
        "| predicted quality | grasps | observed success | target seen >= 95%: grasps | success |\n|---|---|---|---|---|"
    )
    for b, s in zip(table, seen):
        pct = lambda r: "-" if r["success"] is None else f"{r['success'] * 100:.0f}%"  # noqa: E731
        print(f"| {b['lo']:.1f}-{b['hi']:.1f} | {b['n']} | {pct(b)} | {s['n']} | {pct(s)} |")
    for k, v in per_kind.items():
        print(f"{k}: {v['n']} grasps, {v['success'] * 100:.1f}% succeeded")
    print(f"jaws turned from the network's angle: {len(turned)} grasps, {turned_success * 100:.1f}% succeeded")
    print(f"lowest threshold with every bin above it >= {BIN_BAR:.0%}: {threshold}")
    print(f"wall {time.perf_counter() - t0:.0f} s; records in {OUT}")


if __name__ == "__main__":
    main()
