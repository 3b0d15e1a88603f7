"""Is a scene's target graspable before any push? The robot's first look, by both criteria.

The paper trains and evaluates on scenes whose target is initially ungraspable. Two criteria
decide it, the same ones the push env's first step applies (``envs.push_grasp``):

- the paper's: the grasp network's best quality on the target's grasp region exceeds
  ``PAPER_GRASP_THRESHOLD`` (0.7);
- the pipeline's: a grasp on the target whose open jaws come down on free table
  (``grasping.maps.jaws_clear``) is rated above ``CLEAR_GRASP_THRESHOLD`` (0.1, calibrated in
  RESULTS.md).

A scene is graspable at the first look when either holds. The look is taken as
``PushGrasp-v0.reset`` takes it: the cell built from the scenario, settled 0.3 s, arm at home.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from dataclasses import dataclass

from pushgraspthrow.grasping.maps import CORE_FRACTION, GraspMaps, target_grasp
from pushgraspthrow.perception.camera import CameraIntrinsics, calibration_corrects, robot_camera
from pushgraspthrow.perception.heightmap import HeightmapBuilder
from pushgraspthrow.perception.target import TargetModel, detect_target
from pushgraspthrow.sim.cell import WorkCell
from pushgraspthrow.sim.scenario import Scenario

#: The paper's grasp rule: grasp once the target's best grasp quality exceeds this.
PAPER_GRASP_THRESHOLD = 0.7
#: The pipeline's: grasp once the best clear (jaw-checked) grasp on the target exceeds this.
CLEAR_GRASP_THRESHOLD = 0.1
#: Simulated seconds a fresh cell settles before the first look (as ``PushGrasp-v0.reset``).
SETTLE_S = 0.3


@functools.cache
def _builder(intrinsics: CameraIntrinsics, corrects: bool) -> HeightmapBuilder:
    return HeightmapBuilder(intrinsics, level=corrects, register=corrects)  # it caches the camera's pixel rays


@functools.cache
def _shipped_net() -> Callable[..., GraspMaps]:
    from pushgraspthrow.grasping.network import GraspNet

    return GraspNet.shipped()


@dataclass(frozen=True)
class FirstLook:
    """The target's grasp qualities at the first look (0 where it is not seen or no grasp fits)."""

    paper_quality: float  #: the network's best quality on the target's grasp region
    clear_quality: float  #: the best quality among those grasps whose jaws come down clear

    @property
    def paper_graspable(self) -> bool:
        return self.paper_quality > PAPER_GRASP_THRESHOLD

    @property
    def clear_graspable(self) -> bool:
        return self.clear_quality > CLEAR_GRASP_THRESHOLD

    @property
    def graspable(self) -> bool:
        """Graspable by either criterion (the scene needs no push)."""
        return self.paper_graspable or self.clear_graspable


def first_look(
    scenario: Scenario,
    grasp_net: Callable[..., GraspMaps] | None = None,
    core_fraction: float = CORE_FRACTION,
    robot: str = "arm",
) -> FirstLook:
    """What the robot's first look at ``scenario`` rates the target's grasps (module docstring).
    ``robot="gripper"`` looks in the fast simulator's cell (the robot waits out of view in both)."""
    if grasp_net is None:
        grasp_net = _shipped_net()
    cell = WorkCell(scenario, robot=robot)
    cell.run_for(SETTLE_S)
    fast = robot != "arm"
    camera = robot_camera(cell.model, fast)  # as the env in that simulator sees
    builder = _builder(camera.intrinsics, calibration_corrects(fast, camera_perturbed=False))
    heightmap = builder.build(camera.render(cell.data, builder.pixels(camera.world_from_camera(cell.data))))
    target = detect_target(heightmap, TargetModel.for_object(scenario.objects[scenario.target_index]))
    if not target.visible:
        return FirstLook(0.0, 0.0)
    maps = grasp_net(heightmap, target.mask)
    paper = target_grasp(maps, target.mask, None, core_fraction)
    clear = target_grasp(maps, target.mask, heightmap, core_fraction)
    return FirstLook(0.0 if paper is None else paper.quality, 0.0 if clear is None else clear.quality)
