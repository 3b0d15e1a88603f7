"""Draw one push-suite episode look by look: what the robot saw and did at each look
(``viz.perception_panel``: the heightmap with the target's outline and the grasp-quality map, with the
push or drag made from it, or the grasp), one panel under the other, and print each look.

Usage:
    python tools/episode_looks.py piles --row partial --seed 100462 --out out/looks.png
    python tools/episode_looks.py task1 --row task1-05-tight-3x3 --seed 7 --algo sac --out out/t5.png

Episode ``seed`` of a row is the one ``pgt eval SUITE --seed S`` plays as its episode ``seed - S``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import imageio.v2 as imageio
import numpy as np
import torch

from pushgraspthrow.eval.push import make_env, policy_env_config, run_episode
from pushgraspthrow.eval.suites import suite_rows, suite_scenario
from pushgraspthrow.policies.push import make_push_policy
from pushgraspthrow.viz import perception_panel


def play(suite: str, row: str, seed: int, algo: str, policy_file: str | None) -> tuple[list, dict, float]:
    """The episode's looks, each with the push made from it (None for the last look, or a grasp),
    its record (``eval.push.run_episode``'s) and the env's grasp threshold."""
    env = make_env(suite, policy_env_config(algo, policy_file))
    policy = make_push_policy(algo, env, policy_file=policy_file)
    looks = []
    record = run_episode(
        env, policy, suite_scenario(suite, row, seed), seed, on_step=lambda view, push: looks.append((view, push))
    )
    looks.append((env.view, None))
    return looks, record, env.grasp_threshold


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("suite", choices=["cubic", "task1", "piles", "task3"])
    parser.add_argument("--row", help="task1 scene or piles class (default: the suite's first row)")
    parser.add_argument("--seed", type=int, default=0, help="episode seed")
    parser.add_argument("--algo", default="heuristic", help="push policy: heuristic, random, sac, ddpg or qmap")
    parser.add_argument("--policy", help="an SB3 model file for sac, ddpg or qmap instead of the shipped one")
    parser.add_argument("--out", type=Path, default=Path("out/episode_looks.png"))
    args = parser.parse_args()
    torch.set_num_threads(1)
    row = args.row or suite_rows(args.suite)[0]
    looks, record, threshold = play(args.suite, row, args.seed, args.algo, args.policy)
    panels = []
    for k, (view, push) in enumerate(looks):
        kind = "-" if push is None else ("drag" if push.drag else "push")
        move = kind if push is None else f"{kind} {push.length:.3f} m at z {push.start[2]:.3f} m"
        print(f"look {k}: seen {view.target.visibility:.2f}, rated {view.quality:.2f}; {move}")
        grasp = view.grasp if push is None else None
        panels.append(perception_panel(view, push=push, grasp=grasp, threshold=threshold))
    args.out.parent.mkdir(parents=True, exist_ok=True)
    imageio.imwrite(args.out, np.concatenate(panels, axis=0))
    print(f"{args.out}: {len(looks)} looks, success {record['success']}, failure {record['failure']}")


if __name__ == "__main__":
    main()
