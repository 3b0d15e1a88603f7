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
_CUBE_CORNERS = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], dtype=float)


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

    def __init__(
        self,
        model: mujoco.MjModel,
        camera: str = "topdown",
        width: int = 320,
        height: int = 240,
        geom_groups: tuple[int, ...] = (0, 1, 2),
    ) -> None:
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

    def render(self, data: mujoco.MjData, pixels: np.ndarray | None = None) -> RGBDFrame:
        """Capture depth and colour from the current (forward-computed) state of ``data``.

        ``pixels`` (flat indices, row-major) casts only those rays; the others read as no return
        (depth 0, black). A heightmap needs only the pixels that see its grid
        (:meth:`~pushgraspthrow.perception.heightmap.HeightmapBuilder.pixels`), and gets the same
        heightmap from them.
        """
        pose = self.world_from_camera(data)
        k = self.intrinsics
        index = np.arange(k.width * k.height) if pixels is None else np.asarray(pixels, dtype=np.int64)
        rays = self._rays_cv[index] @ pose[:3, :3].T
        n = len(rays)
        geomid, dist, normal = self._geomid[:n], self._dist[:n], self._normal[: 3 * n]
        mujoco.mj_multiRay(
            self.model, data, pose[:3, 3], rays.reshape(-1), self._groups, 1, -1, geomid, dist, normal, n, 50.0
        )
        return self._frame(pose, index, geomid, dist, normal)

    def _frame(
        self, pose: np.ndarray, index: np.ndarray, geomid: np.ndarray, dist: np.ndarray, normal: np.ndarray
    ) -> RGBDFrame:
        """The RGB-D frame of the hits of the rays through pixels ``index``."""
        k = self.intrinsics
        hit = geomid >= 0
        depth = np.zeros(k.width * k.height, np.float32)
        depth[index] = np.where(hit, dist, 0.0)
        shade = 0.35 + 0.65 * np.clip(normal.reshape(-1, 3)[hit] @ _LIGHT_DIR, 0.0, 1.0)
        rgb = np.zeros((k.width * k.height, 3), np.uint8)
        rgb[index[hit]] = (np.clip(self._geom_rgb[geomid[hit]] * shade[:, None], 0, 1) * 255).astype(np.uint8)
        return RGBDFrame(
            rgb=rgb.reshape(k.height, k.width, 3),
            depth=depth.reshape(k.height, k.width),
            intrinsics=k,
            world_from_camera=pose,
        )


_STATIC_FRAMES: dict[bytes, RGBDFrame] = {}


class SceneCachedCamera(RayCastCamera):
    """A :class:`RayCastCamera` that casts each frame's rays only where something can have moved.

    What the static geom groups (``static_groups``, default 0: table, walls, basket) show is cast
    once per camera pose (and basket pose) and kept; each frame then casts only the rays that pass
    within a movable geom's bounding sphere, against the movable groups alone, and keeps the nearer
    hit. The frames are those of :class:`RayCastCamera` with the same groups: a ray that misses
    every bounding sphere can hit nothing that moves. For a cell whose robot waits out of view
    (the fast training simulator) this casts a few thousand rays a frame instead of ~55,000.
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        camera: str = "topdown",
        width: int = 320,
        height: int = 240,
        geom_groups: tuple[int, ...] = (0, 1, 2),
        static_groups: tuple[int, ...] = (0,),
    ) -> None:
        super().__init__(model, camera, width, height, geom_groups)
        visible = self._groups.astype(bool)
        static = np.zeros(6, bool)
        static[list(static_groups)] = True
        self._static_groups = (visible & static).astype(np.uint8)
        self._moving_groups = (visible & ~static).astype(np.uint8)
        groups = model.geom_group
        self._moving_geoms = np.flatnonzero(self._moving_groups[np.clip(groups, 0, 5)].astype(bool))
        self._static_geoms = np.flatnonzero(self._static_groups[np.clip(groups, 0, 5)].astype(bool))

    def render(self, data: mujoco.MjData, pixels: np.ndarray | None = None) -> RGBDFrame:
        pose = self.world_from_camera(data)
        k = self.intrinsics
        index = np.arange(k.width * k.height) if pixels is None else np.asarray(pixels, dtype=np.int64)
        static = self._static_frame(data, pose, index)
        rgb, depth = static.rgb.copy(), static.depth.copy()
        near = index[self._near_moving(data, pose)[index]]
        if len(near):
            m = len(near)
            rays = self._rays_cv[near] @ pose[:3, :3].T
            gid, dst, nrm = np.zeros(m, np.int32), np.zeros(m), np.zeros(3 * m)
            mujoco.mj_multiRay(
                self.model, data, pose[:3, 3], rays.reshape(-1), self._moving_groups, 1, -1, gid, dst, nrm, m, 50.0
            )
            flat_depth = depth.reshape(-1)
            nearer = (gid >= 0) & ((flat_depth[near] == 0) | (dst < flat_depth[near]))
            pix = near[nearer]
            flat_depth[pix] = dst[nearer]
            shade = 0.35 + 0.65 * np.clip(nrm.reshape(-1, 3)[nearer] @ _LIGHT_DIR, 0.0, 1.0)
            colour = np.clip(self._geom_rgb[gid[nearer]] * shade[:, None], 0, 1) * 255
            rgb.reshape(-1, 3)[pix] = colour.astype(np.uint8)
        return RGBDFrame(rgb=rgb, depth=depth, intrinsics=k, world_from_camera=pose)

    def _static_frame(self, data: mujoco.MjData, pose: np.ndarray, index: np.ndarray) -> RGBDFrame:
        """The frame of the static groups alone at these pixels: cast once per pose and static
        scene (shared by the cameras of every cell with the same static geoms, e.g. episodes)."""
        m, g = self.model, self._static_geoms
        key = b"".join(
            a.tobytes()
            for a in (
                pose,
                index,
                m.geom_type[g],
                m.geom_size[g],
                data.geom_xpos[g],
                data.geom_xmat[g],
                self._geom_rgb[g],
            )
        )
        frame = _STATIC_FRAMES.get(key)
        if frame is None:
            n = len(index)
            gid, dst, nrm = np.zeros(n, np.int32), np.zeros(n), np.zeros(3 * n)
            rays = self._rays_cv[index] @ pose[:3, :3].T
            mujoco.mj_multiRay(
                m, data, pose[:3, 3], rays.reshape(-1), self._static_groups, 1, -1, gid, dst, nrm, n, 50.0
            )
            frame = self._frame(pose, index, gid, dst, nrm)
            _STATIC_FRAMES.clear()  # one static scene at a time is what a training process sees
            _STATIC_FRAMES[key] = frame
        return frame

    def _near_moving(self, data: mujoco.MjData, pose: np.ndarray) -> np.ndarray:
        """(H * W) mask of the pixels whose rays can meet a movable geom: those inside the image
        box of the projection of each movable geom's bounding cube (its bounding sphere's)."""
        k = self.intrinsics
        mask = np.zeros((k.height, k.width), bool)
        g = self._moving_geoms
        if len(g):
            centres = (data.geom_xpos[g] - pose[:3, 3]) @ pose[:3, :3]  # camera frame, z forward
            corners = centres[:, None, :] + self.model.geom_rbound[g][:, None, None] * _CUBE_CORNERS[None]
            z = np.maximum(corners[..., 2], 1e-6)
            u, v = corners[..., 0] / z * k.fx + k.cx, corners[..., 1] / z * k.fy + k.cy
            ahead = (corners[..., 2] > 1e-6).all(axis=1)
            lo_u = np.clip(np.floor(u.min(axis=1)) - 1, 0, k.width).astype(int)
            hi_u = np.clip(np.ceil(u.max(axis=1)) + 1, 0, k.width).astype(int)
            lo_v = np.clip(np.floor(v.min(axis=1)) - 1, 0, k.height).astype(int)
            hi_v = np.clip(np.ceil(v.max(axis=1)) + 1, 0, k.height).astype(int)
            for i in range(len(g)):
                if ahead[i]:
                    mask[lo_v[i] : hi_v[i], lo_u[i] : hi_u[i]] = True
                else:  # reaches behind the camera: any ray may meet it
                    mask[:] = True
        return mask.reshape(-1)


def robot_camera(model: mujoco.MjModel, fast: bool) -> RayCastCamera:
    """The robot's top-down camera: in the full arm's cell every group, in the fast simulator's (whose free
    gripper waits out of view) a :class:`SceneCachedCamera` of the table and the objects alone."""
    return SceneCachedCamera(model, "topdown", geom_groups=(0, 2)) if fast else RayCastCamera(model, "topdown")


def calibration_corrects(fast: bool, camera_perturbed: bool) -> bool:
    """Whether a heightmap builder levels the table and registers the walls: the fast simulator's calibrated
    camera leaves those corrections nothing to find, unless its pose is perturbed."""
    return not fast or camera_perturbed
