"""Pixel-wise grasp maps on a heightmap grid, and picking grasps from them.

A :class:`GraspMaps` holds, for every heightmap cell, the quality (0..1) of a top-down
parallel-jaw grasp centred there, the jaw angle that gives it (world yaw of the closing axis,
modulo pi) and the opening it needs. Grasp predictors (the analytic jaw-fit scorer, the grasp
network) all return this type, so the push policy and the pipeline can use either.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pushgraspthrow.perception.heightmap import Grid

#: The push policy's state is a 50 x 50 grasp-quality map (the paper's MDP).
POLICY_MAP_SIZE = 50


@dataclass
class Grasp:
    """A top-down grasp in world coordinates, ready for :meth:`Primitives.grasp`."""

    x: float
    y: float
    angle: float  #: world yaw of the jaws' closing axis [rad]
    width: float  #: opening to approach with [m]
    quality: float


@dataclass
class GraspMaps:
    """Quality, angle and width per heightmap cell (all (H, W) float32)."""

    quality: np.ndarray
    angle: np.ndarray
    width: np.ndarray
    grid: Grid

    def best(self, mask: np.ndarray | None = None) -> Grasp | None:
        """The highest-quality grasp (restricted to ``mask`` cells if given), or None if none."""
        q = self.quality if mask is None else np.where(mask, self.quality, -1.0)
        r, c = np.unravel_index(int(np.argmax(q)), q.shape)
        if q[r, c] <= 0:
            return None
        x, y = self.grid.to_world(np.array([r, c]))
        return Grasp(float(x), float(y), float(self.angle[r, c]), float(self.width[r, c]), float(q[r, c]))

    def policy_map(self, size: int = POLICY_MAP_SIZE) -> np.ndarray:
        """The quality map max-pooled to ``size`` x ``size`` (the push policy's input)."""
        return max_pool(self.quality, size)


def max_pool(image: np.ndarray, size: int = POLICY_MAP_SIZE) -> np.ndarray:
    """An (H, W) map max-pooled to ``size`` x ``size`` (H and W multiples of ``size``)."""
    h, w = image.shape
    if h % size or w % size:
        raise ValueError(f"the {h}x{w} grid does not pool evenly to {size}x{size}")
    return image.reshape(size, h // size, size, w // size).max(axis=(1, 3))


#: Target grasps are centred within this fraction of the target's equivalent radius of its centroid.
CORE_FRACTION = 0.35


def grasp_region(mask: np.ndarray) -> np.ndarray:
    """The cells of an object's mask where a grasp on it may be centred: near the centre of its
    top view (the paper grasps near the centre of mass; a grasp on an object's edge is how a
    boxed-in object gets picked in simulation, and is not what the push-or-grasp rule means)."""
    cells = np.argwhere(mask)
    if not len(cells):
        return mask.copy()
    centre = cells.mean(axis=0)
    radius = max(1.0, CORE_FRACTION * np.sqrt(len(cells) / np.pi))
    rows, cols = np.indices(mask.shape)
    return mask & ((rows - centre[0]) ** 2 + (cols - centre[1]) ** 2 <= radius**2)


def target_quality(maps: GraspMaps, target_mask: np.ndarray) -> float:
    """The target's grasp quality: the best quality over its grasp region (0 when it is not visible)."""
    region = grasp_region(target_mask)
    return float(maps.quality[region].max()) if region.any() else 0.0
