"""Finding the target object in a heightmap by colour and shape, as the paper's perception does.

The target is described by its colour, its top-view area when fully visible and its height (a
:class:`TargetModel`); nothing is read from the simulator. Cells whose hue is close to the
target's (and which are saturated and bright enough) form connected regions; the largest region
of plausible size is the target. Its visibility is the visible area over the full top-view area,
so a partly covered target reports a fraction and a hidden one reports ``visible = False``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from pushgraspthrow.errors import ConfigError
from pushgraspthrow.perception.heightmap import Heightmap
from pushgraspthrow.sim.scenario import TARGET_RGBA, ObjectSpec


@dataclass(frozen=True)
class TargetModel:
    """What the target looks like: colour (0..1 RGB), tolerances, top-view area [m^2] and height [m]."""

    rgb: tuple[float, float, float] = TARGET_RGBA[:3]
    hue_tolerance: float = 0.05  #: fraction of the hue circle
    min_saturation: float = 0.45
    min_value: float = 0.12
    top_area: float = 0.05 * 0.05  #: a 5 cm cube seen from above
    min_fraction: float = 0.08  #: regions smaller than this fraction of top_area are noise
    height: float = 0.05  #: how tall it stands on the table (a hidden one lies under what stands higher)

    def __post_init__(self) -> None:
        if not all(0.0 <= c <= 1.0 for c in self.rgb):
            raise ConfigError(f"target rgb: expected 3 numbers in [0, 1], got {self.rgb}")
        if self.top_area <= 0:
            raise ConfigError(f"target top_area: expected a positive area in m^2, got {self.top_area}")
        if not self.height > 0:
            raise ConfigError(f"target height: expected a positive height in m, got {self.height}")

    @classmethod
    def for_object(cls, spec: ObjectSpec) -> TargetModel:
        """The description of a scenario's target object (its colour, top-view area and height):
        what a user tells the robot to look for, not where it is."""
        if spec.shape == "box":
            area = 4 * spec.size[0] * spec.size[1]
        else:  # cylinder or sphere: a disc from above
            area = math.pi * spec.size[0] ** 2
        return cls(rgb=tuple(spec.rgba[:3]), top_area=area, height=2 * spec.half_height)


@dataclass
class TargetDetection:
    """Where the target is, how much of it is visible, and its mask on the heightmap grid."""

    visible: bool
    visibility: float
    mask: np.ndarray
    position: np.ndarray | None  #: (x, y, z): mask centroid and the highest point on it [m]
    height: float = TargetModel.height  #: how tall the target stands, from its model [m]


def rgb_to_hsv(rgb: np.ndarray) -> np.ndarray:
    """Vectorised RGB (uint8 or 0..1 floats) to HSV in [0, 1]."""
    c = np.asarray(rgb, dtype=np.float32)
    if c.max(initial=0) > 1.0:
        c = c / 255.0
    mx, mn = c.max(-1), c.min(-1)
    delta = mx - mn
    safe = np.where(delta > 0, delta, 1.0)
    r, g, b = c[..., 0], c[..., 1], c[..., 2]
    hue = np.where(mx == r, ((g - b) / safe) % 6, np.where(mx == g, (b - r) / safe + 2, (r - g) / safe + 4)) / 6
    hue = np.where(delta > 0, hue, 0.0)
    sat = np.where(mx > 0, delta / np.where(mx > 0, mx, 1.0), 0.0)
    return np.stack([hue, sat, mx], -1)


def detect_target(heightmap: Heightmap, model: TargetModel = TargetModel()) -> TargetDetection:
    """Detect the target on a heightmap (see the module docstring)."""
    hsv = rgb_to_hsv(heightmap.color)
    target_hue = rgb_to_hsv(np.array(model.rgb))[0]
    dh = np.abs(hsv[..., 0] - target_hue)
    dh = np.minimum(dh, 1.0 - dh)
    candidate = (dh < model.hue_tolerance) & (hsv[..., 1] > model.min_saturation) & (hsv[..., 2] > model.min_value)
    candidate &= ~heightmap.filled  # filled-in cells were not seen
    labels, n = ndimage.label(candidate)
    cell_area = heightmap.grid.size**2
    empty = TargetDetection(
        visible=False, visibility=0.0, mask=np.zeros_like(candidate), position=None, height=model.height
    )
    if n == 0:
        return empty
    areas = ndimage.sum_labels(candidate, labels, index=np.arange(1, n + 1)) * cell_area
    plausible = np.flatnonzero((areas >= model.min_fraction * model.top_area) & (areas <= 2.0 * model.top_area))
    if len(plausible) == 0:
        return empty
    best = int(plausible[np.argmax(areas[plausible])]) + 1
    mask = labels == best
    cells = np.argwhere(mask)
    xy = heightmap.grid.to_world(cells.mean(axis=0))
    z = float(heightmap.height[mask].max())
    visibility = float(min(1.0, areas[best - 1] / model.top_area))
    return TargetDetection(
        visible=True, visibility=visibility, mask=mask, position=np.array([xy[0], xy[1], z]), height=model.height
    )
