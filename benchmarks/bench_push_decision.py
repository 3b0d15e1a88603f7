"""Wall clock of one push decision of each shipped push policy: its observation in, its push out.

Usage:
    python benchmarks/bench_push_decision.py --looks 30 --json benchmarks/results/push_decision.json

Each policy acts in the env configuration it was trained in (``eval.push.policy_env_config``) on the
same task1 looks; only the policy's call is timed (perception is the env's, the same for every policy),
one torch and BLAS thread, the policies timed in turn in the same process.
"""

from __future__ import annotations

import argparse
import json
import time
from datetime import date
from pathlib import Path

import numpy as np

from pushgraspthrow.envs.push_grasp import PushGraspEnv
from pushgraspthrow.eval.push import episode_plan, policy_env_config
from pushgraspthrow.policies.push import make_push_policy
from pushgraspthrow.provenance import environment
from pushgraspthrow.threads import use_one_thread


def decision_ms(algo: str, looks: int) -> dict[str, float]:
    """Median and 90th-percentile milliseconds of ``algo``'s call on ``looks`` first looks of task1."""
    env = PushGraspEnv(policy_env_config(algo))
    policy = make_push_policy(algo, env)
    plan = episode_plan("task1", -(-looks // 10), 0, progress=False)[:looks]
    times = []
    for _, seed, scenario in plan:
        obs, _ = env.reset(seed=seed, options={"scenario": scenario})
        policy(obs)  # warm: the first call builds what it caches
        t0 = time.perf_counter()
        policy(obs)
        times.append(1000 * (time.perf_counter() - t0))
    return {"median_ms": round(float(np.median(times)), 2), "p90_ms": round(float(np.percentile(times, 90)), 2)}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--looks", type=int, default=30)
    parser.add_argument("--algos", default="qmap,sac,ddpg,heuristic")
    parser.add_argument("--json", type=Path)
    args = parser.parse_args()
    use_one_thread()
    rows = {algo: decision_ms(algo, args.looks) for algo in args.algos.split(",")}
    for algo, row in rows.items():
        print(f"{algo}: median {row['median_ms']:.1f} ms, p90 {row['p90_ms']:.1f} ms a decision")
    if args.json:
        payload = {"date": str(date.today()), "looks": args.looks, "decision": rows, "environment": environment()}
        args.json.write_text(json.dumps(payload, indent=2) + "\n")


if __name__ == "__main__":
    main()
