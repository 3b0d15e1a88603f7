"""A simulated RGB-D camera that needs no OpenGL: one ray per pixel with ``mujoco.mj_multiRay``.

Frames follow the usual real-camera conventions so that perception code can take a real sensor
unchanged: depth is z-depth in metres (distance along the optical axis, not along the ray), 0
where there is no return; intrinsics are pinhole (fx, fy, cx, cy); the extrinsic
``world_from_camera`` is a 4x4 transform in the OpenCV camera convention (x right, y down,
z forward). Colour is the hit geom's colour with Lambertian shading from a fixed overhead light.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np

from pushgraspthrow.errors import ConfigError

_LIGHT_DIR = np.array([0.2, 0.3, 1.0]) / np.linalg.norm([0.2, 0.3, 1.0])  # towards the light
_MJ_TO_CV = np.diag([1.0, -1.0, -1.0])  # MuJoCo cameras look along -z with y up


@dataclass(frozen=True)
class CameraIntrinsics:
    """Pinhole intrinsics of a ``width`` x ``height`` image [pixels]."""

    width: int
    height: int
    fx: float
    fy: float
    cx: float
    cy: float

    @classmethod
    def from_fovy(cls, width: int, height: int, fovy_deg: float) -> CameraIntrinsics:
        """Square-pixel intrinsics from the vertical field of view (Xtion: 45 deg at 4:3)."""
        if width < 1 or height < 1:
            raise ConfigError(f"camera size: expected positive width and height, got {width}x{height}")
        if not 1.0 <= fovy_deg <= 170.0:
            raise ConfigError(f"camera fovy: expected degrees in [1, 170], got {fovy_deg}")
        f = (height / 2) / math.tan(math.radians(fovy_deg) / 2)
        return cls(width, height, f, f, width / 2, height / 2)

    @property
    def matrix(self) -> np.ndarray:
        """The 3x3 camera matrix K."""
        return np.array([[self.fx, 0, self.cx], [0, self.fy, self.cy], [0, 0, 1.0]])


@dataclass
class RGBDFrame:
    """One RGB-D capture: colour (H, W, 3) uint8, z-depth (H, W) float32 [m], calibration."""

    rgb: np.ndarray
    depth: np.ndarray
    intrinsics: CameraIntrinsics
    world_from_camera: np.ndarray


class RayCastCamera:
    """Ray-cast RGB-D rendering of a named MuJoCo camera.

    Args:
        model: compiled model.
        camera: name of the camera in the model (its pose and vertical fov are used).
        width, height: image size in pixels (Xtion: 640x480; 320x240 keeps rendering fast).
        geom_groups: geom groups that are visible (default: 0 static, 1 robot, 2 objects).
    """

    def __init__(self, model: mujoco.MjModel, camera: str = "topdown", width: int = 320, height: int = 240,
                 geom_groups: tuple[int, ...] = (0, 1, 2)) -> None:
        try:
            self.cam_id = model.camera(camera).id
        except KeyError:
            names = [model.camera(i).name for i in range(model.ncam)]
            raise ConfigError(f"camera {camera!r} not in the model; available: {names}") from None
        self.model = model
        self.intrinsics = CameraIntrinsics.from_fovy(width, height, float(model.cam_fovy[self.cam_id]))
        k = self.intrinsics
        u, v = np.meshgrid(np.arange(width) + 0.5, np.arange(height) + 0.5)
        # rays in the OpenCV camera frame with unit optical-axis component: hit distance = z-depth
        self._rays_cv = np.stack([(u - k.cx) / k.fx, (v - k.cy) / k.fy, np.ones_like(u)], axis=-1).reshape(-1, 3)
        self._groups = np.array([1 if g in geom_groups else 0 for g in range(6)], dtype=np.uint8)
        n = width * height
        self._geomid = np.zeros(n, dtype=np.int32)
        self._dist = np.zeros(n)
        self._normal = np.zeros(3 * n)
        rgba = model.geom_rgba.copy()
        has_mat = model.geom_matid >= 0
        rgba[has_mat] = model.mat_rgba[model.geom_matid[has_mat]]
        self._geom_rgb = rgba[:, :3]

    def world_from_camera(self, data: mujoco.MjData) -> np.ndarray:
        """4x4 pose of the camera (OpenCV convention) in the world frame."""
        t = np.eye(4)
        t[:3, :3] = data.cam_xmat[self.cam_id].reshape(3, 3) @ _MJ_TO_CV
        t[:3, 3] = data.cam_xpos[self.cam_id]
        return t

    def render(self, data: mujoco.MjData) -> RGBDFrame:
        """Capture depth and colour from the current (forward-computed) state of ``data``."""
        pose = self.world_from_camera(data)
        rays = self._rays_cv @ pose[:3, :3].T
        mujoco.mj_multiRay(self.model, data, pose[:3, 3], rays.reshape(-1), self._groups, 1, -1,
                           self._geomid, self._dist, self._normal, len(rays), 50.0)
        k = self.intrinsics
        hit = self._geomid >= 0
        depth = np.where(hit, self._dist, 0.0).astype(np.float32).reshape(k.height, k.width)
        normals = self._normal.reshape(-1, 3)
        shade = 0.35 + 0.65 * np.clip(normals @ _LIGHT_DIR, 0.0, 1.0)
        rgb = np.zeros((len(rays), 3))
        rgb[hit] = self._geom_rgb[self._geomid[hit]] * shade[hit, None]
        rgb = (np.clip(rgb, 0, 1) * 255).astype(np.uint8).reshape(k.height, k.width, 3)
        return RGBDFrame(rgb=rgb, depth=depth, intrinsics=k, world_from_camera=pose)
