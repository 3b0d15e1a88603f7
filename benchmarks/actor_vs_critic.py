"""Why does a paper-MDP push actor trail its own critic? Actors fitted to the frozen critic, compared.

Usage:
    python benchmarks/actor_vs_critic.py MODEL.zip BUFFER.pkl --algo sac [--steps 3000] [--episodes 100]
        [--seed 20000] [--json OUT.json]

Takes the critic of ``MODEL`` (a snapshot of a ``policy: push_frame`` run) and the states of its replay
buffer, and fits actors to that critic alone, for ``--steps`` gradient steps of DDPG's actor loss (the
greedy push's min-Q, batch 256, lr 3e-4): the run's own actor continued, a fresh actor of the same
architecture, and a fresh actor that also sees the heightmap around the target (what the critic sees).
Each actor then plays ``--episodes`` development episodes in the fast simulator (seeds from ``--seed``),
beside the run's actor as it is and the critic's best of 32 (``push_ceiling.py``'s). An actor that
closes the gap when fitted longer says the actor's optimisation lags; one that closes it only with the
heightmap says it lacks what the critic sees; none closing it says a unimodal actor cannot follow a critic
whose best pushes lie in several places (RESULTS.md, issue #33, attempt 10).
"""

from __future__ import annotations

import argparse
import copy
import json
import pickle
import sys
from pathlib import Path

import numpy as np
import torch

sys.path.insert(0, str(Path(__file__).parent))
from push_ceiling import critic_choice, success_rate

from pushgraspthrow.envs.push_grasp import PushGraspEnv
from pushgraspthrow.eval.push import policy_env_config
from pushgraspthrow.rl.features import (
    CNN_FEATURES,
    MAP_SIDE,
    N_HEIGHTS,
    OUTSIDE_HEIGHT,
    TARGET_AT,
    TargetCropFeatures,
    frame_cnn,
    frame_crop,
)
from pushgraspthrow.threads import use_one_thread
from pushgraspthrow.weights import load_sb3


class HeightCropFeatures(TargetCropFeatures):
    """:class:`TargetCropFeatures` whose crop also holds the heightmap around the target (the last
    N_HEIGHTS numbers of a ``heightmap_in_state`` observation, as the push-frame critic reads it)."""

    def __init__(self, observation_space) -> None:
        super().__init__(observation_space)
        self.crop_cnn = frame_cnn(2, CNN_FEATURES)

    def forward(self, observations: torch.Tensor) -> torch.Tensor:
        n_map = MAP_SIDE * MAP_SIDE
        maps = torch.stack([observations[:, :n_map], observations[:, -N_HEIGHTS:]], dim=1)
        maps = maps.reshape(len(observations), 2, MAP_SIDE, MAP_SIDE)
        target = observations[:, TARGET_AT : TARGET_AT + 2]
        outside = torch.tensor([0.0, OUTSIDE_HEIGHT])
        crop = frame_crop(maps, outside, target, torch.zeros(len(observations)))
        return torch.cat([super(TargetCropFeatures, self).forward(observations), self.crop_cnn(crop)], dim=1)


def greedy(actor, obs: torch.Tensor) -> torch.Tensor:
    """The actor's push: a SAC actor's mean, a DDPG actor's output."""
    return actor(obs, deterministic=True) if hasattr(actor, "action_dist") else actor(obs)


def fit(actor, critic, states: torch.Tensor, steps: int, seed: int) -> list[float]:
    """``steps`` actor updates towards the critic's greedy min-Q; the mean Q every 500 steps."""
    generator = torch.Generator().manual_seed(seed)
    optimiser = torch.optim.Adam(actor.parameters(), lr=3e-4)
    history = []
    for step in range(steps):
        batch = states[torch.randint(len(states), (256,), generator=generator)]
        actions = greedy(actor, batch)
        q = torch.stack(critic(batch, actions)).min(dim=0).values.mean()
        optimiser.zero_grad()
        (-q).backward()
        optimiser.step()
        if step % 500 == 0 or step == steps - 1:
            history.append(round(q.item(), 4))
            print(f"  step {step}: Q {q.item():.3f}", flush=True)
    return history


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("model", help="an SB3 snapshot of a push_frame run")
    parser.add_argument("buffer", help="its replay buffer (checkpoint/replay_buffer.pkl)")
    parser.add_argument("--algo", choices=["sac", "ddpg"], required=True)
    parser.add_argument("--steps", type=int, default=3000)
    parser.add_argument("--episodes", type=int, default=100)
    parser.add_argument("--seed", type=int, default=20_000)
    parser.add_argument("--json", type=Path)
    args = parser.parse_args()
    use_one_thread()
    torch.manual_seed(0)
    env = PushGraspEnv(policy_env_config(args.algo, args.model).replace(sim="fast"))
    model = load_sb3(args.model, args.algo, env)
    with open(args.buffer, "rb") as f:
        buffer = pickle.load(f)
    n = buffer.buffer_size if buffer.full else buffer.pos
    states = torch.as_tensor(np.array(buffer.observations[:n, 0]))
    del buffer
    critic = model.policy.critic
    critic.requires_grad_(False)
    policy = model.policy

    def play(actor) -> float:
        actor.eval()

        def act(obs: np.ndarray) -> np.ndarray:
            with torch.no_grad():
                return greedy(actor, torch.as_tensor(obs[None], dtype=torch.float32))[0].numpy()

        return success_rate(env, act, args.episodes, args.seed)

    actors = {
        "continued": copy.deepcopy(policy.actor),
        "fresh": policy.make_actor(TargetCropFeatures(policy.observation_space)),
        "fresh_with_heights": policy.make_actor(HeightCropFeatures(policy.observation_space)),
    }
    rates = {"run_actor": play(policy.actor)}
    print(f"run's actor: {rates['run_actor']:.1%}", flush=True)
    rates["critic_best_of_32"] = success_rate(
        env, critic_choice(model, args.algo, 32, np.random.default_rng(0)), args.episodes, args.seed
    )
    print(f"critic's best of 32: {rates['critic_best_of_32']:.1%}", flush=True)
    curves = {}
    for name, actor in actors.items():
        print(name, flush=True)
        actor.train()
        curves[name] = fit(actor, critic, states, args.steps, seed=1)
        rates[name] = play(actor)
        print(f"{name}: {rates[name]:.1%}", flush=True)
    summary = {
        "model": args.model,
        "states": int(n),
        "steps": args.steps,
        "episodes": args.episodes,
        "seed": args.seed,
        "rates": rates,
        "q_during_fit": curves,
    }
    print(json.dumps(summary, indent=1))
    if args.json:
        args.json.write_text(json.dumps(summary, indent=1))


if __name__ == "__main__":
    main()
