"""A hand-written singulation rule that works from perception only (heightmap + target mask).

A jaw axis through the target is blocked by what stands in a finger's room on either side, or
under the palm (what stands higher than the palm's underside at the grasp, a tall neighbour).
A target whose top is free (fully seen) is first dragged out: the closed jaws press on its top and
pull it along by friction, the one move besides the straight push. The rule predicts, rigidly on
the heightmap, the scene each drag leaves: the target moved, into free table or through a
neighbour that it carries ahead (it leaves its side neighbours behind). It makes the first drag
(free ones before carrying ones, then the shortest) whose predicted scene perception rates
graspable (``View.graspable``: the grasp network and the jaws' check on the predicted heightmap),
or, without that rating, only where every jaw axis is blocked, one after which some jaw axis is free.
Otherwise, for each jaw axis through the target the rule measures what blocks it (axes that a
wall blocks are left out: no push frees them). Along the least blocked axis whose blocker can be
moved, it pushes the blocking neighbour sideways, out of the jaws' corridor (or the palm's way),
further off the axis first, from where the closed jaws come down on free table; the push must
hit the blocker solidly, leave it room to move and pass the target by. A target that no push
can free and that stands within a finger's room of a wall is dragged off the wall: what stands
in its way is pushed aside first, or, where no push reaches that either, dragged ahead (where
the jaws come down on it). Failing those, a blocker is dragged off the axis by its top, out of the
jaws' corridor (in a dense pile no free table may be left beside it to push it from). With none
of these it pushes the target itself along the freest
direction, stopping before the target comes within a finger's room of a wall (or, where no such
push exists, before it reaches the wall: pushed into a wall, a target can ride up it and over). A partly covered
target is first dragged out from under its cover where that leaves it graspable (the drag's jaws
press only where nothing stands higher than its top), or else swept: a push just above its top,
toward what covers it (toward each cover in turn, the largest first); where no sweep's jaws can
come down over it, the cover is dragged off it (the jaws press on the cover's top beside it and
pull it straight away). A hidden target lies under
something: it is uncovered by a push through the pile with the fingertips just above the target's
height (known from its model), which carries off what lies on it and passes over what is lower;
where the pile leaves no free table for the closed jaws, the push comes down higher. Each branch
offers its pushes in order; the rule makes the first unlike every futile push of this episode
(``View.futile``: it changed nothing, the robot could not finish it, a drag left the target
where it was, or a sweep or drag of its cover uncovered no more of a partly covered target): a
jammed push repeated from the same view would change nothing again. It is
the ``heuristic`` baseline of Task 1 and the base push of the ``action="residual"``
configuration of PushGrasp-v0.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import replace
from typing import TYPE_CHECKING

import numpy as np
from scipy import ndimage

from pushgraspthrow.grasping.maps import (
    FINGER_THICKNESS,
    FINGER_WIDTH,
    FINGERTIP_BELOW_TCP,
    PALM_ABOVE_TCP,
    PALM_HALF_LENGTH,
    PALM_HALF_WIDTH,
    palm_underside,
)
from pushgraspthrow.pushing.push import PUSH_Z, Push
from pushgraspthrow.pushing.view import PARTLY_HIDDEN, View
from pushgraspthrow.sim.layout import WORKSPACE, rectangle_in_workspace
from pushgraspthrow.sim.scenario import CUBE_HALF

if TYPE_CHECKING:
    from pushgraspthrow.perception.heightmap import Heightmap

FINGER_ROOM = 0.05  #: free space a finger needs beside the target [m]
CORRIDOR = 0.025  #: half width of the jaws' corridor [m]
PUSHER_REACH = FINGER_THICKNESS  #: closed jaws reach ahead of the TCP (one finger's thickness) [m]
WALL_GAP = 0.01  #: pushes end this far short of the walls [m]
MIN_PUSH = 0.04  #: pushes shorter than this (cut by a wall) are not worth making [m]
MIN_CARRY = 0.02  #: a push must carry what it meets at least this far [m]
BLOCKER_PUSH = 0.15  #: length of a push that carries a blocker out of the jaws' corridor [m]
SWEEP_CLEARANCE = 0.008  #: a sweep's fingertips pass this far above the target's top [m]
RING_CELLS = 5  #: what covers the target is looked for this many cells around its visible part
MIN_COVER_CELLS = 8  #: fewer higher cells than this beside the target are noise
#: TCP heights a push through a pile is tried at, lowest first [m]: where a dense pile leaves no
#: free table to come down on, the jaws come down on what is lower and push what stands higher.
THROUGH_HEIGHTS = (PUSH_Z, 0.045, 0.065, 0.085, 0.105)
#: A drag presses this far behind the dragged object's centre, seen along the drag: pulled by its
#: top at its centre, a cube tips over its leading edge (table friction 0.65 > 0.5) and slips out.
DRAG_BEHIND = 0.015
DRAG_SLIP = 0.02  #: the jaws slip this much on a dragged object before it follows (measured: 1.5-2 cm) [m]
DRAG_MARGIN = 0.015  #: a drag out goes this much further than the prediction needs (the slip varies) [m]
COVER_DRAG = 0.10  #: how far a drag pulls what covers the target off it [m]
#: A blocker's drag must carry it at least this far, out of the jaws' corridor (a wall may cut it shorter) [m]
BLOCKER_DRAG = 2 * CORRIDOR + DRAG_SLIP
DRAG_OUTS = (0.06, 0.08, 0.10, 0.12)  #: how far a drag may pull a blocked target with a free top out [m]
#: Pushes along lines this close [m] that go this close to the same way [rad] are alike: the rule
#: does not repeat a push like one that changed nothing (a residual correction moves a push up to
#: 2.1 cm and turns it up to 22.5 deg).
ALIKE_LINE, ALIKE_TURN = 0.025, math.radians(25)


def heuristic_push(view: View) -> Push:
    """The rule's push (or drag) for ``view``: the first it would make that is unlike the pushes
    of ``view.futile`` (they changed nothing, or the robot could not finish them), or its first
    if every one is like one of them."""
    first = None
    for push in _candidates(view):
        if not any(_alike(push, done) for done in view.futile):
            return push
        first = first or push
    return first


def _alike(a: Push, b: Push) -> bool:
    """Whether two pushes go within ``ALIKE_TURN`` of the same way along lines within
    ``ALIKE_LINE`` of each other (and 1 cm in height), both pushes or both drags: one that starts
    further back on the line covers the same ground first."""
    turn = abs(math.remainder(a.direction - b.direction, 2 * math.pi))
    u = np.array([math.cos(b.direction), math.sin(b.direction)])
    _, across = _along_across(a.start[None, :2], b.start[:2], u)
    return bool(
        a.drag == b.drag and turn < ALIKE_TURN and abs(a.start[2] - b.start[2]) < 0.01 and across[0] < ALIKE_LINE
    )


def _candidates(view: View) -> Iterator[Push]:
    """The rule's pushes (and drags) for ``view``, the one it prefers first (module docstring)."""
    hm = view.heightmap
    occ = hm.height > 0.01
    xy = hm.grid.to_world(np.argwhere(np.ones_like(occ)))  # world (x, y) of every cell, row-major
    occupied, tall = _obstacles(hm.height, xy, PUSH_Z)
    if not view.target.visible:  # it lies under what stands higher than it: push that off, over it
        over_it = view.target.height + FINGERTIP_BELOW_TCP + SWEEP_CLEARANCE
        yield from _through(view.anchor[:2], hm.height, xy, lowest=over_it)
        return
    mask = ndimage.binary_dilation(view.target.mask, iterations=2)
    others = xy[(occ & ~mask).reshape(-1)]
    centre = view.anchor[:2]
    target_cells = xy[view.target.mask.reshape(-1)]
    target_near = xy[mask.reshape(-1)]
    under_palm = _under_palm(view, xy, mask)
    axes = _jaw_axes(centre, target_cells)
    blocked = _blocked_axes(centre, axes, others, under_palm)
    inside = _inside_walls(others, hm.grid.size)
    if view.target.visibility < PARTLY_HIDDEN:  # something lies on the target: pull it out from under
        if view.graspable is not None:  # where the scene after it is rated graspable; else sweep it off
            yield from _drag_out(view, centre, target_cells, inside, under_palm, mask)
        covers = list(_toward_covers(view, xy, centre))
        yield from _sweep_off(view, xy, centre, covers)
        yield from _drag_cover_off(view, covers)
    # a free top: pull the target out of the way, where perception rates the scene after it
    # graspable (without that rating, only where no jaw axis is free)
    if view.target.visibility >= PARTLY_HIDDEN and (
        view.graspable is not None or not _free_axis(centre, target_cells, inside, under_palm)
    ):
        yield from _drag_out(view, centre, target_cells, inside, under_palm, mask)
    for _, blocker, perp in blocked:
        yield from _blocker_push(blocker, perp, occupied, tall, target_near, centre)
    if blocked or not axes:  # what the walls leave of the jaw axes is blocked, and no push frees it
        yield from _drag_from_walls(view, centre, target_cells, others, occupied, tall, target_near)
    for _, blocker, perp in blocked:  # no push reaches a blocker: drag one off the axis by its top
        yield from _blocker_drag(hm, blocker, perp, centre, others)
    # nothing blocks any axis (the net may still doubt), or no blocker can be pushed: push the target
    yield from _through(centre, hm.height, xy, target_cells)


def _covers(view: View) -> list[np.ndarray]:
    """What covers the target: the connected groups (masks) of cells that stand higher than its
    top within ``RING_CELLS`` of its visible part, the largest first (one group of all of them
    where there is only one); none where fewer than ``MIN_COVER_CELLS`` stand higher."""
    top = float(view.target.position[2])  # the highest point on its mask
    ring = ndimage.binary_dilation(view.target.mask, iterations=RING_CELLS) & ~view.target.mask
    over = ring & (view.heightmap.height > top + 0.01)
    if over.sum() < MIN_COVER_CELLS:
        return []
    labels, n = ndimage.label(over)
    sizes = ndimage.sum(over, labels, range(1, n + 1))
    covers = [labels == i + 1 for i in np.argsort(-sizes, kind="stable") if sizes[i] >= MIN_COVER_CELLS]
    return covers if len(covers) > 1 else [over]


def _toward_covers(view: View, xy: np.ndarray, centre: np.ndarray) -> Iterator[tuple[np.ndarray, np.ndarray, float]]:
    """For each cover (:func:`_covers`, the largest first): where it is seen beside the target (its
    cells' mean), the unit vector from ``centre`` toward there, and how far that is."""
    for cover in _covers(view):
        at = xy[cover.reshape(-1)].mean(axis=0)
        reach = float(np.linalg.norm(at - centre))
        if reach >= 1e-6:
            yield at, (at - centre) / reach, reach


def _drag_cover_off(view: View, covers: list[tuple[np.ndarray, np.ndarray, float]]) -> Iterator[Push]:
    """Drags of what covers the target off it (``covers``: :func:`_toward_covers`), straight away
    from it: the closed jaws press on the cover's top where it is seen beside the target (where
    nothing stands higher) and pull it along."""
    hm = view.heightmap
    for at, u, _ in covers:
        top = float(hm.height[tuple(hm.grid.clipped_cell(at))])
        if top <= float(view.target.position[2]) + 0.01:  # ``at`` falls between the cover's cells
            continue
        drag = _drag(at + u * DRAG_BEHIND, u, COVER_DRAG, top, _higher_than(hm, top))  # pressing at ``at``
        if drag is not None:
            yield drag


def _sweep_off(
    view: View, xy: np.ndarray, centre: np.ndarray, covers: list[tuple[np.ndarray, np.ndarray, float]]
) -> Iterator[Push]:
    """Pushes just above the target's top, from over its visible part toward what stands higher
    beside it (``covers``: :func:`_toward_covers`, what covers the rest of it), to carry that off;
    none where nothing covers it."""
    hm = view.heightmap
    top = float(view.target.position[2])  # the highest point on its mask
    z = top + FINGERTIP_BELOW_TCP + SWEEP_CLEARANCE
    below = xy[(hm.height > z - FINGERTIP_BELOW_TCP - 0.005).reshape(-1)]  # would meet the fingertips
    palm = xy[(hm.height > z + PALM_ABOVE_TCP - 0.01).reshape(-1)]
    for _, u, reach in covers:  # toward each cover, the largest first
        for back in np.arange(0.0, 0.12, 0.015):  # from further back where the palm would come down on the cover
            start = centre - u * back
            length = _short_of_walls(start, u, reach + back + 0.05)
            if length >= MIN_PUSH and _free(start, u, below, palm, margin=0.005):
                yield Push(np.array([start[0], start[1], z]), math.atan2(u[1], u[0]), length)


def _jaw_axes(centre: np.ndarray, target_cells: np.ndarray) -> list[tuple[np.ndarray, float]]:
    """The jaw axes through the target (every 22.5 deg) that no wall blocks, with the target's
    half extent along each: a finger's room on both sides lies inside the walls."""
    axes = []
    for k in range(8):
        axis = np.array([math.cos(k * math.pi / 8), math.sin(k * math.pi / 8)])
        half = _half_extent(target_cells, centre, axis)
        if min(_room_to_wall(centre, axis), _room_to_wall(centre, -axis)) >= half + FINGER_ROOM:
            axes.append((axis, half))
    return axes


def _blocked_axes(
    centre: np.ndarray, axes: list[tuple[np.ndarray, float]], others: np.ndarray, under_palm: np.ndarray
) -> list[tuple[int, np.ndarray, np.ndarray]]:
    """The ``axes`` that something blocks, least blocked first: (cost, where a blocker is, the
    axis' normal). A blocker stands in a finger's room on either side (``others``) or under the
    palm (``under_palm``: cells the palm would come down on); all of them count towards the cost."""
    blocked = []
    for axis, half in axes:
        along, across = _along_across(others, centre, axis)
        across = across < CORRIDOR
        zones = [others[(side * along > half) & (side * along < half + FINGER_ROOM) & across] for side in (1, -1)]
        along, across = _along_across(under_palm, centre, axis)
        zones.append(under_palm[(np.abs(along) < PALM_HALF_LENGTH) & (across < PALM_HALF_WIDTH)])
        cost = sum(len(zone) for zone in zones)
        for zone in zones:
            if len(zone):
                blocked.append((cost, zone.mean(axis=0), np.array([-axis[1], axis[0]])))
    return sorted(blocked, key=lambda a: a[0])


def _under_palm(view: View, xy: np.ndarray, near_target: np.ndarray) -> np.ndarray:
    """The cells (world x, y; not the target's) that stand higher than the palm's underside
    when the jaws grasp the target: the palm would come down on them."""
    palm = palm_underside(float(view.target.position[2]))
    return xy[((view.heightmap.height > palm - 0.002) & ~near_target).reshape(-1)]


def _blocker_push(
    blocker: np.ndarray,
    perp: np.ndarray,
    occupied: np.ndarray,
    tall: np.ndarray,
    target_near: np.ndarray,
    centre: np.ndarray,
) -> Iterator[Push]:
    """Pushes that carry ``blocker`` sideways out of the jaws' corridor (along ``perp``, from
    where the closed jaws come down on free table; away from the axis through ``centre`` first)."""
    away = 1 if (blocker - centre) @ perp >= 0 else -1
    for back in (0.0, 0.03, 0.06):  # from further off when something stands beside the blocker
        for sign in (away, -away):
            direction = sign * perp
            start = blocker - direction * (CORRIDOR + PUSHER_REACH + 0.02 + back)
            length = _short_of_walls(start, direction, BLOCKER_PUSH + back)
            # the jaws must carry the blocker a little way (a solid hit, not a graze, and not into
            # a wall) and pass the target by
            contact = _first_contact(start, direction, occupied, -0.004)
            if (
                length >= MIN_PUSH
                and _free(start, direction, occupied, tall)
                and contact <= length + PUSHER_REACH - MIN_CARRY
                and _room_ahead(start, direction, occupied, contact) >= MIN_CARRY
                and _first_contact(start, direction, target_near, 0.005) > length + PUSHER_REACH
            ):
                yield Push(np.array([start[0], start[1], PUSH_Z]), math.atan2(direction[1], direction[0]), length)


def _blocker_drag(
    hm: Heightmap, blocker: np.ndarray, perp: np.ndarray, centre: np.ndarray, others: np.ndarray
) -> Iterator[Push]:
    """A drag that pulls a blocker sideways (along ``perp``, away from the axis through ``centre``)
    out of the jaws' corridor, the closed jaws pressing on its top at the cell of ``others`` nearest
    to ``blocker`` (where it blocks the axis): in a dense pile no free table may be left beside it
    to push it from. Nothing where that cell is bare table, something higher than its top stands
    under the jaws, or a wall leaves less than ``BLOCKER_DRAG`` of the drag."""
    u = perp if (blocker - centre) @ perp >= 0 else -perp
    press = others[np.argmin(np.linalg.norm(others - blocker, axis=1))] if len(others) else blocker
    top = float(hm.height[tuple(hm.grid.clipped_cell(press))])
    drag = _drag(press + u * DRAG_BEHIND, u, COVER_DRAG + DRAG_SLIP, top, _higher_than(hm, top)) if top > 0.01 else None
    if drag is not None and drag.length >= BLOCKER_DRAG:
        yield drag


def _drag_from_walls(
    view: View,
    centre: np.ndarray,
    target_cells: np.ndarray,
    others: np.ndarray,
    occupied: np.ndarray,
    tall: np.ndarray,
    target_near: np.ndarray,
) -> Iterator[Push]:
    """For a target within a finger's room of a wall: drags that pull it straight away from the
    wall, or first pushes (or drags) that clear what stands in its way; none if it has room."""
    hm = view.heightmap
    others = _inside_walls(others, hm.grid.size)
    for need, u in _off_wall_moves(centre, target_cells):
        perp = np.array([-u[1], u[0]])
        half, half_across = _half_extent(target_cells, centre, u), _half_extent(target_cells, centre, perp)
        along, across = _along_across(others, centre, u)
        in_way = (along > half) & (along < half + need + FINGER_THICKNESS + 0.01) & (across < half_across + 0.005)
        if not in_way.any():
            top = float(view.target.position[2])  # the highest point on its mask
            drag = _drag(centre, u, need + DRAG_SLIP, top, _higher_than(hm, top))
            if drag is not None:
                yield drag
            continue
        near = in_way & (along < along[in_way].min() + 2 * CUBE_HALF)  # the first object in the way
        blocker = others[near].mean(axis=0)
        yield from _blocker_push(blocker, perp, occupied, tall, target_near, centre)
        # or, where no push reaches it: drag it ahead, past where the target goes, where the jaws come down on it
        top = float(hm.height[tuple(hm.grid.clipped_cell(blocker - u * DRAG_BEHIND))])
        drag = _drag(blocker, u, need + 2 * FINGER_ROOM + DRAG_SLIP, top, _higher_than(hm, top)) if top > 0.01 else None
        if drag is not None:
            yield drag


def _drag_out(
    view: View,
    centre: np.ndarray,
    target_cells: np.ndarray,
    others: np.ndarray,
    under_palm: np.ndarray,
    near_target: np.ndarray,
) -> Iterator[Push]:
    """The drags (of ``DRAG_OUTS``, along 16 directions) after which the target is graspable, by a
    rigid prediction: the target moves along, what lies straight ahead of it is carried ahead
    (:func:`_carried`), the rest stays. Drags that carry nothing come first, then the shortest,
    then the one that carries least. With ``view.graspable``, the predicted scene is rated as
    perception would rate it (the grasp network and the jaws' check on the predicted heightmap);
    without it, some jaw axis through the target must be free."""
    top = float(view.target.position[2])
    higher = _higher_than(view.heightmap, top)
    candidates = []
    for d in DRAG_OUTS:
        for k in range(16):
            u = np.array([math.cos(k * math.pi / 8), math.sin(k * math.pi / 8)])
            carried = _carried(centre, u, d, target_cells, others, DRAG_MARGIN)
            if carried is None:
                continue
            after, load = carried
            length = d + DRAG_SLIP + DRAG_MARGIN
            drag = _drag(centre, u, length, top, higher)
            if drag is not None and drag.length >= length - 1e-9:
                candidates.append(((load > 0, d, load, k), u * d, after, drag))
    for _, move, after, drag in sorted(candidates, key=lambda c: c[0]):
        if view.graspable is None:
            ok = _free_axis(centre + move, target_cells + move, after, under_palm)
        else:
            ok = view.graspable(*_predicted(view, near_target, move, others, after))
        if ok:
            yield drag


def _predicted(
    view: View, near_target: np.ndarray, move: np.ndarray, others: np.ndarray, after: np.ndarray
) -> tuple[Heightmap, np.ndarray]:
    """The heightmap and target mask after the target (what is seen in ``near_target``, the mask
    round it that ``others`` leaves out) moves by ``move`` (world x, y) and the cells of
    ``others`` that differ in ``after`` move there (one carried block, one shift)."""
    hm = view.heightmap
    near = near_target & (hm.height > 0.01)
    moved = np.flatnonzero(np.any(after != others, axis=1))
    carried = np.zeros_like(near)
    carried[tuple(hm.grid.clipped_cell(others[moved]).T)] = True
    height = np.maximum(np.where(near | carried, 0.0, hm.height), _shifted(np.where(near, hm.height, 0.0), move, hm))
    if len(moved):
        height = np.maximum(height, _shifted(np.where(carried, hm.height, 0.0), after[moved[0]] - others[moved[0]], hm))
    mask = _shifted(view.target.mask.astype(np.uint8), move, hm).astype(bool)
    return replace(hm, height=height.astype(hm.height.dtype)), mask


def _shifted(image: np.ndarray, move: np.ndarray, hm: Heightmap) -> np.ndarray:
    """A heightmap-shaped ``image`` moved by ``move`` (world x, y [m]) to the nearest cell (rows run along x)."""
    return ndimage.shift(image, move / hm.grid.size, order=0)


def _carried(
    centre: np.ndarray, u: np.ndarray, d: float, target_cells: np.ndarray, others: np.ndarray, overshoot: float = 0.0
) -> tuple[np.ndarray, int] | None:
    """``others`` after the target moves ``d`` along ``u``, and how many cells it carried: the cells
    straight ahead of it (within its width) that it reaches, and those in line behind them, move
    on as one block. None if that block would meet a wall or is longer than two cubes."""
    half = _half_extent(target_cells, centre, u)
    half_across = _half_extent(target_cells, centre, np.array([-u[1], u[0]]))
    if half + d + overshoot > _room_to_wall(centre, u) - WALL_GAP:
        return None
    along, across = _along_across(others, centre, u)
    ahead = np.flatnonzero((along > 0) & (across < half_across + 0.01))  # others leave out 8 mm round the target
    ahead = ahead[np.argsort(along[ahead])]
    shift = half + d - (along[ahead[0]] if len(ahead) else math.inf)
    if shift <= 0:
        return others, 0
    n = 1
    while n < len(ahead) and along[ahead[n]] < along[ahead[n - 1]] + 0.01 + shift:  # touching, or reached
        n += 1
    block = ahead[:n]
    if (
        along[block[-1]] - along[block[0]] > 4 * CUBE_HALF + 0.01
        or along[block[-1]] + shift + overshoot > _room_to_wall(centre, u) - WALL_GAP
    ):
        return None
    after = others.copy()
    after[block] += u * shift
    return after, n


def _free_axis(centre: np.ndarray, target_cells: np.ndarray, others: np.ndarray, under_palm: np.ndarray) -> bool:
    """Whether some jaw axis through the target has a finger's room on both sides (walls and
    ``others``) and nothing ``under_palm``."""
    axes = _jaw_axes(centre, target_cells)
    return any(not _blocked_axes(centre, [(axis, half)], others, under_palm) for axis, half in axes)


def _drag(centre: np.ndarray, u: np.ndarray, length: float, top: float, higher: np.ndarray) -> Push | None:
    """A drag of what stands at ``centre`` (its seen top at ``top``) along ``u``, pressed
    ``DRAG_BEHIND`` behind it and cut short of the walls; None if that leaves too short a drag, or
    if the closed jaws would come down on something standing ``higher`` (cells) instead."""
    start = centre - u * DRAG_BEHIND
    length = _short_of_walls(start, u, length)
    if length < MIN_PUSH or _under_jaws(start, u, higher):
        return None
    return Push(np.array([*start, top]), math.atan2(u[1], u[0]), length, drag=True)


def _higher_than(hm: Heightmap, top: float) -> np.ndarray:
    """The cells (world x, y) that stand more than 5 mm above ``top``."""
    return hm.grid.to_world(np.argwhere(hm.height > top + 0.005))


def _off_wall_moves(centre: np.ndarray, target_cells: np.ndarray) -> list[tuple[float, np.ndarray]]:
    """(how far, which way) the target must move to stand a finger's room off each wall it is
    closer to than that, shortest first."""
    moves = []
    for u in (np.array([1.0, 0.0]), np.array([-1.0, 0.0]), np.array([0.0, 1.0]), np.array([0.0, -1.0])):
        half = _half_extent(target_cells, centre, u)
        need = FINGER_ROOM + 0.005 - (_room_to_wall(centre, -u) - half)  # the wall lies behind, along -u
        if need > 0:
            moves.append((need, u))
    return sorted(moves, key=lambda move: move[0])


def _inside_walls(cells: np.ndarray, cell: float) -> np.ndarray:
    """``cells`` without the outermost ring of heightmap cells (``cell`` wide), which sees the walls' tops."""
    x0, x1, y0, y1 = WORKSPACE
    x, y = cells[:, 0], cells[:, 1]
    return cells[(x > x0 + cell) & (x < x1 - cell) & (y > y0 + cell) & (y < y1 - cell)]


def _obstacles(height: np.ndarray, xy: np.ndarray, z: float) -> tuple[np.ndarray, np.ndarray]:
    """The cells (world x, y) that closed jaws pushing with the TCP at height ``z`` meet, and
    those that reach the palm above them."""
    fingertips = z - FINGERTIP_BELOW_TCP
    occupied = xy[(height > max(0.01, fingertips - 0.005)).reshape(-1)]  # 5 mm under the fingertips
    return occupied, xy[(height > z + PALM_ABOVE_TCP - 0.01).reshape(-1)]


def _through(
    centre: np.ndarray, height: np.ndarray, xy: np.ndarray, target_cells: np.ndarray | None = None, lowest: float = 0.0
) -> Iterator[Push]:
    """Pushes through ``centre`` from a free start behind it, along the freest of 16 directions first.

    With the target's cells, the push stops before it brings the target within a finger's room
    of a wall, at every height (a target against a wall can only be grasped with the jaws closing
    along it), or where no such push exists, before it reaches the wall (into a wall, a target
    lying on something rides up and over it). Where the closed jaws find no free
    table to come down on around ``centre`` (a dense pile), the push is made higher, over what
    is lower, carrying off the tops of the pile; it is made no lower than ``lowest`` (TCP height)
    where such a push carries something."""
    above = [lowest] * (lowest > PUSH_Z) + [z for z in THROUGH_HEIGHTS if z >= lowest]
    heights = above + [z for z in THROUGH_HEIGHTS if z < lowest]  # lower only where nothing higher carries anything
    # the target is pushed no closer to a wall than a finger's room, or else up to it, never into it
    for wall_room in (FINGER_ROOM, WALL_GAP) if target_cells is not None else (0.0,):
        for z in heights:
            yield from _through_at(centre, *_obstacles(height, xy, z), z, target_cells, wall_room)
    # nowhere to come down even over the pile: a push that will report "blocked"
    yield Push(np.array([centre[0] - 0.08, centre[1], PUSH_Z]), 0.0, 0.1)


def _through_at(
    centre: np.ndarray,
    occupied: np.ndarray,
    tall: np.ndarray,
    z: float,
    target_cells: np.ndarray | None = None,
    wall_room: float = FINGER_ROOM,
) -> Iterator[Push]:
    """:func:`_through`'s pushes at TCP height ``z`` (``occupied``/``tall``: what it meets there), leaving
    the target (its cells) ``wall_room`` from the wall ahead."""
    for back in np.arange(0.0, 0.1, 0.015):  # boxed in all round: push the neighbours behind too
        pushes = []
        for k in range(16):
            u = np.array([math.cos(k * math.pi / 8), math.sin(k * math.pi / 8)])
            start = centre - u * (CORRIDOR + PUSHER_REACH + 0.015 + back)
            length = _short_of_walls(start, u, 0.1 + back)
            if target_cells is not None:
                half = _half_extent(target_cells, centre, u)
                # the pusher's front carries the target's near edge: its centre ends
                # length + PUSHER_REACH + half ahead of the start
                length = min(length, _room_to_wall(start, u) - PUSHER_REACH - 2 * half - wall_room)
            if (
                length < MIN_PUSH
                or not _free(start, u, occupied, tall)
                or _first_contact(start, u, occupied, -0.004) > length + PUSHER_REACH - MIN_CARRY
            ):
                continue
            along, across = _along_across(occupied, centre, u)
            ahead = (along > 0.03) & (across < CORRIDOR)
            room = float(np.min(along[ahead])) if ahead.any() else _room_to_wall(centre, u)
            pushes.append((-room, k, Push(np.array([start[0], start[1], z]), math.atan2(u[1], u[0]), length)))
        yield from (push for *_, push in sorted(pushes, key=lambda p: p[:2]))


def _free(
    start: np.ndarray, direction: np.ndarray, occupied: np.ndarray, tall: np.ndarray, margin: float = 0.01
) -> bool:
    """Whether the closed jaws (5.6 cm along the push, 2.5 cm across, plus ``margin``) can come
    down at ``start`` inside the walls without touching anything seen, and the palm above them clears the
    ``tall`` cells (as the jaws close along the push, the palm reaches 10 cm ahead and behind)."""
    if not rectangle_in_workspace(
        start[0], start[1], direction[0], direction[1], PUSHER_REACH + margin, FINGER_WIDTH / 2 + margin
    ):  # the jaws would come down on a wall
        return False
    if _under_jaws(start, direction, occupied, margin):
        return False
    along, across = _along_across(tall, start, direction)
    return bool(not ((np.abs(along) < PALM_HALF_LENGTH + margin) & (across < PALM_HALF_WIDTH + margin)).any())


def _under_jaws(start: np.ndarray, u: np.ndarray, cells: np.ndarray, margin: float = 0.0) -> bool:
    """Whether any of ``cells`` lies under the closed jaws at ``start`` (5.6 cm along ``u``, 2.5 cm
    across, grown by ``margin``)."""
    along, across = _along_across(cells, start, u)
    return bool(((np.abs(along) < PUSHER_REACH + margin) & (across < FINGER_WIDTH / 2 + margin)).any())


def _along_across(cells: np.ndarray, origin: np.ndarray, u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Where ``cells`` lie from ``origin``: signed distance along the unit vector ``u``, and
    unsigned distance across it."""
    rel = cells - origin
    return rel @ u, np.abs(rel @ np.array([-u[1], u[0]]))


def _first_contact(start: np.ndarray, u: np.ndarray, cells: np.ndarray, margin: float) -> float:
    """How far along ``u`` from ``start`` the closed jaws' band (a finger's width across, grown
    by ``margin`` on either side) meets the first of ``cells`` (inf if it meets none)."""
    along, across = _along_across(cells, start, u)
    hit = (along > 0) & (across < FINGER_WIDTH / 2 + margin)
    return float(along[hit].min()) if hit.any() else math.inf


def _half_extent(cells: np.ndarray, centre: np.ndarray, u: np.ndarray) -> float:
    """How far ``cells`` reach from ``centre`` along the unit vector ``u``, either way."""
    return float(np.abs((cells - centre) @ u).max())


def _room_ahead(start: np.ndarray, u: np.ndarray, cells: np.ndarray, contact: float) -> float:
    """How far what the closed jaws meet ``contact`` along ``u`` from ``start`` (an object up to
    two cubes long) can be carried before it meets a wall."""
    along, across = _along_across(cells, start, u)
    met = (across < FINGER_WIDTH / 2) & (along >= contact) & (along < contact + 4 * CUBE_HALF)
    return _room_to_wall(start, u) - float(along[met].max()) if met.any() else math.inf


def _short_of_walls(start: np.ndarray, u: np.ndarray, length: float) -> float:
    """``length`` cut so that the jaws' front corners stop ``WALL_GAP`` short of the walls: a
    push into a wall squeezes whatever is in between (MuJoCo may then shoot it over the wall)."""
    perp = np.array([-u[1], u[0]]) * FINGER_WIDTH / 2
    room = min(_room_to_wall(start + side * perp, u) for side in (1, -1)) - PUSHER_REACH - WALL_GAP
    return float(min(length, room))


def _room_to_wall(p: np.ndarray, u: np.ndarray) -> float:
    x0, x1, y0, y1 = WORKSPACE
    ts = [
        t
        for t in (
            (x1 - p[0]) / u[0] if u[0] > 1e-9 else math.inf,
            (x0 - p[0]) / u[0] if u[0] < -1e-9 else math.inf,
            (y1 - p[1]) / u[1] if u[1] > 1e-9 else math.inf,
            (y0 - p[1]) / u[1] if u[1] < -1e-9 else math.inf,
        )
    ]
    return float(min(ts))
