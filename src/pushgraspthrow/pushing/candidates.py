"""A dense set of candidate pushes around the target, and the target-centred image they are chosen on.

The learned push-value map (``--algo qmap``, :mod:`pushgraspthrow.rl.qmap`) scores every candidate at
once, as VPG (Zeng et al. 2018) scores a push per pixel and direction. A candidate is a straight push
of ``PUSH_LENGTH`` in one of ``DIRECTIONS`` directions, starting at one of ``GRID`` x ``GRID`` points
``PITCH`` apart around the target, of one of ``KINDS``: a push ``PUSH_Z`` over the table (of what
stands on it), a sweep just over the target's top (of what lies on it, as a cover) and, where the set
has drags, a drag (the closed jaws pressed on what lies under the start point pull it along: what
stands flush against a wall, whose free faces all look away from where it must go, moves only so).

The image is a ``CROP`` x ``CROP`` window of the 8 mm maps (``grasping.maps.POLICY_MAP_SIZE``) centred on
the map corner nearest the target (or, when it is hidden, on what is seen): heights [mm], the target's
mask, the grasp network's quality, the workspace (1 inside the walls) and the share of the push budget
used, each as uint8. Each start point is the centre of a 2 x 2 block of image cells, so a network that
halves the image's resolution lands on the start grid exactly.

Index of a candidate: ``((direction * n_kinds + kind) * GRID + row) * GRID + col``, rows along world x
and columns along world y, as the heightmap's; ``n_kinds`` is 2 without drags (8192 candidates), 3 with.
"""

from __future__ import annotations

import math

import numpy as np

from pushgraspthrow.grasping.maps import FINGERTIP_BELOW_TCP, POLICY_MAP_SIZE, max_pool
from pushgraspthrow.pushing.push import PUSH_Z, Push
from pushgraspthrow.pushing.view import View
from pushgraspthrow.sim.layout import WORKSPACE

DIRECTIONS = 16  #: push directions, 22.5 deg apart (a multiple of 4: the network shares weights over 90 deg turns)
KINDS = ("push", "sweep", "drag")  #: what a candidate does from its start point (a set without drags: the first two)
GRID = 16  #: start points per side
CROP = 2 * GRID  #: image side [8 mm cells]
CELL = (WORKSPACE[1] - WORKSPACE[0]) / POLICY_MAP_SIZE  #: image cell [m] (8 mm)
PITCH = 2 * CELL  #: spacing of the start points [m] (1.6 cm; they span +-12 cm)
PUSH_LENGTH = 0.10  #: every candidate's length [m]
SWEEP_CLEARANCE = 0.008  #: a sweep's fingertips pass this far above the target's top [m]
CHANNELS = ("height_mm", "target", "quality", "workspace", "pushes_made")
PER_KIND = DIRECTIONS * GRID * GRID  #: candidates of each kind


def n_kinds(drags: bool) -> int:
    """How many kinds a candidate set has, with or without drags."""
    return len(KINDS) if drags else len(KINDS) - 1


def n_candidates(drags: bool) -> int:
    """The size of the candidate set, with or without drags (8192 without, 12288 with)."""
    return n_kinds(drags) * PER_KIND


def crop_origin(view: View) -> np.ndarray:
    """The 8 mm map cell (row, col) where the image starts: its centre is the map corner nearest the
    target (or the centroid of what is seen)."""
    x0, _, y0, _ = WORKSPACE
    corner = np.rint((np.asarray(view.anchor[:2]) - (x0, y0)) / CELL).astype(int)
    return corner - GRID


def image_centre(view: View) -> np.ndarray:
    """World (x, y) of the image's centre (a map corner)."""
    x0, _, y0, _ = WORKSPACE
    return (crop_origin(view) + GRID) * CELL + (x0, y0)


def observation(view: View, pushes_made: int, max_pushes: int) -> np.ndarray:
    """The (len(CHANNELS), CROP, CROP) uint8 image of ``view`` (module docstring); cells off the map are 0."""
    heights = np.clip(max_pool(view.heightmap.height) * 1000.0, 0, 255)
    maps = (
        heights,
        max_pool(view.target.mask.astype(np.float32)) * 255,
        view.maps.policy_map() * 255,
        np.full((POLICY_MAP_SIZE, POLICY_MAP_SIZE), 255.0),
    )
    r, c = crop_origin(view) + CROP  # in the padded maps
    crops = [np.pad(m, CROP)[r : r + CROP, c : c + CROP] for m in maps]
    used = np.full((CROP, CROP), 255.0 * min(pushes_made / max_pushes, 1.0))
    return np.rint(np.stack([*crops, used])).clip(0, 255).astype(np.uint8)


def candidate(index: int, drags: bool = False) -> tuple[int, int, int, int]:
    """(direction, kind, row, col) of a candidate index (``kind`` indexes ``KINDS``)."""
    if not 0 <= index < n_candidates(drags):
        raise ValueError(f"candidate index {index} outside 0..{n_candidates(drags) - 1}")
    rest, col = divmod(int(index), GRID)
    rest, row = divmod(rest, GRID)
    direction, kind = divmod(rest, n_kinds(drags))
    return direction, kind, row, col


def candidate_push(index: int, view: View, drags: bool = False) -> Push:
    """The push (or drag) a candidate index asks for in ``view``."""
    direction, kind, row, col = candidate(index, drags)
    offset = (np.array([row, col]) - (GRID - 1) / 2) * PITCH
    xy = image_centre(view) + offset
    heading = math.remainder(direction * 2 * math.pi / DIRECTIONS, 2 * math.pi)
    if KINDS[kind] == "drag":  # the jaws come down on whatever the map shows under the start point
        grid = view.heightmap.grid
        top = float(view.heightmap.height[tuple(grid.clipped_cell(xy))])
        return Push(np.array([*xy, top]), heading, PUSH_LENGTH, drag=True)
    z = PUSH_Z if KINDS[kind] == "push" else max(PUSH_Z, view.target.height + FINGERTIP_BELOW_TCP + SWEEP_CLEARANCE)
    return Push(np.array([*xy, z]), heading, PUSH_LENGTH)
