"""The ray-cast RGB-D camera: z-depth, Xtion-class intrinsics, consistent extrinsics."""

from __future__ import annotations

import numpy as np
import pytest

from pushgraspthrow.errors import ConfigError
from pushgraspthrow.perception.camera import CameraIntrinsics, RayCastCamera
from pushgraspthrow.sim.cell import WorkCell
from pushgraspthrow.sim.scenario import single_object
from pushgraspthrow.viz import FrameRenderer


def test_depth_is_z_depth_of_a_plane_at_known_distance() -> None:
    cell = WorkCell(None)
    frame = RayCastCamera(cell.model, "topdown", 160, 120).render(cell.data)
    # the camera is 0.75 m above the table: every table pixel, centre or corner, reads 0.75 m
    table = frame.depth[(frame.depth > 0.74)]
    assert table.size > 0.5 * frame.depth.size
    np.testing.assert_allclose(table, 0.75, atol=1e-5)
    assert frame.depth[0, 0] == pytest.approx(0.75, abs=1e-5)  # a corner ray is longer, its z-depth is not


def test_xtion_class_field_of_view() -> None:
    k = CameraIntrinsics.from_fovy(640, 480, 45.0)
    fovx = 2 * np.degrees(np.arctan(k.width / 2 / k.fx))
    assert fovx == pytest.approx(58.0, abs=0.5)
    with pytest.raises(ConfigError):
        CameraIntrinsics.from_fovy(0, 480, 45.0)


def test_back_projection_finds_the_object_top() -> None:
    cell = WorkCell(single_object(xy=(0.5, 0.1)))
    cam = RayCastCamera(cell.model, "topdown")
    frame = cam.render(cell.data)
    k, pose = frame.intrinsics, frame.world_from_camera
    green = (frame.rgb[..., 1] > 120) & (frame.rgb[..., 0] < 80)
    v, u = np.nonzero(green)
    z = frame.depth[v, u]
    points_cam = np.stack([(u + 0.5 - k.cx) / k.fx * z, (v + 0.5 - k.cy) / k.fy * z, z], axis=-1)
    points = points_cam @ pose[:3, :3].T + pose[:3, 3]
    np.testing.assert_allclose(points.mean(axis=0), [0.5, 0.1, 0.05], atol=3e-3)


def test_unknown_camera_is_a_clear_error() -> None:
    with pytest.raises(ConfigError, match="available"):
        RayCastCamera(WorkCell(None).model, "nope")


def test_raycast_frame_renderer_needs_no_opengl() -> None:
    cell = WorkCell(single_object())
    renderer = FrameRenderer(cell.model, "closeup", 64, 48, backend="raycast")
    frame = renderer.render(cell.data)
    assert renderer.backend == "raycast" and frame.shape == (48, 64, 3) and frame.dtype == np.uint8
    assert frame.std() > 5  # not a blank image
