"""Does a push run's critic believe what its own pushes earned? Q against Monte-Carlo returns.

Usage:
    python benchmarks/critic_vs_returns.py RUN [--last 3000] [--json OUT.json]

Reads ``RUN/checkpoint`` (model and replay buffer of a PushGrasp-v0 training run, one env) and, for
the last ``--last`` transitions, compares the critic's Q(s, a) of the push made with the discounted
return that followed it in its episode, per push of the episode (0 = first), and Q(s, pi(s)) of the
greedy push. A critic whose values sit far above the returns at every push alike has diverged
(RESULTS.md, issue #33, attempt 4b).
"""

from __future__ import annotations

import argparse
import json
import pickle
from pathlib import Path

import numpy as np
import torch

from pushgraspthrow.rl.config import TrainConfig
from pushgraspthrow.threads import use_one_thread
from pushgraspthrow.weights import load_sb3


def episode_returns(rewards: np.ndarray, dones: np.ndarray, gamma: float) -> tuple[np.ndarray, np.ndarray]:
    """The discounted return after each transition, and the transition's push index in its episode."""
    returns, after = np.zeros(len(rewards)), 0.0
    for i in range(len(rewards) - 1, -1, -1):
        after = rewards[i] + gamma * (0.0 if dones[i] else after)
        returns[i] = after
    index, k = np.zeros(len(rewards), int), 0
    for i, done in enumerate(dones):
        index[i], k = k, 0 if done else k + 1
    return returns, index


def q_values(model, obs: np.ndarray, actions: np.ndarray) -> np.ndarray:
    """The critic's (first) Q of each (state, action)."""
    with torch.no_grad():
        o, a = torch.as_tensor(obs), torch.as_tensor(actions)
        return model.critic(o, a)[0].squeeze(-1).numpy()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("run", type=Path, help="a training run folder (with checkpoint/ and config.yaml)")
    parser.add_argument("--last", type=int, default=3000, help="transitions looked at, the latest (default 3000)")
    parser.add_argument("--json", type=Path, help="write the numbers here")
    args = parser.parse_args()
    use_one_thread()
    config = TrainConfig.load(args.run / "config.yaml")
    model = load_sb3(args.run / "checkpoint" / "model.zip", config.algo)
    with open(args.run / "checkpoint" / "replay_buffer.pkl", "rb") as f:
        buffer = pickle.load(f)
    n = buffer.buffer_size if buffer.full else buffer.pos
    returns, index = episode_returns(buffer.rewards[:n, 0], buffer.dones[:n, 0], config.gamma)
    pick = np.arange(max(0, n - args.last), n)
    obs, actions = buffer.observations[pick, 0], buffer.actions[pick, 0]
    q = q_values(model, obs, actions)
    q_greedy = q_values(model, obs, model.predict(obs, deterministic=True)[0])
    result = {
        "run": str(args.run),
        "env_steps": int(model.num_timesteps),
        "transitions": len(pick),
        "q_mean": round(float(q.mean()), 4),
        "return_mean": round(float(returns[pick].mean()), 4),
        "q_greedy_mean": round(float(q_greedy.mean()), 4),
        "by_push": {
            int(k): {
                "n": int((index[pick] == k).sum()),
                "q": round(float(q[index[pick] == k].mean()), 4),
                "return": round(float(returns[pick][index[pick] == k].mean()), 4),
            }
            for k in np.unique(index[pick])
        },
    }
    print(json.dumps(result, indent=1))
    if args.json:
        args.json.write_text(json.dumps(result, indent=2) + "\n")


if __name__ == "__main__":
    main()
