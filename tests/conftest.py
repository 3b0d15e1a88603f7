"""Shared fixtures: small cells and primitives built from deterministic scenarios."""

from __future__ import annotations

import numpy as np
import pytest

from pushgraspthrow.sim.cell import WorkCell
from pushgraspthrow.sim.primitives import Primitives
from pushgraspthrow.sim.scenario import BasketSpec, single_object


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(1234)


def make_skills(scenario) -> Primitives:
    """Primitives on a fresh cell for ``scenario``."""
    return Primitives(WorkCell(scenario))


@pytest.fixture
def cube_skills() -> Primitives:
    """One 5 cm cube at (0.45, 0) and a reachable basket."""
    return make_skills(single_object(basket=BasketSpec(pos=(0.25, -0.5))))
