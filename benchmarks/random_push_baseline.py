"""The reference a push-training curve starts from: uniformly random actions on its evaluation episodes.

Usage:
    python benchmarks/random_push_baseline.py [--config src/pushgraspthrow/rl/configs/push_sac.yaml] [--json FILE]

Plays ``eval_episodes`` episodes of the config's env (its ``env_kwargs``, the evaluation seeds from
``eval_seed``, as ``rl.train.evaluate`` does) with actions drawn uniformly from the action space
(generator seed 0), and prints the success rate and mean return, the level a learned policy's
curve has to rise above.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import gymnasium as gym
import numpy as np

import pushgraspthrow  # noqa: F401  (registers the env ids)
from pushgraspthrow.provenance import environment
from pushgraspthrow.rl.config import TrainConfig


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--config", default=None, help="training config (default: the shipped push_sac.yaml)")
    parser.add_argument("--json", type=Path, help="write the numbers here")
    args = parser.parse_args()
    cfg = TrainConfig.load(args.config) if args.config else TrainConfig.default("push", "sac")
    env = gym.make(cfg.env_id, **cfg.env_kwargs)
    rng = np.random.default_rng(0)
    successes, returns = [], []
    for i in range(cfg.eval_episodes):
        env.reset(seed=cfg.eval_seed + i)
        done, ret, info = False, 0.0, {}
        while not done:
            _, reward, terminated, truncated, info = env.step(rng.uniform(-1, 1, env.action_space.shape))
            ret, done = ret + float(reward), terminated or truncated
        successes.append(bool(info["success"]))
        returns.append(ret)
    result = {
        "episodes": cfg.eval_episodes,
        "eval_seed": cfg.eval_seed,
        "env_kwargs": cfg.env_kwargs,
        "success_rate": float(np.mean(successes)),
        "mean_return": round(float(np.mean(returns)), 4),
        "environment": environment(),
    }
    print(json.dumps({k: result[k] for k in ("episodes", "success_rate", "mean_return")}))
    if args.json:
        args.json.write_text(json.dumps(result, indent=2) + "\n")


if __name__ == "__main__":
    main()
