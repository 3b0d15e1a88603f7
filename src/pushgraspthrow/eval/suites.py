"""Task 1 scenario suites: ``cubic`` (the training distribution), ``task1`` (ten fixed cubic
test scenarios) and ``piles`` (piles of 10 household-like objects, target fully visible,
partially visible or hidden).

``task1`` scenario #1 is drawn like training; #2-#10 are novel: other cube counts and sizes, the
target against a wall or in a corner, tight packs (:func:`task1_scenarios`; the same scenes are
shipped as files under ``assets/scenarios/task1`` for ``--scenarios``). A fixed scene is run
many times with a small seeded placement jitter (+-3 mm, +-3 deg per object, as when a person
rebuilds it on a real table), so its success rate is a rate and not one coin flip.

``task3`` and ``task3-piles`` are the cubic and piles scenes with a basket beyond the arm's reach.

Piles are dropped and settled in simulation (a pile with an object outside the walls is drawn
again), then classified by what the camera sees of the
target (visibility >= 0.9: fully, 0.15-0.9: partially, below or not detected: hidden), with
seeded re-draws until the requested class comes out.
"""

from __future__ import annotations

import math
from dataclasses import replace
from importlib import resources
from pathlib import Path

import numpy as np

from pushgraspthrow.errors import ConfigError
from pushgraspthrow.scenes import VISIBILITY_CLASSES, sample_cubic, sample_pile, sample_task3
from pushgraspthrow.sim.scenario import (
    CUBE_HALF,
    DISTRACTOR_RGBAS,
    TARGET_RGBA,
    ObjectSpec,
    Scenario,
    sample_basket,
    yaw_quat,
)

PUSH_SUITES = ("cubic", "task1", "piles", "task3", "task3-piles")
#: The suites whose episodes end with a throw into a basket beyond reach (PushGraspThrow-v0).
THROW_SUITES = ("task3", "task3-piles")


def _cubes(
    cells: list[tuple[float, float]],
    origin: tuple[float, float],
    yaw: float,
    half: float = CUBE_HALF,
    gap: float = 0.004,
    target: int = 0,
    name: str = "",
) -> Scenario:
    """Cubes on a grid (cell units of one cube plus ``gap``), turned by ``yaw`` about ``origin``."""
    c, s = math.cos(yaw), math.sin(yaw)
    step = 2 * half + gap
    objects = []
    for i, (u, v) in enumerate(cells):
        x, y = origin[0] + step * (c * u - s * v), origin[1] + step * (s * u + c * v)
        rgba = TARGET_RGBA if i == target else DISTRACTOR_RGBAS[len(objects) % len(DISTRACTOR_RGBAS)]
        objects.append(
            ObjectSpec(
                name="target" if i == target else f"cube{i}",
                shape="box",
                size=(half,) * 3,
                mass=0.08,
                friction=0.65,
                rgba=rgba,
                pos=(x, y, half),
                quat=yaw_quat(yaw),
            )
        )
    return Scenario(objects=objects, target="target", name=name)


def task1_scenarios() -> list[Scenario]:
    """The ten fixed Task 1 test scenarios (#1 like training, #2-#10 novel)."""
    # #1 was drawn like training (sample_cubic, seed 20240101, two distractors) by the sampler before
    # git b1637e6; a test scene stays fixed, so it is read back from its shipped file
    first = Scenario.load(shipped_task1_dir() / "task1-01-like-training.json")
    wall_x = 0.65 - CUBE_HALF - 0.003  # against the far wall
    return [
        replace(first, name="task1-01-like-training"),
        _cubes([(0, 0), (1, 0), (0, 1), (0, -1), (1, 1), (1, -1)], (0.45, 0.0), 0.3, name="task1-02-tee"),
        _cubes([(0, 0), (-1, 0), (0, -1), (0, 1)], (wall_x, 0.02), 0.0, name="task1-03-against-wall"),
        _cubes([(0, 0), (-1, 0), (0, -1)], (wall_x, 0.2 - CUBE_HALF - 0.003), 0.0, name="task1-04-corner"),
        _cubes(
            [(u, v) for u in (-1, 0, 1) for v in (-1, 0, 1)],
            (0.45, 0.0),
            0.5,
            target=4,
            gap=0.002,
            name="task1-05-tight-3x3",
        ),
        _cubes(
            [(1, 0), (0, 0), (2, 0), (3, 0), (0, 1), (1, 1), (2, 1), (3, 1)],
            (0.38, -0.08),
            -0.4,
            name="task1-06-two-rows",
        ),
        _cubes([(0, 0), (1, 0), (0, 1), (-1, 0), (0, -1)], (0.45, 0.05), 0.8, half=0.02, name="task1-07-small-cubes"),
        _cubes(
            [(0, 0), (1, 0), (0, -1), (-1, 0), (0, 1)],
            (0.46, -0.02),
            0.2,
            half=0.03,
            gap=0.003,
            name="task1-08-large-cubes-cross",
        ),
        _cubes([(0, 0), (1, 0), (1, 1), (0, 1), (-1, 1), (-1, 0)], (0.4, 0.06), -0.9, name="task1-09-pack-of-six"),
        _cubes(
            [(0, 0), (0, 1), (0, -1), (1, 1), (1, -1), (-1, 0), (-1, 1), (-1, -1)],
            (0.5, -0.06),
            1.2,
            name="task1-10-eight-neighbours",
        ),
    ]


def shipped_task1_dir() -> Path:
    """Folder of the shipped Task 1 scenario files (task1-01-....json ...)."""
    return Path(str(resources.files("pushgraspthrow").joinpath("assets", "scenarios", "task1")))


def jitter(scenario: Scenario, rng: np.random.Generator, pos: float = 0.003, yaw_deg: float = 3.0) -> Scenario:
    """The scenario with every object moved by up to ``pos`` [m] and turned by up to ``yaw_deg``."""
    objects = []
    for o in scenario.objects:
        dx, dy = rng.uniform(-pos, pos, 2)
        dq = yaw_quat(math.radians(rng.uniform(-yaw_deg, yaw_deg)))
        w0, x0, y0, z0 = o.quat
        w1, _, _, z1 = dq  # a turn about z composed with the object's orientation
        quat = (w1 * w0 - z1 * z0, w1 * x0 - z1 * y0, w1 * y0 + z1 * x0, w1 * z0 + z1 * w0)
        objects.append(replace(o, pos=(o.pos[0] + dx, o.pos[1] + dy, o.pos[2]), quat=quat))
    return replace(scenario, objects=objects)


def suite_rows(suite: str) -> list[str]:
    """The rows of a suite's report: cubic and task3 one each, task1 its ten scenarios, piles
    its three visibility classes."""
    if suite in ("cubic", "task3"):
        return [suite]
    if suite == "task1":
        return [t.name for t in task1_scenarios()]
    if suite in ("piles", "task3-piles"):
        return list(VISIBILITY_CLASSES)
    raise ConfigError(f"suite: expected one of {PUSH_SUITES}, got {suite!r}")


def suite_plan(suite: str, episodes: int, seed: int) -> list[tuple[str, int]]:
    """``(row, episode seed)`` for each episode of a suite: ``episodes`` per row, seeds from
    ``seed``. :func:`suite_scenario` draws each one's scene (in the process that runs it: a pile
    takes a second to drop and settle)."""
    return [(row, s) for row in suite_rows(suite) for s in range(seed, seed + episodes)]


def suite_scenario(suite: str, row: str, seed: int) -> Scenario:
    """The scene of one episode of a suite (a row of :func:`suite_rows`), drawn from its seed."""
    if row not in suite_rows(suite):
        raise ConfigError(f"row: expected one of {suite_rows(suite)} for suite {suite!r}, got {row!r}")
    if suite == "cubic":
        return sample_cubic(np.random.default_rng(seed))
    if suite == "task1":
        return jitter({t.name: t for t in task1_scenarios()}[row], np.random.default_rng(seed))
    if suite == "piles":
        return sample_pile(np.random.default_rng([seed, VISIBILITY_CLASSES.index(row)]), row)
    if suite == "task3-piles":
        return sample_task3_pile(seed, row)
    return sample_task3(np.random.default_rng(seed))


def sample_task3_pile(seed: int, visibility: str) -> Scenario:
    """The ``piles`` suite's pile of the same seed and class, with a basket beyond reach drawn from a
    generator of its own (so each Task 3 pile is the Task 1 pile it is compared with)."""
    pile = suite_scenario("piles", visibility, seed)
    basket = sample_basket(
        np.random.default_rng([seed, VISIBILITY_CLASSES.index(visibility), TASK3_BASKET_STREAM]), "far"
    )
    return replace(pile, basket=basket, name=f"task3-{pile.name}")


#: The generator stream of a Task 3 pile's basket (beside the pile's own).
TASK3_BASKET_STREAM = 3


def suite_scenes(suite: str, plan: list[tuple[str, int]]) -> list[tuple[str, int, Scenario]]:
    """``(row, episode seed, scenario)`` for each ``(row, seed)`` of ``plan`` (a part of
    :func:`suite_plan`; evaluations draw their parts in worker processes)."""
    return [(row, seed, suite_scenario(suite, row, seed)) for row, seed in plan]


def suite_episodes(suite: str, episodes: int, seed: int) -> list[tuple[str, int, Scenario]]:
    """``(row, episode seed, scenario)`` for each episode of :func:`suite_plan`; episode i of a
    row draws its scenario from seed + i (and the env is reset with that seed)."""
    return suite_scenes(suite, suite_plan(suite, episodes, seed))
