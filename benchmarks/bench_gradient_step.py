"""Wall clock of one SB3 gradient step in the paper's push MDP, stock and as training runs it.

Usage:
    python benchmarks/bench_gradient_step.py --steps 20 --json benchmarks/results/gradient_step.json

The paper's networks (2x256 ReLU, batch 256) on its 2511-number state and 4-number action,
one torch and BLAS thread, a replay buffer of random transitions. Three variants of each of
SAC and DDPG, timed in turn in the same process: SB3 as shipped (``stock``); with
``rl.train.speed_up_updates`` (``sped_up``: the critic's weight gradients skipped in the actor's
loss, and its first layer split at the action so that loss asks for no gradient of the state;
the same updates up to float rounding); with fused Adam too (``training``); and that with the CNN
features of the push state (``push_cnn``: ``features: push_cnn``, what the paper-MDP configs train).
"""

from __future__ import annotations

import argparse
import json
import time
from datetime import date
from pathlib import Path

import gymnasium as gym
import numpy as np
from stable_baselines3 import DDPG, SAC

from pushgraspthrow.provenance import environment
from pushgraspthrow.rl.features import PushStateFeatures
from pushgraspthrow.rl.train import speed_up_updates
from pushgraspthrow.threads import use_one_thread

STATE, ACTION, BATCH = 2511, 4, 256


class _Shapes(gym.Env):
    """The spaces of PushGrasp-v0's paper configuration (SB3 resets it once; nothing steps it)."""

    observation_space = gym.spaces.Box(-np.inf, np.inf, (STATE,), np.float32)
    action_space = gym.spaces.Box(-1.0, 1.0, (ACTION,), np.float32)

    def reset(self, *, seed: int | None = None, options: dict | None = None) -> tuple[np.ndarray, dict]:
        return np.zeros(STATE, np.float32), {}


def _model(algo: type, sped_up: bool, fused: bool, cnn: bool = False) -> SAC | DDPG:
    kwargs: dict = {"optimizer_kwargs": {"fused": True}} if fused else {}
    if cnn:
        kwargs["features_extractor_class"] = PushStateFeatures
    model = algo(
        "MlpPolicy",
        _Shapes(),
        buffer_size=2000,
        learning_starts=0,
        batch_size=BATCH,
        seed=0,
        policy_kwargs={"net_arch": [256, 256], **kwargs},
        device="cpu",
    )
    if sped_up:
        speed_up_updates(model)
    rng = np.random.default_rng(0)
    for _ in range(1000):
        obs = rng.random((1, STATE), dtype=np.float32)
        model.replay_buffer.add(
            obs,
            rng.random((1, STATE), dtype=np.float32),
            rng.uniform(-1, 1, (1, ACTION)).astype(np.float32),
            rng.random(1),
            np.zeros(1),
            [{}],
        )
    model._setup_learn(1)
    return model


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--steps", type=int, default=20, help="gradient steps per timing (default 20)")
    parser.add_argument("--rounds", type=int, default=3, help="timings of each variant, interleaved (default 3)")
    parser.add_argument("--json", type=Path, help="write the numbers here")
    args = parser.parse_args()
    use_one_thread()
    variants = {
        "stock": (False, False),
        "sped_up": (True, False),
        "training": (True, True),
        "push_cnn": (True, True, True),
    }
    result: dict = {
        "steps": args.steps,
        "rounds": args.rounds,
        "batch": BATCH,
        "state": STATE,
        "date": date.today().isoformat(),
        "environment": environment(),
    }
    for name, algo in (("sac", SAC), ("ddpg", DDPG)):
        models = {v: _model(algo, *flags) for v, flags in variants.items()}
        times: dict[str, list[float]] = {v: [] for v in variants}
        for _ in range(args.rounds + 1):  # the first round warms up
            for v, model in models.items():
                t = time.perf_counter()
                model.train(gradient_steps=args.steps, batch_size=BATCH)
                times[v].append((time.perf_counter() - t) / args.steps * 1000)
        result[name] = {v: round(float(np.median(ms[1:])), 1) for v, ms in times.items()}
        print(name, result[name], "ms per gradient step")
    if args.json:
        args.json.write_text(json.dumps(result, indent=2) + "\n")


if __name__ == "__main__":
    main()
