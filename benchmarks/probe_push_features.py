"""How well can a network given the push state and action tell a push that ends in a grasp?

Usage:
    python benchmarks/probe_push_features.py RUN/checkpoint/replay_buffer.pkl --json OUT.json

A probe of what the critic can learn from a paper-MDP run's replay buffer (issue #33): the
transitions are split 75 / 25 (fixed seed), and for each way of reading the state a 2 x 256 ReLU
network (the paper's) with that front end learns to predict "the push's reward is the grasp's +1"
from (state, action); the held-out ROC AUC and log-loss say how much of the signal it finds (AUC
0.5 = none; log-loss above the base rate's = it over-fits). Front ends: ``flat`` (SB3's flatten of
the 2511 numbers), ``numbers`` (the 11 numbers in action units alone, no map) and ``push_cnn``
(``rl.features.PushStateFeatures``); with ``_relative``, the network also reads the push seen from the
target (``rl.policies.target_relative``, what ``policy: paper_actor_relative`` gives the critic).
"""

from __future__ import annotations

import argparse
import json
import pickle
from datetime import date
from pathlib import Path

import gymnasium as gym
import numpy as np
import torch
from torch import nn

from pushgraspthrow.provenance import environment
from pushgraspthrow.rl.features import MAP_SIDE, N_NUMBERS, PushStateFeatures, number_scaling
from pushgraspthrow.rl.policies import N_RELATIVE, target_relative
from pushgraspthrow.threads import use_one_thread

N_MAP = MAP_SIDE * MAP_SIDE


class _Numbers(nn.Module):
    def __init__(self) -> None:
        super().__init__()
        offset, scale = number_scaling()
        self.register_buffer("offset", torch.as_tensor(offset, dtype=torch.float32))
        self.register_buffer("scale", torch.as_tensor(scale, dtype=torch.float32))
        self.features_dim = N_NUMBERS

    def forward(self, obs: torch.Tensor) -> torch.Tensor:
        return (obs[:, N_MAP:] - self.offset) / self.scale


def _front_end(name: str) -> nn.Module:
    if name == "flat":
        front = nn.Flatten()
        front.features_dim = N_MAP + N_NUMBERS
        return front
    if name == "numbers":
        return _Numbers()
    return PushStateFeatures(gym.spaces.Box(-np.inf, np.inf, (N_MAP + N_NUMBERS,), np.float32))


class _Probe(nn.Module):
    def __init__(self, front: str) -> None:
        super().__init__()
        self.relative = front.endswith("_relative")
        self.front = _front_end(front.removesuffix("_relative"))
        width = self.front.features_dim + 4 + (N_RELATIVE if self.relative else 0)
        self.head = nn.Sequential(nn.Linear(width, 256), nn.ReLU(), nn.Linear(256, 256), nn.ReLU(), nn.Linear(256, 1))

    def forward(self, obs: torch.Tensor, action: torch.Tensor) -> torch.Tensor:
        extra = [target_relative(obs, action)] if self.relative else []
        return self.head(torch.cat([self.front(obs), *extra, action], dim=1)).squeeze(-1)


def load_transitions(path: Path) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """States, actions and grasp labels (reward > 0.5) of a saved SB3 replay buffer (one env)."""
    with open(path, "rb") as f:
        buffer = pickle.load(f)
    n = buffer.buffer_size if buffer.full else buffer.pos
    obs, actions = buffer.observations[:n, 0].astype(np.float32), buffer.actions[:n, 0].astype(np.float32)
    if obs.shape[1] != N_MAP + N_NUMBERS:
        raise SystemExit(f"{path}: not a buffer of the paper's push state (states of {obs.shape[1]} numbers)")
    return obs, actions, (buffer.rewards[:n, 0] > 0.5).astype(np.float32)


def probe(front: str, obs: np.ndarray, actions: np.ndarray, labels: np.ndarray, epochs: int, seed: int) -> dict:
    """Train the probe with ``front`` on 75% of the transitions; held-out AUC and log-loss."""
    rng = np.random.default_rng(seed)
    order = rng.permutation(len(labels))
    train, test = order[: len(order) * 3 // 4], order[len(order) * 3 // 4 :]
    torch.manual_seed(seed)
    net = _Probe(front)
    opt = torch.optim.Adam(net.parameters(), 3e-4)
    o, a, y = torch.as_tensor(obs), torch.as_tensor(actions), torch.as_tensor(labels)
    for _ in range(epochs):
        for batch in np.array_split(rng.permutation(train), max(1, len(train) // 256)):
            loss = nn.functional.binary_cross_entropy_with_logits(net(o[batch], a[batch]), y[batch])
            opt.zero_grad()
            loss.backward()
            opt.step()
    with torch.no_grad():
        scores = net(o[test], a[test])
    log_loss = float(nn.functional.binary_cross_entropy_with_logits(scores, y[test]))
    pos, neg = scores[y[test] > 0.5].numpy(), scores[y[test] < 0.5].numpy()
    auc = float((pos[:, None] > neg[None, :]).mean() + 0.5 * (pos[:, None] == neg[None, :]).mean())
    base = float(labels[train].mean())
    base_loss = -float(np.mean(labels[test] * np.log(base) + (1 - labels[test]) * np.log(1 - base)))
    return {"auc": round(auc, 3), "log_loss": round(log_loss, 4), "base_rate_log_loss": round(base_loss, 4)}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("buffer", type=Path, help="a paper-MDP run's checkpoint/replay_buffer.pkl")
    parser.add_argument("--epochs", type=int, default=20, help="passes over the training split (default 20)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--json", type=Path, help="write the numbers here")
    args = parser.parse_args()
    use_one_thread()
    obs, actions, labels = load_transitions(args.buffer)
    result: dict = {
        "buffer": str(args.buffer),
        "transitions": len(labels),
        "grasps": int(labels.sum()),
        "epochs": args.epochs,
        "seed": args.seed,
        "date": date.today().isoformat(),
        "environment": environment(),
    }
    for front in ("flat", "numbers", "push_cnn", "numbers_relative", "push_cnn_relative"):
        result[front] = probe(front, obs, actions, labels, args.epochs, args.seed)
        print(front, result[front], flush=True)
    if args.json:
        args.json.write_text(json.dumps(result, indent=2) + "\n")


if __name__ == "__main__":
    main()
