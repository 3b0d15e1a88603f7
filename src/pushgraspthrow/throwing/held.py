"""What Throw-v0 throws: the paper's cube held at its middle, or a household object held where its
grasp landed, and what the robot can know of it at release time.

The household classes, their size, mass and friction ranges are the piles' (``sim.scenario.HOUSEHOLD``).
What the robot knows is what it measured, never the simulator's truth: the object's extent in the
heightmap it grasped from (its footprint's half-length and half-width along the footprint's own axes,
its height), where the grasp landed on that footprint (along the pads and along the closing direction),
and the jaw opening the gripper reports while it holds the object.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from pushgraspthrow.errors import ConfigError
from pushgraspthrow.sim.scenario import HOUSEHOLD, ObjectSpec, single_object, yaw_quat

if TYPE_CHECKING:  # types only: importing them pulls in scipy, and the CLI's parser reads this module's names
    from pushgraspthrow.grasping.maps import Grasp
    from pushgraspthrow.perception.heightmap import Heightmap

#: Which objects Throw-v0 can throw.
HELD_OBJECTS = ("cube", "household")
#: The throw states a policy may read: the paper's 10 numbers, or those and what the robot measured.
THROW_STATES = ("paper", "informed")
#: Where an object stands when it is grasped for a throw [m].
GRASP_XY = (0.45, 0.0)
#: Number of what the robot knows of a held object (:meth:`HeldObject.known`) and their bounds.
KNOWN_LOW = np.array([0.0, 0.0, 0.0, -0.1, -0.1, 0.0], dtype=np.float32)
KNOWN_HIGH = np.array([0.1, 0.1, 0.15, 0.1, 0.1, 0.14], dtype=np.float32)


@dataclass(frozen=True)
class GraspPlan:
    """A top-down grasp of an object standing at ``GRASP_XY``: point, closing yaw [rad], opening [m]."""

    x: float
    y: float
    angle: float
    width: float


@dataclass(frozen=True)
class HeldObject:
    """One object to throw: its class, its spec, and the grasp made of it."""

    kind: str
    spec: ObjectSpec
    grasp: GraspPlan

    @staticmethod
    def paper_cube() -> HeldObject:
        """The paper's 5 cm cube, grasped at its middle (Throw-v0's default)."""
        spec = single_object().objects[0]
        return HeldObject("cube", spec, GraspPlan(*GRASP_XY, 0.0, 0.1))

    @staticmethod
    def draw(rng: np.random.Generator, objects: str, offset: float, turn: float) -> HeldObject:
        """An object of ``objects`` (one of ``HELD_OBJECTS``) at a random yaw, and a grasp across its
        narrower side, ``offset`` [m] at most off its centre along the pads and turned by ``turn`` [rad]
        at most (uniform)."""
        if objects not in HELD_OBJECTS:
            raise ConfigError(f"objects: expected one of {HELD_OBJECTS}, got {objects!r}")
        kind = "cube" if objects == "cube" else str(rng.choice(sorted(HOUSEHOLD)))
        spec = _object(kind, rng)
        yaw = 2 * math.atan2(spec.quat[3], spec.quat[0])
        across = yaw if spec.shape != "box" or spec.size[0] <= spec.size[1] else yaw + math.pi / 2
        angle = across + float(rng.uniform(-turn, turn))
        along = float(rng.uniform(-offset, offset))
        x, y = GRASP_XY[0] - math.sin(angle) * along, GRASP_XY[1] + math.cos(angle) * along
        return HeldObject(kind, spec, GraspPlan(x, y, angle, min(0.14, 2 * max(spec.size[:2]) + 0.04)))


def _object(kind: str, rng: np.random.Generator) -> ObjectSpec:
    """The paper's cube (its mass and friction), or a household object drawn from its class's ranges."""
    if kind == "cube":
        spec = single_object(xy=GRASP_XY).objects[0]
    else:
        shape, ranges, (m0, m1) = HOUSEHOLD[kind]
        size = tuple(float(rng.uniform(lo, hi)) for lo, hi in ranges)
        mass, friction = float(rng.uniform(m0, m1)), float(rng.uniform(0.4, 1.0))
        spec = single_object(shape, size, GRASP_XY, mass, friction).objects[0]
    spec.quat = yaw_quat(float(rng.uniform(-math.pi, math.pi)))
    return spec


def seen_extent(
    heightmap: Heightmap, mask: np.ndarray | None = None, near: float = 0.1, floor: float = 0.005
) -> np.ndarray:
    """``(half_long, half_short, height, cx, cy, long_yaw)`` of an object in a heightmap: of the cells of
    ``mask`` (a target detection's), or else of what stands within ``near`` of ``GRASP_XY``: the
    footprint's half-extents along its principal axes, its top, its centre and the yaw of its long axis."""
    raised = heightmap.height > floor
    cells = np.argwhere(raised if mask is None else raised & mask)
    points = heightmap.grid.to_world(cells)
    close = np.hypot(*(points - GRASP_XY).T) < near if mask is None else np.ones(len(points), bool)
    if not close.any():
        return np.array([0.0, 0.0, 0.0, *GRASP_XY, 0.0])
    points, tops = points[close], heightmap.height[tuple(cells[close].T)]
    centre = points.mean(axis=0)
    _, vectors = np.linalg.eigh(np.cov((points - centre).T) + 1e-12 * np.eye(2))
    long_axis = vectors[:, 1]
    axes = np.stack([long_axis, vectors[:, 0]])
    spans = (points - centre) @ axes.T
    half = (spans.max(axis=0) - spans.min(axis=0) + heightmap.grid.size) / 2
    return np.array([half[0], half[1], tops.max(), *centre, math.atan2(long_axis[1], long_axis[0])])


def known_numbers(extent: np.ndarray, grasp: GraspPlan | Grasp, opening: float) -> np.ndarray:
    """What the robot knows of a held object (``KNOWN_LOW``..``KNOWN_HIGH``): its seen half-length,
    half-width and height, the grasp point's offset from the seen centre along the pads and along the
    closing direction (of Throw-v0's planned grasp or the pipeline's), and the measured jaw opening."""
    closing = np.array([math.cos(grasp.angle), math.sin(grasp.angle)])
    pads = np.array([-closing[1], closing[0]])
    offset = np.array([grasp.x, grasp.y]) - extent[3:5]
    known = np.array([*extent[:3], offset @ pads, offset @ closing, opening], dtype=np.float32)
    return np.clip(known, KNOWN_LOW, KNOWN_HIGH)
