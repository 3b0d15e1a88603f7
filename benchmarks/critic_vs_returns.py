"""Does a push run's critic believe what its own pushes earned? Q against Monte-Carlo returns.

Usage:
    python benchmarks/critic_vs_returns.py RUN [--last 3000] [--json OUT.json]

Reads ``RUN/checkpoint`` (model and replay buffer of a PushGrasp-v0 training run, one env) and, for
the last ``--last`` transitions, compares the critic's Q(s, a) of the push made with the discounted
return that followed it in its episode, per push of the episode (0 = first), and Q(s, pi(s)) of the
greedy push. A critic whose values sit far above the returns at every push alike has diverged
(RESULTS.md, issue #33, attempt 4b).

Two more readings on the latest ``--states`` states: how far the critic tells one push from another
(``q_over_pushes``: the spread of Q over ``--pushes`` uniformly drawn pushes, and how far the greedy push
falls short of the best of them), and whether the actor pushes at the target (``actor``: the correlation
of its push start with the target's position, the start's distance from the target, and the share of
its pushes heading within 45 degrees of the target).
"""

from __future__ import annotations

import argparse
import json
import pickle
from pathlib import Path

import numpy as np
import torch

from pushgraspthrow.rl.config import TrainConfig
from pushgraspthrow.rl.features import number_scaling
from pushgraspthrow.rl.policies import target_relative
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


def q_over_pushes(model, obs: np.ndarray, pushes: int, seed: int = 0) -> dict[str, float]:
    """Per state, Q of ``pushes`` uniform random pushes: its spread (max - min, std) and how much the
    best of them beats the greedy push, averaged over the states."""
    actions = np.random.default_rng(seed).uniform(-1, 1, (pushes, model.action_space.shape[0])).astype(np.float32)
    grid = np.stack([q_values(model, np.repeat(o[None], pushes, 0), actions) for o in obs])
    greedy = q_values(model, obs, model.predict(obs, deterministic=True)[0])
    return {
        "states": len(obs),
        "pushes": pushes,
        "q_range_mean": round(float((grid.max(1) - grid.min(1)).mean()), 4),
        "q_std_mean": round(float(grid.std(1).mean()), 4),
        "best_minus_greedy_mean": round(float((grid.max(1) - greedy).mean()), 4),
    }


def actor_aim(model, obs: np.ndarray) -> dict[str, float]:
    """Where the greedy pushes start and head, against the target's position in the state."""
    actions = model.predict(obs, deterministic=True)[0]
    relative = target_relative(torch.as_tensor(obs), torch.as_tensor(actions)).numpy()
    target = actions[:, :2] - relative[:, :2]  # the target in the action's units
    half = number_scaling()[1][5:7]
    return {
        "start_target_correlation_x": round(float(np.corrcoef(actions[:, 0], target[:, 0])[0, 1]), 3),
        "start_target_correlation_y": round(float(np.corrcoef(actions[:, 1], target[:, 1])[0, 1]), 3),
        "start_to_target_m_median": round(float(np.median(np.linalg.norm(relative[:, :2] * half, axis=1))), 4),
        "heading_at_target_share": round(float((relative[:, 2] > np.cos(np.pi / 4)).mean()), 3),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("run", type=Path, help="a training run folder (with checkpoint/ and config.yaml)")
    parser.add_argument("--last", type=int, default=3000, help="transitions looked at, the latest (default 3000)")
    parser.add_argument("--states", type=int, default=500, help="states for the push spread and aim (default 500)")
    parser.add_argument("--pushes", type=int, default=256, help="random pushes scored per state (default 256)")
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
        "q_over_pushes": q_over_pushes(model, obs[-args.states :], args.pushes),
        "actor": actor_aim(model, obs[-args.states :]),
    }
    print(json.dumps(result, indent=1))
    if args.json:
        args.json.write_text(json.dumps(result, indent=2) + "\n")


if __name__ == "__main__":
    main()
