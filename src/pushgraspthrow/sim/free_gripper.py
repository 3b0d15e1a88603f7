"""The fast training simulator's robot: the gripper alone, servoed in free space.

:class:`FreeGripperPrimitives` makes the same push, drag and grasp as
:class:`~pushgraspthrow.sim.primitives.Primitives` (the same code: validation, clipping, heights,
guards, results) on a cell built with ``robot="gripper"``, where the gripper hangs pointing down
from x, y, z slides and a yaw hinge, each a stiff position servo. Only the motion layer differs:

- moves through free space (to a travel height above the start, and home) are made at once,
  kinematically: the arm's joint-space travel and its return home are what the full simulator
  spends most of a push on, and they touch nothing;
- guarded descents (to a push start, around a grasp, onto a drag's object) are made kinematically
  in 1 mm steps that stop at the first touch, as the force-guarded descent does;
- whatever touches objects (the stroke, a drag's press, the first centimetres of a lift, closing the
  jaws, the shake) is simulated as in the full cell, along the same minimum-jerk tool lines, with the
  same objects and contacts (at a coarser time step than the full cell's, pushes and drags at a coarser
  one still); the rest of a lift is made at once, a held object carried rigidly along.

The grasp's shake swings the gripper sideways and about its axis as the arm's shoulder-pan swing
moves the tool (the free gripper cannot tilt, so the wrist's part of the shake is left out).
It cannot place or throw: the fast simulator is for training PushGrasp-v0.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np

from pushgraspthrow.errors import ConfigError
from pushgraspthrow.sim.cell import PARK_POS, WorkCell
from pushgraspthrow.sim.primitives import Failure, PrimitiveConfig, PrimitiveResult, Primitives
from pushgraspthrow.sim.trajectory import MIN_JERK_PEAK, min_jerk

#: Physics time step of the fast simulator [s] (the full cell's is 2 ms): checked against the full
#: simulator by ``benchmarks/bench_training_sim.py``.
FAST_TIMESTEP = 0.004
#: Steps of a kinematic guarded descent [m]: coarse until a touch, then fine from the step above it;
#: the touch height is found to within the fine step.
COARSE_STEP, DESCENT_STEP = 0.005, 0.001
#: The servo reference is updated at this period [s] (50 Hz; between updates the velocity feed-forward
#: carries it); the guards (the robot touching the table or a wall, a touch) are checked as often.
SERVO_PERIOD = 0.02
#: A lift (after a stroke, or holding a grasped object) is simulated this high [m], clear of what it
#: touched; the rest is made at once.
SIMULATED_LIFT = 0.04
#: Physics time step of pushes and drags [s], three a servo period: they hold nothing between the pads,
#: whose stiff contacts a grasp needs FAST_TIMESTEP for (its closing, lift and shake at 8 ms ended
#: otherwise in 11 of 20 grasps; pushes at 6.7 ms end as at 4 ms: BENCHMARKS.md, issue #32).
STROKE_TIMESTEP = SERVO_PERIOD / 3


class FreeGripperPrimitives(Primitives):
    """Push, drag and grasp with the free gripper of a ``robot="gripper"`` cell (module docstring)."""

    def __init__(self, cell: WorkCell, config: PrimitiveConfig | None = None) -> None:
        if cell.robot != "gripper":
            raise ConfigError("FreeGripperPrimitives needs a cell built with robot='gripper'")
        self.cell = cell
        self.cfg = config or PrimitiveConfig()
        self._surface_groups = np.array([1, 0, 1, 1, 1, 1], dtype=np.uint8)  # everything but the robot
        self._stopped: Failure | None = None

    # ------------------------------------------------------------------ what the free gripper cannot do
    def place(self, basket=None) -> PrimitiveResult:  # the arm's signature
        raise ConfigError("the free gripper (sim='fast') cannot place; use the full simulator (sim='full')")

    def throw(self, *args, **kwargs) -> PrimitiveResult:
        raise ConfigError("the free gripper (sim='fast') cannot throw; use the full simulator (sim='full')")

    def move_joints(self, q: np.ndarray, speed_fraction: float = 1.0, settle: float = 0.1) -> None:
        raise ConfigError("the free gripper (sim='fast') has no arm joints")

    # ------------------------------------------------------------------ strokes at their own time step
    def push(self, point_xyz: Any, direction_rad: float, length_m: float) -> PrimitiveResult:
        """:meth:`Primitives.push`, simulated at ``STROKE_TIMESTEP``."""
        with self.cell.timestep(STROKE_TIMESTEP):
            return super().push(point_xyz, direction_rad, length_m)

    def drag(self, x: float, y: float, direction_rad: float, length_m: float) -> PrimitiveResult:
        """:meth:`Primitives.drag`, simulated at ``STROKE_TIMESTEP``."""
        with self.cell.timestep(STROKE_TIMESTEP):
            return super().drag(x, y, direction_rad, length_m)

    # ------------------------------------------------------------------ the motion layer
    def go_home(self) -> Failure | None:
        """Lift clear of what the jaws touched, then wait out of the camera's view."""
        pos, yaw = self._pose()
        self._retreat(max(pos[2], self.cfg.min_travel_height), yaw)
        self.cell.place_gripper(np.array(PARK_POS), yaw)
        return None

    def _move_to(self, pos: np.ndarray, yaw: float) -> Failure | None:
        """At once to a pose at travel height, the jaws at their commanded opening."""
        self.cell.set_jaws(self.cell.commanded_opening())
        self.cell.place_gripper(pos, yaw)
        return None

    def _closed_jaws_above(self, start: np.ndarray, end: np.ndarray, yaw: float) -> tuple[float, Failure | None]:
        self.cell.set_gripper_opening(0.0)
        travel = self._travel_height([start, end])
        self._move_to(np.array([start[0], start[1], travel]), yaw)
        return travel, None

    def _lift(self, goal: np.ndarray, yaw: float) -> Failure | None:
        """Straight up to ``goal``: the first ``SIMULATED_LIFT`` simulated (what the jaws hold leaves its
        neighbours), the rest at once, carrying what they hold along."""
        pos, _ = self.cell.tcp_pose()
        self._line(
            np.array([goal[0], goal[1], min(goal[2], pos[2] + SIMULATED_LIFT)]),
            yaw,
            self.cfg.approach_speed,
            guarded=False,
        )
        now, _ = self.cell.tcp_pose()
        self.cell.place_gripper(np.array([now[0], now[1], goal[2]]), yaw, carry=True)
        return None

    def _line(
        self,
        goal: np.ndarray,
        yaw: float,
        speed: float,
        stop: Callable[[], bool] | None = None,
        stop_reason: Failure = Failure.COLLISION,
        guarded: bool = True,
    ) -> Failure | None:
        """Straight tool line to ``goal``: a guarded descent kinematically, anything else simulated."""
        start, _ = self.cell.tcp_pose()
        if stop is not None and np.allclose(goal[:2], start[:2], atol=1e-6) and goal[2] < start[2]:
            return self._descend(goal, yaw, stop, stop_reason, guarded)
        return self._servo_line(start, np.asarray(goal, float), yaw, speed, stop, stop_reason, guarded)

    def _descend(
        self, goal: np.ndarray, yaw: float, stop: Callable[[], bool], stop_reason: Failure, guarded: bool
    ) -> Failure | None:
        """Down in ``COARSE_STEP`` steps until something is touched, then back up and down again
        in ``DESCENT_STEP`` steps: the first touch, found to within ``DESCENT_STEP``."""
        c = self.cell
        top, _ = c.tcp_pose()
        z_hi = top[2]

        def touched(z: float) -> Failure | None:
            c.probe_gripper(np.array([goal[0], goal[1], z]), yaw)
            if guarded and c.robot_hits_environment():
                return Failure.COLLISION
            return stop_reason if stop() else None

        failure = None
        for step in (COARSE_STEP, DESCENT_STEP):
            n = max(1, int(math.ceil((z_hi - goal[2]) / step)))
            for k in range(1, n + 1):
                z = max(goal[2], z_hi - k * step)
                failure = touched(z)
                if failure is not None:
                    break
            else:
                break
            if step == DESCENT_STEP:
                break
            z_hi = z + step  # the last height that touched nothing
        c.place_gripper(np.array([goal[0], goal[1], z]), yaw)  # where it stopped, the whole state
        return failure

    def _servo_line(
        self,
        start: np.ndarray,
        goal: np.ndarray,
        yaw: float,
        speed: float,
        stop: Callable[[], bool] | None,
        stop_reason: Failure,
        guarded: bool,
    ) -> Failure | None:
        c = self.cell
        duration = MIN_JERK_PEAK * float(np.linalg.norm(goal - start)) / speed
        k = max(1, int(round(SERVO_PERIOD / c.dt)))
        chunks = int(math.ceil((duration + 0.05) / (k * c.dt)))  # the full cell's paths settle 0.05 s too
        u = (np.arange(chunks) + 0.5) * k * c.dt / duration if duration > 0 else np.ones(chunks)
        s, ds = min_jerk(u)  # the reference at the middle of each servo period
        for i in range(chunks):
            velocity = (goal - start) * ds[i] / duration if duration > 0 else None
            c.set_gripper_pose(start + (goal - start) * s[i], yaw, velocity)
            c.step(k)
            hit = guarded and c.robot_hits_environment()
            if hit or (stop is not None and stop()):
                self._stopped = Failure.COLLISION if hit else stop_reason
                here, _ = c.tcp_pose()
                c.set_gripper_pose(here, yaw)
                c.run_for(0.1)
                return self._stopped
        return None

    def _shake(self) -> None:
        """The arm's shoulder-pan shake as the tool feels it: a sideways swing about the base and a
        turn about the tool's axis, of the same amplitude and frequency."""
        c, cfg = self.cell, self.cfg
        centre, yaw = self._pose()
        radius = float(np.hypot(centre[0], centre[1]))
        sideways = np.array([-centre[1], centre[0], 0.0]) / max(radius, 1e-9)
        w = 2 * math.pi * cfg.shake_frequency
        t_start, duration = c.time, cfg.shake_cycles / cfg.shake_frequency
        while c.time - t_start < duration:
            t = c.time - t_start
            a = cfg.shake_amplitude * math.sin(w * t)
            c.set_gripper_pose(
                centre + sideways * radius * a, yaw + a, sideways * radius * cfg.shake_amplitude * w * math.cos(w * t)
            )
            c.step()
        c.set_gripper_pose(centre, yaw)
        c.run_for(0.2)

    def _pose(self) -> tuple[np.ndarray, float]:
        pos, rot = self.cell.tcp_pose()
        return pos, math.atan2(rot[1, 0], rot[0, 0])
