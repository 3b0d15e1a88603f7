"""Perception from RGB-D only: heightmap geometry, target detection vs ground truth, bad input."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from pushgraspthrow.errors import ConfigError
from pushgraspthrow.perception.camera import RayCastCamera, RGBDFrame
from pushgraspthrow.perception.heightmap import HeightmapBuilder
from pushgraspthrow.perception.target import TargetModel, detect_target
from pushgraspthrow.scenes import sample_cubic
from pushgraspthrow.sim.cell import WorkCell
from pushgraspthrow.sim.layout import TABLE_Z
from pushgraspthrow.sim.scenario import ObjectSpec, Scenario, single_object


def _frame(scenario: Scenario) -> tuple[WorkCell, RGBDFrame]:
    cell = WorkCell(scenario)
    return cell, RayCastCamera(cell.model, "topdown").render(cell.data)


def test_heightmap_of_a_cube_has_its_height_and_footprint() -> None:
    cell, frame = _frame(single_object(xy=(0.42, 0.07)))
    hm = HeightmapBuilder(frame.intrinsics).build(frame)
    r, c = hm.grid.to_cell(np.array([0.42, 0.07]))
    assert hm.height[r, c] == pytest.approx(0.05, abs=1e-3)
    footprint = (hm.height > 0.04).sum() * hm.grid.size**2
    assert footprint == pytest.approx(0.05 * 0.05, rel=0.2)
    assert hm.height[hm.grid.to_cell(np.array([0.3, -0.15]))[0], hm.grid.to_cell(np.array([0.3, -0.15]))[1]] < 1e-3


@pytest.mark.parametrize("seed", range(4))
def test_target_found_by_colour_matches_ground_truth(seed: int) -> None:
    cell, frame = _frame(sample_cubic(np.random.default_rng(seed)))
    det = detect_target(HeightmapBuilder(frame.intrinsics).build(frame))
    truth = cell.object_pos(cell.scenario.target_index)
    assert det.visible and det.visibility > 0.9
    np.testing.assert_allclose(det.position[:2], truth[:2], atol=4e-3)
    assert det.position[2] == pytest.approx(0.05, abs=2e-3)  # the top of the 5 cm cube


def _covered(fraction: float) -> Scenario:
    """The target under a floating lid that hides ``fraction`` of it (a perception-only scene)."""
    base = single_object(xy=(0.45, 0.0))
    lid_x = 0.45 - 0.025 - 0.05 + 0.05 * fraction
    lid = ObjectSpec(
        name="lid",
        shape="box",
        size=(0.05, 0.05, 0.005),
        mass=0.1,
        friction=0.5,
        rgba=(0.8, 0.2, 0.2, 1.0),
        pos=(lid_x, 0.0, 0.08),
    )
    return Scenario(objects=[*base.objects, lid], target="target")


def test_partly_and_fully_hidden_targets() -> None:
    _, frame = _frame(_covered(0.5))
    half = detect_target(HeightmapBuilder(frame.intrinsics).build(frame))
    assert half.visible and 0.35 < half.visibility < 0.65
    _, frame = _frame(_covered(1.0))
    hidden = detect_target(HeightmapBuilder(frame.intrinsics).build(frame))
    assert not hidden.visible and hidden.position is None and not hidden.mask.any()


def test_depth_holes_are_handled() -> None:
    cell, frame = _frame(single_object(xy=(0.45, 0.0)))
    rng = np.random.default_rng(0)
    depth = frame.depth.copy()
    holes = rng.random(depth.shape) < 0.15
    depth[holes] = 0.0
    depth[rng.random(depth.shape) < 0.05] = np.nan
    hm = HeightmapBuilder(frame.intrinsics).build(dataclasses.replace(frame, depth=depth))
    assert np.isfinite(hm.height).all()
    det = detect_target(hm)
    assert det.visible
    np.testing.assert_allclose(det.position[:2], cell.object_pos(0)[:2], atol=5e-3)


def test_no_depth_at_all_reports_no_target() -> None:
    _, frame = _frame(single_object())
    blind = dataclasses.replace(frame, depth=np.zeros_like(frame.depth))
    hm = HeightmapBuilder(frame.intrinsics).build(blind)
    assert hm.filled.all() and not detect_target(hm).visible


@pytest.mark.parametrize(
    ("change", "match"),
    [
        (lambda f: dataclasses.replace(f, depth=f.depth[:, :-1]), "rgb: expected uint8 of shape"),
        (lambda f: dataclasses.replace(f, depth=(f.depth * 1000).astype(np.uint16)), "depth: expected a 2-D float"),
        (lambda f: dataclasses.replace(f, rgb=f.rgb.astype(np.float32)), "rgb: expected uint8"),
        (
            lambda f: dataclasses.replace(f, intrinsics=dataclasses.replace(f.intrinsics, width=640)),
            "intrinsics are for",
        ),
        (lambda f: dataclasses.replace(f, world_from_camera=np.eye(3)), "world_from_camera"),
        (lambda f: dataclasses.replace(f, world_from_camera=f.world_from_camera * 2), "orthonormal"),
    ],
)
def test_bad_frames_get_clear_errors(change, match: str) -> None:
    _, frame = _frame(single_object())
    builder = HeightmapBuilder(frame.intrinsics)
    with pytest.raises(ConfigError, match=match):
        builder.build(change(frame))


def test_bad_target_model() -> None:
    with pytest.raises(ConfigError, match="rgb"):
        TargetModel(rgb=(2.0, 0.0, 0.0))
    with pytest.raises(ConfigError, match="height"):
        TargetModel(height=float("nan"))


def test_target_model_of_an_object_knows_its_height() -> None:
    """The model a user gives (colour, top area, height), here read off a scenario's target."""
    target = single_object().objects[0]
    model = TargetModel.for_object(target)
    assert model.height == pytest.approx(2 * target.half_height)


def test_a_tilted_calibration_is_levelled_against_the_table() -> None:
    """A camera believed 1 deg off its true tilt sees the table tilted and every point ~1.3 cm off; the
    levelled cloud lies on the table again, and the cube where it stands. A calibrated cloud is untouched."""
    from scipy.spatial.transform import Rotation

    from pushgraspthrow.perception.heightmap import level_to_table

    cell, frame = _frame(single_object(xy=(0.42, 0.07)))
    true = HeightmapBuilder(frame.intrinsics).build(frame)
    error = np.eye(4)
    error[:3, :3] = Rotation.from_euler("xy", [1.0, -0.8], degrees=True).as_matrix()
    believed = dataclasses.replace(frame, world_from_camera=frame.world_from_camera @ error)
    raw = HeightmapBuilder(frame.intrinsics, level=False, register=False).build(believed)
    levelled = HeightmapBuilder(frame.intrinsics, register=False).build(believed)
    cube = true.height > 0.04
    assert np.abs(raw.height[cube] - true.height[cube]).mean() > 0.01  # the cube seen off its place
    assert np.abs(levelled.height[cube] - true.height[cube]).mean() < 0.002
    assert np.abs(levelled.height[~cube & (true.height < 0.001)]).max() < 0.002  # the table at its height
    points = np.random.default_rng(0).uniform([0.2, -0.3, 0.0], [0.7, 0.3, 0.0], (2000, 3))
    points[:, 2] += TABLE_Z
    assert level_to_table(points, np.array([0.45, 0.0, 0.75])) is points  # level already: left as it is


@pytest.mark.parametrize("shift, turn_deg", [((0.01, -0.006), 0.0), ((0.0, 0.0), 1.0), ((-0.007, 0.008), -0.9)])
def test_a_shifted_or_turned_calibration_is_registered_against_the_walls(shift, turn_deg: float) -> None:
    """A camera believed up to 1 cm off along the table or 1 deg turned about the vertical (what the table
    cannot show) sees the cube off its place; the walls' outer edges put it back within a millimetre or
    two, and leave a calibrated camera's cloud exactly as it is."""
    from scipy.spatial.transform import Rotation

    from pushgraspthrow.perception.heightmap import register_to_walls

    cell, frame = _frame(single_object(xy=(0.6, 0.15)))  # 17 cm from the centre: 3 mm off per degree
    true = HeightmapBuilder(frame.intrinsics).build(frame)
    assert np.array_equal(true.height, HeightmapBuilder(frame.intrinsics, register=False).build(frame).height)
    error = np.eye(4)
    error[:3, :3] = Rotation.from_euler("z", turn_deg, degrees=True).as_matrix()
    error[:3, 3] = error[:3, :3] @ np.array([*shift, 0.0])  # in the camera's frame, x and y along the table
    believed = dataclasses.replace(frame, world_from_camera=frame.world_from_camera @ error)
    raw = HeightmapBuilder(frame.intrinsics, register=False).build(believed)
    registered = HeightmapBuilder(frame.intrinsics).build(believed)

    def centre(hm) -> np.ndarray:
        return np.argwhere(hm.height > 0.04).mean(axis=0) * hm.grid.size

    off, left = np.linalg.norm(centre(raw) - centre(true)), np.linalg.norm(centre(registered) - centre(true))
    assert off > 0.0025  # the cube seen off its place
    assert left < 0.0015 and left < off / 3
    points = np.random.default_rng(0).uniform([0.2, -0.3, 0.0], [0.7, 0.3, 0.0], (2000, 3))
    assert register_to_walls(points) is points  # no wall tops among them: left as they are


def test_a_wall_edge_line_ignores_what_lies_on_the_wall() -> None:
    """Edge bins where something lies on a wall's top stand out; the line through the others is kept."""
    from pushgraspthrow.perception.heightmap import _robust_line

    v = np.linspace(-0.17, 0.17, 34)
    u = 0.003 - 0.012 * v + np.random.default_rng(0).uniform(-5e-4, 5e-4, 34)
    u[5:14] += 0.015  # nine bins of a sponge lying across the wall, past its outer edge
    a, b = _robust_line(v, u)
    assert a == pytest.approx(0.003, abs=5e-4) and b == pytest.approx(-0.012, abs=1e-3)
    assert _robust_line(v[:8], u[:8]) is None  # too little of the wall seen
