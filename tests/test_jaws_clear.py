"""The jaw-clearance check that gates the grasp-or-push decision (grasping.maps.jaws_clear)."""

from __future__ import annotations

import math

import numpy as np

from pushgraspthrow.grasping.maps import GraspMaps, jaws_clear, robust_target_grasp, target_grasp
from pushgraspthrow.perception.heightmap import Grid, Heightmap


def _boxes(*boxes: tuple[float, float, float]) -> Heightmap:
    """A heightmap of 5 cm cubes centred at (x, y) with heights h."""
    grid = Grid()
    height = np.zeros(grid.shape)
    xy = grid.to_world(np.indices(grid.shape).transpose(1, 2, 0))
    for x, y, h in boxes:
        height[(np.abs(xy[..., 0] - x) < 0.025) & (np.abs(xy[..., 1] - y) < 0.025)] = h
    return Heightmap(height, np.zeros((*grid.shape, 3), np.uint8), np.zeros(grid.shape, bool), grid)


def test_free_cube_is_clear_at_every_angle() -> None:
    hm = _boxes((0.45, 0.0, 0.05))
    angles = np.linspace(0, math.pi, 8, endpoint=False)
    assert jaws_clear(hm, np.full(8, 0.45), np.zeros(8), angles, np.full(8, 0.09)).all()


def test_neighbour_under_a_finger_blocks_only_that_axis() -> None:
    hm = _boxes((0.45, 0.0, 0.05), (0.45, 0.055, 0.05))  # a neighbour 5 mm off the target's +y face
    along_y, along_x = jaws_clear(hm, [0.45, 0.45], [0.0, 0.0], [math.pi / 2, 0.0], [0.09, 0.09])
    assert not along_y and along_x


def test_low_clutter_does_not_block() -> None:
    hm = _boxes((0.45, 0.0, 0.05), (0.45, 0.07, 0.008))  # a flat object under the finger's path
    assert jaws_clear(hm, 0.45, 0.0, math.pi / 2, 0.09).all()


def test_too_small_opening_lands_on_the_object_itself() -> None:
    hm = _boxes((0.45, 0.0, 0.05))
    assert not jaws_clear(hm, 0.45, 0.0, 0.0, 0.04).any()


def test_a_cell_counts_with_its_width() -> None:
    """A heightmap cell is a square, not its centre: pads 3 mm past the target's outermost cell
    centres come down 1 mm from its edge (inside the 2 mm margin), 6 mm past them clear."""
    hm = _boxes((0.45, 0.0, 0.05))
    reach = float(np.abs(hm.grid.to_world(np.argwhere(hm.height > 0))[:, 0] - 0.45).max())
    near, clear = jaws_clear(hm, [0.45, 0.45], [0.0, 0.0], [0.0, 0.0], [2 * (reach + 0.003), 2 * (reach + 0.006)])
    assert not near and clear


def test_with_the_targets_mask_nothing_else_lies_between_target_and_pad() -> None:
    """A 1.6 cm post 9 mm off the cube's +x face, inside a 12 cm opening along x: the fingers
    come down on free table, but closing they would squeeze the post in with the target; closing
    along y they pass it by."""
    target = (0.45, 0.0, 0.05)
    hm = _boxes(target)
    xy = hm.grid.to_world(np.indices(hm.grid.shape).transpose(1, 2, 0))
    hm.height[(np.abs(xy[..., 0] - 0.492) < 0.008) & (np.abs(xy[..., 1]) < 0.008)] = 0.04
    mask = _boxes(target).height > 0
    assert jaws_clear(hm, 0.45, 0.0, 0.0, 0.12).all()  # without the mask: only where the fingers land
    along_x, along_y = jaws_clear(
        hm, [0.45, 0.45], [0.0, 0.0], [0.0, math.pi / 2], [0.12, 0.09], target_mask=mask, squeeze=True
    )
    assert not along_x and along_y


def test_a_neighbour_beside_a_turned_targets_flank_is_squeezed_in() -> None:
    """A 2 x 12 cm bar turned 60 deg from the closing axis (x) and a post beside its flank, in the
    pads' band: the bar's ends reach further along x than the post, but outside the band, where
    the rigid pad never meets them; closing, the pad meets the post first."""
    grid = Grid()
    xy = grid.to_world(np.indices(grid.shape).transpose(1, 2, 0)) - np.array([0.45, 0.0])
    u = np.array([math.cos(math.pi / 3), math.sin(math.pi / 3)])
    bar = (np.abs(xy @ u) < 0.06) & (np.abs(xy @ np.array([-u[1], u[0]])) < 0.01)
    post = (xy[..., 0] > 0.027) & (xy[..., 0] < 0.037) & (xy[..., 1] > -0.012) & (xy[..., 1] < 0.0)
    assert not (bar & post).any()
    hm = Heightmap(
        np.where(bar | post, 0.03, 0.0), np.zeros((*grid.shape, 3), np.uint8), np.zeros(grid.shape, bool), grid
    )
    assert jaws_clear(hm, 0.45, 0.0, 0.0, 0.12).all()  # the fingers come down on free table
    assert not jaws_clear(hm, 0.45, 0.0, 0.0, 0.12, target_mask=bar, squeeze=True).any()


def test_a_neighbour_side_by_side_with_the_target_between_the_pads_is_not_clear() -> None:
    """Grasped near its +y edge, a cube's neighbour beside it (2 mm off that face) lies in the pads'
    band, as long along the closing axis (x) as the cube: the jaws would close on both, and may
    lift the neighbour. Centred on the cube, or beside a narrower post, the jaws close on the cube."""
    target = (0.45, 0.0, 0.05)
    hm, mask = _boxes(target, (0.45, 0.052, 0.05)), _boxes(target).height > 0
    near_edge, centred = jaws_clear(hm, [0.45, 0.45], [0.022, 0.0], [0.0, 0.0], [0.098, 0.098], target_mask=mask)
    assert jaws_clear(hm, 0.45, 0.022, 0.0, 0.098).all()  # the fingers come down on free table
    assert not near_edge and centred
    xy = hm.grid.to_world(np.indices(hm.grid.shape).transpose(1, 2, 0))
    hm.height[xy[..., 1] > 0.026] = 0.0
    hm.height[(np.abs(xy[..., 0] - 0.45) < 0.01) & (np.abs(xy[..., 1] - 0.037) < 0.01)] = 0.05  # a 2 cm post
    assert jaws_clear(hm, 0.45, 0.022, 0.0, 0.098, target_mask=mask).all()


def test_the_networks_own_opening_never_closes_on_a_neighbour_beside_the_target() -> None:
    """The network rates best a cell near the cube's edge by its neighbour, closing along x with its
    own (wide) opening: the jaws would grip both, so the grasp is made where they grip the cube alone."""
    target = (0.45, 0.0, 0.05)
    hm, mask = _boxes(target, (0.45, 0.052, 0.05)), _boxes(target).height > 0
    quality = np.where(mask, 0.5, 0.0).astype(np.float32)
    edge = tuple(hm.grid.to_cell(np.array([0.45, 0.018])))
    quality[edge] = 0.9
    maps = GraspMaps(quality, np.zeros(hm.grid.shape, np.float32), np.full(hm.grid.shape, 0.098, np.float32), hm.grid)
    grasp = target_grasp(maps, mask, hm, core_fraction=1.0)
    assert grasp is not None and grasp.quality == np.float32(0.5) and grasp.y < 0.018


def test_fingers_outside_the_walls_are_not_clear() -> None:
    hm = _boxes((0.62, 0.0, 0.05))  # 3 mm from the far wall (x = 0.65)
    across_wall, along_wall = jaws_clear(hm, [0.62, 0.62], [0.0, 0.0], [0.0, math.pi / 2], [0.09, 0.09])
    assert not across_wall and along_wall


def _rated_along_y(hm: Heightmap, mask: np.ndarray, width: float = 0.09) -> GraspMaps:
    """Grasp maps that rate the target's cells 0.5, its middle 0.9, with the jaws closing along y."""
    quality = np.where(mask, 0.5, 0.0).astype(np.float32)
    quality[tuple(np.argwhere(mask).mean(axis=0).round().astype(int))] = 0.9
    return GraspMaps(
        quality, np.full(hm.grid.shape, math.pi / 2, np.float32), np.full(hm.grid.shape, width, np.float32), hm.grid
    )


def test_target_grasp_skips_blocked_cells() -> None:
    """The network rates a blocked axis best; boxed in on all four sides, no jaw angle is clear."""
    target = (0.45, 0.0, 0.05)
    hm = _boxes(target, (0.45, 0.055, 0.05), (0.45, -0.055, 0.05), (0.505, 0.0, 0.05), (0.395, 0.0, 0.05))
    mask = _boxes(target).height > 0
    maps = _rated_along_y(hm, mask)
    assert target_grasp(maps, mask).quality == np.float32(0.9)  # the network alone would grasp
    assert target_grasp(maps, mask, hm) is None  # no clear cell: push first


def test_blocked_jaws_turn_to_close_across_the_free_faces() -> None:
    """A neighbour 5 mm off the cube's +y face: the network's y-closing grasp lands a finger on
    it, so the jaws turn a quarter to close along x (across the other pair of faces), snug,
    keeping the network's rating; with the network closing along x, nothing turns."""
    target = (0.45, 0.0, 0.05)
    hm = _boxes(target, (0.45, 0.055, 0.05))
    mask = _boxes(target).height > 0
    maps = _rated_along_y(hm, mask)
    assert not jaws_clear(hm, 0.45, 0.0, math.pi / 2, 0.09).any()
    grasp = target_grasp(maps, mask, hm)
    assert grasp is not None and grasp.quality == np.float32(0.9)
    assert abs(abs(grasp.turn) - math.pi / 2) < 1e-6 and min(grasp.angle, math.pi - grasp.angle) < 1e-6
    assert grasp.width < 0.09 and jaws_clear(hm, grasp.x, grasp.y, grasp.angle, grasp.width).all()
    maps.angle[:] = 0.0
    grasp = target_grasp(maps, mask, hm)
    assert grasp is not None and grasp.turn == 0.0 and grasp.width == np.float32(0.09)


def test_jaws_never_turn_onto_a_cubes_diagonal() -> None:
    """Neighbours off the cube's +y and +x faces: the diagonal is free, but a squeeze across
    corners turns the cube in the jaws; no grasp, push first."""
    target = (0.45, 0.0, 0.05)
    hm = _boxes(target, (0.45, 0.055, 0.05), (0.505, 0.0, 0.05))
    mask = _boxes(target).height > 0
    maps = _rated_along_y(hm, mask)
    assert jaws_clear(hm, 0.45, 0.0, 3 * math.pi / 4, 0.1).all()
    assert target_grasp(maps, mask, hm) is None


def test_targets_against_a_wall_have_no_clear_grasp_until_the_cubes_beside_them_move() -> None:
    """task1 #3 with the front cube gone, and #4's target alone in its corner: no jaw angle puts
    both fingers on free table (a wall or the cubes along the wall are in the way)."""
    from dataclasses import replace

    from pushgraspthrow.eval.suites import task1_scenarios
    from pushgraspthrow.perception.camera import RayCastCamera
    from pushgraspthrow.perception.heightmap import HeightmapBuilder
    from pushgraspthrow.sim.cell import WorkCell

    scenes = {s.name: s for s in task1_scenarios()}
    wall = scenes["task1-03-against-wall"]
    corner = scenes["task1-04-corner"]
    front_gone = replace(wall, objects=[o for o in wall.objects if o.pos[0] > wall.objects[0].pos[0] - 0.03])
    alone = replace(corner, objects=corner.objects[:1])
    angles = np.linspace(0, math.pi, 16, endpoint=False)
    for scene in (front_gone, alone):
        cell = WorkCell(scene)
        frame = RayCastCamera(cell.model, "topdown").render(cell.data)
        hm = HeightmapBuilder(frame.intrinsics).build(frame)
        x, y = scene.objects[0].pos[:2]
        for width in (0.07, 0.09, 0.12):
            assert not jaws_clear(hm, np.full(16, x), np.full(16, y), angles, np.full(16, width)).any()


def test_a_grasp_opens_snug_where_the_networks_opening_lands_on_a_neighbour() -> None:
    """A neighbour 5 cm off the target's +y face: a 12 cm opening along y lands a finger on it,
    an opening just wider than the target (5 cm + 2 x SNUG_CLEARANCE + a cell) comes down clear."""
    from pushgraspthrow.grasping.maps import SNUG_CLEARANCE, snug_opening

    hm = _boxes((0.45, 0.0, 0.05), (0.45, 0.10, 0.05))
    mask = _boxes((0.45, 0.0, 0.05)).height > 0
    maps = GraspMaps(
        np.where(mask, 0.9, 0.0).astype(np.float32),
        np.full(hm.grid.shape, math.pi / 2, np.float32),
        np.full(hm.grid.shape, 0.12, np.float32),
        hm.grid,
    )
    assert not jaws_clear(hm, 0.45, 0.0, math.pi / 2, 0.12).any()
    grasp = target_grasp(maps, mask, hm)
    assert grasp is not None and grasp.width < 0.12
    assert jaws_clear(hm, grasp.x, grasp.y, grasp.angle, grasp.width).all()
    target_xy = hm.grid.to_world(np.argwhere(mask))
    assert (
        grasp.width
        >= snug_opening(target_xy, [grasp.x], [grasp.y], [grasp.angle])[0]
        >= 0.05 + 2 * SNUG_CLEARANCE - 0.004
    )


def test_a_tall_neighbour_under_the_palm_blocks_a_grasp_a_low_one_does_not() -> None:
    """A 2 cm post 9 cm along the closing axis: beyond the fingers, under the palm (10 cm half
    length). A 5 cm cube's grasp comes down to 2.5 cm, the palm to 9.6 cm: a 12 cm post is in
    its way, a 6 cm one is not."""
    for post, clear in ((0.12, False), (0.06, True)):
        hm = _boxes((0.45, 0.0, 0.05))
        xy = hm.grid.to_world(np.indices(hm.grid.shape).transpose(1, 2, 0))
        hm.height[(np.abs(xy[..., 0] - 0.54) < 0.01) & (np.abs(xy[..., 1]) < 0.01)] = post
        assert bool(jaws_clear(hm, 0.45, 0.0, 0.0, 0.09)[0]) is clear


def test_a_robust_grasp_keeps_its_fingers_away_from_a_near_neighbour() -> None:
    """The network rates best (0.6) a cell 6 mm towards a neighbour 5.4 cm off the cube's +x face,
    closing along x: its snug jaws come down clear, a few mm from the neighbour, so the arm's error
    (3 mm, 2 deg) would often land a finger on it. The robust pick takes a 0.5 cell whose jaws
    keep clear under the error; with no error it is the best-rated clear grasp."""
    target = (0.45, 0.0, 0.05)
    hm, mask = _boxes(target, (0.554, 0.0, 0.05)), _boxes(target).height > 0
    quality = np.where(mask, 0.5, 0.0).astype(np.float32)
    quality[tuple(hm.grid.to_cell(np.array([0.456, 0.0])))] = 0.6
    maps = GraspMaps(quality, np.zeros(hm.grid.shape, np.float32), np.full(hm.grid.shape, 0.09, np.float32), hm.grid)
    best = target_grasp(maps, mask, hm, core_fraction=1.0)
    robust = robust_target_grasp(maps, mask, hm, 0.003, math.radians(2.0), core_fraction=1.0)
    assert best is not None and best.quality == np.float32(0.6) and best.x > 0.455
    assert robust is not None and robust.quality == np.float32(0.5) and robust.x < best.x
    assert robust_target_grasp(maps, mask, hm, 0.0, 0.0, core_fraction=1.0) == best
    assert robust_target_grasp(maps, mask, hm, 0.003, math.radians(2.0), 1.0, min_quality=0.5) == best
