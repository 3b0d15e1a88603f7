"""Same seed, same scenario, same trajectory."""

from __future__ import annotations

import numpy as np

from pushgraspthrow.scripted import run_episode
from pushgraspthrow.sim.cell import WorkCell
from pushgraspthrow.sim.primitives import Primitives
from pushgraspthrow.sim.scenario import sample_basket, sample_cubic


def _episode(seed: int) -> tuple[np.ndarray, list]:
    rng = np.random.default_rng(seed)
    cell = WorkCell(sample_cubic(rng, basket=sample_basket(rng, "near")))
    trace = []
    cell.recorder = lambda c: trace.append(c.data.qpos.copy())
    cell.record_fps = 10
    log = run_episode(Primitives(cell), max_pushes=2)
    return np.array(trace), [str(r) for _, r in log.pushes]


def test_same_seed_gives_the_same_trajectory() -> None:
    (a, pa), (b, pb) = _episode(3), _episode(3)
    assert len(a) > 50 and pa == pb
    np.testing.assert_array_equal(a, b)
