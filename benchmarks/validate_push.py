"""Learned push policies (or checkpoints of one run) side by side on development episodes of their
training distribution, in the fast simulator they trained in: success, pushes and actions.

Usage:
    python benchmarks/validate_push.py POLICY.zip [POLICY.zip ...] --algo qmap [--episodes 200]
        [--seed 3000000] [--json OUT.json]

Each file acts in the env its provenance names (``eval.push.policy_env_config``) with ``sim="fast"``;
every file plays the same episodes (seeds ``--seed``, ``--seed + 1``, ...: development seeds, apart
from the suites' test seeds and the training runs' own evaluation seeds). A training run's own
evaluation (50 episodes) saturates near 100% success; the pushes an episode takes still tell
checkpoints apart, and picking one here leaves the test seeds untouched.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from tqdm import tqdm

from pushgraspthrow.envs.push_grasp import PushGraspEnv
from pushgraspthrow.eval.push import policy_env_config, run_episode, summarize
from pushgraspthrow.policies.push import make_push_policy
from pushgraspthrow.threads import use_one_thread


def validate(policy_file: str, algo: str, episodes: int, seed: int) -> dict:
    """Success rate, mean pushes and actions (``eval.push.summarize``) of one policy file over the
    development episodes."""
    env = PushGraspEnv(policy_env_config(algo, policy_file).replace(sim="fast"))
    policy = make_push_policy(algo, env, policy_file=policy_file)
    records = [run_episode(env, policy, None, seed + i) for i in tqdm(range(episodes), desc=Path(policy_file).name)]
    return {
        "policy": policy_file,
        **summarize(records),
        "successes_with_one_push": int(sum(r["success"] and r["pushes"] <= 1 for r in records)),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("policies", nargs="+", help="SB3 model files (shipped, or a run's model.zip / checkpoints)")
    parser.add_argument("--algo", default="qmap", help="their algorithm (default qmap)")
    parser.add_argument("--episodes", type=int, default=200)
    parser.add_argument("--seed", type=int, default=3_000_000, help="first development seed (default 3000000)")
    parser.add_argument("--json", type=Path, help="write the numbers here")
    args = parser.parse_args()
    if args.episodes < 1:
        parser.error("--episodes: expected a positive number")
    use_one_thread()
    rows = [validate(f, args.algo, args.episodes, args.seed) for f in args.policies]
    print("| policy | success | pushes | actions |\n|---|---|---|---|")
    for r in rows:
        print(f"| {r['policy']} | {r['success_rate']:.1%} | {r['avg_pushes']:.2f} | {r['avg_actions']:.2f} |")
    if args.json:
        args.json.write_text(
            json.dumps({"episodes": args.episodes, "seed": args.seed, "results": rows}, indent=1) + "\n"
        )


if __name__ == "__main__":
    main()
