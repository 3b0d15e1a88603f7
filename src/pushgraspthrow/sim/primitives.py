"""Motion primitives of the paper: push, grasp, place and throw, on a :class:`WorkCell`; and a
drag (press on an object's top, pull it along by friction) for what no push reaches.

Every primitive returns a :class:`PrimitiveResult` (ok, failure reason, message, details) instead
of raising from inside MuJoCo. Bad input (NaN, wrong types) raises :class:`ActionError`; finite
values outside the documented ranges are clipped, and the result says so (``info["clipped"]``).
A diverging simulation raises :class:`SimulationError` from the cell.

Motions are planned in joint space (minimum-jerk, within the 180 deg/s joint speed limit) and
tracked by the arm's servos; straight tool lines (descents, pushes, lifts) are IK waypoints every
centimetre. Travel between places happens at a collision-aware height: above the highest surface
under the tool's path (ray cast, robot excluded) plus a clearance.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from enum import Enum
from typing import Any

import mujoco
import numpy as np

from pushgraspthrow.errors import ActionError
from pushgraspthrow.sim.cell import HOME_Q, JOINT_SPEED_LIMIT, MAX_OPENING, WorkCell
from pushgraspthrow.sim.ik import IKSolver, top_down_rotation
from pushgraspthrow.sim.layout import TABLE_Z, UR5E_REACH
from pushgraspthrow.sim.scenario import BasketSpec
from pushgraspthrow.sim.trajectory import MIN_JERK_PEAK, JointPath, plan

#: Shoulder-lift joint index in the arm's joint vector (the joint that swings in a throw).
SHOULDER = 1
#: The UR5e's pose error at a push or grasp (std per axis [m], about the vertical [deg]): what every
#: evaluation's grasp is picked to withstand, and the robustness suite's control error at level 1.
ARM_ERROR_M, ARM_ERROR_DEG = 0.003, 2.0


class Failure(str, Enum):
    """Why a primitive did not achieve its goal."""

    UNREACHABLE = "unreachable"  # target outside the arm's reach
    IK_FAILED = "ik_failed"  # no joint solution along the requested tool path
    COLLISION = "collision"  # the robot touched the table, a wall or the basket; motion stopped
    BLOCKED = "blocked"  # the tool met an object while descending (to a push start or around a grasp)
    NOTHING_GRASPED = "nothing_grasped"  # jaws closed on nothing
    DROPPED = "dropped"  # object lost during lift or shake
    NOTHING_HELD = "nothing_held"  # place/throw called with an empty gripper
    INFEASIBLE = "infeasible"  # parameters violate joint speed or timing limits
    MISSED = "missed"  # the object did not come to rest in the basket
    NOTHING_TOUCHED = "nothing_touched"  # a drag's jaws came down to the table without meeting anything


@dataclass
class PrimitiveResult:
    """Outcome of one primitive: ``ok``, a failure reason, a message and details in ``info``."""

    ok: bool
    reason: Failure | None = None
    message: str = ""
    sim_time: float = 0.0
    info: dict[str, Any] = field(default_factory=dict)

    def __str__(self) -> str:
        return "ok" if self.ok else f"{self.reason.value}: {self.message}"


def grasp_height(top: Any, depth: float) -> Any:
    """The TCP height a top-down grasp comes down to over a surface at height ``top``: ``depth``
    below it, at most half the way down to the table (scalars or arrays)."""
    return top - np.minimum(depth, (top - TABLE_Z) / 2)


@dataclass
class PrimitiveConfig:
    """Speeds, heights and timings of the primitives (SI units)."""

    clearance: float = 0.08  #: travel height above the highest surface under the path
    min_travel_height: float = 0.15  #: lowest TCP height for travel moves
    tcp_min_z: float = 0.024  #: lowest TCP (pad centre) height: fingertips 2 mm above the table
    max_push_length: float = 0.25  #: pushes and drags are clipped to this length
    press_depth: float = 0.01  #: a drag presses the jaws this far below where they touched the object
    push_speed: float = 0.10  #: tool speed while pushing [m/s]
    approach_speed: float = 0.25  #: tool speed of descents and lifts [m/s]
    joint_speed_fraction: float = 1.0  #: fraction of the 180 deg/s joint limit for free moves
    lift_height: float = 0.25  #: TCP height after a grasp
    grasp_depth: float = 0.045  #: pads go this far below the object's top (at most half its height)
    shake_amplitude: float = 0.12  #: shoulder-pan / wrist shake amplitude [rad]
    shake_frequency: float = 2.0  #: [Hz]
    shake_cycles: int = 2
    throw_pose: tuple[float, float, float, float] = (0.0, 0.0, math.pi / 2, 0.0)  #: elbow, wrist 1-3
    throw_max_wait: float = 3.0  #: simulated seconds to wait for the thrown object to settle
    place_height: float = 0.12  #: TCP height above the basket rim when releasing


class Primitives:
    """The robot's skills on a work cell.

    Args:
        cell: the work cell to act in.
        config: speeds, heights and timings.
    """

    def __init__(self, cell: WorkCell, config: PrimitiveConfig | None = None) -> None:
        self.cell = cell
        self.cfg = config or PrimitiveConfig()
        self.ik = IKSolver(cell.model, cell.tcp_site, cell.arm_qpos_adr, cell.arm_dof_adr, cell.arm_range)
        self._speed = JOINT_SPEED_LIMIT * self.cfg.joint_speed_fraction
        groups = np.array([1, 0, 1, 1, 1, 1], dtype=np.uint8)  # everything but the robot (group 1)
        self._surface_groups = groups
        self._stopped: Failure | None = None

    # ================================================================== primitives
    def push(self, point_xyz: Any, direction_rad: float, length_m: float) -> PrimitiveResult:
        """Straight-line push with the closed gripper, starting at ``point_xyz`` (TCP = pad centre).

        The closed jaws push with a finger's outer face (closing axis along the push direction:
        a 2.5 cm wide contact face, 2.8 cm ahead of the TCP), for precise pushes. The tool
        travels at a safe height above the start, descends, pushes ``length_m`` along
        ``direction_rad`` (world yaw), lifts and returns home.
        """
        c, t0 = self.cell, self.cell.time
        p = finite_vector(point_xyz, 3, "push point_xyz")
        theta = _finite(direction_rad, "push direction_rad")
        length = _finite(length_m, "push length_m")
        clipped = self._clip_info(z=(p[2], self.cfg.tcp_min_z, 0.2), length=(length, 0.0, self.cfg.max_push_length))
        p[2] = np.clip(p[2], self.cfg.tcp_min_z, 0.2)
        length = float(np.clip(length, 0.0, self.cfg.max_push_length))
        d = np.array([math.cos(theta), math.sin(theta), 0.0])
        end = p + d * length
        if not self._reachable(p) or not self._reachable(end):
            return self._done(False, Failure.UNREACHABLE, "push path outside the arm's reach", t0, clipped=clipped)
        yaw = self._nearest_yaw(theta)
        before = c.object_positions()
        info: dict[str, Any] = {"clipped": clipped, "start": p.tolist(), "end": end.tolist()}
        travel, failure = self._closed_jaws_above(p[:2], end[:2], yaw)
        if failure is None:
            failure = self._line(
                np.array([p[0], p[1], p[2]]),
                yaw,
                self.cfg.approach_speed,
                stop=c.gripper_touches_objects,
                stop_reason=Failure.BLOCKED,
            )
        if failure is None:
            failure = self._line(end, yaw, self.cfg.push_speed)
        return self._stroke_done(travel, yaw, failure, before, t0, info)

    def drag(self, x: float, y: float, direction_rad: float, length_m: float) -> PrimitiveResult:
        """Drag by friction: the closed jaws come down on the top of what lies under (x, y) (a
        force-guarded descent that stops on contact), press ``press_depth`` further and move
        ``length_m`` along ``direction_rad`` (world yaw), carrying the object; then lift and go
        home. It moves what a push cannot reach, such as a cube against a wall whose free faces
        all look away from where it must go. Press behind the object's centre (seen along the
        drag): a cube pulled by its top with table friction above 0.5 otherwise tips over its
        leading edge and slips out. Fails with NOTHING_TOUCHED where the jaws reach the table
        without meeting anything.
        """
        c, t0 = self.cell, self.cell.time
        x, y = _finite(x, "drag x"), _finite(y, "drag y")
        theta, length = _finite(direction_rad, "drag direction_rad"), _finite(length_m, "drag length_m")
        clipped = self._clip_info(length=(length, 0.0, self.cfg.max_push_length))
        length = float(np.clip(length, 0.0, self.cfg.max_push_length))
        d = np.array([math.cos(theta), math.sin(theta), 0.0])
        floor = np.array([x, y, self.cfg.tcp_min_z])
        if not self._reachable(floor) or not self._reachable(floor + d * length):
            return self._done(False, Failure.UNREACHABLE, "drag path outside the arm's reach", t0, clipped=clipped)
        yaw = self._nearest_yaw(theta)
        before = c.object_positions()
        info: dict[str, Any] = {"clipped": clipped}
        travel, failure = self._closed_jaws_above(floor[:2], floor[:2] + d[:2] * length, yaw)
        if failure is None:
            contact = self._line(
                floor, yaw, self.cfg.approach_speed / 2, stop=c.gripper_touches_objects, stop_reason=Failure.BLOCKED
            )
            failure = Failure.NOTHING_TOUCHED if contact is None else None if contact is Failure.BLOCKED else contact
        if failure is None:
            touch, _ = c.tcp_pose()
            pressed = np.array([touch[0], touch[1], max(touch[2] - self.cfg.press_depth, self.cfg.tcp_min_z)])
            self._line(pressed, yaw, self.cfg.approach_speed / 4, guarded=False)  # pressing on the object
            info.update(start=pressed.tolist(), end=(pressed + d * length).tolist())
            failure = self._line(pressed + d * length, yaw, self.cfg.push_speed)
        return self._stroke_done(travel, yaw, failure, before, t0, info)

    def grasp(self, x: float, y: float, angle_rad: float, width_m: float, z: float | None = None) -> PrimitiveResult:
        """Top-down grasp at (x, y) with jaws closing along world yaw ``angle_rad``.

        The jaws open to ``width_m`` (clipped to 0..0.14 m), descend (stopping with ``blocked`` if they
        touch any object on the way) to ``z`` (default: below the
        surface seen under (x, y) by min(grasp_depth, half its height)), close with the grip force,
        lift and shake. Success: an object is held between both pads after the shake.
        """
        c, t0 = self.cell, self.cell.time
        x, y = _finite(x, "grasp x"), _finite(y, "grasp y")
        angle, width = _finite(angle_rad, "grasp angle_rad"), _finite(width_m, "grasp width_m")
        top = self.surface_height(np.array([[x, y]]))[0]
        if z is None:
            z = grasp_height(top, self.cfg.grasp_depth)
        z = _finite(z, "grasp z")
        clipped = self._clip_info(width=(width, 0.0, MAX_OPENING), z=(z, self.cfg.tcp_min_z, 0.4))
        z = float(np.clip(z, self.cfg.tcp_min_z, 0.4))
        width = float(np.clip(width, 0.0, MAX_OPENING))
        info: dict[str, Any] = {"clipped": clipped, "z": z, "surface": float(top)}
        if not self._reachable(np.array([x, y, z])):
            return self._done(False, Failure.UNREACHABLE, "grasp point outside the arm's reach", t0, **info)
        yaw = self._nearest_yaw(angle)
        c.set_gripper_opening(width)
        travel = self._travel_height([np.array([x, y])])
        failure = self._move_to(np.array([x, y, travel]), yaw)
        if failure is None:
            self._wait_gripper(width)
            # the open jaws must come down around the object: landing on anything (a neighbour,
            # or the object itself when the opening is too small) stops the descent, as a
            # force-guarded approach on a real arm would
            failure = self._line(
                np.array([x, y, z]),
                yaw,
                self.cfg.approach_speed / 2,
                stop=c.gripper_touches_objects,
                stop_reason=Failure.BLOCKED,
            )
        if failure is not None:
            self._retreat(travel, yaw)
            return self._done(False, failure, _MESSAGES[failure], t0, **info)
        c.set_gripper_opening(0.0)
        self._wait_gripper(0.0, timeout=1.2)
        grabbed = c.held_object()
        failure = self._lift(np.array([x, y, self.cfg.lift_height]), yaw)
        if failure is None:
            self._shake()
        held = c.held_object()
        info["held"] = None if held is None else c.object_names[held]
        if held is None:
            failure = Failure.DROPPED if grabbed is not None else (failure or Failure.NOTHING_GRASPED)
        return self._done(held is not None, failure, "" if held is not None else _MESSAGES[failure], t0, **info)

    def place(self, basket: BasketSpec | None = None) -> PrimitiveResult:
        """Carry the held object above a reachable basket, release it, and return home."""
        c, t0 = self.cell, self.cell.time
        basket = self._basket(basket)
        held = c.held_object()
        if held is None:
            return self._done(False, Failure.NOTHING_HELD, _MESSAGES[Failure.NOTHING_HELD], t0)
        if not basket.reachable:
            return self._done(False, Failure.UNREACHABLE, f"basket at {basket.distance:.2f} m is beyond reach", t0)
        above = np.array([basket.pos[0], basket.pos[1], basket.height + self.cfg.place_height])
        _, rot = c.tcp_pose()
        failure = self._move_to(above, self._nearest_yaw(math.atan2(rot[1, 0], rot[0, 0])))
        if failure is not None:
            return self._done(False, failure, _MESSAGES[failure], t0)
        c.set_gripper_opening(MAX_OPENING)
        self._wait_gripper(MAX_OPENING)
        self.go_home()
        c.settle(speed=0.01, max_seconds=1.5, objects=[held])
        rest = c.object_pos(held)
        ok = basket.contains(rest)
        return self._done(
            ok,
            None if ok else Failure.MISSED,
            "" if ok else _MESSAGES[Failure.MISSED],
            t0,
            rest_pos=rest.tolist(),
            object=c.object_names[held],
        )

    def throw(
        self,
        j_i: float,
        j_f: float,
        tau: float,
        t_r: float,
        *,
        latency: float = 0.0,
        basket: BasketSpec | None = None,
        aim: bool = True,
    ) -> PrimitiveResult:
        """The paper's throw: the shoulder swings from ``j_i`` to ``j_f`` [rad] in ``tau`` seconds.

        The other joints hold the throwing pose (arm straight, tool along the arm); with ``aim``
        the base turns so that the swing plane passes through the basket centre. The gripper is
        commanded open ``t_r`` seconds into the swing and opens ``latency`` seconds later (the
        paper's main cause of misses). The swing follows a minimum-jerk profile whose peak speed
        must stay within 180 deg/s, and 0 <= t_r < tau <= 2 s; otherwise INFEASIBLE.
        info: release_pos/vel, landing_pos (first contact), rest_pos, in_basket, error (distance
        from the basket centre, xy).
        """
        c, t0 = self.cell, self.cell.time
        j_i, j_f = _finite(j_i, "throw j_i"), _finite(j_f, "throw j_f")
        tau, t_r, latency = _finite(tau, "throw tau"), _finite(t_r, "throw t_r"), _finite(latency, "throw latency")
        lo, hi = c.arm_range[SHOULDER]
        peak = MIN_JERK_PEAK * abs(j_f - j_i) / tau if tau > 0 else math.inf
        problem = (
            f"tau={tau:.3f} s outside (0.1, 2]"
            if not 0.1 < tau <= 2.0
            else f"t_r={t_r:.3f} s not in [0, tau)"
            if not 0.0 <= t_r < tau
            else f"latency={latency:.3f} s not in [0, 0.5]"
            if not 0.0 <= latency <= 0.5
            else f"shoulder angles outside [{lo:.2f}, {hi:.2f}]"
            if not (lo <= j_i <= hi and lo <= j_f <= hi)
            else f"peak shoulder speed {math.degrees(peak):.0f} deg/s exceeds 180 deg/s"
            if peak > JOINT_SPEED_LIMIT
            else ""
        )
        if problem:
            return self._done(False, Failure.INFEASIBLE, problem, t0)
        held = c.held_object()
        if held is None:
            return self._done(False, Failure.NOTHING_HELD, _MESSAGES[Failure.NOTHING_HELD], t0)
        basket = self._basket(basket) if (basket is not None or (c.scenario and c.scenario.basket)) else None
        start = self.throw_configuration(j_i, basket if aim else None)
        if np.abs(c.arm_q() - start).max() > 1e-3:  # carry the object to the throwing pose
            self.move_joints(start, speed_fraction=0.6, settle=0.2)
        end = start.copy()
        end[SHOULDER] = j_f
        swing = JointPath(np.stack([start, end]), tau)
        c.set_gripper_opening(MAX_OPENING, delay=t_r + latency)  # a zero delay opens at once
        release: dict[str, Any] = {}
        body = c.object_bodies[held]
        t_swing = c.time
        n_steps = int(math.ceil(tau / c.dt))
        for i in range(n_steps):
            q, qd = swing.sample(c.time - t_swing)
            c.set_arm_command(q, qd)
            c.step()
            if not release and c.time - t_swing >= t_r + latency and i % 5 == 0 and c.held_object() is None:
                release = {
                    "release_pos": c.object_pos(held).tolist(),
                    "release_vel": _body_vel(c, body).tolist(),
                    "release_time": c.time - t_swing,
                }
        c.set_arm_command(end)
        landing, rest = self._flight(held, release_time=t_swing + t_r + latency)
        info: dict[str, Any] = {
            **release,
            "landing_pos": None if landing is None else landing.tolist(),
            "rest_pos": rest.tolist(),
            "object": c.object_names[held],
        }
        if basket is None:
            return self._done(True, None, "", t0, **info)
        info["error"] = float(math.hypot(rest[0] - basket.pos[0], rest[1] - basket.pos[1]))
        info["in_basket"] = basket.contains(rest)
        ok = info["in_basket"]
        return self._done(ok, None if ok else Failure.MISSED, "" if ok else _MESSAGES[Failure.MISSED], t0, **info)

    def move_joints(self, q: np.ndarray, speed_fraction: float = 1.0, settle: float = 0.1) -> None:
        """Joint-space move to ``q`` at a fraction of the joint speed limit, then settle."""
        c = self.cell
        self._follow(plan([c.arm_q(), np.asarray(q, float)], self._speed * speed_fraction, c.arm_range), settle=settle)

    def go_home(self) -> Failure | None:
        """Return to the observation pose (out of the top-down camera's view) via a safe height."""
        q = self.cell.arm_q()
        pos, _ = self.cell.tcp_pose()
        if pos[2] < self.cfg.min_travel_height - 0.01:
            _, rot = self.cell.tcp_pose()
            self._retreat(self.cfg.min_travel_height, math.atan2(rot[1, 0], rot[0, 0]))
            q = self.cell.arm_q()
        self._follow(plan([q, HOME_Q], self._speed, self.cell.arm_range), settle=0.1)
        return None

    # ================================================================== queries
    def throw_configuration(self, shoulder: float, basket: BasketSpec | None = None) -> np.ndarray:
        """Arm joints of the throwing pose at shoulder angle ``shoulder``, aimed at ``basket``."""
        q = np.array([self.cell.arm_q()[0], shoulder, *self.cfg.throw_pose])
        if basket is not None:
            q[0] = 0.0
            lateral = self.ik.forward(q)[0][1]  # the swing plane's offset from the base's pan axis
            q[0] = math.atan2(basket.pos[1], basket.pos[0]) - math.asin(np.clip(lateral / basket.distance, -1, 1))
        return q

    def surface_height(self, xy: np.ndarray) -> np.ndarray:
        """Height of the highest non-robot surface below each (x, y) (a downward depth probe)."""
        c = self.cell
        out = np.empty(len(xy))
        geomid = np.zeros(1, dtype=np.int32)
        for i, (x, y) in enumerate(xy):
            dist = mujoco.mj_ray(
                c.model, c.data, np.array([x, y, 2.0]), np.array([0.0, 0.0, -1.0]), self._surface_groups, 1, -1, geomid
            )
            out[i] = 2.0 - dist if dist >= 0 else TABLE_Z
        return out

    # ================================================================== motion helpers
    def _reachable(self, p: np.ndarray) -> bool:
        return bool(np.linalg.norm(p - np.array([0.0, 0.0, 0.1625])) < UR5E_REACH + 0.1)

    def _nearest_yaw(self, yaw: float) -> float:
        """The parallel jaw is symmetric: pick yaw or yaw + pi, whichever needs less wrist turn."""
        _, rot = self.cell.tcp_pose()
        current = math.atan2(rot[1, 0], rot[0, 0])
        return min((yaw, yaw + math.pi, yaw - math.pi), key=lambda a: abs(_wrap(a - current)))

    def _travel_height(self, xy_points: list[np.ndarray]) -> float:
        """Collision-aware travel height: the highest surface near the points, plus clearance."""
        offsets = np.array([[dx, dy] for dx in (-0.1, 0.0, 0.1) for dy in (-0.1, 0.0, 0.1)])
        probe = np.concatenate([np.asarray(p)[None, :2] + offsets for p in xy_points])
        return float(max(self.cfg.min_travel_height, self.surface_height(probe).max() + self.cfg.clearance))

    def _follow(self, path: JointPath, settle: float = 0.05, stop: Callable[[], bool] | None = None) -> bool:
        """Track ``path``; returns False if ``stop`` fired (the arm then holds where it is)."""
        c = self.cell
        t_start = c.time
        n = int(math.ceil((path.duration + settle) / c.dt))
        for i in range(n):
            q, qd = path.sample(c.time - t_start)
            c.set_arm_command(q, qd)
            c.step()
            if stop is not None and i % 5 == 0 and stop():
                c.set_arm_command(c.arm_q())
                c.run_for(0.1)
                return False
        return True

    def _move_to(self, pos: np.ndarray, yaw: float) -> Failure | None:
        """Joint-space move to a top-down tool pose."""
        c = self.cell
        sol = self.ik.solve(pos, top_down_rotation(yaw), c.arm_q())
        if not sol.ok:
            return Failure.IK_FAILED
        self._follow(plan([c.arm_q(), sol.q], self._speed, c.arm_range), stop=c.robot_hits_environment)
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
        """Straight tool line from the current TCP position to ``goal`` at ``speed`` [m/s]; it stops
        where the robot touches the environment (``guarded``) or ``stop()`` says so."""
        c = self.cell
        start, _ = c.tcp_pose()
        dist = float(np.linalg.norm(goal - start))
        n = max(1, int(math.ceil(dist / 0.01)))
        rot = top_down_rotation(yaw)
        q = c.arm_q()
        waypoints = [q]
        for k in range(1, n + 1):
            sol = self.ik.solve(start + (goal - start) * k / n, rot, q)
            if not sol.ok or np.abs(sol.q - q).max() > 0.5:
                return Failure.IK_FAILED
            q = sol.q
            waypoints.append(q)
        path = plan(waypoints, self._speed, c.arm_range, min_duration=MIN_JERK_PEAK * dist / speed)

        def stop_any() -> bool:
            if guarded and c.robot_hits_environment():
                self._stopped = Failure.COLLISION
                return True
            if stop is not None and stop():
                self._stopped = stop_reason
                return True
            return False

        return None if self._follow(path, stop=stop_any) else self._stopped

    def _closed_jaws_above(self, start: np.ndarray, end: np.ndarray, yaw: float) -> tuple[float, Failure | None]:
        """Close the jaws and bring them above ``start`` (x, y) at a travel height that clears
        what lies under the stroke to ``end``; returns that height and any failure."""
        self.cell.set_gripper_opening(0.0)
        travel = self._travel_height([start, end])
        failure = self._move_to(np.array([start[0], start[1], travel]), yaw)
        if failure is None:
            self._wait_gripper(0.0)
        return travel, failure

    def _stroke_done(
        self, travel: float, yaw: float, failure: Failure | None, before: np.ndarray, t0: float, info: dict[str, Any]
    ) -> PrimitiveResult:
        """End a push or drag: lift to ``travel``, go home (also after a failure: the next look
        must not see the arm) and report, with how far each object moved."""
        self._retreat(travel, yaw)
        self.go_home()
        moved = self.cell.object_positions() - before
        info["displacement"] = np.linalg.norm(moved, axis=1).tolist() if len(before) else []
        return self._done(failure is None, failure, "" if failure is None else _MESSAGES[failure], t0, **info)

    def _retreat(self, height: float, yaw: float) -> None:
        """Lift the tool straight up to ``height`` (best effort). Unguarded: a push that pressed
        the jaws onto the table must still lift off it, or the way home sweeps through the scene."""
        pos, _ = self.cell.tcp_pose()
        if pos[2] < height - 0.005:
            self._lift(np.array([pos[0], pos[1], height]), yaw)

    def _lift(self, goal: np.ndarray, yaw: float) -> Failure | None:
        """Lift the tool (and what the jaws hold) straight up to ``goal`` at the approach speed; unguarded:
        a lift moves away from the table the jaws may rest on."""
        return self._line(goal, yaw, self.cfg.approach_speed, guarded=False)

    def _wait_gripper(self, width: float, timeout: float = 1.0) -> None:
        """Step until the jaws reach ``width`` or stop moving (blocked by an object)."""
        c = self.cell
        t_end = c.time + timeout
        last = c.gripper_opening()
        while c.time < t_end:
            c.run_for(0.04)
            now = c.gripper_opening()
            if abs(now - width) < 0.002 or abs(now - last) < 2e-4:
                break
            last = now
        c.run_for(0.05)

    def _shake(self) -> None:
        """Oscillate the shoulder pan and wrist 1 to test that the grasp holds."""
        c, cfg = self.cell, self.cfg
        q0 = c.arm_q()
        w = 2 * math.pi * cfg.shake_frequency
        t_start, duration = c.time, cfg.shake_cycles / cfg.shake_frequency
        shape = np.zeros(6)
        shape[[0, 3]] = cfg.shake_amplitude
        while c.time - t_start < duration:
            t = c.time - t_start
            c.set_arm_command(q0 + shape * math.sin(w * t), shape * w * math.cos(w * t))
            c.step()
        c.set_arm_command(q0)
        c.run_for(0.2)

    def _flight(self, obj: int, release_time: float) -> tuple[np.ndarray | None, np.ndarray]:
        """Step until the released object lands and rests; returns (landing point, rest point)."""
        c = self.cell
        geom = int(c.object_geoms[obj])
        body = c.object_bodies[obj]
        landing = None
        still = 0
        t_end = c.time + self.cfg.throw_max_wait
        while c.time < t_end:
            c.step(5)
            if landing is None and c.time > release_time:
                pairs = c.contacts()
                others = np.concatenate([pairs[pairs[:, 0] == geom, 1], pairs[pairs[:, 1] == geom, 0]])
                if any(int(o) not in c.gripper_geoms for o in others):
                    landing = c.object_pos(obj)
            if landing is not None:
                still = still + 1 if np.linalg.norm(_body_vel(c, body)) < 0.02 else 0
                if still >= 10:
                    break
        return landing, c.object_pos(obj)

    def _basket(self, basket: BasketSpec | None) -> BasketSpec:
        if basket is None:
            basket = self.cell.scenario.basket if self.cell.scenario else None
        if basket is None:
            raise ActionError("no basket: pass one or use a scenario that has a basket")
        return basket

    @staticmethod
    def _clip_info(**values: tuple[float, float, float]) -> list[str]:
        return [name for name, (v, lo, hi) in values.items() if not lo <= v <= hi]

    def _done(self, ok: bool, reason: Failure | None, message: str, t0: float, **info: Any) -> PrimitiveResult:
        return PrimitiveResult(ok=ok, reason=reason, message=message, sim_time=self.cell.time - t0, info=info)


_MESSAGES = {
    Failure.UNREACHABLE: "target outside the arm's reach",
    Failure.IK_FAILED: "no inverse-kinematics solution along the tool path",
    Failure.COLLISION: "the robot touched the table, a wall or the basket; motion stopped",
    Failure.BLOCKED: "the tool met an object on its way down (push start or grasp approach)",
    Failure.NOTHING_GRASPED: "the jaws closed on nothing",
    Failure.DROPPED: "the object slipped out during lift or shake",
    Failure.NOTHING_HELD: "the gripper holds no object",
    Failure.INFEASIBLE: "parameters violate the joint speed or timing limits",
    Failure.MISSED: "the object did not come to rest inside the basket",
    Failure.NOTHING_TOUCHED: "the drag's jaws came down to the table without meeting an object",
}


def _wrap(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi


def _finite(value: Any, name: str) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ActionError(f"{name}: expected a number, got {value!r}") from None
    if not math.isfinite(v):
        raise ActionError(f"{name}: expected a finite number, got {v}")
    return v


def finite_vector(value: Any, n: int, name: str) -> np.ndarray:
    """``value`` as ``n`` floats; a wrong count, NaN or inf raise ``ActionError`` naming ``name``."""
    try:
        v = np.asarray(value, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise ActionError(f"{name}: expected {n} numbers, got {value!r}") from None
    if v.shape != (n,):
        raise ActionError(f"{name}: expected {n} numbers, got {v.shape[0]}")
    if not np.isfinite(v).all():
        raise ActionError(f"{name}: expected finite numbers, got {v.tolist()}")
    return v


def _body_vel(cell: WorkCell, body: int) -> np.ndarray:
    vel = np.zeros(6)
    mujoco.mj_objectVelocity(cell.model, cell.data, mujoco.mjtObj.mjOBJ_BODY, body, vel, 0)
    return vel[3:]
