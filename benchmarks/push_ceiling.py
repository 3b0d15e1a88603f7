"""How far a learned paper-MDP push policy is from what the paper's action can do, on development scenes.

Usage:
    python benchmarks/push_ceiling.py POLICY.zip --algo sac [--episodes 300] [--seed 20000]
        [--candidates 8,32,128] [--rule-episodes 200] [--json OUT.json]

On the policy's training distribution (its provenance's env, in the fast simulator it trained in;
development seeds from ``--seed``) it plays the policy's own deterministic pushes; then, for each
``--candidates`` K, the push its critic rates best (the highest min over its Q networks) among K
candidates: the actor's push, K/2 - 1 of its samples (SAC; DDPG: its push plus N(0, 0.2) noise) and
uniform random pushes; then the singulation rule with its drags left out, i.e. straight pushes only,
the paper's action. A critic that limits the policy gains little from the candidates; a rule far
ahead says the action is not the limit (RESULTS.md, issue #33, attempt 8).
"""

from __future__ import annotations

import argparse
import json
from collections.abc import Callable

import numpy as np
import torch

from pushgraspthrow.envs.push_grasp import PushGraspEnv
from pushgraspthrow.eval.push import BASELINE_ENV, policy_env_config, run_episode
from pushgraspthrow.pushing import singulation
from pushgraspthrow.threads import use_one_thread
from pushgraspthrow.weights import load_sb3


def success_rate(env: PushGraspEnv, act: Callable[[np.ndarray], np.ndarray], episodes: int, seed: int) -> float:
    """Share of ``episodes`` (seeds ``seed``, ``seed + 1``, ...) that end in a grasp of the target."""
    return sum(run_episode(env, act, None, seed + i)["success"] for i in range(episodes)) / episodes


def critic_choice(model, algo: str, k: int, rng: np.random.Generator) -> Callable[[np.ndarray], np.ndarray]:
    """The push the critic rates best among ``k`` candidates (the class docstring's)."""

    def act(obs: np.ndarray) -> np.ndarray:
        mean = model.predict(obs, deterministic=True)[0]
        if algo == "sac":
            near = [model.predict(obs, deterministic=False)[0] for _ in range(k // 2 - 1)]
        else:
            near = list(np.clip(mean + rng.normal(0, 0.2, (k // 2 - 1, 4)), -1, 1))
        candidates = np.array([mean, *near, *rng.uniform(-1, 1, (k - k // 2, 4))], np.float32)
        with torch.no_grad():
            obs_t = torch.as_tensor(obs[None], dtype=torch.float32).repeat(len(candidates), 1)
            q = torch.stack(model.policy.critic(obs_t, torch.as_tensor(candidates))).min(dim=0).values
        return candidates[int(q.squeeze(1).argmax())]

    return act


def straight_push_rule(episodes: int, seed: int, env_config) -> float:
    """The singulation rule with its drags left out, on the same scenes."""
    rule = singulation._candidates
    singulation._candidates = lambda view: (p for p in rule(view) if not p.drag)
    try:
        env = PushGraspEnv(BASELINE_ENV["heuristic"].replace(sim="fast", scenes=env_config.scenes))
        return success_rate(env, lambda obs: env.action_from_push(env.view.proposal), episodes, seed)
    finally:
        singulation._candidates = rule


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("policy", help="an SB3 model file of a paper-MDP push run")
    parser.add_argument("--algo", choices=["sac", "ddpg"], required=True)
    parser.add_argument("--episodes", type=int, default=300)
    parser.add_argument("--seed", type=int, default=20_000, help="first development seed (default 20000)")
    parser.add_argument("--candidates", default="8,32,128", help="comma-separated K ('' for none)")
    parser.add_argument("--rule-episodes", type=int, default=200, help="0: leave the rule out")
    parser.add_argument("--json", help="write the rates here")
    args = parser.parse_args()
    use_one_thread()
    config = policy_env_config(args.algo, args.policy).replace(sim="fast")
    env = PushGraspEnv(config)
    model = load_sb3(args.policy, args.algo, env)
    rates = {
        "actor": success_rate(env, lambda obs: model.predict(obs, deterministic=True)[0], args.episodes, args.seed)
    }
    print(f"actor: {rates['actor']:.1%}", flush=True)
    for k in [int(k) for k in args.candidates.split(",") if k]:
        act = critic_choice(model, args.algo, k, np.random.default_rng(0))
        rates[f"critic_best_of_{k}"] = success_rate(env, act, args.episodes, args.seed)
        print(f"critic's best of {k}: {rates[f'critic_best_of_{k}']:.1%}", flush=True)
    if args.rule_episodes:
        rates["rule_straight_pushes"] = straight_push_rule(args.rule_episodes, args.seed, config)
        print(f"rule, straight pushes only ({args.rule_episodes} episodes): {rates['rule_straight_pushes']:.1%}")
    if args.json:
        summary = {"policy": args.policy, "algo": args.algo, "episodes": args.episodes, "seed": args.seed, **rates}
        with open(args.json, "w") as f:
            json.dump(summary, f, indent=1)


if __name__ == "__main__":
    main()
