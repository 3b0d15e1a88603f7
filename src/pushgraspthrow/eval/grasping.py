"""Grasp evaluation: perceive, pick the top-ranked grasp, execute it, lift and shake.

Suites: ``grasp-isolated`` (one household-like object) and ``grasp-clutter`` (6 of them, apart
enough to stand, close enough to crowd the jaws). Scenes are sampled from the episode seed.
Records keep the predicted quality beside the outcome for calibration plots.
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np

from pushgraspthrow.errors import ConfigError
from pushgraspthrow.grasping.analytic import JawFitScorer
from pushgraspthrow.perception.camera import RayCastCamera
from pushgraspthrow.perception.heightmap import HeightmapBuilder
from pushgraspthrow.sim.cell import WorkCell
from pushgraspthrow.sim.primitives import Primitives
from pushgraspthrow.sim.scenario import Scenario, sample_household

SUITES = {"grasp-isolated": 1, "grasp-clutter": 6}
GRASPERS = ("analytic",)


def grasp_trial(scenario: Scenario, scorer: JawFitScorer) -> dict[str, Any]:
    """One trial: the best grasp overall on the scene, executed; the record of what happened."""
    cell = WorkCell(scenario)
    cell.run_for(0.3)  # let the scene settle before looking
    camera = RayCastCamera(cell.model, "topdown")
    heightmap = HeightmapBuilder(camera.intrinsics).build(camera.render(cell.data))
    grasp = scorer(heightmap).best()
    if grasp is None:
        return {"success": False, "quality": 0.0, "reason": "no_grasp"}
    result = Primitives(cell).grasp(grasp.x, grasp.y, grasp.angle, grasp.width)
    return {"success": bool(result.ok), "quality": round(grasp.quality, 4), "grasp": [round(grasp.x, 4),
            round(grasp.y, 4), round(grasp.angle, 4), round(grasp.width, 4)], "held": result.info.get("held"),
            "reason": None if result.reason is None else result.reason.value}


def evaluate_grasping(suite: str, algo: str, episodes: int, seed: int,
                      scenarios: list[Scenario] | None = None) -> tuple[dict[str, Any], list[dict[str, Any]]]:
    """Success rate of the top-ranked grasp; returns the summary and the per-trial records."""
    if suite not in SUITES:
        raise ConfigError(f"suite: expected one of {sorted(SUITES)}, got {suite!r}")
    if algo not in GRASPERS:
        raise ConfigError(f"grasp algo: expected one of {GRASPERS} (the grasp network is not built yet), got {algo!r}")
    scorer = JawFitScorer()
    t0 = time.perf_counter()
    records = []
    for i in range(episodes):
        scenario = scenarios[i % len(scenarios)] if scenarios else sample_household(
            np.random.default_rng(seed + i), SUITES[suite])
        records.append({"episode": i, "seed": seed + i, **grasp_trial(scenario, scorer)})
    success = np.array([r["success"] for r in records])
    failures = {"inaccurate_grasp": int((~success).sum())}
    summary = {"suite": suite, "algo": algo, "episodes": episodes, "success_rate": float(success.mean()),
               "avg_actions": 1.0, "avg_pushes": 0.0, "failures": failures, "wall_s": round(time.perf_counter() - t0, 2)}
    return summary, records
