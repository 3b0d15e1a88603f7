"""Grasp evaluation: perceive, pick the top-ranked grasp, execute it, lift and shake.

Suites: ``grasp-isolated`` (one household-like object) and ``grasp-clutter`` (6 of them, apart
enough to stand, close enough to crowd the jaws). Scenes are sampled from the episode seed, so
every grasper sees the same scenes. Graspers: ``network`` (the shipped grasp network, or a
weights file) and ``analytic`` (the jaw-fit scorer baseline).

Calibration (:func:`calibration_trials`) executes, besides the top grasp, grasps drawn across
the predicted-quality range, so that predicted quality can be compared with observed success.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from functools import partial
from pathlib import Path
from typing import Any

import numpy as np

from pushgraspthrow.errors import ConfigError
from pushgraspthrow.eval.parallel import map_chunks
from pushgraspthrow.grasping.analytic import JawFitScorer
from pushgraspthrow.grasping.maps import Grasp, GraspMaps, jaws_clear
from pushgraspthrow.grasping.network import GraspNet
from pushgraspthrow.perception.heightmap import Heightmap, topdown_heightmap
from pushgraspthrow.sim.cell import WorkCell
from pushgraspthrow.sim.primitives import Primitives
from pushgraspthrow.sim.scenario import Scenario, sample_household

SUITES = {"grasp-isolated": 1, "grasp-clutter": 6}
GRASPERS = ("network", "analytic")
Grasper = Callable[[Heightmap], GraspMaps]


def make_grasper(name: str, weights: str | Path | None = None) -> Grasper:
    """The grasp predictor called ``name`` (``weights``: a network weights file to use instead of the shipped one)."""
    if name == "network":
        return GraspNet.load(weights) if weights else GraspNet.shipped()
    if name == "analytic":
        return JawFitScorer()
    raise ConfigError(f"grasp algo: expected one of {GRASPERS}, got {name!r}")


def suite_scenario(suite: str, seed: int) -> Scenario:
    """Scene ``seed`` of a grasp suite."""
    return sample_household(np.random.default_rng(seed), SUITES[suite])


def _settled(scenario: Scenario) -> tuple[WorkCell, Heightmap]:
    cell = WorkCell(scenario)
    cell.run_for(0.3)  # let the scene settle before looking
    return cell, topdown_heightmap(cell.model, cell.data)


def _execute(cell: WorkCell, grasp: Grasp) -> dict[str, Any]:
    result = Primitives(cell).grasp(grasp.x, grasp.y, grasp.angle, grasp.width)
    return {
        "success": bool(result.ok),
        "quality": round(grasp.quality, 4),
        "grasp": [round(grasp.x, 4), round(grasp.y, 4), round(grasp.angle, 4), round(grasp.width, 4)],
        "held": result.info.get("held"),
        "reason": None if result.reason is None else result.reason.value,
    }


def grasp_trial(scenario: Scenario, grasper: Grasper) -> dict[str, Any]:
    """One trial: the best grasp overall on the scene, executed; the record of what happened."""
    cell, heightmap = _settled(scenario)
    grasp = grasper(heightmap).best()
    if grasp is None:
        return {"success": False, "quality": 0.0, "reason": "no_grasp"}
    return _execute(cell, grasp)


def _trials(
    suite: str, algo: str, weights: str | Path | None, scenarios: list[Scenario] | None, seed: int, indices: list[int]
) -> list[dict[str, Any]]:
    """Grasp trials ``indices`` of one grasper (in a worker process or in this one)."""
    grasper = make_grasper(algo, weights)
    return [
        {
            "episode": i,
            "seed": seed + i,
            **grasp_trial(scenarios[i % len(scenarios)] if scenarios else suite_scenario(suite, seed + i), grasper),
        }
        for i in indices
    ]


def evaluate_grasping(
    suite: str,
    algos: list[str],
    episodes: int,
    seed: int,
    scenarios: list[Scenario] | None = None,
    weights: str | Path | None = None,
    progress: bool = True,
    workers: int = 1,
    ray: str | None = None,
) -> tuple[dict[str, Any], dict[str, list[dict[str, Any]]]]:
    """Success rate of each grasper's top-ranked grasp on the same scenes (records do not depend
    on ``workers``).

    Returns the report ``{suite, seed, episodes, results: [summary per algo]}`` and the
    per-trial records of each algo.
    """
    if suite not in SUITES:
        raise ConfigError(f"suite: expected one of {sorted(SUITES)}, got {suite!r}")
    if episodes < 1:
        raise ConfigError(f"--episodes: expected a positive number, got {episodes}")
    for algo in algos:  # unknown names and unreadable weights fail here, before any work starts
        make_grasper(algo, weights)
    results, all_records = [], {}
    for algo in algos:
        t0 = time.perf_counter()
        records = map_chunks(
            partial(_trials, suite, algo, weights, scenarios, seed),
            list(range(episodes)),
            workers,
            f"{suite} {algo}",
            progress,
            unit="grasp",
            ray=ray,
        )
        success = np.array([r["success"] for r in records])
        quality = np.array([r["quality"] for r in records])
        confident = quality > 0.7
        results.append(
            {
                "suite": suite,
                "algo": algo,
                "episodes": episodes,
                "success_rate": float(success.mean()),
                "avg_actions": 1.0,
                "avg_pushes": 0.0,
                "failures": {"inaccurate_grasp": int((~success).sum())},
                "success_if_q_gt_0.7": float(success[confident].mean()) if confident.any() else None,
                "wall_s": round(time.perf_counter() - t0, 2),
            }
        )
        all_records[algo] = records
    return {"suite": suite, "seed": seed, "episodes": episodes, "results": results}, all_records


def calibration_trials(seed: int, grasper: Grasper, per_scene: int = 6, n_objects: int = 6) -> list[dict[str, Any]]:
    """Execute, on one clutter scene, grasps at cells drawn evenly across predicted-quality bins
    (each from the same settled state); records hold the predicted quality, whether the jaws
    come down on free table in the heightmap (:func:`~pushgraspthrow.grasping.maps.jaws_clear`,
    the check PushGrasp-v0 makes before it grasps) and the outcome."""
    rng = np.random.default_rng(seed)
    cell, heightmap = _settled(sample_household(rng, n_objects))
    maps = grasper(heightmap)
    start = cell.snapshot()
    bins = np.digitize(maps.quality, np.linspace(0, 1, 11)[1:-1])
    on_objects = heightmap.height > 0.005
    records = []
    for b in rng.permutation(10)[:per_scene]:
        cells = np.argwhere((bins == b) & on_objects)
        if not len(cells):
            continue
        r, c = cells[rng.integers(len(cells))]
        x, y = heightmap.grid.to_world(np.array([r, c]))
        cell.restore(start)
        grasp = Grasp(float(x), float(y), float(maps.angle[r, c]), float(maps.width[r, c]), float(maps.quality[r, c]))
        clear = bool(jaws_clear(heightmap, grasp.x, grasp.y, grasp.angle, grasp.width)[0])
        records.append({"seed": seed, "jaws_clear": clear, **_execute(cell, grasp)})
    return records


def reliability(records: list[dict[str, Any]], bins: int = 10) -> list[dict[str, Any]]:
    """Observed success per predicted-quality bin."""
    q = np.array([r["quality"] for r in records])
    ok = np.array([r["success"] for r in records])
    edges = np.linspace(0, 1, bins + 1)
    rows = []
    for lo, hi in zip(edges[:-1], edges[1:]):
        sel = (q >= lo) & ((q < hi) if hi < 1 else (q <= hi))
        rows.append(
            {
                "lo": float(lo),
                "hi": float(hi),
                "n": int(sel.sum()),
                "success": float(ok[sel].mean()) if sel.any() else None,
            }
        )
    return rows


def plot_reliability(
    rows: list[dict[str, Any]], path: Path, title: str, thresholds: tuple[float, ...] = (0.7,)
) -> None:
    """Reliability diagram: observed success vs predicted quality, with trial counts and the
    grasp ``thresholds`` marked."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(5, 4.2))
    filled = [r for r in rows if r["n"]]
    mids = [(r["lo"] + r["hi"]) / 2 for r in filled]
    ax.bar(mids, [r["success"] for r in filled], width=0.09, color="tab:blue", alpha=0.8, label="observed success")
    for m, r in zip(mids, filled):
        ax.text(m, r["success"] + 0.02, str(r["n"]), ha="center", fontsize=7)
    ax.plot([0, 1], [0, 1], "k--", lw=1, label="perfect calibration")
    for t, colour in zip(thresholds, ("tab:red", "tab:green")):
        ax.axvline(t, color=colour, lw=1, ls=":", label=f"grasp threshold {t:g}")
    ax.set(xlim=(0, 1), ylim=(0, 1.1), xlabel="predicted grasp quality", ylabel="observed success rate", title=title)
    ax.legend(loc="lower right", fontsize=8)  # over the bars, below their counts
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120)
    plt.close(fig)
