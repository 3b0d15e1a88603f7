"""The scenes episodes start from: the paper's initially ungraspable cubic scenes, Task 3's, piles.

Each distribution draws from :mod:`pushgraspthrow.sim.scenario` and keeps a draw only when the robot's
first look (:mod:`pushgraspthrow.grasping.first_look`) finds its target ungraspable, as the paper's
training scenes are; the same generator state always gives the same scene.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from pushgraspthrow.errors import ConfigError
from pushgraspthrow.grasping.first_look import first_look
from pushgraspthrow.perception.heightmap import topdown_heightmap
from pushgraspthrow.perception.target import TargetModel, detect_target
from pushgraspthrow.sim.cell import WorkCell
from pushgraspthrow.sim.free_gripper import FAST_TIMESTEP
from pushgraspthrow.sim.layout import in_workspace
from pushgraspthrow.sim.scenario import BasketSpec, Scenario, draw_cubic, drop_pile, sample_basket, settled_scenario

#: Redraws of a cubic scene whose target is graspable at the first look, before giving up.
MAX_CUBIC_DRAWS = 100


def sample_cubic(
    rng: np.random.Generator,
    basket: BasketSpec | None = None,
    n_distractors: int | None = None,
    ungraspable: bool = True,
    wall: str | None = None,
) -> Scenario:
    """The paper's cubic training scenario (:func:`~pushgraspthrow.sim.scenario.draw_cubic`),
    initially ungraspable: with ``ungraspable`` (default) a scene whose target is
    graspable at the robot's first look by the paper's or the pipeline's criterion
    (:mod:`pushgraspthrow.grasping.first_look`) is drawn again from the same generator, so the
    same generator state always gives the same scene. ``wall``: the target against a wall or in a corner
    (``draw_cubic``).
    """
    for _ in range(MAX_CUBIC_DRAWS):
        scenario = draw_cubic(rng, basket, n_distractors, wall)
        if not ungraspable or not _graspable_at_first_look(scenario):
            return scenario
    raise ConfigError(f"no initially ungraspable cubic scene in {MAX_CUBIC_DRAWS} draws")


def _graspable_at_first_look(scenario: Scenario) -> bool:
    # the gripper-only cell looks as the arm's does (the robot is out of view and touches nothing: the
    # same qualities, tests/test_training_sim.py), at a fraction of the cost
    return first_look(scenario, robot="gripper").graspable


def _cubic_by_walls(rng: np.random.Generator) -> Scenario:
    """A cubic scene, its target against a wall or in a corner with ``WALL_SHARES``' odds."""
    u, wall = rng.random(), None
    if u < WALL_SHARES["side"]:
        wall = "side"
    elif u < WALL_SHARES["side"] + WALL_SHARES["corner"]:
        wall = "corner"
    return sample_cubic(rng, wall=wall)


def sample_task3(rng: np.random.Generator) -> Scenario:
    """A Task 3 scene: the cubic training scene with a basket beyond the arm's reach."""
    return sample_cubic(rng, basket=sample_basket(rng, "far"))


#: What the camera sees of a pile's target: visibility >= 0.9, 0.15-0.9, below (or not detected).
VISIBILITY_CLASSES = ("full", "partial", "hidden")


def sample_pile(rng: np.random.Generator, visibility: str, max_tries: int = 200) -> Scenario:
    """A settled pile of 10 household-like objects whose target is ``visibility`` (one of
    ``VISIBILITY_CLASSES``) and ungraspable at the first look (as :func:`sample_cubic`'s)."""
    if visibility not in VISIBILITY_CLASSES:
        raise ConfigError(f"visibility: expected one of {VISIBILITY_CLASSES}, got {visibility!r}")
    for _ in range(max_tries):
        pile = _settled_pile(rng, visibility, fast=False)
        if pile is not None and pile.name == f"pile-{visibility}" and not _graspable_at_first_look(pile):
            return pile  # a pile that needs no push is drawn again
    raise ConfigError(f"no initially ungraspable {visibility} pile in {max_tries} draws")


def sample_training_pile(rng: np.random.Generator, max_tries: int = 200) -> Scenario:
    """A pile for training: dropped as one of a visibility class drawn uniformly, settled in the fast
    simulator (the gripper alone, ``FAST_TIMESTEP``) and kept in whatever class it settles into, if its
    target is ungraspable at the first look: about a tenth of :func:`sample_pile`'s cost, which redraws
    until the class matches and settles on the full arm."""
    for _ in range(max_tries):
        pile = _settled_pile(rng, VISIBILITY_CLASSES[int(rng.integers(len(VISIBILITY_CLASSES)))], fast=True)
        if pile is not None and not _graspable_at_first_look(pile):
            return pile
    raise ConfigError(f"no initially ungraspable training pile in {max_tries} draws")


def _settled_pile(rng: np.random.Generator, visibility: str, fast: bool) -> Scenario | None:
    """A pile dropped as ``visibility``'s, settled, named by the class it shows (None: something rolled out)."""
    scenario = drop_pile(rng, visibility)
    cell = WorkCell(scenario, robot="gripper", timestep=FAST_TIMESTEP) if fast else WorkCell(scenario)
    cell.run_for(1.5)
    if not all(in_workspace(p[:2]) and p[2] > 0 for p in cell.object_positions()):
        return None
    heightmap = topdown_heightmap(cell.model, cell.data)
    seen = detect_target(heightmap, TargetModel.for_object(scenario.objects[scenario.target_index]))
    got = "hidden" if not seen.visible or seen.visibility < 0.15 else "full" if seen.visibility >= 0.9 else "partial"
    return settled_scenario(scenario, cell, f"pile-{got}")


#: Scene distributions a PushGrasp-v0 episode can be drawn from (``scene_sampler``).
SCENE_KINDS = ("cubic", "piles", "mixed", "training", "training-walls")
#: ``training-walls``: the share of its cubic scenes with the target against a wall, and in a corner
WALL_SHARES = {"side": 0.2, "corner": 0.1}


def scene_sampler(kind: str) -> Callable[[np.random.Generator], Scenario]:
    """A sampler of scenes of ``kind``: ``cubic`` (the paper's training scenes), ``piles`` (a
    pile with its target's visibility class drawn uniformly), ``mixed`` (either, even odds) or
    ``training`` (a cubic scene or a :func:`sample_training_pile`, even odds) or ``training-walls``
    (as ``training``, but ``WALL_SHARES`` of its cubic scenes have the target against a wall or in a corner)."""
    if kind not in SCENE_KINDS:
        raise ConfigError(f"scenes: expected one of {SCENE_KINDS}, got {kind!r}")

    def pile(rng: np.random.Generator) -> Scenario:
        return sample_pile(rng, VISIBILITY_CLASSES[int(rng.integers(len(VISIBILITY_CLASSES)))])

    if kind == "cubic":
        return sample_cubic
    if kind == "piles":
        return pile
    if kind == "training":
        return lambda rng: sample_cubic(rng) if rng.random() < 0.5 else sample_training_pile(rng)
    if kind == "training-walls":
        return lambda rng: _cubic_by_walls(rng) if rng.random() < 0.5 else sample_training_pile(rng)
    return lambda rng: sample_cubic(rng) if rng.random() < 0.5 else pile(rng)
