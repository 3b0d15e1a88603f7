"""Pictures and videos of the cell: frame rendering, video recording and top-down snapshots.

Frames come from MuJoCo's OpenGL renderer when a GL context can be made (EGL, headless), and from
the ray-cast camera otherwise, so videos work on machines with no GPU and no display at all.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import imageio.v2 as imageio
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import mujoco
import numpy as np

from pushgraspthrow.perception.camera import RayCastCamera, RGBDFrame
from pushgraspthrow.sim.cell import WorkCell


class FrameRenderer:
    """Colour frames of a named camera: OpenGL when available (or forced), else ray casting.

    Args:
        model: compiled model.
        camera: camera name.
        width, height: frame size in pixels.
        backend: "auto" (GL, falling back to ray casting), "gl" or "raycast".
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        camera: str = "overview",
        width: int = 480,
        height: int = 360,
        backend: str = "auto",
    ) -> None:
        if backend not in ("auto", "gl", "raycast"):
            raise ValueError(f"backend: expected 'auto', 'gl' or 'raycast', got {backend!r}")
        self.camera = camera
        self._gl = None
        if backend in ("auto", "gl"):
            try:
                self._gl = mujoco.Renderer(model, height=height, width=width)
            except Exception:  # no GL stack here: a missing libEGL/OSMesa raises various errors
                if backend == "gl":
                    raise
        self._ray = None if self._gl is not None else RayCastCamera(model, camera, width, height)
        self.backend = "gl" if self._gl is not None else "raycast"

    def render(self, data: mujoco.MjData) -> np.ndarray:
        """An (H, W, 3) uint8 frame of the current state."""
        if self._gl is not None:
            self._gl.update_scene(data, camera=self.camera)
            return self._gl.render().copy()
        return self._ray.render(data).rgb

    def close(self) -> None:
        """Release the GL context, if any."""
        if self._gl is not None:
            self._gl.close()
            self._gl = None


class VideoRecorder:
    """Collects frames while the cell steps (install with ``cell.recorder = recorder``).

    With ``overlay=True`` every frame gets a perception panel on its right (``self.panel``, set
    with :func:`perception_panel` at each decision; blank until the first)."""

    def __init__(
        self,
        cell: WorkCell,
        camera: str = "overview",
        width: int = 480,
        height: int = 360,
        fps: float = 12.5,
        backend: str = "auto",
        overlay: bool = False,
    ) -> None:
        self.renderer = FrameRenderer(cell.model, camera, width, height, backend)
        self.fps = fps
        self.frames: list[np.ndarray] = []
        self.panel = np.full((height, 2 * height, 3), 255, np.uint8) if overlay else None
        cell.record_fps = fps

    def __call__(self, cell: WorkCell) -> None:
        frame = self.renderer.render(cell.data)
        self.frames.append(frame if self.panel is None else np.hstack([frame, self.panel]))

    def save(self, path: str | Path) -> Path:
        """Write the frames as MP4 (or GIF, by the suffix); returns the path written."""
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        if not self.frames:
            raise ValueError("no frames recorded")
        if path.suffix == ".gif":
            imageio.mimsave(path, self.frames, duration=1.0 / self.fps, loop=0)
        else:
            imageio.mimsave(path, self.frames, fps=self.fps, macro_block_size=8)
        return path


class SlowMotionThrows:
    """A thrower whose throws a recording cell films ``factor`` times more often, so that the video
    plays the flight ``factor`` times slower than the rest (a throw lasts about a second)."""

    def __init__(self, thrower: Any, factor: float = 4.0) -> None:
        self.thrower, self.factor = thrower, factor

    def __getattr__(self, name: str) -> Any:  # everything else is the thrower's (its kernel, policy)
        return getattr(self.thrower, name)

    def throw(self, skills: Any, basket: Any, **kwargs: Any) -> Any:
        cell = skills.cell
        fps = cell.record_fps
        cell.record_fps = fps * self.factor
        try:
            return self.thrower.throw(skills, basket, **kwargs)
        finally:
            cell.record_fps = fps


def perception_panel(view, push=None, grasp=None, height: int = 360, threshold: float = 0.7) -> np.ndarray:
    """What the robot saw and decided, as an (height, 2 height, 3) image like the paper's perception
    figure: the top-down colour heightmap with the target's outline, and the grasp-quality map with
    the push arrow (red; a drag's is orange) or the chosen grasp's jaws (green). ``view`` is a
    PushGrasp-v0 view, ``push`` an :class:`~pushgraspthrow.pushing.push.Push`."""
    hm, size = view.heightmap, view.heightmap.grid.size
    fig, axes = plt.subplots(1, 2, figsize=(2 * height / 100, height / 100), dpi=100)
    fig.subplots_adjust(left=0.01, right=0.99, bottom=0.01, top=0.9, wspace=0.04)
    axes[0].imshow(hm.color)
    axes[1].imshow(view.maps.quality, cmap="magma", vmin=0, vmax=1)
    for ax in axes:
        if view.target.visible:
            ax.contour(view.target.mask, levels=[0.5], colors="lime", linewidths=1)
        ax.set_xticks([])
        ax.set_yticks([])
    axes[0].set_title("target" + ("" if view.target.visible else " hidden: push the pile"), fontsize=9)
    axes[1].set_title(
        f"grasp quality: target {view.quality:.2f} {'>' if view.quality > threshold else '<='} {threshold}", fontsize=9
    )
    if push is not None:
        point, direction, length = push.start, push.direction, push.length
        r, c = (np.asarray(point[:2]) - (hm.grid.bounds[0], hm.grid.bounds[2])) / size - 0.5  # pixel centres
        dr, dc = np.cos(direction) * length / size, np.sin(direction) * length / size
        color = "orange" if push.drag else "red"
        for ax in axes:
            ax.annotate(
                "", xy=(c + dc, r + dr), xytext=(c, r), arrowprops={"arrowstyle": "-|>", "color": color, "lw": 2}
            )
    if grasp is not None:
        r, c = (np.array([grasp.x, grasp.y]) - (hm.grid.bounds[0], hm.grid.bounds[2])) / size - 0.5
        half = grasp.width / 2 / size
        dr, dc = np.cos(grasp.angle) * half, np.sin(grasp.angle) * half
        for ax in axes:
            ax.plot([c - dc, c + dc], [r - dr, r + dr], color="lime", lw=3)
    fig.canvas.draw()
    image = np.asarray(fig.canvas.buffer_rgba())[..., :3].copy()
    plt.close(fig)
    return image


def save_topdown(frame: RGBDFrame, path: str | Path, title: str = "") -> Path:
    """Save an RGB-D frame as a PNG: colour beside depth (metres, colour bar)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.6), constrained_layout=True)
    axes[0].imshow(frame.rgb)
    axes[0].set_title("top-down colour")
    depth = np.where(frame.depth > 0, frame.depth, np.nan)
    im = axes[1].imshow(depth, cmap="viridis_r")
    axes[1].set_title("top-down depth [m]")
    fig.colorbar(im, ax=axes[1], shrink=0.85)
    for ax in axes:
        ax.set_axis_off()
    if title:
        fig.suptitle(title)
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def save_grasp_maps(heightmap, maps, path: str | Path, target_mask: np.ndarray | None = None, title: str = "") -> Path:
    """Save a heightmap beside its grasp-quality map, with the best grasp (and the target's) drawn
    as jaw lines (world x down the rows, world y along the columns, as the grid is stored)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig, axes = plt.subplots(1, 3, figsize=(11, 3.8), constrained_layout=True)
    axes[0].imshow(heightmap.color)
    axes[0].set_title("colour (top-down)")
    im = axes[1].imshow(heightmap.height * 100, cmap="viridis")
    fig.colorbar(im, ax=axes[1], label="height [cm]")
    axes[1].set_title("heightmap")
    im = axes[2].imshow(maps.quality, cmap="magma", vmin=0, vmax=1)
    fig.colorbar(im, ax=axes[2], label="grasp quality")
    axes[2].set_title("grasp quality (network)")
    size = heightmap.grid.size
    from pushgraspthrow.grasping.maps import grasp_region

    region = None if target_mask is None else grasp_region(target_mask)
    for mask, colour in ((None, "cyan"), (region, "lime")):
        grasp = maps.best(mask) if mask is None or mask.any() else None
        if grasp is None:
            continue
        r, c = heightmap.grid.to_cell(np.array([grasp.x, grasp.y]))
        half = grasp.width / 2 / size
        dr, dc = np.cos(grasp.angle) * half, np.sin(grasp.angle) * half
        for ax in axes:
            ax.plot([c - dc, c + dc], [r - dr, r + dr], color=colour, lw=2)
            ax.plot(c, r, "o", color=colour, ms=4)
    if target_mask is not None and target_mask.any():
        axes[2].contour(target_mask, levels=[0.5], colors="lime", linewidths=1)
    for ax in axes:
        ax.set_xticks([])
        ax.set_yticks([])
    fig.suptitle(title or "best grasp (cyan) and best grasp centred on the target (green)")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
