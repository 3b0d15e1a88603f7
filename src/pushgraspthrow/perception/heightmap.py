"""RGB-D to a top-down orthographic heightmap and colour map of the workspace.

Input is only what a real camera gives: colour, z-depth in metres (0 or NaN where there is no
return), pinhole intrinsics and the camera's pose. Each valid pixel is back-projected to the
world, and each heightmap cell keeps the highest point that falls into it (with its colour).
Cells that no point reached (depth holes, occlusion shadows) are filled from their highest
valid neighbour, and reported in ``Heightmap.filled``.

Before that, the cloud is levelled to the table it sees (:func:`level_to_table`): the table plane is
fitted and the cloud turned about the camera's centre until the plane lies level at the table's height.
A hand-eye calibration's tilt error moves every point seen 0.75 m below the camera by 1.3 cm per degree,
which the table itself measures. What the table cannot show, a shift along it and a turn about the
vertical, the workspace's walls do (:func:`register_to_walls`): the outer edges of their tops, which
nothing inside the walls can hide, are found and the cloud moved until they lie where the layout has
them. A calibrated camera's cloud is left exactly as it is by both.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import ndimage
from scipy.spatial.transform import Rotation

from pushgraspthrow.errors import ConfigError
from pushgraspthrow.perception.camera import CameraIntrinsics, RayCastCamera, RGBDFrame
from pushgraspthrow.sim.layout import TABLE_Z, WALL_HEIGHT, WALL_THICKNESS, WORKSPACE, WORKSPACE_CENTRE


@dataclass(frozen=True)
class Grid:
    """A top-down grid over the table: ``bounds`` (x_min, x_max, y_min, y_max) [m], cell size [m].

    Row index grows with x, column index with y: ``cell = ((x - x_min) / size, (y - y_min) / size)``.
    """

    bounds: tuple[float, float, float, float] = WORKSPACE
    size: float = 0.004

    @property
    def shape(self) -> tuple[int, int]:
        x0, x1, y0, y1 = self.bounds
        return int(round((x1 - x0) / self.size)), int(round((y1 - y0) / self.size))

    def to_cell(self, xy: np.ndarray) -> np.ndarray:
        """Integer (row, col) of world (x, y) points, shape (..., 2)."""
        x0, _, y0, _ = self.bounds
        return np.floor((np.asarray(xy)[..., :2] - (x0, y0)) / self.size).astype(int)

    def clipped_cell(self, xy: np.ndarray) -> np.ndarray:
        """:meth:`to_cell`, clipped to the grid (points off it get the nearest edge cell)."""
        return np.clip(self.to_cell(xy), 0, np.array(self.shape) - 1)

    def to_world(self, cells: np.ndarray) -> np.ndarray:
        """World (x, y) of cell centres, shape (..., 2)."""
        x0, _, y0, _ = self.bounds
        return (np.asarray(cells, dtype=float) + 0.5) * self.size + (x0, y0)


@dataclass
class Heightmap:
    """Heights above the table [m] (H, W), colours (H, W, 3) uint8, and which cells were filled in."""

    height: np.ndarray
    color: np.ndarray
    filled: np.ndarray
    grid: Grid


def validate_frame(frame: RGBDFrame) -> None:
    """Raise ConfigError when images, intrinsics and extrinsics do not fit together."""
    k: CameraIntrinsics = frame.intrinsics
    depth, rgb = np.asarray(frame.depth), np.asarray(frame.rgb)
    if depth.ndim != 2 or not np.issubdtype(depth.dtype, np.floating):
        raise ConfigError(f"depth: expected a 2-D float array in metres, got shape {depth.shape} dtype {depth.dtype}")
    if rgb.shape != depth.shape + (3,) or rgb.dtype != np.uint8:
        raise ConfigError(
            f"rgb: expected uint8 of shape {depth.shape + (3,)} to match depth, got {rgb.shape} {rgb.dtype}"
        )
    if (k.height, k.width) != depth.shape:
        raise ConfigError(
            f"intrinsics are for {k.width}x{k.height} images, but depth is {depth.shape[1]}x{depth.shape[0]}"
        )
    if not (k.fx > 0 and k.fy > 0 and np.isfinite([k.fx, k.fy, k.cx, k.cy]).all()):
        raise ConfigError(f"intrinsics: expected positive finite focal lengths, got fx={k.fx}, fy={k.fy}")
    pose = np.asarray(frame.world_from_camera)
    if pose.shape != (4, 4) or not np.isfinite(pose).all():
        raise ConfigError(f"world_from_camera: expected a finite 4x4 transform, got shape {pose.shape}")
    rot = pose[:3, :3]
    if not np.allclose(rot @ rot.T, np.eye(3), atol=1e-4):
        raise ConfigError("world_from_camera: the rotation part is not orthonormal")


class HeightmapBuilder:
    """Projects RGB-D frames of one camera onto a :class:`Grid` (precomputes the pixel rays)."""

    def __init__(
        self, intrinsics: CameraIntrinsics, grid: Grid = Grid(), level: bool = True, register: bool = True
    ) -> None:
        self.grid, self.k, self.level, self.register = grid, intrinsics, level, register
        u, v = np.meshgrid(np.arange(intrinsics.width) + 0.5, np.arange(intrinsics.height) + 0.5)
        self._rays = np.stack([(u - intrinsics.cx) / intrinsics.fx, (v - intrinsics.cy) / intrinsics.fy], -1).reshape(
            -1, 2
        )
        self._roi_key: bytes | None = None
        self._roi_index, self._roi_dirs = np.zeros(0, np.int64), np.zeros((0, 3))

    def _roi(self, pose: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Pixels that can see the grid (between the table and 0.25 m above it; with ``register``, the
        walls around it too) and their world ray directions scaled to unit z-depth, cached per camera pose."""
        key = pose.tobytes()
        if self._roi_key != key:
            x0, x1, y0, y1 = self.grid.bounds
            if self.register:
                reach = WALL_THICKNESS + WALL_SEARCH + 0.005
                x0, x1, y0, y1 = x0 - reach, x1 + reach, y0 - reach, y1 + reach
            corners = np.array([[x, y, z] for x in (x0, x1) for y in (y0, y1) for z in (TABLE_Z, TABLE_Z + 0.25)])
            cam = (corners - pose[:3, 3]) @ pose[:3, :3]
            k = self.k
            u, v = cam[:, 0] / cam[:, 2] * k.fx + k.cx, cam[:, 1] / cam[:, 2] * k.fy + k.cy
            us, vs = self._rays[:, 0] * k.fx + k.cx, self._rays[:, 1] * k.fy + k.cy
            mask = (us >= u.min() - 1) & (us <= u.max() + 1) & (vs >= v.min() - 1) & (vs <= v.max() + 1)
            rays = self._rays[mask]
            rot = pose[:3, :3]
            self._roi_index = np.flatnonzero(mask)
            self._roi_dirs = rays[:, :1] * rot[:, 0] + rays[:, 1:2] * rot[:, 1] + rot[:, 2]
            self._roi_key = key
        return self._roi_index, self._roi_dirs

    def pixels(self, world_from_camera: np.ndarray) -> np.ndarray:
        """Flat indices of the pixels that can see the grid from this camera pose: all that
        :meth:`build` reads (``RayCastCamera.render(data, pixels=...)`` casts only these)."""
        return self._roi(np.asarray(world_from_camera, dtype=np.float64))[0]

    def build(self, frame: RGBDFrame) -> Heightmap:
        """The heightmap of one frame (see the module docstring)."""
        validate_frame(frame)
        if frame.intrinsics != self.k:
            raise ConfigError("frame intrinsics differ from the builder's; make a HeightmapBuilder for this camera")
        pose = np.asarray(frame.world_from_camera, dtype=np.float64)
        index, dirs = self._roi(pose)
        z = np.asarray(frame.depth, dtype=np.float64).reshape(-1)[index]
        valid = np.isfinite(z) & (z > 0)
        if not valid.all():  # lost returns (a real camera's; the simulated one has none)
            index, dirs, z = index[valid], dirs[valid], z[valid]
        world = dirs * z[:, None] + pose[:3, 3]
        if self.level:
            world = level_to_table(world, pose[:3, 3])
        if self.register:
            world = register_to_walls(world)
        h, w = self.grid.shape
        x0, _, y0, _ = self.grid.bounds
        rows = np.floor((world[:, 0] - x0) / self.grid.size).astype(np.int64)
        cols = np.floor((world[:, 1] - y0) / self.grid.size).astype(np.int64)
        inside = (rows >= 0) & (rows < h) & (cols >= 0) & (cols < w)
        heights = world[:, 2] - TABLE_Z
        if not inside.all():  # the ROI also sees around the grid (the walls, for the registration)
            rows, cols, heights, index = rows[inside], cols[inside], heights[inside], index[inside]
        flat = rows * w + cols
        # keep the highest point per cell, and the colour of that point (gathered for those points only)
        height = np.full(h * w, -np.inf)
        np.maximum.at(height, flat, heights)
        top = heights >= height[flat]
        color = np.zeros((h * w, 3), dtype=np.uint8)
        color[flat[top]] = frame.rgb.reshape(-1, 3)[index[top]]
        height[np.isneginf(height)] = np.nan
        height, color = height.reshape(h, w), color.reshape(h, w, 3)
        holes = np.isnan(height)
        if holes.any():
            height, color = _fill(height, color, holes)
        return Heightmap(height=np.maximum(height, 0.0).astype(np.float32), color=color, filled=holes, grid=self.grid)


#: The cloud is levelled only past these (a calibrated camera's table is level to within far less).
LEVEL_MIN_TILT = math.radians(0.05)
LEVEL_MIN_OFFSET = 0.001  # [m]
TABLE_BAND = 0.02  #: first fit: the points this close to the table's height [m] (objects stand higher)
TABLE_INLIER = 0.004  #: second fit: the points this close to the first plane [m]


def level_to_table(world: np.ndarray, eye: np.ndarray) -> np.ndarray:
    """``world`` (N, 3) points turned about ``eye`` (the camera's believed centre) so that the table
    plane they show is level at ``TABLE_Z``; unchanged where it already is, or too little table shows."""
    fit = _table_plane(world)
    if fit is None:
        return world
    (a, b, c), table = fit  # z = a x + b y + c, and the points on it
    normal = np.array([-a, -b, 1.0]) / math.sqrt(a * a + b * b + 1.0)
    offset = TABLE_Z - (a * eye[0] + b * eye[1] + c)  # the plane's height under the camera, off by this
    if math.acos(min(normal[2], 1.0)) < LEVEL_MIN_TILT and abs(offset) < LEVEL_MIN_OFFSET:
        return world
    level, _ = Rotation.align_vectors([[0.0, 0.0, 1.0]], [normal])
    turned = level.apply(world - eye) + eye
    turned[:, 2] += TABLE_Z - np.median(turned[table, 2])
    return turned


def _table_plane(world: np.ndarray) -> tuple[tuple[float, float, float], np.ndarray] | None:
    """(a, b, c) of the table plane z = a x + b y + c and the indices of the points on it, fitted twice
    (the second time to the first fit's inliers); None where fewer than 500 points lie near the table."""
    on = np.flatnonzero(np.abs(world[:, 2] - TABLE_Z) < TABLE_BAND)
    for _ in range(2):
        if len(on) < 500:
            return None
        x, y, z = world[on, 0], world[on, 1], world[on, 2]
        coef = _plane_fit(x, y, z)
        on = on[np.abs(coef[0] * x + coef[1] * y + coef[2] - z) < TABLE_INLIER]
    return (float(coef[0]), float(coef[1]), float(coef[2])), on


#: The walls register the cloud only past these (a calibrated camera's walls lie where the layout has them,
#: and what less leaves moves a point 0.2 m from the centre under a millimetre).
REGISTER_MIN_SHIFT = 0.002  # [m]
REGISTER_MIN_TURN = math.radians(0.25)
WALL_TOP_BAND = 0.006  #: the points this close to the walls' top height are the walls' tops [m]
WALL_SEARCH = 0.02  #: an outer edge is looked for this far either side of the layout's [m]
EDGE_BIN = 0.01  #: along each wall, its outer edge is found once per this much [m]
MIN_EDGE_BINS = 10  #: a wall with fewer bins that show its edge registers nothing
EDGE_INLIER = 0.002  #: second line fit: the bins this close to the first [m]
#: Each wall: (axis across it, the outward sign along that axis, the layout's outer edge, axis along it).
_WALLS = (
    (0, -1, WORKSPACE[0] - WALL_THICKNESS, 1),
    (0, +1, WORKSPACE[1] + WALL_THICKNESS, 1),
    (1, -1, WORKSPACE[2] - WALL_THICKNESS, 0),
    (1, +1, WORKSPACE[3] + WALL_THICKNESS, 0),
)


def register_to_walls(world: np.ndarray) -> np.ndarray:
    """``world`` (N, 3) levelled points turned about the workspace's centre and shifted along the table
    so that the outer edges of the wall tops they show lie where the layout has them; unchanged where
    they already do, or where a wall shows too little of its edge."""
    fit = _wall_error(world)
    if fit is None:
        return world
    dx, dy, turn = fit
    if math.hypot(dx, dy) < REGISTER_MIN_SHIFT and abs(turn) < REGISTER_MIN_TURN:
        return world
    # the points are true = R(-turn) (seen - centre - shift) + centre
    x, y = world[:, 0] - WORKSPACE_CENTRE[0] - dx, world[:, 1] - WORKSPACE_CENTRE[1] - dy
    cos, sin = math.cos(turn), math.sin(turn)
    out = world.copy()
    out[:, 0] = cos * x + sin * y + WORKSPACE_CENTRE[0]
    out[:, 1] = -sin * x + cos * y + WORKSPACE_CENTRE[1]
    return out


def _wall_error(world: np.ndarray) -> tuple[float, float, float] | None:
    """The cloud's shift (x, y) [m] and turn [rad] about the workspace's centre, as the four walls' outer
    edges show them; None where a wall shows too little. Each edge is the outermost wall-top point per
    ``EDGE_BIN`` (it lies up to a pixel's footprint inside the true edge, alike on opposite walls, so the
    shifts, taken as the mean over opposite walls, do not carry it)."""
    top = world[np.abs(world[:, 2] - (TABLE_Z + WALL_HEIGHT)) < WALL_TOP_BAND]
    lines = []
    for across, sign, edge, along in _WALLS:
        u = (top[:, across] - edge) * sign  # outward, from the layout's outer edge
        lo, hi = (WORKSPACE[0], WORKSPACE[1]) if along == 0 else (WORKSPACE[2], WORKSPACE[3])
        lo, hi = lo + WALL_SEARCH + 0.01, hi - WALL_SEARCH - 0.01  # clear of the walls across this one's ends
        keep = (u > -WALL_SEARCH - WALL_THICKNESS) & (u < WALL_SEARCH) & (top[:, along] > lo) & (top[:, along] < hi)
        v, u = top[keep, along] - WORKSPACE_CENTRE[along], u[keep]
        bins = np.floor((v - (lo - WORKSPACE_CENTRE[along])) / EDGE_BIN).astype(np.int64)
        outer = np.full(int(math.ceil((hi - lo) / EDGE_BIN)) + 1, -np.inf)
        np.maximum.at(outer, bins, u)
        seen = np.isfinite(outer)
        if seen.sum() < MIN_EDGE_BINS:
            return None
        centres = lo - WORKSPACE_CENTRE[along] + (np.flatnonzero(seen) + 0.5) * EDGE_BIN
        line = _robust_line(centres, outer[seen])
        if line is None:
            return None
        lines.append(line)
    (a_back, s_back), (a_front, s_front), (a_right, s_right), (a_left, s_left) = lines
    dx, dy = (a_front - a_back) / 2, (a_left - a_right) / 2
    # a turn tilts each edge line its own way; the median of four leaves out a wall something lies on
    turn = float(np.median([s_back, -s_front, -s_right, s_left]))
    return dx, dy, turn


def _robust_line(v: np.ndarray, u: np.ndarray) -> tuple[float, float] | None:
    """(offset at v = 0, slope) of u = a + b v: the Theil-Sen line (the median of the pairwise slopes, then
    of the offsets; what lies on a wall's top shows as outlying bins), refitted by least squares to the bins
    within ``EDGE_INLIER`` of it; None where fewer than ``MIN_EDGE_BINS`` are."""
    i, j = np.triu_indices(len(v), 1)
    b = float(np.median((u[j] - u[i]) / (v[j] - v[i])))
    a = float(np.median(u - b * v))
    keep = np.abs(a + b * v - u) < EDGE_INLIER
    if keep.sum() < MIN_EDGE_BINS:
        return None
    b, a = np.polyfit(v[keep], u[keep], 1)
    return float(a), float(b)


def _plane_fit(x: np.ndarray, y: np.ndarray, z: np.ndarray) -> np.ndarray:
    """Least-squares (a, b, c) of z = a x + b y + c by the normal equations about the points' mean
    (a 2 x 2 solve: the same plane as ``np.linalg.lstsq``, several times faster on 30k points)."""
    mx, my, mz = x.mean(), y.mean(), z.mean()
    dx, dy, dz = x - mx, y - my, z - mz
    sxx, sxy, syy = dx @ dx, dx @ dy, dy @ dy
    a, b = np.linalg.lstsq(np.array([[sxx, sxy], [sxy, syy]]), np.array([dx @ dz, dy @ dz]), rcond=None)[0]
    return np.array([a, b, mz - a * mx - b * my])


def _fill(height: np.ndarray, color: np.ndarray, holes: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Fill holes with the nearest valid cell's height and colour (table height if none)."""
    if holes.all():
        return np.zeros_like(height), color
    idx = ndimage.distance_transform_edt(holes, return_distances=False, return_indices=True)
    return height[tuple(idx)], color[tuple(idx)]


def topdown_heightmap(model, data, camera: str = "topdown") -> Heightmap:
    """One look through a simulated camera: ray-cast RGB-D of the current state, then its heightmap.
    (Builds the camera each call; for repeated looks keep a camera and a HeightmapBuilder.)"""
    cam = RayCastCamera(model, camera)
    return HeightmapBuilder(cam.intrinsics).build(cam.render(data))
