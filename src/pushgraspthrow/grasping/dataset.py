"""Grasp data from grasp trials in the project's own simulator.

Each scene (random clutter of household-like objects, or the paper's boxed-in cubes) is
settled, seen through the top-down RGB-D camera and turned into a heightmap, exactly as at run
time. Candidate grasps are proposed on it, mostly by the analytic jaw-fit scorer (its angle and
opening at a cell, which is the pre-filter) and some at cells where no jaw fits (random angle),
and each candidate is executed from the same saved state with the grasp primitive (descend,
close, lift, shake). The label is the physical outcome: the object under the grasp centre is
held after the shake.

Scenes are written in shards (``shard_00012.npz``) of ``SHARD_SCENES`` scenes; a shard that
exists is not generated again, so an interrupted generation continues where it stopped.
Shard arrays: ``heights`` (S, H, W) float32 [m]; per trial ``scene`` (index in the shard),
``cell`` (row, col), ``angle`` [rad], ``width`` [m], ``analytic`` (the scorer's quality there)
and ``success`` (bool).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np
from scipy import ndimage

from pushgraspthrow.errors import ConfigError, SimulationError
from pushgraspthrow.grasping.analytic import JawFitScorer
from pushgraspthrow.grasping.maps import GraspMaps
from pushgraspthrow.perception.heightmap import Heightmap, topdown_heightmap
from pushgraspthrow.sim.cell import MAX_OPENING, WorkCell
from pushgraspthrow.sim.primitives import Primitives
from pushgraspthrow.sim.scenario import Scenario, draw_cubic, sample_household

SHARD_SCENES = 20
#: Scene seeds of the training data start here, far from the evaluation suites' seeds (0-2999).
DATA_SEED_BASE = 10_000_000


@dataclass(frozen=True)
class TrialPlan:
    """How many candidates a scene gets, and from where."""

    analytic: int = 10  #: proposals at cells where the scorer fits a jaw (its angle and opening)
    infeasible: int = 6  #: proposals on or next to objects where no jaw fits (random angle)
    network: int = 0  #: proposals of a previous network (its angle and opening), across its quality range


def sample_training_scene(rng: np.random.Generator) -> Scenario:
    """The grasp network's training distribution: isolated objects, loose and tight household
    clutter (1-8 objects), and the paper's boxed-in cubes, graspable or not (the shipped network was
    trained on these draws, before the training scenes were made initially ungraspable)."""
    kind = rng.uniform()
    if kind < 0.3:
        return draw_cubic(rng)
    n = int(rng.integers(1, 9))
    return sample_household(rng, n, spacing=float(rng.uniform(0.07, 0.12)))


def _object_under(cell: WorkCell, x: float, y: float) -> int:
    """Index of the object whose surface is under (x, y) from above, or -1 (table, nothing)."""
    geom = np.zeros(1, dtype=np.int32)
    groups = np.array([1, 0, 1, 1, 1, 1], dtype=np.uint8)
    mujoco.mj_ray(cell.model, cell.data, np.array([x, y, 2.0]), np.array([0.0, 0.0, -1.0]), groups, 1, -1, geom)
    hits = np.flatnonzero(cell.object_geoms == geom[0])
    return int(hits[0]) if len(hits) else -1


def propose(
    heightmap: Heightmap, rng: np.random.Generator, plan: TrialPlan = TrialPlan(), scorer: JawFitScorer | None = None
) -> list[tuple[int, int, float, float, float]]:
    """Candidate grasps ``(row, col, angle, width, analytic_quality)`` on a heightmap."""
    maps = (scorer or JawFitScorer())(heightmap)
    out = []
    feasible = np.argwhere(maps.quality > 0.02)
    if len(feasible):
        q = maps.quality[feasible[:, 0], feasible[:, 1]]
        # half by quality, half uniform over feasible cells: labels over the whole quality range
        p = 0.5 * q / q.sum() + 0.5 / len(q)
        for r, c in feasible[rng.choice(len(feasible), size=min(plan.analytic, len(feasible)), replace=False, p=p)]:
            out.append((int(r), int(c), float(maps.angle[r, c]), float(maps.width[r, c]), float(maps.quality[r, c])))
    near = ndimage.binary_dilation(heightmap.height > 0.01, iterations=2) & (maps.quality <= 0.02)
    near[[0, -1], :] = near[:, [0, -1]] = False
    cells = np.argwhere(near)
    if len(cells):
        for r, c in cells[rng.choice(len(cells), size=min(plan.infeasible, len(cells)), replace=False)]:
            out.append((int(r), int(c), float(rng.uniform(0, math.pi)), float(rng.uniform(0.04, MAX_OPENING)), 0.0))
    return out


def propose_network(
    heightmap: Heightmap, rng: np.random.Generator, grasper: Callable[[Heightmap], GraspMaps], n: int
) -> list[tuple[int, int, float, float, float]]:
    """``n`` candidates of a grasp network on object cells, one per quality decile (its angle and
    opening): a second round labels what the network itself would execute."""
    maps = grasper(heightmap)
    deciles = np.minimum((maps.quality * 10).astype(int), 9)
    on_objects = heightmap.height > 0.005
    out = []
    for b in rng.permutation(10)[:n]:
        cells = np.argwhere((deciles == b) & on_objects)
        if len(cells):
            r, c = cells[rng.integers(len(cells))]
            out.append((int(r), int(c), float(maps.angle[r, c]), float(maps.width[r, c]), float(maps.quality[r, c])))
    return out


def scene_trials(
    seed: int, plan: TrialPlan = TrialPlan(), grasper: Callable[[Heightmap], GraspMaps] | None = None
) -> tuple[np.ndarray, list[dict]] | None:
    """Sample scene ``seed``, perceive it, and execute every candidate from the same state.

    Returns the heightmap and the trial records, or None if the scene's physics failed.
    """
    rng = np.random.default_rng(seed)
    try:
        cell = WorkCell(sample_training_scene(rng))
        cell.run_for(0.4)
        heightmap = topdown_heightmap(cell.model, cell.data)
        start = cell.snapshot()
        primitives = Primitives(cell)
        trials = []
        candidates = propose(heightmap, rng, plan) if plan.analytic or plan.infeasible else []
        if plan.network and grasper is not None:
            candidates += propose_network(heightmap, rng, grasper, plan.network)
        for r, c, angle, width, quality in candidates:
            cell.restore(start)
            x, y = heightmap.grid.to_world(np.array([r, c]))
            under = _object_under(cell, x, y)
            primitives.grasp(x, y, angle, width)
            held = cell.held_object()
            success = held is not None and (held == under or under < 0)
            trials.append({"cell": (r, c), "angle": angle, "width": width, "analytic": quality, "success": success})
    except SimulationError:
        return None
    return heightmap.height.astype(np.float32), trials


def write_shard(path: Path, seeds: range, plan: TrialPlan = TrialPlan(), proposer: str | None = None) -> int:
    """Generate the scenes ``seeds`` into one shard file (``proposer``: weights of the network whose
    proposals a second round labels); returns the number of trials."""
    from pushgraspthrow.grasping.network import GraspNet

    grasper = GraspNet.load(proposer) if proposer else None
    heights, rows = [], []
    for seed in seeds:
        result = scene_trials(seed, plan, grasper)
        if result is None:
            continue
        rows += [(len(heights), t) for t in result[1]]
        heights.append(result[0])
    arrays = {
        "heights": np.stack(heights) if heights else np.zeros((0, 100, 100), np.float32),
        "scene": np.array([i for i, _ in rows], np.int32),
        "cell": np.array([t["cell"] for _, t in rows], np.int32).reshape(-1, 2),
        "angle": np.array([t["angle"] for _, t in rows], np.float32),
        "width": np.array([t["width"] for _, t in rows], np.float32),
        "analytic": np.array([t["analytic"] for _, t in rows], np.float32),
        "success": np.array([t["success"] for _, t in rows], bool),
        "seeds": np.array(list(seeds), np.int64),
    }
    tmp = path.with_suffix(".tmp.npz")
    np.savez_compressed(tmp, **arrays)
    tmp.replace(path)  # a shard is either complete or absent
    return len(rows)


def shard_path(folder: Path, index: int) -> Path:
    return Path(folder) / f"shard_{index:05d}.npz"


def shard_seeds(index: int, base: int = DATA_SEED_BASE) -> range:
    """The scene seeds of shard ``index``."""
    return range(base + index * SHARD_SCENES, base + (index + 1) * SHARD_SCENES)


def load_shards(folder: Path, count: int) -> dict[str, np.ndarray]:
    """Shards 0..count-1 of a folder concatenated (``scene`` re-indexed into the joint ``heights``)."""
    files = [shard_path(folder, i) for i in range(count)]
    missing = [f.name for f in files if not f.exists()]
    if missing:
        raise ConfigError(
            f"{folder}: grasp data shards missing ({', '.join(missing[:3])}...); generate them with `pgt train grasp`"
        )
    parts = [dict(np.load(f)) for f in files]
    offset = np.cumsum([0] + [len(p["heights"]) for p in parts[:-1]])
    out = {
        k: np.concatenate([p[k] for p in parts]) for k in ("heights", "cell", "angle", "width", "analytic", "success")
    }
    out["scene"] = np.concatenate([p["scene"] + o for p, o in zip(parts, offset)])
    return out


#: The second (on-policy) round: network proposals only, on scenes of its own seed range.
ROUND2_PLAN = TrialPlan(analytic=0, infeasible=0, network=10)
ROUND2_SEED_BASE = DATA_SEED_BASE + 1_000_000


def _write_indexed(args: tuple[str, int, int, TrialPlan, str | None]) -> int:
    folder, index, base, plan, proposer = args
    return write_shard(shard_path(Path(folder), index), shard_seeds(index, base), plan, proposer)


def generate(
    folder: str | Path,
    scenes: int,
    workers: int = 1,
    base_seed: int = DATA_SEED_BASE,
    progress: bool = True,
    plan: TrialPlan = TrialPlan(),
    proposer: str | None = None,
) -> int:
    """Make sure ``folder`` holds the shards of the first ``scenes`` scenes (missing shards are
    generated, ``workers`` processes in parallel); returns the number of new trials."""
    from multiprocessing import get_context

    from tqdm import tqdm

    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    todo = [
        (str(folder), i, base_seed, plan, proposer)
        for i in range(math.ceil(scenes / SHARD_SCENES))
        if not shard_path(folder, i).exists()
    ]
    bar = tqdm(total=len(todo), desc="grasp data shards", unit="shard", disable=not progress or not todo)
    new = 0
    if workers > 1 and len(todo) > 1:
        with get_context("spawn").Pool(workers) as pool:
            for n in pool.imap_unordered(_write_indexed, todo):
                new += n
                bar.update()
    else:
        for job in todo:
            new += _write_indexed(job)
            bar.update()
    bar.close()
    return new


def join(*datasets: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Datasets from :func:`load_shards` concatenated (scene indices re-based)."""
    offsets = np.cumsum([0] + [len(d["heights"]) for d in datasets[:-1]])
    out = {k: np.concatenate([d[k] for d in datasets]) for k in datasets[0] if k != "scene"}
    out["scene"] = np.concatenate([d["scene"] + o for d, o in zip(datasets, offsets)])
    return out
