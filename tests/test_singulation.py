"""The singulation rule's push starts: where the closed jaws and the palm can come down."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pushgraspthrow.grasping.maps import FINGER_WIDTH, GraspMaps
from pushgraspthrow.perception.heightmap import Grid, Heightmap
from pushgraspthrow.perception.target import TargetDetection
from pushgraspthrow.pushing.singulation import (
    FINGER_ROOM,
    PUSH_Z,
    PUSHER_REACH,
    Push,
    _free,
    _room_to_wall,
    heuristic_push,
)
from pushgraspthrow.sim.primitives import PrimitiveConfig

X = np.array([1.0, 0.0])


def test_start_on_free_table_is_free() -> None:
    assert _free(np.array([0.45, 0.0]), X, np.empty((0, 2)), np.empty((0, 2)))


def test_start_beside_a_low_object_is_free_but_under_the_palm_of_a_tall_one_is_not() -> None:
    start = np.array([0.45, 0.0])
    nearby = np.array([[0.52, 0.0]])  # 7 cm ahead: clear of the jaws (3.8 cm), under the palm (11 cm)
    assert _free(start, X, nearby, np.empty((0, 2)))
    assert not _free(start, X, nearby, tall=nearby)


def test_start_on_an_object_or_outside_the_walls_is_not_free() -> None:
    assert not _free(np.array([0.45, 0.0]), X, np.array([[0.46, 0.005]]), np.empty((0, 2)))
    assert not _free(np.array([0.26, 0.0]), X, np.empty((0, 2)), np.empty((0, 2)))


def test_start_whose_jaws_would_come_down_on_a_wall_is_not_free() -> None:
    """The centre 2 cm inside the back wall (x = 0.25): the jaws reach 2.8 cm along the push and
    1.25 cm across it, so they land on the wall either way round; 4 cm inside they clear it."""
    none = np.empty((0, 2))
    assert not _free(np.array([0.27, 0.0]), X, none, none)
    assert not _free(np.array([0.255, 0.0]), np.array([0.0, 1.0]), none, none)
    assert _free(np.array([0.29, 0.0]), X, none, none)


def test_boxed_in_target_gets_a_push_from_free_table() -> None:
    """A target in a ring of cubes, its top partly seen (so it is not dragged out): the rule
    finds a start outside the ring (further back)."""
    grid = Grid()
    height = np.zeros(grid.shape)
    xy = grid.to_world(np.indices(grid.shape).transpose(1, 2, 0))
    centres = [(0.45 + 0.054 * i, 0.054 * j) for i in (-1, 0, 1) for j in (-1, 0, 1)]
    for cx, cy in centres:
        height[(np.abs(xy[..., 0] - cx) < 0.025) & (np.abs(xy[..., 1] - cy) < 0.025)] = 0.05
    target = (np.abs(xy[..., 0] - 0.45) < 0.025) & (np.abs(xy[..., 1]) < 0.025)
    hm = Heightmap(height, np.zeros((*grid.shape, 3), np.uint8), np.zeros(grid.shape, bool), grid)
    detection = TargetDetection(visible=True, mask=target, position=np.array([0.45, 0.0, 0.05]), visibility=0.9)
    zeros = np.zeros(grid.shape, np.float32)
    from pushgraspthrow.pushing.view import View

    view = View(hm, detection, GraspMaps(zeros, zeros, zeros, grid), 0.0, np.array([0.45, 0.0, 0.05]))
    push = heuristic_push(view)
    start, direction, length = push.start, push.direction, push.length
    occupied = grid.to_world(np.argwhere(height > 0.01))
    u = np.array([math.cos(direction), math.sin(direction)])
    assert start[2] == PUSH_Z and _free(start[:2], u, occupied, np.empty((0, 2)))
    assert 0.05 < length <= PrimitiveConfig.max_push_length


def _view(cubes: list[tuple[float, float]], target: int = 0):
    """A View of 5 cm cubes centred at ``cubes`` (the first is the target) that the net rates 0."""
    from pushgraspthrow.pushing.view import View

    grid = Grid()
    height = np.zeros(grid.shape)
    xy = grid.to_world(np.indices(grid.shape).transpose(1, 2, 0))
    masks = [(np.abs(xy[..., 0] - cx) < 0.025) & (np.abs(xy[..., 1] - cy) < 0.025) for cx, cy in cubes]
    for m in masks:
        height[m] = 0.05
    hm = Heightmap(height, np.zeros((*grid.shape, 3), np.uint8), np.zeros(grid.shape, bool), grid)
    centre = np.array([*cubes[target], 0.05])
    detection = TargetDetection(visible=True, mask=masks[target], position=centre, visibility=1.0)
    zeros = np.zeros(grid.shape, np.float32)
    return View(hm, detection, GraspMaps(zeros, zeros, zeros, grid), 0.0, centre), grid.to_world(
        np.argwhere(masks[target])
    )


def _swept(start: np.ndarray, direction: float, length: float, cells: np.ndarray) -> np.ndarray:
    """Cells the closed jaws' front sweeps over (a finger's width across) during the push."""
    u = np.array([math.cos(direction), math.sin(direction)])
    rel = cells - start[:2]
    along, across = rel @ u, np.abs(rel @ np.array([-u[1], u[0]]))
    return (along > 0) & (along < length + PUSHER_REACH) & (across < FINGER_WIDTH / 2)


def test_a_blocker_push_hits_the_blocker_and_passes_the_target_by() -> None:
    """Target with one neighbour 5 mm off its +y face, its top partly seen (so it is not dragged
    out): the rule pushes the neighbour sideways (along x), its jaws sweep over the neighbour and
    never over the target."""
    from dataclasses import replace

    view, target_xy = _view([(0.45, 0.0), (0.45, 0.055)])
    view.target = replace(view.target, visibility=0.9)
    push = heuristic_push(view)
    start, direction, length = push.start, push.direction, push.length
    blocker_xy = view.heightmap.grid.to_world(np.argwhere((view.heightmap.height > 0) & ~view.target.mask))
    assert abs(math.sin(direction)) < 0.4  # sideways to the target-neighbour line
    assert _swept(start, direction, length, blocker_xy).any()
    assert not _swept(start, direction, length, target_xy).any()


def test_a_target_push_stops_a_finger_room_short_of_the_wall() -> None:
    """A target 2 cm from the far wall beside a neighbour that blocks the jaws along the wall: the rule
    moves the target, and it does not end up within a finger's room of a wall."""
    view, target_xy = _view([(0.60, 0.0), (0.60, 0.055)])
    push = heuristic_push(view)
    start, direction, length = push.start, push.direction, push.length
    u = np.array([math.cos(direction), math.sin(direction)])
    assert _swept(start, direction, length, target_xy).any()  # it moves the target: predict where it ends
    half = np.abs((target_xy - view.anchor[:2]) @ u).max()
    end = start[:2] + u * (length + PUSHER_REACH + half)
    assert _room_to_wall(end, u) >= half + FINGER_ROOM - 1e-6


def test_no_push_goes_to_an_axis_that_a_wall_blocks() -> None:
    """Target 3 mm from the far wall, one neighbour on its inward side: the jaws cannot close
    across the wall whatever happens to the neighbour, so the rule does not push it sideways;
    it pushes the target (along the wall, where the jaws can close)."""
    view, target_xy = _view([(0.622, 0.0), (0.567, 0.0)])
    push = heuristic_push(view)
    start, direction, length = push.start, push.direction, push.length
    assert _swept(start, direction, length, target_xy).any()
    assert abs(math.cos(direction)) < 0.5  # along the wall, not into it


def _covered_view(cover_from: float):
    """The View of a 5 cm cube target at (0.45, 0) under a 9 cm tall box from x = ``cover_from`` to
    0.50 (6 cm wide): the mask is what the box leaves seen, the visibility 0.5."""
    from dataclasses import replace

    view, _ = _view([(0.45, 0.0)])
    hm = view.heightmap
    xy = hm.grid.to_world(np.indices(hm.grid.shape).transpose(1, 2, 0))
    cover = (xy[..., 0] > cover_from) & (xy[..., 0] < 0.50) & (np.abs(xy[..., 1]) < 0.03)
    hm.height[cover] = 0.09
    view.target = replace(view.target, mask=view.target.mask & ~cover, visibility=0.5)
    return view


def test_a_partly_covered_target_gets_a_sweep_above_its_top_toward_the_cover() -> None:
    """Half the target's top seen, a 9 cm tall box on its +x side: the rule's push starts over the
    visible half, with the fingertips above the target's top, heading for the box."""
    from pushgraspthrow.pushing.singulation import FINGERTIP_BELOW_TCP

    push = heuristic_push(_covered_view(0.45))
    start, direction, length = push.start, push.direction, push.length
    assert start[2] - FINGERTIP_BELOW_TCP > 0.05  # fingertips above the target's 5 cm top
    assert abs(direction) < math.radians(30) and start[0] < 0.45 and length > 0.04


def test_a_partly_covered_target_that_no_sweep_reaches_gets_its_cover_dragged_off() -> None:
    """Half the target's top seen under a 9 cm tall box on its +x side, and on its -x side a
    neighbour a little higher than its top, where the sweep's jaws would come down: no sweep
    fits, so the closed jaws press on the box's top beside the target and drag it off, along +x."""
    view = _covered_view(0.45)
    hm = view.heightmap
    xy = hm.grid.to_world(np.indices(hm.grid.shape).transpose(1, 2, 0))
    hm.height[(xy[..., 0] > 0.36) & (xy[..., 0] < 0.42) & (np.abs(xy[..., 1]) < 0.05)] = 0.057
    drag = heuristic_push(view)
    assert drag.drag and abs(drag.direction) < math.radians(10)  # straight off the target
    assert drag.start[0] > 0.45 and drag.start[2] == pytest.approx(0.09)  # pressing on the box's top


def test_a_partly_covered_target_is_dragged_out_from_under_its_cover_before_a_sweep() -> None:
    """The target's +x 1.5 cm under a 9 cm tall box: where perception rates the scene after a
    drag graspable, the rule presses on the seen part of the target's top and pulls it out
    sideways, from under the box, instead of sweeping the box (without that rating it sweeps)."""
    view = _covered_view(0.46)
    assert not heuristic_push(view).drag  # no rating of the scene after it: the sweep
    view.graspable = lambda heightmap, mask: True
    drag = heuristic_push(view)
    assert drag.drag and abs(math.sin(drag.direction)) > 0.99  # out from under the box, sideways
    assert drag.start[0] < 0.46 and drag.start[2] == pytest.approx(0.05)  # pressing on the seen top


def test_a_pile_with_no_free_table_gets_a_push_over_its_lower_layer() -> None:
    """A hidden target under a 5 cm tall heap on a 1.5 cm layer that covers the whole workspace:
    no table is free to come down on, so the push comes down on the layer (fingertips above it)
    and carries off what stands higher, instead of a push that would report ``blocked``."""
    from dataclasses import replace

    from pushgraspthrow.pushing.singulation import FINGERTIP_BELOW_TCP

    view, _ = _view([(0.45, 0.0), (0.45, 0.055), (0.50, 0.0)])
    hm = view.heightmap
    hm.height[hm.height == 0] = 0.015
    view.target = replace(view.target, visible=False, mask=np.zeros_like(view.target.mask), visibility=0.0)
    push = heuristic_push(view)
    start, direction, length = push.start, push.direction, push.length
    u = np.array([math.cos(direction), math.sin(direction)])
    assert start[2] > PUSH_Z and start[2] - FINGERTIP_BELOW_TCP > 0.015  # above the layer
    heap = hm.grid.to_world(np.argwhere(hm.height > 0.03))
    assert _free(start[:2], u, heap, np.empty((0, 2))) and _swept(start, direction, length, heap).any()


def test_a_hidden_target_gets_a_push_that_passes_over_it_and_carries_off_what_lies_on_it() -> None:
    """A hidden 3 cm tall target (its model's height) under a 5 cm cube on it, in a ring of low
    2 cm boxes: the push comes with its fingertips above 3 cm, so it carries off the cube on top
    and neither the target nor the low boxes around."""
    from dataclasses import replace

    from pushgraspthrow.pushing.singulation import FINGERTIP_BELOW_TCP

    ring = [(0.45 + 0.08 * math.cos(a), 0.08 * math.sin(a)) for a in np.linspace(0, 2 * math.pi, 6, endpoint=False)]
    view, _ = _view([(0.45, 0.0), *ring])
    hm = view.heightmap
    hm.height[(hm.height > 0) & ~view.target.mask] = 0.02
    hm.height[view.target.mask] = 0.08  # the cube's top, 3 cm target under 5 cm cube
    view.target = replace(view.target, visible=False, mask=np.zeros_like(view.target.mask), visibility=0.0, height=0.03)
    view.anchor = np.array([0.45, 0.0, 0.0])
    push = heuristic_push(view)
    u = np.array([math.cos(push.direction), math.sin(push.direction)])
    assert 0.03 < push.start[2] - FINGERTIP_BELOW_TCP < 0.05
    on_top = hm.grid.to_world(np.argwhere(hm.height > 0.05))
    assert _swept(push.start, push.direction, push.length, on_top).any()
    assert _free(
        push.start[:2],
        u,
        hm.grid.to_world(np.argwhere(hm.height > push.start[2] - FINGERTIP_BELOW_TCP)),
        np.empty((0, 2)),
    )


def test_a_target_against_a_wall_is_dragged_off_it_carrying_the_cube_in_front() -> None:
    """Task 1 #3 as the camera sees it: a target 3 mm from the far wall, cubes flush beside it
    along the wall and one in front. Its top is free, so the rule presses on it behind its centre
    and drags it straight off the wall, pushing the front cube ahead, far enough to leave the cubes
    beside it behind (the jaws then close along the wall)."""
    target, front, beside = (0.622, 0.0), (0.568, 0.0), [(0.622, 0.054), (0.622, -0.054)]
    view, _ = _view([target, front, *beside])
    drag = heuristic_push(view)
    assert drag.drag and math.cos(drag.direction) < -0.99  # straight off the far wall
    assert target[0] < drag.start[0] < target[0] + 0.025 and abs(drag.start[1]) < 0.005  # on its top, behind its centre
    assert drag.start[2] == pytest.approx(0.05) and 0.05 + 0.025 <= drag.length <= 0.15  # past the side cubes


def test_a_partly_seen_target_against_a_wall_is_cleared_in_front_and_then_dragged_off_the_wall() -> None:
    """Task 1 #3 with the target's top partly seen (no drag out, which needs a free top): no
    finger fits behind it or between it and the cubes beside it, so the rule first pushes the
    front cube aside (sideways, passing the target by), then drags the target straight off the
    wall, pressing behind its centre."""
    from dataclasses import replace

    target, front, beside = (0.622, 0.0), (0.568, 0.0), [(0.622, 0.054), (0.622, -0.054)]
    view, target_xy = _view([target, front, *beside])
    view.target = replace(view.target, visibility=0.9)
    push = heuristic_push(view)
    front_xy = view.heightmap.grid.to_world(np.argwhere(_view([front])[0].target.mask))
    assert not push.drag and abs(math.sin(push.direction)) > 0.9  # sideways, along the wall
    assert _swept(push.start, push.direction, push.length, front_xy).any()
    assert not _swept(push.start, push.direction, push.length, target_xy).any()

    view, _ = _view([target, *beside])  # the front cube pushed away
    view.target = replace(view.target, visibility=0.9)
    drag = heuristic_push(view)
    assert drag.drag and math.cos(drag.direction) < -0.99  # straight off the far wall
    assert target[0] < drag.start[0] < target[0] + 0.025 and abs(drag.start[1]) < 0.005  # on its top, behind its centre
    assert drag.start[2] == pytest.approx(0.05) and FINGER_ROOM <= drag.length <= 0.1


def test_in_a_corner_a_target_is_dragged_out_diagonally_carrying_both_neighbours() -> None:
    """Task 1 #4: a target in the far corner with a neighbour on each inward face. Pulled out of
    the corner diagonally, it pushes both neighbours ahead and leaves each behind the other's
    line, so the jaws can close along either wall's direction."""
    view, _ = _view([(0.622, 0.172), (0.568, 0.172), (0.622, 0.118)])
    drag = heuristic_push(view)
    assert drag.drag
    assert math.cos(drag.direction) == pytest.approx(-math.sqrt(0.5), abs=1e-6)
    assert math.sin(drag.direction) == pytest.approx(-math.sqrt(0.5), abs=1e-6)
    assert drag.length >= 0.1  # each neighbour's 5 cm and a finger's half width, both ways


def test_in_a_corner_a_partly_seen_target_has_its_unreachable_neighbour_dragged_ahead_first() -> None:
    """Task 1 #4 with the target's top partly seen: the neighbour in the way of a drag off a wall
    has no face a push could use, so it is dragged ahead, further than the target will go."""
    from dataclasses import replace

    target, front, side = (0.622, 0.172), (0.568, 0.172), (0.622, 0.118)
    view, _ = _view([target, front, side])
    view.target = replace(view.target, visibility=0.9)
    drag = heuristic_push(view)
    u = np.array([math.cos(drag.direction), math.sin(drag.direction)])
    on = front if u[0] < -0.99 else side
    assert drag.drag and (u[0] < -0.99 or u[1] < -0.99)
    assert np.linalg.norm(drag.start[:2] - np.array(on)) < 0.025  # pressing on that neighbour's top
    assert drag.length >= 2 * FINGER_ROOM


def test_no_drag_where_a_jaw_axis_is_free_of_walls_and_neighbours() -> None:
    """A target 3 mm from the far wall with free table along the wall: the jaws can close along
    the wall, so the rule does not drag (the grasp network's doubt is not about room)."""
    view, _ = _view([(0.622, 0.0), (0.567, 0.0)])
    assert not heuristic_push(view).drag


def test_a_blocked_target_with_a_free_top_is_dragged_out_toward_free_table() -> None:
    """Neighbours on three sides, free table toward the robot (-x): the rule presses on the
    target's top, behind its centre, and pulls it out that way, far enough for a finger behind it."""
    from pushgraspthrow.pushing.singulation import DRAG_MARGIN, DRAG_OUTS, DRAG_SLIP

    view, _ = _view([(0.45, 0.0), (0.45, 0.055), (0.45, -0.055), (0.505, 0.0)])
    drag = heuristic_push(view)
    assert drag.drag and math.cos(drag.direction) < -0.99
    assert 0.45 < drag.start[0] < 0.475 and abs(drag.start[1]) < 0.005
    assert drag.length == pytest.approx(DRAG_OUTS[0] + DRAG_SLIP + DRAG_MARGIN)  # the shortest that frees it


def test_a_boxed_in_target_is_dragged_through_a_neighbour_that_it_carries_ahead() -> None:
    """Boxed in on all four sides: no free table to pull the target into, but pulled through one
    neighbour (pushing it ahead) it leaves the two beside it behind."""
    view, _ = _view([(0.45, 0.0), (0.45, 0.055), (0.45, -0.055), (0.505, 0.0), (0.395, 0.0)])
    drag = heuristic_push(view)
    assert drag.drag and max(abs(math.cos(drag.direction)), abs(math.sin(drag.direction))) > 0.99  # through a face


def test_no_drag_out_where_it_would_carry_more_than_two_cubes() -> None:
    """A cross of three cubes in each arm: every drag through an arm would push a block of three
    cubes, so the rule pushes instead."""
    arms = [(0.45 + k * 0.055 * a, k * 0.055 * b) for k in (1, 2, 3) for a, b in ((1, 0), (-1, 0), (0, 1), (0, -1))]
    view, _ = _view([(0.45, 0.0), *arms])
    assert not heuristic_push(view).drag


def test_what_a_drag_carries_moves_on_ahead_of_the_target_and_not_into_a_wall() -> None:
    """The rigid prediction: a cube 5 mm ahead moves on by what the target travels past the gap;
    cubes off to the side stay; a block that the drag would push into the wall is refused."""
    from pushgraspthrow.pushing.singulation import _carried

    view, target_xy = _view([(0.45, 0.0)])
    ahead = _view([(0.505, 0.0)])[0]
    beside = _view([(0.45, 0.055)])[0]
    cells = lambda v: v.heightmap.grid.to_world(np.argwhere(v.target.mask))  # noqa: E731
    others = np.concatenate([cells(ahead), cells(beside)])
    after, n = _carried(np.array([0.45, 0.0]), X, 0.06, target_xy, others)
    moved = np.linalg.norm(after - others, axis=1)
    # 6 cm less the 5 mm gap, less up to a cell (4 mm) of the gap as cell centres see it
    assert n == len(cells(ahead)) and np.allclose(moved[:n], moved[0]) and 0.055 - 0.008 < moved[0] < 0.055
    assert np.all(moved[n:] == 0)
    near_wall = _view([(0.60, 0.0)])[0]
    assert _carried(np.array([0.545, 0.0]), X, 0.06, target_xy + [0.095, 0.0], cells(near_wall)) is None


def test_a_push_through_the_target_never_pushes_it_into_a_wall() -> None:
    """A target 1.5 cm from the far wall, in a 1.5 cm layer that covers the workspace (no free
    table for the closed jaws at the lowest height): every push the rule would make through it,
    at every height, stops before the target's far side reaches the wall."""
    from pushgraspthrow.pushing.singulation import WALL_GAP, _through

    view, target_xy = _view([(0.61, 0.0), (0.555, 0.0), (0.61, 0.055), (0.61, -0.055)])
    hm = view.heightmap
    hm.height[hm.height == 0] = 0.015
    xy = hm.grid.to_world(np.argwhere(np.ones(hm.grid.shape, bool)))
    pushes = list(_through(view.anchor[:2], hm.height, xy, target_xy))
    assert pushes
    for push in pushes[:-1]:  # the last is the one that reports "blocked"
        u = np.array([math.cos(push.direction), math.sin(push.direction)])
        if _swept(push.start, push.direction, push.length, target_xy).any():
            half = np.abs((target_xy - view.anchor[:2]) @ u).max()
            end = push.start[:2] + u * (push.length + PUSHER_REACH + half)  # the target's centre at the end
            assert _room_to_wall(end, u) >= half + WALL_GAP - 1e-6


def test_a_free_target_mid_table_may_be_pushed_through_its_full_length_every_way() -> None:
    """Alone in the middle of the table, the target is a full push (10 cm) from every wall's finger
    room, whichever direction the rule pushes it along: the wall limit of one direction does not
    carry over to the next."""
    from pushgraspthrow.pushing.singulation import _through

    view, target_xy = _view([(0.45, 0.0)])
    xy = view.heightmap.grid.to_world(np.argwhere(np.ones(view.heightmap.grid.shape, bool)))
    first = list(_through(view.anchor[:2], view.heightmap.height, xy, target_xy))[:12]
    assert len({round(p.direction, 6) for p in first}) == 12  # the diagonals start too near the target
    assert all(p.length == pytest.approx(0.1) and p.start[2] == PUSH_Z for p in first)


def test_a_drag_never_presses_where_something_higher_stands_under_the_jaws() -> None:
    """The closed jaws come down on the dragged object's top; a taller neighbour under their
    footprint would stop them first (and the object would not move), so no such drag is made."""
    from pushgraspthrow.pushing.singulation import DRAG_BEHIND, _drag

    centre, top = np.array([0.45, 0.0]), 0.05
    beside = _view([(0.45 - DRAG_BEHIND - 0.02, 0.0)])[0]  # behind the press point, under the jaws
    tall = beside.heightmap.grid.to_world(np.argwhere(beside.target.mask))
    assert _drag(centre, X, 0.1, top, tall) is None
    assert _drag(centre, X, 0.1, top, tall + [0.0, 0.1]).drag  # the same neighbour 10 cm aside


def test_no_drag_out_while_a_jaw_axis_is_free() -> None:
    """One neighbour on the +x face: the jaws can close along y, so the network's doubt is not
    about room, and the rule does not drag."""
    view, _ = _view([(0.45, 0.0), (0.505, 0.0)])
    assert not heuristic_push(view).drag


def test_a_tall_neighbour_under_the_palm_blocks_a_jaw_axis_that_the_fingers_clear() -> None:
    """Closing along y, the fingers stand 2.5-7.5 cm either side of the target and within 2.5 cm
    across; the palm reaches 10 cm along and 3.5 cm across. A tall neighbour 3 cm off the axis
    misses the fingers but not the palm."""
    from pushgraspthrow.pushing.singulation import _blocked_axes

    centre, axis, none = np.array([0.45, 0.0]), np.array([0.0, 1.0]), np.empty((0, 2))
    assert not _blocked_axes(centre, [(axis, 0.025)], none, under_palm=none)
    ((_, blocker, perp),) = _blocked_axes(centre, [(axis, 0.025)], none, under_palm=np.array([[0.48, 0.06]]))
    assert blocker == pytest.approx([0.48, 0.06]) and abs(perp[0]) == pytest.approx(1.0)
    assert not _blocked_axes(centre, [(axis, 0.025)], none, under_palm=np.array([[0.49, 0.06]]))  # 4 cm off


def test_under_palm_is_what_stands_higher_than_the_palm_at_the_grasp() -> None:
    """A 5 cm target is grasped with the TCP 2.5 cm up, the palm's underside 7.1 cm above that:
    a 10 cm neighbour is under the palm, a 5 cm one is not, and the target itself never is."""
    from pushgraspthrow.pushing.singulation import _under_palm

    view, _ = _view([(0.45, 0.0), (0.45, 0.06), (0.45, -0.06)])
    hm = view.heightmap
    xy = hm.grid.to_world(np.indices(hm.height.shape).transpose(1, 2, 0))
    tall = (np.abs(xy[..., 0] - 0.45) < 0.025) & (np.abs(xy[..., 1] - 0.06) < 0.025)
    hm.height[tall] = 0.10
    near = view.target.mask
    cells = _under_palm(view, xy.reshape(-1, 2), near)
    assert len(cells) == tall.sum() and (cells[:, 1] > 0.03).all()


def test_a_blocker_off_the_axis_line_is_pushed_further_off_it() -> None:
    """A neighbour that blocks the y axis 1 cm to the +x side of it is pushed on toward +x, out of the
    corridor the short way, not back across it."""
    from pushgraspthrow.pushing.singulation import _blocker_push

    view, _ = _view([(0.45, 0.0), (0.46, 0.065)])
    hm = view.heightmap
    occupied = hm.grid.to_world(np.argwhere(hm.height > 0.01))
    target_near = hm.grid.to_world(np.argwhere(view.target.mask))
    push = next(
        _blocker_push(
            np.array([0.46, 0.065]),
            np.array([-1.0, 0.0]),
            occupied,
            np.empty((0, 2)),
            target_near,
            centre=np.array([0.45, 0.0]),
        ),
        None,
    )
    assert push is not None and math.cos(push.direction) == pytest.approx(1.0)


def test_a_blocker_that_no_push_reaches_is_dragged_off_the_axis_by_its_top() -> None:
    """A blocker 1 cm off the y axis: its drag presses on its top (no free table is needed beside
    it) and pulls it on toward +x, out of the jaws' corridor; against the wall the drag would be
    cut too short to clear the corridor, and none is made."""
    from pushgraspthrow.pushing.singulation import BLOCKER_DRAG, _blocker_drag

    view, _ = _view([(0.45, 0.0), (0.46, 0.065)])
    hm = view.heightmap
    others = hm.grid.to_world(np.argwhere((hm.height > 0.01) & ~view.target.mask))
    drag = next(_blocker_drag(hm, np.array([0.46, 0.065]), np.array([-1.0, 0.0]), np.array([0.45, 0.0]), others))
    assert drag.drag and math.cos(drag.direction) == pytest.approx(1.0) and drag.length >= BLOCKER_DRAG
    assert drag.start[2] == pytest.approx(0.05) and np.linalg.norm(drag.start[:2] - [0.46, 0.065]) < 0.01
    view, _ = _view([(0.56, 0.0), (0.57, 0.065)])  # the blocker 5.5 cm from the far wall (x = 0.65)
    hm = view.heightmap
    others = hm.grid.to_world(np.argwhere((hm.height > 0.01) & ~view.target.mask))
    assert (
        next(_blocker_drag(hm, np.array([0.57, 0.065]), np.array([-1.0, 0.0]), np.array([0.56, 0.0]), others), None)
        is None
    )


def test_a_drag_out_is_the_first_whose_predicted_scene_perception_rates_graspable() -> None:
    """Neighbours on three sides: the rule asks ``view.graspable`` about the scene each drag
    would leave (target and mask moved, its old place free) and makes the first it accepts."""
    view, target_cells = _view([(0.45, 0.0), (0.45, 0.055), (0.45, -0.055), (0.505, 0.0)])
    asked = []

    def graspable(heightmap: Heightmap, mask: np.ndarray) -> bool:
        asked.append((heightmap.height.copy(), mask))
        return len(asked) == 3

    view.graspable = graspable
    drag = heuristic_push(view)
    assert drag.drag and len(asked) == 3
    height, mask = asked[-1]
    moved = view.heightmap.grid.to_world(np.argwhere(mask)).mean(axis=0) - target_cells.mean(axis=0)
    u = np.array([math.cos(drag.direction), math.sin(drag.direction)])
    assert moved @ u == pytest.approx(np.linalg.norm(moved), abs=1e-3) and 0.05 < np.linalg.norm(moved) < 0.13
    assert height[mask] == pytest.approx(0.05) and mask.sum() == view.target.mask.sum()
    row, col = view.heightmap.grid.to_cell(np.array([0.45, 0.0]))
    assert height[row, col] == 0.0  # the target left its old place


def test_no_drag_out_where_perception_rates_no_predicted_scene_graspable() -> None:
    view, _ = _view([(0.45, 0.0), (0.45, 0.055), (0.45, -0.055), (0.505, 0.0)])
    view.graspable = lambda heightmap, mask: False
    assert not heuristic_push(view).drag


def test_pushes_along_the_same_line_the_same_way_are_alike() -> None:
    """A push that starts further back on a futile push's line covers the same ground first; one
    on a line 3 cm aside, turned 30 deg, higher, or a drag is another push."""
    from pushgraspthrow.pushing.singulation import _alike

    push = Push(np.array([0.45, 0.0, PUSH_Z]), 0.0, 0.1)
    assert _alike(Push(np.array([0.42, 0.01, PUSH_Z]), math.radians(10), 0.15), push)
    assert not _alike(Push(np.array([0.45, 0.03, PUSH_Z]), 0.0, 0.1), push)
    assert not _alike(Push(np.array([0.45, 0.0, PUSH_Z]), math.radians(30), 0.1), push)
    assert not _alike(Push(np.array([0.45, 0.0, PUSH_Z + 0.02]), 0.0, 0.1), push)
    assert not _alike(Push(np.array([0.45, 0.0, PUSH_Z]), 0.0, 0.1, drag=True), push)


def test_the_rule_does_not_repeat_a_push_like_one_that_changed_nothing() -> None:
    """The same view again after its push changed nothing: the rule makes its next push unlike
    that one; with every push it has futile, it makes its first again."""
    from dataclasses import replace

    from pushgraspthrow.pushing.singulation import _alike, _candidates

    view, _ = _view([(0.45, 0.0), (0.45, 0.055), (0.40, -0.06)])
    view.target = replace(view.target, visibility=0.9)  # partly seen: no drag out
    first = heuristic_push(view)
    view.futile = (first,)
    second = heuristic_push(view)
    assert not _alike(second, first)
    assert any(_same(second, push) for push in _candidates(view))  # one of the rule's own, not made up
    view.futile = tuple(_candidates(view))
    assert _same(heuristic_push(view), first)


def _same(a: Push, b: Push) -> bool:
    return np.array_equal(a.start, b.start) and (a.direction, a.length, a.drag) == (b.direction, b.length, b.drag)
