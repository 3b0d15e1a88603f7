"""Pixel-wise grasp maps on a heightmap grid, and picking grasps from them.

A :class:`GraspMaps` holds, for every heightmap cell, the quality (0..1) of a top-down
parallel-jaw grasp centred there, the jaw angle that gives it (world yaw of the closing axis,
modulo pi) and the opening it needs. Grasp predictors (the analytic jaw-fit scorer, the grasp
network) all return this type, so the push policy and the pipeline can use either.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from pushgraspthrow.perception.heightmap import Grid, Heightmap
from pushgraspthrow.sim.cell import MAX_OPENING
from pushgraspthrow.sim.layout import rectangle_in_workspace
from pushgraspthrow.sim.primitives import PrimitiveConfig, grasp_height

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
    turn: float = 0.0  #: how far the jaws turned from the grasp map's angle at this cell [rad]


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


#: Target grasps are centred within this fraction of the target's equivalent radius of its centroid
#: (2.6 cm on a 6 x 10 cm sponge): wide enough for a pile target whose free part is off its middle,
#: narrow enough to keep grasps off cube edges (the choice's measurements: docs/results_history.md).
CORE_FRACTION = 0.6


def grasp_region(mask: np.ndarray, fraction: float = CORE_FRACTION) -> np.ndarray:
    """The cells of an object's mask where a grasp on it may be centred: within ``fraction`` of
    its equivalent radius of the centre of its top view (the paper grasps near the centre of
    mass; a grasp on an object's edge is how a boxed-in object gets picked in simulation, and is
    not what the push-or-grasp rule means)."""
    cells = np.argwhere(mask)
    if not len(cells):
        return mask.copy()
    centre = cells.mean(axis=0)
    radius = max(1.0, fraction * np.sqrt(len(cells) / np.pi))
    rows, cols = np.indices(mask.shape)
    return mask & ((rows - centre[0]) ** 2 + (cols - centre[1]) ** 2 <= radius**2)


#: Each finger (with its pad) of the 2F-140 seen from above: thickness along the closing axis
#: outward from the pad face, and width across it [m]; ``gripper_2f140.xml``.
FINGER_THICKNESS, FINGER_WIDTH = 0.028, 0.025
#: Cells higher than this above the table stop a descending finger [m]: the pads reach about
#: 2 cm below the TCP, which comes down to half the object's height.
FINGER_STOP_HEIGHT = 0.01
#: The gripper's palm (``gripper_2f140.xml``): half length along the closing axis, half width
#: across it, and its underside above the TCP [m]. Tall neighbours reach it.
PALM_HALF_LENGTH, PALM_HALF_WIDTH, PALM_ABOVE_TCP = 0.1, 0.035, 0.071
#: The closed jaws' fingertips are this far below the TCP (``PrimitiveConfig.tcp_min_z`` puts
#: them 2 mm above the table) [m].
FINGERTIP_BELOW_TCP = 0.022


def _jaw_frame(points: np.ndarray, x: np.ndarray, y: np.ndarray, angle: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Where world ``points`` lie from each grasp centre (n grasps, m points): signed distance along
    its closing axis, and unsigned distance across it."""
    axis = np.stack([np.cos(angle), np.sin(angle)], axis=-1)  # (n, 2)
    rel = points[None, :, :] - np.stack([x, y], axis=-1)[:, None, :]  # (n, m, 2)
    along = np.einsum("nmk,nk->nm", rel, axis)
    across = np.abs(rel[..., 0] * -axis[:, None, 1] + rel[..., 1] * axis[:, None, 0])
    return along, across


def palm_underside(top: float | np.ndarray) -> float | np.ndarray:
    """The height of the palm's underside [m] when the jaws grasp over a surface at height ``top``
    (scalars or arrays): ``PALM_ABOVE_TCP`` above the grasp's TCP height."""
    return grasp_height(top, PrimitiveConfig.grasp_depth) + PALM_ABOVE_TCP


def jaws_clear(
    heightmap: Heightmap,
    x: np.ndarray,
    y: np.ndarray,
    angle: np.ndarray,
    width: np.ndarray,
    margin: float = 0.002,
    target_mask: np.ndarray | None = None,
    squeeze: bool = False,
    others: np.ndarray | None = None,
) -> np.ndarray:
    """Whether the open jaws of each grasp (arrays of centres, closing angles and openings) come
    down on free table: no seen cell higher than ``FINGER_STOP_HEIGHT`` under either finger
    (grown by ``margin``), both fingers inside the walled workspace, and nothing under the palm
    higher than the palm's underside at the grasp height. A cell counts wherever any of it lies
    (it is ``heightmap.grid.size`` wide, not a point at its centre). With the target's mask, no
    other object between the pads may reach as far as the target on both sides (:func:`_spans_target`:
    the jaws would close on it as well, or instead), and with ``squeeze`` (an opening the rule
    chose, not the network) nothing else may lie between the target and a pad (:func:`_squeezed_in`).

    This is the geometric check a force-guarded descent makes physically: a finger that lands on
    a neighbour (or on a wall) ends the grasp as ``blocked``, however good the network rates it.
    ``others``: :func:`_other_objects` of this heightmap and mask, where the caller has it already.
    """
    x, y, angle, width = (np.atleast_1d(np.asarray(v, dtype=float)) for v in (x, y, angle, width))
    if not len(x):
        return np.zeros(0, bool)
    cells = _within_reach(heightmap, x, y, width, margin)
    occupied, height = heightmap.grid.to_world(cells), heightmap.height[tuple(cells.T)]
    signed, across = _jaw_frame(occupied, x, y, angle)
    along = np.abs(signed)
    inner = width[:, None] / 2
    grow = margin + heightmap.grid.size / 2
    under = (along >= inner - grow) & (along <= inner + FINGER_THICKNESS + grow) & (across <= FINGER_WIDTH / 2 + grow)
    rows, cols = heightmap.grid.clipped_cell(np.stack([x, y], axis=-1)).T
    palm = palm_underside(heightmap.height[rows, cols])  # over the surface the TCP goes down into
    under |= (
        (along <= PALM_HALF_LENGTH + grow)
        & (across <= PALM_HALF_WIDTH + grow)
        & (height[None, :] > palm[:, None] - margin)
    )
    spanned = np.zeros(len(x), bool)
    if target_mask is not None:
        on_target = target_mask[tuple(cells.T)]
        band = across <= FINGER_WIDTH / 2 + grow  # the cells a pad sweeps over as it closes
        if others is None:
            others = _other_objects(heightmap, target_mask)
        spanned = _spans_target(
            signed, band & (along < inner - grow), on_target, others[tuple(cells.T)], heightmap.grid.size
        )
        if squeeze:
            under |= band & _squeezed_in(signed, band, on_target, inner - grow, heightmap.grid.size)
    # the fingers' outer corners must stay inside the walls
    inside = rectangle_in_workspace(
        x, y, np.cos(angle), np.sin(angle), width / 2 + FINGER_THICKNESS + margin, FINGER_WIDTH / 2 + margin
    )
    return ~under.any(axis=1) & ~spanned & inside


def _within_reach(heightmap: Heightmap, x: np.ndarray, y: np.ndarray, width: np.ndarray, margin: float) -> np.ndarray:
    """The occupied cells (higher than ``FINGER_STOP_HEIGHT``) that the fingers, pads or palm of
    any of these grasps can reach: those in the box round the grasp centres grown by the largest
    reach; the others cannot change what :func:`jaws_clear` says."""
    grow = margin + heightmap.grid.size
    along = max(float(width.max(initial=0.0)) / 2 + FINGER_THICKNESS, PALM_HALF_LENGTH) + grow
    reach = math.hypot(along, max(FINGER_WIDTH / 2, PALM_HALF_WIDTH) + grow)
    lo = heightmap.grid.clipped_cell(np.array([x.min(initial=np.inf) - reach, y.min(initial=np.inf) - reach]))
    hi = heightmap.grid.clipped_cell(np.array([x.max(initial=-np.inf) + reach, y.max(initial=-np.inf) + reach]))
    window = heightmap.height[lo[0] : hi[0] + 1, lo[1] : hi[1] + 1] > FINGER_STOP_HEIGHT
    return np.argwhere(window) + lo


def _other_objects(heightmap: Heightmap, target_mask: np.ndarray) -> np.ndarray:
    """Labels (1, 2, ...; 0 elsewhere) of the seen objects besides the target: connected cells
    higher than ``FINGER_STOP_HEIGHT``, leaving out a cell's ring round the target (its own
    edges, which the mask misses, would join its neighbours into one)."""
    others = (heightmap.height > FINGER_STOP_HEIGHT) & ~ndimage.binary_dilation(target_mask)
    return ndimage.label(others)[0]


def _spans_target(
    signed: np.ndarray, between: np.ndarray, on_target: np.ndarray, label: np.ndarray, cell: float
) -> np.ndarray:
    """(n grasps,): whether some other object (``label``, per occupied cell) reaches, among the
    cells ``between`` the pads and in their band, as far along the closing axis as the target's
    cells there on both sides, to within a cell: side by side with the target (a turned target
    beside a neighbour), the closing jaws grip the wider of the two, or both, and may lift it
    instead (``other_object``). (``signed``, ``between``: (n, m), :func:`_jaw_frame`.)"""
    on = between & on_target[None, :]
    low = np.where(on, signed, np.inf).min(axis=1, keepdims=True)
    high = np.where(on, signed, -np.inf).max(axis=1, keepdims=True)
    grasp, cells = np.nonzero(between & (label > 0)[None, :])
    other_low = np.full((len(signed), label.max(initial=0) + 1), np.inf)
    other_high = np.full_like(other_low, -np.inf)
    np.minimum.at(other_low, (grasp, label[cells]), signed[grasp, cells])
    np.maximum.at(other_high, (grasp, label[cells]), signed[grasp, cells])
    return ((other_low <= low + cell) & (other_high >= high - cell)).any(axis=1)


def _squeezed_in(
    signed: np.ndarray, band: np.ndarray, on_target: np.ndarray, pad: np.ndarray, cell: float
) -> np.ndarray:
    """(n grasps, m cells): which occupied cells (``signed``: their distance along each grasp's
    closing axis, :func:`_jaw_frame`; ``band``: whether they lie across it within the pads' width;
    ``on_target``: the target's) lie between the target and a pad (``pad`` from the grasp centre),
    a cell or more past the target's furthest cell in the pads' band on that side: the rigid pad
    first meets them, and squeezes them in with the target or closes on them instead. (The reach
    is the band's: a turned target's corner outside it does not shield a neighbour beside its
    flank.) Cells within the target's reach but off its mask are left alone (its own edges, which
    the mask misses)."""
    squeezed = np.zeros(signed.shape, bool)
    for side in (signed, -signed):
        reach = np.where(on_target[None, :] & band, side, -np.inf).max(axis=1, keepdims=True, initial=-np.inf)
        squeezed |= (side > reach + cell) & (side < pad)
    return squeezed & ~on_target[None, :]


#: A snug grasp opens this much wider than the target's top view on either side [m].
SNUG_CLEARANCE = 0.012


def snug_opening(target_xy: np.ndarray, x: np.ndarray, y: np.ndarray, angle: np.ndarray) -> np.ndarray:
    """The narrowest opening, per grasp (arrays of centres and closing angles), whose fingers
    still come down outside the target's top view (``target_xy``, its cells' world (x, y)),
    with ``SNUG_CLEARANCE`` to spare on either side."""
    along, _ = _jaw_frame(target_xy, x, y, np.asarray(angle, dtype=float))
    return 2 * (np.abs(along).max(axis=1) + SNUG_CLEARANCE)


#: Where a cell's own jaw angle lands a finger on a neighbour even with the snug opening, the
#: jaws may turn to one of the target's squeeze angles, searched in steps of this.
TURN_STEP = math.pi / 16


def target_grasp(
    maps: GraspMaps, target_mask: np.ndarray, heightmap: Heightmap | None = None, core_fraction: float = CORE_FRACTION
) -> Grasp | None:
    """The best grasp centred in the target's grasp region (:func:`grasp_region` with
    ``core_fraction``), or None (target not visible).

    With ``heightmap``, only grasps whose jaws come down on free table count
    (:func:`jaws_clear`), so the grasp-or-push decision does not send the fingers onto a
    neighbour that the network's receptive field under-weighs. Where the network's opening
    would land a finger on a neighbour or a wall, the grasp opens just wide enough for the
    target (:func:`snug_opening`) if that comes down clear: the network opens generously,
    and a target beside a wall is graspable with the jaws closing along the wall. Where the
    network's angle is blocked even so, the snug jaws turn to the narrowest of the target's
    squeeze angles (:func:`_squeeze_angles`; on a box, across a pair of faces) that comes down
    clear: in a pile the free sides of a target are often not the ones the network closes on.
    No opening, the network's included, may close on another object lying side by side with the
    target between the pads (``jaws_clear(..., target_mask=...)``): the jaws would grip it too, or
    instead. A snug or turned opening must also leave nothing else between the target and either
    pad (``squeeze=True``): centred off the target's middle, it may take in a neighbour on its near
    side. A cell keeps the network's quality however its jaws turn
    (``Grasp.turn`` says how far), and the best-rated cell with clear jaws is the grasp."""
    region = grasp_region(target_mask, core_fraction)
    if not region.any():
        return None
    if heightmap is None:
        return maps.best(region)
    clear = _clear_grasps(maps, target_mask, heightmap, region)
    if not clear.ok.any():
        return None
    return clear.grasp(int(np.argmax(np.where(clear.ok, clear.quality, -1.0))))


@dataclass
class _ClearGrasps:
    """The grasps of a target's grasp region, one per cell, with the openings and angles
    :func:`target_grasp` gave them; ``ok``: their jaws come down clear; ``fitted``: the opening
    (and perhaps the angle) is the rule's, not the network's; ``others``: :func:`_other_objects`
    of the heightmap they were checked on."""

    x: np.ndarray
    y: np.ndarray
    angle: np.ndarray
    width: np.ndarray
    quality: np.ndarray
    turn: np.ndarray
    ok: np.ndarray
    fitted: np.ndarray
    others: np.ndarray

    def grasp(self, k: int) -> Grasp | None:
        if self.quality[k] <= 0:
            return None
        values = (self.x, self.y, self.angle, self.width, self.quality, self.turn)
        return Grasp(*(float(v[k]) for v in values))


def _clear_grasps(maps: GraspMaps, target_mask: np.ndarray, heightmap: Heightmap, region: np.ndarray) -> _ClearGrasps:
    """The jaw-checked grasps of the ``region`` cells (:func:`target_grasp` says how)."""
    cells = np.argwhere(region)
    x, y = maps.grid.to_world(cells).T
    rows, cols = cells.T
    quality = maps.quality[rows, cols]
    angle, width = maps.angle[rows, cols].astype(float), maps.width[rows, cols].astype(float)
    target_xy = maps.grid.to_world(np.argwhere(target_mask))
    others = _other_objects(heightmap, target_mask)
    ok = jaws_clear(heightmap, x, y, angle, width, target_mask=target_mask, others=others)
    fitted = np.zeros(len(cells), bool)
    todo = _rated_above_clear(ok, quality)  # the network's angle, opened snug
    snug, clear = _snug_and_clear(heightmap, target_mask, target_xy, x[todo], y[todo], angle[todo], width[todo], others)
    width[todo[clear]], ok[todo[clear]], fitted[todo[clear]] = snug[clear], True, True
    turn = np.zeros(len(cells))
    for squeeze in _squeeze_angles(target_xy):  # the jaws turned to a squeeze angle, narrowest first
        todo = _rated_above_clear(ok, quality)
        squeezed = np.full(len(todo), squeeze)
        snug, clear = _snug_and_clear(
            heightmap, target_mask, target_xy, x[todo], y[todo], squeezed, MAX_OPENING, others
        )
        idx = todo[clear]
        turn[idx] = (squeeze - angle[idx] + math.pi / 2) % math.pi - math.pi / 2
        angle[idx], width[idx], ok[idx], fitted[idx] = squeeze, snug[clear], True, True
    return _ClearGrasps(x, y, angle, width, quality, turn, ok, fitted, others)


#: The arm's pose errors a robust grasp is rated under, in units of their std (x, y, yaw): one
#: fixed set of draws, so the pick is deterministic.
POSE_ERROR_DRAWS = np.random.default_rng(0).standard_normal((16, 3))
#: A robust grasp is picked among this many best-rated clear grasps (the rest rarely win, and
#: each costs a jaw check per draw).
ROBUST_CANDIDATES = 32


def robust_target_grasp(
    maps: GraspMaps,
    target_mask: np.ndarray,
    heightmap: Heightmap,
    position_std: float,
    angle_std: float,
    core_fraction: float = CORE_FRACTION,
    min_quality: float = 0.0,
) -> Grasp | None:
    """The grasp most likely to succeed when the arm lands off the pose it is asked for (errors
    of ``position_std`` [m] per axis and ``angle_std`` [rad] about the vertical): among the
    clear grasps of :func:`target_grasp`, the one whose quality times the share of
    ``POSE_ERROR_DRAWS`` under which its jaws still come down clear is highest (the robust
    grasp quality of Dex-Net 1.0, Mahler et al. 2016, over the jaw check), rated above
    ``min_quality``. None where there is none."""
    region = grasp_region(target_mask, core_fraction)
    if not region.any():
        return None
    clear = _clear_grasps(maps, target_mask, heightmap, region)
    ranked = np.flatnonzero(clear.ok & (clear.quality > max(min_quality, 0.0)))
    ranked = ranked[np.argsort(-clear.quality[ranked], kind="stable")][:ROBUST_CANDIDATES]
    if not len(ranked):
        return None
    held = np.zeros(len(ranked))
    # the rule's openings keep their check on what lies beside the target
    groups = [(squeeze, clear.fitted[ranked] == squeeze) for squeeze in (False, True)]
    for dx, dy, dyaw in POSE_ERROR_DRAWS * np.array([position_std, position_std, angle_std]):
        for squeeze, picked in groups:
            k = ranked[picked]
            held[picked] += jaws_clear(
                heightmap,
                clear.x[k] + dx,
                clear.y[k] + dy,
                clear.angle[k] + dyaw,
                clear.width[k],
                target_mask=target_mask,
                squeeze=squeeze,
                others=clear.others,
            )
    robust = clear.quality[ranked] * held / len(POSE_ERROR_DRAWS)
    return clear.grasp(int(ranked[np.argmax(robust)]))


def _rated_above_clear(ok: np.ndarray, quality: np.ndarray) -> np.ndarray:
    """Indices of the cells not yet clear that are rated above the best clear one: only they
    can change which grasp is best."""
    return np.flatnonzero(~ok & (quality > quality[ok].max(initial=0.0)))


def _squeeze_angles(target_xy: np.ndarray) -> np.ndarray:
    """The closing angles (multiples of :data:`TURN_STEP`) at which the target's top view
    (its cells' world (x, y)) is narrowest locally, narrowest first: parallel jaws squeeze a
    part into such an angle (Goldberg 1993), on a box across its faces, never its diagonal."""
    angles = TURN_STEP * np.arange(round(math.pi / TURN_STEP))
    along = np.cos(angles)[:, None] * target_xy[None, :, 0] + np.sin(angles)[:, None] * target_xy[None, :, 1]
    width = along.max(axis=1) - along.min(axis=1)
    local = (width <= np.roll(width, 1) + 1e-9) & (width <= np.roll(width, -1) + 1e-9)
    return angles[local][np.argsort(width[local], kind="stable")]


def _snug_and_clear(
    heightmap: Heightmap,
    target_mask: np.ndarray,
    target_xy: np.ndarray,
    x: np.ndarray,
    y: np.ndarray,
    angle: np.ndarray,
    limit: float | np.ndarray,
    others: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """The snug opening of each grasp, and whether it is narrower than ``limit`` with jaws clear
    and nothing else between the target and a pad: an opening this rule chose (unlike the
    network's) may take in what lies beside the target, on the near side of an off-middle cell."""
    # cells are centres: the target reaches half a cell further on either side
    snug = snug_opening(target_xy, x, y, angle) + heightmap.grid.size  # target_xy: the mask's cells, world (x, y)
    clear = snug < limit
    clear[clear] = jaws_clear(
        heightmap, x[clear], y[clear], angle[clear], snug[clear], target_mask=target_mask, squeeze=True, others=others
    )
    return snug, clear


def target_quality(maps: GraspMaps, target_mask: np.ndarray, heightmap: Heightmap | None = None) -> float:
    """The target's grasp quality: that of :func:`target_grasp` (0 when there is none)."""
    grasp = target_grasp(maps, target_mask, heightmap)
    return 0.0 if grasp is None else grasp.quality
