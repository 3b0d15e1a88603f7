"""Re-run a sample of a suite's recorded episodes and check each comes out as its record says.

Usage:
    python benchmarks/replay_records.py task1 results/task1/task1_heuristic_seed0.jsonl --algo heuristic --sample 10

Each record names its suite row and episode seed; the episode is drawn and run again with the
shipped policy (or ``--policy FILE``) in the env configuration its provenance gives, and every
outcome field of the record (success, pushes, grasps, failure, the grasp made, ...) must come out
the same. A refactoring that leaves behaviour alone passes; exit status 1 lists what differs.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

from pushgraspthrow.eval.push import make_env, policy_env_config, run_episode
from pushgraspthrow.eval.suites import suite_scenario
from pushgraspthrow.policies.push import POLICIES, make_push_policy
from pushgraspthrow.threads import use_one_thread

#: Fields that say which episode a record is, not how it went.
KEYS = ("episode", "row", "seed")


def replay(suite: str, records: list[dict], algo: str, policy_file: str | None = None) -> list[str]:
    """The differences between ``records`` and the same episodes run again (empty: identical)."""
    env = make_env(suite, policy_env_config(algo, policy_file))
    policy = make_push_policy(algo, env, policy_file=policy_file)
    differences = []
    for record in records:
        again = run_episode(env, policy, suite_scenario(suite, record["row"], record["seed"]), record["seed"])
        for field, value in record.items():
            if field not in KEYS and again.get(field) != value:
                differences.append(f"episode {record['episode']} ({record['row']}, seed {record['seed']}): "
                                   f"{field} {value!r} recorded, {again.get(field)!r} now")  # fmt: skip
    return differences


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("suite", choices=("cubic", "task1", "piles", "task3"))
    parser.add_argument("records", type=Path, help="a suite's per-episode records (JSONL)")
    parser.add_argument("--algo", choices=POLICIES, required=True, help="the policy the records are of")
    parser.add_argument("--policy", help="its weights file (default: the shipped one)")
    parser.add_argument("--sample", type=int, default=10, help="records to re-run, drawn at random (default 10)")
    parser.add_argument("--seed", type=int, default=0, help="seed of the sample's draw")
    args = parser.parse_args()
    use_one_thread()
    records = [json.loads(line) for line in args.records.read_text().splitlines() if line.strip()]
    if not records:
        raise SystemExit(f"{args.records}: no records")
    picked = np.random.default_rng(args.seed).choice(len(records), min(args.sample, len(records)), replace=False)
    differences = replay(args.suite, [records[i] for i in sorted(picked)], args.algo, args.policy)
    for line in differences:
        print(line)
    print(f"{args.records}: {len(picked)} episodes re-run, {len(differences)} differences")
    sys.exit(1 if differences else 0)


if __name__ == "__main__":
    main()
