"""How many scenes are graspable at the robot's first look, and how often ``sample_cubic`` redraws.

Usage:
    python benchmarks/initial_graspability.py --cubic 500 --task1-jitters 100 \
        --json benchmarks/results/initial_graspability.json

The first look is the env's own (``PushGrasp-v0`` on the full arm, reset on the scene): the
target counts as graspable when the network's best quality on it exceeds the paper's 0.7
(``jaw_check=False``) or a clear, jaw-checked grasp on it exceeds the pipeline's 0.1 (the
evaluated configuration). It checks every ``cubic`` scene of seeds ``--seed``... (the suite's
and training's sampler, which redraws graspable scenes) and every Task 1 scene over
``--task1-jitters`` jittered copies (the seeds the evaluation uses, 0...), and reports the
sampler's redraw rate: the share of raw cubic draws that were graspable and drawn again.
"""

from __future__ import annotations

import argparse
import json
from datetime import date
from pathlib import Path

import numpy as np
from tqdm import tqdm

from pushgraspthrow.envs.push_grasp import PushGraspEnv
from pushgraspthrow.eval.suites import jitter, task1_scenarios
from pushgraspthrow.grasping.first_look import CLEAR_GRASP_THRESHOLD, PAPER_GRASP_THRESHOLD, first_look
from pushgraspthrow.provenance import environment
from pushgraspthrow.scenes import MAX_CUBIC_DRAWS
from pushgraspthrow.sim.scenario import Scenario, draw_cubic
from pushgraspthrow.threads import use_one_thread


class FirstLooks:
    """The env's first look at a scene, by both criteria."""

    def __init__(self) -> None:
        self.paper = PushGraspEnv(jaw_check=False)
        self.pipeline = PushGraspEnv(jaw_check=True, grasp_threshold=CLEAR_GRASP_THRESHOLD)

    def graspable(self, scenario: Scenario) -> tuple[bool, bool]:
        self.paper.reset(seed=0, options={"scenario": scenario})
        self.pipeline.reset(seed=0, options={"scenario": scenario})
        return self.paper.view.quality > PAPER_GRASP_THRESHOLD, self.pipeline.view.quality > CLEAR_GRASP_THRESHOLD


def redraws(seed: int) -> tuple[Scenario, int]:
    """The scene ``sample_cubic(default_rng(seed))`` returns, and how many draws it redrew first."""
    rng = np.random.default_rng(seed)
    for drawn in range(MAX_CUBIC_DRAWS):
        scenario = draw_cubic(rng, None, None)
        if not first_look(scenario).graspable:
            return scenario, drawn
    raise RuntimeError(f"seed {seed}: no ungraspable scene in {MAX_CUBIC_DRAWS} draws")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--cubic", type=int, default=500, help="fresh cubic scenes to check (default 500)")
    parser.add_argument("--seed", type=int, default=0, help="first cubic seed (default 0)")
    parser.add_argument("--task1-jitters", type=int, default=100, help="jittered copies of each Task 1 scene")
    parser.add_argument("--json", type=Path, help="write the counts here")
    args = parser.parse_args()
    use_one_thread()
    looks = FirstLooks()
    cubic = {"scenes": args.cubic, "graspable_paper": 0, "graspable_pipeline": 0, "redrawn": 0, "graspable_seeds": []}
    for seed in tqdm(range(args.seed, args.seed + args.cubic), desc="cubic", unit="scene"):
        scenario, drawn = redraws(seed)
        paper, pipeline = looks.graspable(scenario)
        cubic["graspable_paper"] += paper
        cubic["graspable_pipeline"] += pipeline
        cubic["redrawn"] += drawn
        if paper or pipeline:
            cubic["graspable_seeds"].append(seed)
    cubic["redraw_rate"] = round(cubic["redrawn"] / (cubic["redrawn"] + args.cubic), 3)
    task1 = {}
    scenes = task1_scenarios()
    for scene in tqdm(scenes, desc="task1 scenes", unit="scene"):
        row = {"jitters": args.task1_jitters, "graspable_paper": 0, "graspable_pipeline": 0}
        for seed in range(args.task1_jitters):
            paper, pipeline = looks.graspable(jitter(scene, np.random.default_rng(seed)))
            row["graspable_paper"] += paper
            row["graspable_pipeline"] += pipeline
        task1[scene.name] = row
    out = {"cubic": cubic, "task1": task1}
    print(json.dumps(out, indent=2))
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(
            json.dumps({**out, "date": date.today().isoformat(), "environment": environment()}, indent=2) + "\n"
        )


if __name__ == "__main__":
    main()
