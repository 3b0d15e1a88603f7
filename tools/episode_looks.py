"""Draw one push-suite episode look by look: the heightmap at each look, the target outlined, the
push (white) or drag (orange) made from it, and the grasp (magenta) where one was rated.

Usage:
    python tools/episode_looks.py piles --row partial --seed 100462 --out out/looks.png
    python tools/episode_looks.py task1 --row task1-05-tight-3x3 --seed 7 --algo sac --out out/t5.png

Episode ``seed`` of a row is the one ``pgt eval SUITE --seed S`` plays as its episode ``seed - S``.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import torch  # noqa: E402

from pushgraspthrow.eval.push import make_env, make_push_policy, policy_env_config  # noqa: E402
from pushgraspthrow.eval.suites import suite_rows, suite_scenario  # noqa: E402


def play(suite: str, row: str, seed: int, algo: str, policy_file: str | None) -> tuple[list, dict]:
    """The episode's looks, each with the push made from it (None for the last look, or a grasp)."""
    env = make_env(suite, policy_env_config(algo, policy_file))
    policy = make_push_policy(algo, env, policy_file=policy_file)
    obs, info = env.reset(seed=seed, options={"scenario": suite_scenario(suite, row, seed)})
    looks, done = [], False
    while not done:
        view, before = env.view, env.executed
        obs, _, terminated, truncated, info = env.step(policy(obs))
        looks.append((view, env.executed if env.executed is not before else None))
        done = terminated or truncated
    looks.append((env.view, None))
    return looks, info


def draw(looks: list, info: dict, out: Path) -> None:
    """One panel per look, side by side, saved to ``out``."""
    fig, axes = plt.subplots(1, len(looks), figsize=(3.2 * len(looks), 3.4), squeeze=False)
    for ax, (view, push) in zip(axes[0], looks):
        grid = view.heightmap.grid
        x0, x1, y0, y1 = grid.bounds
        ax.imshow(view.heightmap.height.T, origin="lower", extent=(x0, x1, y0, y1), cmap="viridis", vmin=0, vmax=0.12)
        if view.target.mask.any():
            ax.contour(np.linspace(x0, x1, grid.shape[0]), np.linspace(y0, y1, grid.shape[1]),
                       view.target.mask.T.astype(float), [0.5], colors="r", linewidths=1)
        title = f"seen {view.target.visibility:.2f}, rated {view.quality:.2f}"
        if push is not None:
            ax.arrow(push.start[0], push.start[1], push.length * math.cos(push.direction),
                     push.length * math.sin(push.direction), color="orange" if push.drag else "w", width=0.002,
                     length_includes_head=True)
            title += f"\n{'drag' if push.drag else 'push'} at z {push.start[2]:.3f} m"
        if view.grasp is not None:
            g = view.grasp
            dx, dy = math.cos(g.angle) * g.width / 2, math.sin(g.angle) * g.width / 2
            ax.plot([g.x - dx, g.x + dx], [g.y - dy, g.y + dy], "m-", linewidth=2)
        ax.set_title(title, fontsize=8)
        ax.tick_params(labelsize=6)
    outcome = "success" if info.get("success") else f"failed: {info.get('failure')}"
    fig.suptitle(f"{outcome}, {info.get('pushes', 0)} pushes", fontsize=9)
    fig.tight_layout()
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=90)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("suite", choices=["cubic", "task1", "piles", "task3"])
    parser.add_argument("--row", help="task1 scene or piles class (default: the suite's first row)")
    parser.add_argument("--seed", type=int, default=0, help="episode seed")
    parser.add_argument("--algo", default="heuristic", help="push policy: heuristic, random, sac or ddpg")
    parser.add_argument("--policy", help="an SB3 model file for sac or ddpg instead of the shipped one")
    parser.add_argument("--out", type=Path, default=Path("out/episode_looks.png"))
    args = parser.parse_args()
    torch.set_num_threads(1)
    row = args.row or suite_rows(args.suite)[0]
    looks, info = play(args.suite, row, args.seed, args.algo, args.policy)
    draw(looks, info, args.out)
    print(f"{args.out}: {len(looks)} looks, success {bool(info.get('success'))}, failure {info.get('failure')}")


if __name__ == "__main__":
    main()
