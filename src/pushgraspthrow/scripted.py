"""A scripted singulate-grasp-place/throw episode, used by ``pgt demo``.

The pushes and the grasp are scripted and read object poses from the simulator (privileged
information: no perception), so this is a demonstration of the cell and its primitives, not a
baseline; a basket beyond reach is thrown into with a (learned) throw policy. For a cube target it checks the
two jaw axes of the target's faces: an axis is graspable when the gaps on both sides fit a
finger. Otherwise it pushes the neighbour that blocks the most open axis sideways, out of the
jaw's corridor, and looks again (at most ``max_pushes`` times), then grasps and places.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from pushgraspthrow.sim.cell import WorkCell
from pushgraspthrow.sim.layout import in_workspace
from pushgraspthrow.sim.primitives import PrimitiveResult, Primitives
from pushgraspthrow.sim.scenario import CUBE_HALF
from pushgraspthrow.throwing.controller import ThrowController

FINGER_GAP = 0.035  # free space a finger needs beside the target face [m]
PUSHER_HALF = 0.028  # reach of the closed jaws ahead of the TCP in the push direction [m]


@dataclass
class Push:
    """Parameters of one push primitive."""

    point: np.ndarray
    direction: float
    length: float


@dataclass
class EpisodeLog:
    """What happened in a scripted episode."""

    pushes: list[tuple[Push, PrimitiveResult]] = field(default_factory=list)
    grasp: PrimitiveResult | None = None
    place: PrimitiveResult | None = None  #: the place, or the throw for a basket beyond reach

    @property
    def success(self) -> bool:
        return self.place is not None and self.place.ok


def _yaw(quat: np.ndarray) -> float:
    w, x, y, z = quat
    return math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))


def _face_axes(cell: WorkCell, target: int) -> list[np.ndarray]:
    yaw = _yaw(cell.object_quat(target))
    return [np.array([math.cos(yaw + k * math.pi / 2), math.sin(yaw + k * math.pi / 2)]) for k in range(4)]


def side_gaps(cell: WorkCell, target: int) -> tuple[list[float], list[int | None]]:
    """Free gap beside each of the target's four faces and the object that closes it (or None)."""
    positions = cell.object_positions()[:, :2]
    centre = positions[target]
    gaps, blockers = [], []
    for k, axis in enumerate(_face_axes(cell, target)):
        tangent = np.array([-axis[1], axis[0]])
        best, who = math.inf, None
        for i, p in enumerate(positions):
            rel = p - centre
            along, across = rel @ axis, abs(rel @ tangent)
            # in the jaw's corridor: the finger (2.5 cm wide) would meet this (possibly turned) cube
            if i != target and along > CUBE_HALF and across < 0.0125 + 1.4 * CUBE_HALF:
                gap = along - 2 * CUBE_HALF
                if gap < best:
                    best, who = gap, i
        gaps.append(best)
        blockers.append(who)
    return gaps, blockers


def plan_grasp_axis(cell: WorkCell, target: int) -> float | None:
    """Jaw yaw of a graspable face axis of the target, or None when both axes are blocked."""
    gaps, _ = side_gaps(cell, target)
    axes = _face_axes(cell, target)
    for k in (0, 1):
        if gaps[k] > FINGER_GAP and gaps[k + 2] > FINGER_GAP:
            return math.atan2(axes[k][1], axes[k][0])
    return None


def plan_push(cell: WorkCell, target: int) -> Push | None:
    """A sideways push of the neighbour that blocks the most open jaw axis, or None."""
    gaps, blockers = side_gaps(cell, target)
    axes = _face_axes(cell, target)
    positions = cell.object_positions()[:, :2]
    # prefer the axis whose other side is already the most open
    order = sorted(range(4), key=lambda k: -gaps[(k + 2) % 4])
    for k in order:
        who = blockers[k]
        if who is None or gaps[k] > FINGER_GAP:
            continue
        for sign in (1, -1):
            tangent = sign * np.array([-axes[k][1], axes[k][0]])
            start = positions[who] - tangent * (CUBE_HALF + PUSHER_HALF + 0.02)
            if _footprint_clear(positions, start, tangent) and in_workspace(start, margin=PUSHER_HALF):
                return Push(np.array([start[0], start[1], CUBE_HALF]), math.atan2(tangent[1], tangent[0]), 0.11)
    return None


def _footprint_clear(positions: np.ndarray, start: np.ndarray, direction: np.ndarray) -> bool:
    """Whether the closed jaws (2.8 cm along the push, 1.25 cm across) fit at ``start``."""
    rel = positions - start
    along = np.abs(rel @ direction)
    across = np.abs(rel @ np.array([-direction[1], direction[0]]))
    corner = 1.4 * CUBE_HALF  # a turned cube reaches up to sqrt(2) half-sizes
    return bool(not np.any((along < PUSHER_HALF + corner) & (across < 0.0125 + corner)))


def run_episode(skills: Primitives, max_pushes: int = 5, thrower: ThrowController | None = None,
                latency: float = 0.0) -> EpisodeLog:
    """Push until the target is graspable, grasp it, and place it in the basket if it is reachable,
    else throw it with ``thrower`` (release ``latency`` seconds late)."""
    cell = skills.cell
    target = cell.scenario.target_index
    log = EpisodeLog()
    while plan_grasp_axis(cell, target) is None and len(log.pushes) < max_pushes:
        push = plan_push(cell, target)
        if push is None:
            break
        log.pushes.append((push, skills.push(push.point, push.direction, push.length)))
    angle = plan_grasp_axis(cell, target)
    if angle is None:
        return log
    x, y, _ = cell.object_pos(target)
    log.grasp = skills.grasp(x, y, angle, 2 * CUBE_HALF + 0.04)
    if log.grasp.ok and cell.held_object() == target:
        basket = cell.scenario.basket
        if basket.reachable or thrower is None:
            log.place = skills.place()
        else:
            log.place = thrower.throw(skills, basket, latency=latency)
    return log
