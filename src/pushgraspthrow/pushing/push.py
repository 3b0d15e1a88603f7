"""A push: the one manipulation besides the grasp (a straight push of the closed jaws, or a drag)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

PUSH_Z = 0.025  #: push height above the table [m]


@dataclass(frozen=True)
class Push:
    """A push: the closed jaws come down at ``start`` (TCP, world [m]) and move ``length`` [m]
    along ``direction`` [rad]. With ``drag``, they come down on the top of what lies under
    ``start`` instead (``start[2]``: its seen top) and drag it along by friction
    (:meth:`~pushgraspthrow.sim.primitives.Primitives.drag`)."""

    start: np.ndarray
    direction: float
    length: float
    drag: bool = False
