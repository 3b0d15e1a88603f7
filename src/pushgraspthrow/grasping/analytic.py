"""Analytic grasp scorer: does a parallel jaw fit around the object at this cell and angle?

For each of ``n_angles`` jaw angles the heightmap is rotated so that the closing axis runs
along image columns. Along that axis, the occupied run through a cell (anything higher than
``min_height`` above the table) is the object slice the jaws would close on; the grasp is
feasible when the slice fits in the opening and both fingers (2.8 cm thick, 2.5 cm wide) find
free space beside it. Quality favours jaws centred on the slice, closing across the object's
narrowest slice at that cell (antipodal), near the object's centroid in the top view, so the
best grasp is near the centre of mass, as the paper prescribes. Neighbours
that touch the target leave no room for a finger: such a target scores 0 until pushed free.
"""

from __future__ import annotations

import math

import numpy as np
from scipy import ndimage

from pushgraspthrow.grasping.maps import FINGER_THICKNESS, FINGER_WIDTH, GraspMaps
from pushgraspthrow.perception.heightmap import Heightmap
from pushgraspthrow.sim.cell import MAX_OPENING


def _runs(occ: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Per cell of each row: start/end column of its occupied run, free cells before/after it."""
    h, w = occ.shape
    idx = np.broadcast_to(np.arange(w), (h, w))
    left = np.pad(occ, ((0, 0), (1, 0)))[:, :-1]
    right = np.pad(occ, ((0, 0), (0, 1)))[:, 1:]
    starts, ends = occ & ~left, occ & ~right
    run_start = np.maximum.accumulate(np.where(starts, idx, 0), axis=1)
    run_end = np.minimum.accumulate(np.where(ends, idx, w - 1)[:, ::-1], axis=1)[:, ::-1]
    last_occ = np.maximum.accumulate(np.where(occ, idx, -1), axis=1)  # at or before each column
    next_occ = np.minimum.accumulate(np.where(occ, idx, w)[:, ::-1], axis=1)[:, ::-1]  # at or after
    rows = np.arange(h)[:, None]
    before = np.where(run_start > 0, last_occ[rows, np.maximum(run_start - 1, 0)], -1)
    after = np.where(run_end < w - 1, next_occ[rows, np.minimum(run_end + 1, w - 1)], w)
    return run_start, run_end, run_start - before - 1, after - run_end - 1


def _centrality(occ: np.ndarray, target_mask: np.ndarray | None) -> np.ndarray:
    """1 at each object's centroid falling to 0 at its equivalent radius (objects: connected
    occupied regions; the target's mask is its own object)."""
    labels, n = ndimage.label(occ)
    if target_mask is not None and target_mask.any():
        labels[target_mask] = n + 1
        n += 1
    out = np.zeros(occ.shape)
    if n == 0:
        return out
    index = np.arange(1, n + 1)
    centres = np.array(ndimage.center_of_mass(np.ones_like(occ), labels, index)).reshape(-1, 2)
    areas = ndimage.sum_labels(np.ones_like(occ), labels, index)
    rows, cols = np.nonzero(labels)
    k = labels[rows, cols] - 1
    d2 = (rows - centres[k, 0]) ** 2 + (cols - centres[k, 1]) ** 2
    out[rows, cols] = np.clip(1 - d2 / (areas[k] / np.pi), 0, 1)
    return out


class JawFitScorer:
    """Grasp maps from jaw fit (see the module docstring).

    Args:
        n_angles: jaw angles tried over [0, pi).
        min_height: cells higher than this above the table are occupied [m].
        jaw_margin: how far the open jaws stand off the slice on each side [m].
        finger_thickness: finger (with pad) thickness along the jaw [m]; a finger needs
            jaw_margin + finger_thickness of free space beside the slice.
        finger_width: finger width across the jaw [m].
        wall_clearance: how far the fingers stay off the workspace walls [m] (against the
            map's 4 mm rounding and the jaws' footprint approximations).
    """

    def __init__(
        self,
        n_angles: int = 16,
        min_height: float = 0.01,
        jaw_margin: float = 0.02,
        finger_thickness: float = FINGER_THICKNESS,
        finger_width: float = FINGER_WIDTH,
        wall_clearance: float = 0.008,
    ) -> None:
        self.angles = np.arange(n_angles) * math.pi / n_angles
        self.min_height, self.jaw_margin, self.finger_width = min_height, jaw_margin, finger_width
        self.wall_clearance = wall_clearance
        # the open jaw stands jaw_margin off the slice on each side; the finger behind it needs room too
        self.finger_space = jaw_margin + finger_thickness

    def __call__(self, heightmap: Heightmap, target_mask: np.ndarray | None = None) -> GraspMaps:
        """Grasp maps of a heightmap. With ``target_mask``, grasps centred on the target count
        only if the jaws close on the target alone (their slice stays inside its mask): touching
        neighbours would otherwise make a two-object grasp look good."""
        occ = heightmap.height > self.min_height
        # the outermost cells see the inner faces of the workspace walls: not objects to grasp
        occ[[0, -1], :] = occ[:, [0, -1]] = False
        cell = heightmap.grid.size
        # the walls stand at the map's edge: a ring of occupied cells wider than a finger's room,
        # starting wall_clearance inside the map, so that fingers that would land on a wall find
        # no space there at any jaw angle
        pad, inset = int(math.ceil(1.5 * self.finger_space / cell)), max(1, round(self.wall_clearance / cell))
        walled = np.pad(occ[inset:-inset, inset:-inset], pad + inset, constant_values=True)
        mask = None if target_mask is None else np.pad(target_mask, pad, constant_values=False)
        inner = (slice(pad, -pad), slice(pad, -pad))
        per_angle = [[a[inner] for a in self._score_rotated(walled, theta, cell, mask)] for theta in self.angles]
        fits, widths, lengths = (np.stack(x) for x in zip(*per_angle))
        # antipodal preference: the jaws should close across the object's narrowest slice
        shortest = np.where(lengths > 0, lengths, np.inf).min(axis=0)
        qs = fits * np.where(lengths > 0, (shortest / np.maximum(lengths, 1e-9)) ** 4, 0.0)
        qs *= _centrality(occ if target_mask is None else occ & ~target_mask, target_mask)
        best = qs.argmax(axis=0)
        pick = lambda a: np.take_along_axis(a, best[None], axis=0)[0].astype(np.float32)  # noqa: E731
        return GraspMaps(
            quality=pick(qs), angle=self.angles[best].astype(np.float32), width=pick(widths), grid=heightmap.grid
        )

    def _score_rotated(
        self, occ: np.ndarray, theta: float, cell: float, target_mask: np.ndarray | None
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        # Grid rows run along world x and columns along world y (a mirrored view of the xy plane),
        # so image columns are world yaw pi/2 and ndimage's rotation by (pi/2 - theta) puts a
        # closing axis of world yaw theta along them (checked against turned boxes in the tests).
        deg = math.degrees(math.pi / 2 - theta)
        rotate = lambda a: ndimage.rotate(a, deg, reshape=False, order=0, mode="constant", cval=0)  # noqa: E731
        rot = rotate(occ.astype(np.uint8)) > 0
        start, end, free_before, free_after = _runs(rot)
        length = (end - start + 1) * cell
        need = length + 2 * self.jaw_margin  # the opening to approach with
        space = self.finger_space / cell
        ok = rot & (need <= MAX_OPENING) & (free_before >= space) & (free_after >= space)
        if target_mask is not None:
            mask = rotate(ndimage.binary_dilation(target_mask, iterations=1).astype(np.uint8)) > 0
            rows = np.arange(rot.shape[0])[:, None]
            on_target = rotate(target_mask.astype(np.uint8)) > 0
            alone = mask[rows, start] & mask[rows, end]
            ok &= ~on_target | alone
        half_rows = max(1, int(round(self.finger_width / 2 / cell)))
        ok = ndimage.minimum_filter1d(ok.astype(np.uint8), 2 * half_rows + 1, axis=0) > 0  # fingers are wide
        cols = np.arange(rot.shape[1])[None, :]
        along = (cols - (start + end) / 2) / np.maximum((end - start + 1) / 2, 1)  # jaws centred on the slice
        q = np.where(ok, np.clip(1 - along**2, 0, 1), 0.0)

        def unrotate(a: np.ndarray) -> np.ndarray:
            return ndimage.rotate(a.astype(np.float32), -deg, reshape=False, order=0, mode="constant", cval=0)

        return unrotate(q), unrotate(np.where(ok, need, 0)), unrotate(np.where(ok, length, 0))
