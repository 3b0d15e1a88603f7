"""What the robot saw at one look, as a push is planned on it, and whether a push was futile."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from pushgraspthrow.grasping.maps import FINGERTIP_BELOW_TCP, Grasp, GraspMaps
from pushgraspthrow.perception.heightmap import Heightmap
from pushgraspthrow.perception.target import TargetDetection
from pushgraspthrow.pushing.push import Push

#: A target seen less than this fraction of its top view is partly covered (and gets a sweep if
#: something stands higher beside it): a block lying on a corner hides only 10-20% of a sponge.
PARTLY_HIDDEN = 0.95
MIN_CHANGED_CELLS = 10  #: a push that changes fewer heightmap cells (4 mm) changed nothing (measured: 0 then)
MIN_DRAG_MOVE = 0.02  #: a drag on the target that moves it less than this [m] slipped
#: A sweep or drag of its cover that uncovers less of a partly covered target than this (a share
#: of its top) was futile.
MIN_UNCOVERED = 0.05


@dataclass
class View:
    """What the robot sees at one moment."""

    heightmap: Heightmap
    target: TargetDetection
    maps: GraspMaps
    quality: float  #: the target's best grasp quality (0 when not visible)
    anchor: np.ndarray  #: target position, or the centroid of what is seen when it is hidden
    grasp: Grasp | None = None  #: the grasp on the target that ``quality`` rates (None when not visible)
    proposal: Push | None = None  #: the rule's push (residual action only)
    #: whether the target would be graspable on a (predicted) heightmap with this target mask, as
    #: perception rates it (the rule's lookahead); None where no grasp rating is at hand
    graspable: Callable[[Heightmap, np.ndarray], bool] | None = None
    #: this episode's futile pushes: they changed nothing seen, the robot could not finish them,
    #: (drags) they left the target where it was, or (sweeps, cover drags) they uncovered no more
    #: of a partly covered target; the rule proposes none like them again
    futile: tuple[Push, ...] = ()
    #: the network's best quality on the target, jaws unchecked (the paper's beta; = ``quality``
    #: without the jaw check; None where the env does not track it: jaw check and ``beta="grasp"``)
    network_quality: float | None = None


def futile(push: Push, finished: bool, before: View, after: View) -> bool:
    """Whether ``push`` was futile: the robot could not finish it, it changed fewer than
    ``MIN_CHANGED_CELLS`` heightmap cells by more than 5 mm (a jammed push, or one that slid over
    everything), a drag pressed on the target moved it less than ``MIN_DRAG_MOVE`` (the jaws
    slipped on it), or a sweep over a partly covered target (or a drag pressed off it) uncovered
    less than ``MIN_UNCOVERED`` more of it (the cover stayed: the next sweep heads for another)."""
    if (
        not finished
        or int((np.abs(after.heightmap.height - before.heightmap.height) > 0.005).sum()) < MIN_CHANGED_CELLS
    ):
        return True
    if not before.target.visible:
        return False
    pressed = push.drag and before.target.mask[tuple(before.heightmap.grid.clipped_cell(push.start[:2]))]
    over = push.start[2] - FINGERTIP_BELOW_TCP > before.target.position[2]
    if (
        before.target.visibility < PARTLY_HIDDEN
        and (over or push.drag)
        and not pressed
        and after.target.visibility < before.target.visibility + MIN_UNCOVERED
    ):
        return True  # a sweep or drag of what covers the target that uncovered no more of it
    return bool(
        pressed
        and after.target.visible
        and np.linalg.norm(after.target.position[:2] - before.target.position[:2]) < MIN_DRAG_MOVE
    )
