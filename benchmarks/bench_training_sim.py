"""The fast training simulator against the full one: speed and agreement on the same pushes.

Usage:
    python benchmarks/bench_training_sim.py --pushes 200 --json benchmarks/results/training_sim.json

Each push starts from a fresh initially ungraspable cubic scene (``sample_cubic``, seeds from
``--seed``); even pushes are a random policy's (PushGrasp-v0's paper action, drawn uniformly),
odd ones the singulation rule's (its push or drag planned once, on the full simulator's first look,
outside the timing). Every push is played as one ``PushGrasp-v0`` step of the paper configuration's
action (random: ``env.step``; the rule's: ``env.play_push``, so that neither simulator plans the
rule's next proposal inside the step) from the same start state:

- in the full simulator (``sim="full"``) as given, and again with its start moved 1 mm in a
  random direction (the full simulator's agreement with itself: the floor);
- in the fast simulator (``sim="fast"``).

After each, the target counts as graspable when either criterion of
``grasping.first_look`` holds on the view after the push (the paper's 0.7 on the network's
quality, or a clear, jaw-checked grasp above 0.1). ``agreement`` is the share of pushes after
which the fast and the full simulator agree, ``self_agreement`` that of the 1 mm pair;
``full_step_ms`` and ``fast_step_ms`` are the mean wall clock of the step (push, settle,
look; a grasp where the push made the target graspable), both measured in this run at one
thread. ``grasp_agreement``: of the pushes after which both simulators grasped, the share where
both grasps held the target or both failed. The envs run the evaluated configuration (jaw check,
grasp threshold 0.1).
"""

from __future__ import annotations

import argparse
import json
import math
import time
from dataclasses import replace
from datetime import date
from pathlib import Path

import numpy as np
from tqdm import tqdm

from pushgraspthrow.envs.push_grasp import PushGraspEnv
from pushgraspthrow.grasping.first_look import CLEAR_GRASP_THRESHOLD, PAPER_GRASP_THRESHOLD
from pushgraspthrow.grasping.maps import target_grasp
from pushgraspthrow.provenance import environment
from pushgraspthrow.pushing.push import Push
from pushgraspthrow.scenes import sample_cubic
from pushgraspthrow.threads import use_one_thread

#: Full-scale start shift of the paper action [m] per action unit (0.4 m workspace over [-1, 1]).
SHIFT_PER_UNIT = 0.2


def graspable_after(env: PushGraspEnv) -> tuple[bool, bool]:
    """The view after the step: (paper criterion, pipeline criterion)."""
    view = env.view
    if not view.target.visible:
        return False, False
    paper = target_grasp(view.maps, view.target.mask, None, env.grasp_core)
    return (paper is not None and paper.quality > PAPER_GRASP_THRESHOLD, view.quality > CLEAR_GRASP_THRESHOLD)


def play(
    env: PushGraspEnv, scenario, seed: int, move: np.ndarray | Push
) -> tuple[tuple[bool, bool], float, bool | None]:
    """One step from ``scenario``: a paper action, or a push played as given; graspability after it,
    the step's wall clock, and whether the grasp it made held the target (None: it made none)."""
    env.reset(seed=seed, options={"scenario": scenario})
    t = time.perf_counter()
    _, _, _, _, info = env.play_push(move) if isinstance(move, Push) else env.step(move)
    seconds = time.perf_counter() - t
    return graspable_after(env), seconds, (bool(info["success"]) if info.get("grasp") is not None else None)


def nudged(move: np.ndarray | Push, angle: float) -> np.ndarray | Push:
    """``move`` with its start 1 mm away along ``angle``."""
    shift = 0.001 * np.array([math.cos(angle), math.sin(angle)])
    if isinstance(move, Push):
        return replace(move, start=move.start + np.array([shift[0], shift[1], 0.0]))
    moved = move.copy()
    moved[:2] += (shift / SHIFT_PER_UNIT).astype(np.float32)
    return moved


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--pushes", type=int, default=200, help="pushes to play in each simulator (default 200)")
    parser.add_argument("--seed", type=int, default=500_000, help="first scene seed (default 500000)")
    parser.add_argument("--json", type=Path, help="write the numbers here")
    args = parser.parse_args()
    if args.pushes < 2:
        parser.error("--pushes: expected at least 2")
    use_one_thread()
    config = dict(state="crop", jaw_check=True, grasp_threshold=CLEAR_GRASP_THRESHOLD)
    envs = {sim: PushGraspEnv(sim=sim, action="paper", **config) for sim in ("full", "fast")}
    planner = PushGraspEnv(sim="full", action="residual", **config)  # the rule's push, on the full sim's look
    rng = np.random.default_rng(args.seed)
    rows = []
    for i in tqdm(range(args.pushes), desc="pushes", unit="push"):
        seed = args.seed + i
        scenario = sample_cubic(np.random.default_rng(seed))
        policy = "random" if i % 2 == 0 else "rule"
        if policy == "random":
            move = rng.uniform(-1, 1, 4).astype(np.float32)
        else:
            planner.reset(seed=seed, options={"scenario": scenario})
            move = planner.view.proposal
            if move is None:
                raise SystemExit(f"scene seed {seed}: the rule proposed no push on an initially ungraspable scene")
        angle = rng.uniform(-math.pi, math.pi)
        full, full_s, full_held = play(envs["full"], scenario, seed, move)
        moved, _, _ = play(envs["full"], scenario, seed, nudged(move, angle))
        fast, fast_s, fast_held = play(envs["fast"], scenario, seed, move)
        rows.append(
            {
                "seed": seed,
                "policy": policy,
                "full": full,
                "full_1mm": moved,
                "fast": fast,
                "full_s": full_s,
                "fast_s": fast_s,
                "full_held": full_held,
                "fast_held": fast_held,
            }
        )
    print(json.dumps(summary(rows), indent=2))
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        out = {
            **summary(rows),
            "pushes": args.pushes,
            "seed": args.seed,
            "date": date.today().isoformat(),
            "environment": environment(),
            "records": rows,
        }
        args.json.write_text(json.dumps(out, indent=1) + "\n")


def summary(rows: list[dict]) -> dict:
    """The benchmark's numbers from its per-push records."""

    def agree(a: str, b: str, criterion: slice | int) -> float:
        pick = (lambda g: g[0] or g[1]) if criterion == "either" else (lambda g: g[criterion])
        return float(np.mean([pick(r[a]) == pick(r[b]) for r in rows]))

    full_ms, fast_ms = 1000 * np.mean([r["full_s"] for r in rows]), 1000 * np.mean([r["fast_s"] for r in rows])
    both_grasped = [r for r in rows if r.get("full_held") is not None and r.get("fast_held") is not None]
    return {
        "full_step_ms": round(float(full_ms), 1),
        "fast_step_ms": round(float(fast_ms), 1),
        "speedup": round(float(full_ms / fast_ms), 2),
        # of the grasps both simulators made after the same push: the share whose outcome they agree on
        "grasps_in_both": len(both_grasped),
        "grasp_agreement": round(float(np.mean([r["full_held"] == r["fast_held"] for r in both_grasped])), 3)
        if both_grasped
        else None,
        "agreement": round(agree("full", "fast", "either"), 3),
        "self_agreement": round(agree("full", "full_1mm", "either"), 3),
        "agreement_paper_criterion": round(agree("full", "fast", 0), 3),
        "agreement_pipeline_criterion": round(agree("full", "fast", 1), 3),
        **{
            f"{key}_{policy}": value
            for policy in ("random", "rule")
            for key, value in _speeds([r for r in rows if r["policy"] == policy]).items()
        },
        "graspable_after_full": round(float(np.mean([r["full"][0] or r["full"][1] for r in rows])), 3),
        "graspable_after_fast": round(float(np.mean([r["fast"][0] or r["fast"][1] for r in rows])), 3),
    }


def _speeds(rows: list[dict]) -> dict:
    """Step times and speed-up of one policy's pushes."""
    if not rows:
        return {}
    full_ms, fast_ms = 1000 * np.mean([r["full_s"] for r in rows]), 1000 * np.mean([r["fast_s"] for r in rows])
    return {
        "full_step_ms": round(float(full_ms), 1),
        "fast_step_ms": round(float(fast_ms), 1),
        "speedup": round(float(full_ms / fast_ms), 2),
    }


if __name__ == "__main__":
    main()
