"""Fixed geometry of the work cell, shared by the model builder, samplers and checks.

These numbers mirror ``assets/scene.xml`` (a test checks that they agree).
"""

from __future__ import annotations

import numpy as np

#: Inner area of the walled workspace on the table: (x_min, x_max, y_min, y_max) [m].
WORKSPACE = (0.25, 0.65, -0.20, 0.20)
#: Its centre (x, y) [m].
WORKSPACE_CENTRE = ((WORKSPACE[0] + WORKSPACE[1]) / 2, (WORKSPACE[2] + WORKSPACE[3]) / 2)
#: Height and thickness of the workspace walls [m].
WALL_HEIGHT = 0.03
WALL_THICKNESS = 0.02
#: Table top height [m]; the robot base stands on it at the world origin.
TABLE_Z = 0.0
#: Table top extent (x_min, x_max, y_min, y_max) [m] and slab thickness [m].
TABLE = (-0.5, 2.5, -1.3, 1.3)
TABLE_THICKNESS = 0.04
#: Published reach of the UR5e [m], measured from the shoulder axis.
UR5E_REACH = 0.85
#: Anything outside this box (x_min, x_max, y_min, y_max, z_min, z_max) has left the world.
WORLD_BOUNDS = (-3.5, 4.5, -3.5, 3.5, -1.0, 4.0)
#: Height of the room's floor below the table top [m]; objects that fall off the table land there.
FLOOR_Z = -0.75
#: How far below the table top a free object may sink before the simulation counts as broken.
MAX_PENETRATION = 0.03


def in_workspace(xy: np.ndarray, margin: float = 0.0) -> bool:
    """Whether a point's (x, y) lies inside the walled workspace, shrunk by ``margin``."""
    x0, x1, y0, y1 = WORKSPACE
    return bool(x0 + margin <= xy[0] <= x1 - margin and y0 + margin <= xy[1] <= y1 - margin)


def rectangle_in_workspace(
    x: np.ndarray, y: np.ndarray, cos: np.ndarray, sin: np.ndarray, half_along: np.ndarray, half_across: np.ndarray
) -> np.ndarray:
    """Whether rectangles seen from above (centres ``x``, ``y``; long axis along (``cos``, ``sin``);
    half extents along and across it) lie strictly inside the walls: all four corners (arrays
    broadcast). A gripper footprint outside them would come down on a wall."""
    x0, x1, y0, y1 = WORKSPACE
    inside = np.ones(np.broadcast(x, y, cos, sin, half_along, half_across).shape, dtype=bool)
    for s_along in (1, -1):
        for s_across in (1, -1):
            cx = x + s_along * half_along * cos - s_across * half_across * sin
            cy = y + s_along * half_along * sin + s_across * half_across * cos
            inside &= (cx > x0) & (cx < x1) & (cy > y0) & (cy < y1)
    return inside
