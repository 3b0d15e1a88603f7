"""The simulated work cell: model building (MjSpec) and a handle with robot, gripper and objects.

:func:`build_spec` assembles ``scene.xml`` + ``ur5e.xml`` + ``gripper_2f140.xml`` and the
scenario's objects and basket into one :class:`mujoco.MjSpec`. :class:`WorkCell` owns the compiled
model and data, exposes the arm and gripper as commands (joint reference + velocity feed-forward,
rate-limited gripper opening with optional latency), and steps physics with divergence checks.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np

from pushgraspthrow.errors import ConfigError, SimulationError
from pushgraspthrow.sim.layout import MAX_PENETRATION, TABLE, TABLE_THICKNESS, TABLE_Z, WORLD_BOUNDS
from pushgraspthrow.sim.scenario import BasketSpec, ObjectSpec, Scenario, yaw_quat

ASSETS = Path(__file__).resolve().parent.parent / "assets"
ARM_JOINTS = ("shoulder_pan", "shoulder_lift", "elbow", "wrist_1", "wrist_2", "wrist_3")
ARM = "ur5e/"  # name prefix of the arm's elements in the compiled model
GRIPPER = "ur5e/gripper/"  # name prefix of the gripper's elements
#: UR5e joint speed limit: 180 deg/s on every joint.
JOINT_SPEED_LIMIT = math.pi
#: Gripper stroke [m]: opening = MAX_OPENING - 2 * finger travel.
MAX_OPENING = 0.14
#: Observation pose: arm folded back beside the base, gripper pointing down, out of the top-down view.
HOME_Q = np.array([-1.5708, -1.9, 1.9, -1.5708, -1.5708, 0.0])
_INSTABILITY_WARNINGS = [
    int(w)
    for w in (
        mujoco.mjtWarning.mjWARN_BADQACC,
        mujoco.mjtWarning.mjWARN_BADQVEL,
        mujoco.mjtWarning.mjWARN_BADQPOS,
        mujoco.mjtWarning.mjWARN_CONTACTFULL,
        mujoco.mjtWarning.mjWARN_CNSTRFULL,
    )
]
_INSTABILITY_MASK = np.isin(np.arange(mujoco.mjtWarning.mjNWARNING), _INSTABILITY_WARNINGS).astype(np.int64)
_WORLD_LOW, _WORLD_HIGH = np.array(WORLD_BOUNDS[0::2]), np.array(WORLD_BOUNDS[1::2])
#: Range of the gripper's force limit [N] (2F-140: 10..125 N).
GRIP_FORCE_RANGE = (10.0, 125.0)


@dataclass
class CellConfig:
    """Run-time settings of the cell's actuators."""

    grip_force: float = 60.0  #: gripper force limit [N], in GRIP_FORCE_RANGE
    gripper_speed: float = 0.15  #: opening/closing speed of the jaws [m/s] (2F-140: <= 0.15)
    check_every: int = 10  #: physics steps between divergence checks

    def __post_init__(self) -> None:
        lo, hi = GRIP_FORCE_RANGE
        if not lo <= self.grip_force <= hi:
            raise ConfigError(f"grip_force: expected newtons in [{lo}, {hi}], got {self.grip_force}")
        if not 0.01 <= self.gripper_speed <= 0.5:
            raise ConfigError(f"gripper_speed: expected m/s in [0.01, 0.5], got {self.gripper_speed}")
        if self.check_every < 1:
            raise ConfigError(f"check_every: expected a positive number of steps, got {self.check_every}")


#: Rolling friction of balls and cans [m]: the lever arm of the rolling resistance, about 1% of a
#: ball's radius (rubber or plastic on a table); a 3 cm ball rolling at 10 cm/s stops within ~2 s.
ROLLING_FRICTION = 3e-4


def _add_object(body: mujoco.MjsBody, spec: ObjectSpec) -> None:
    obj = body.add_body(name=f"obj/{spec.name}", pos=list(spec.pos), quat=list(spec.quat))
    obj.add_freejoint(name=f"obj/{spec.name}")
    shape = {
        "box": mujoco.mjtGeom.mjGEOM_BOX,
        "cylinder": mujoco.mjtGeom.mjGEOM_CYLINDER,
        "sphere": mujoco.mjtGeom.mjGEOM_SPHERE,
    }[spec.shape]
    size = list(spec.size) + [0.0] * (3 - len(spec.size))
    rolls = spec.shape in ("sphere", "cylinder")  # a ball or a can lying down would roll on forever without it
    obj.add_geom(
        name=f"obj/{spec.name}",
        type=shape,
        size=size,
        mass=spec.mass,
        rgba=list(spec.rgba),
        friction=[spec.friction, 0.005, ROLLING_FRICTION if rolls else 0.0001],
        condim=6 if rolls else 4,
        group=2,
    )


def _basket_pose(spec: BasketSpec) -> tuple[list[float], list[float]]:
    """The basket body's position and orientation: standing on the table, turned by its yaw."""
    return [spec.pos[0], spec.pos[1], TABLE_Z], list(yaw_quat(spec.yaw))


def _add_basket(body: mujoco.MjsBody, spec: BasketSpec) -> None:
    pos, quat = _basket_pose(spec)
    # mocap: MuJoCo fixes a static body's pose at compile time, so only a mocap basket can move
    basket = body.add_body(name="basket", pos=pos, quat=quat, mocap=True)
    s, h, t = spec.half_size, spec.height, 0.01
    rgba = [0.35, 0.25, 0.15, 1.0]
    kw = dict(type=mujoco.mjtGeom.mjGEOM_BOX, rgba=rgba, group=0, friction=[0.8, 0.005, 0.0001])
    basket.add_geom(name="basket_floor", size=[s + t, s + t, t / 2], pos=[0, 0, t / 2], **kw)
    for i, (x, y, hx, hy) in enumerate(
        [
            (s + t / 2, 0, t / 2, s + t),
            (-s - t / 2, 0, t / 2, s + t),
            (0, s + t / 2, s, t / 2),
            (0, -s - t / 2, s, t / 2),
        ]
    ):
        basket.add_geom(name=f"basket_wall{i}", size=[hx, hy, h / 2], pos=[x, y, h / 2], **kw)


ROBOTS = ("arm", "gripper")
#: The free gripper's mocap body and the prefix of its elements (``robot="gripper"``).
PUSHER = "pusher"
FREE_GRIPPER = "gripper/"
#: Where the free gripper's TCP waits between moves: out of the top-down camera's view, touching nothing.
PARK_POS = (0.0, -0.8, 0.6)
#: The free gripper's servos: x, y, z slides [N/m] and the yaw hinge [Nm/rad], critically damped; z is softer,
#: so that a drag presses on an object with about the arm's force (30-60 N, measured in the full cell).
FREE_GRIPPER_KP = (20000.0, 20000.0, 8000.0, 300.0)
FREE_GRIPPER_FORCE = 200.0  #: force limit of the slide servos [N] (the arm's joints give at least this)


def _add_free_gripper(spec: mujoco.MjSpec, gripper: mujoco.MjSpec) -> None:
    """The gripper pointing down on x, y, z slides and a yaw hinge, each position-servoed."""
    pusher = spec.worldbody.add_body(name=PUSHER, pos=[0, 0, 0], gravcomp=1)
    pusher.add_geom(type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[0.01, 0, 0], mass=0.2, contype=0, conaffinity=0, group=1)
    masses = (1.2, 1.2, 1.2, 0.004)  # what each servo moves: the gripper's mass, its yaw inertia
    for name, axis, kind, kp, mass in zip(
        ("x", "y", "z", "yaw"),
        ((1, 0, 0), (0, 1, 0), (0, 0, 1), (0, 0, 1)),
        ("slide",) * 3 + ("hinge",),
        FREE_GRIPPER_KP,
        masses,
    ):
        jtype = mujoco.mjtJoint.mjJNT_SLIDE if kind == "slide" else mujoco.mjtJoint.mjJNT_HINGE
        pusher.add_joint(name=f"{PUSHER}_{name}", type=jtype, axis=list(axis), armature=0.01)
        act = spec.add_actuator(name=f"{PUSHER}_{name}", target=f"{PUSHER}_{name}", trntype=mujoco.mjtTrn.mjTRN_JOINT)
        act.set_to_position(kp=kp, kv=2 * math.sqrt(kp * mass))
        limit = FREE_GRIPPER_FORCE if kind == "slide" else 20.0
        act.forcelimited, act.forcerange = True, [-limit, limit]
    mount = pusher.add_site(name="attachment", quat=[0, 1, 0, 0])  # gripper z (approach) points down
    mount.attach_body(gripper.body("gripper_base"), FREE_GRIPPER, "")


def build_spec(scenario: Scenario | None = None, robot: str = "arm") -> mujoco.MjSpec:
    """The cell's MjSpec: scene, the robot, objects, basket. ``robot="arm"``: the UR5e on its base
    mount with the gripper on its flange; ``robot="gripper"``: the gripper alone on a mocap body
    (moved kinematically; its fingers keep their joints and actuator), for fast training."""
    if robot not in ROBOTS:
        raise ConfigError(f"robot: expected one of {ROBOTS}, got {robot!r}")
    spec = mujoco.MjSpec.from_file(str(ASSETS / "scene.xml"))
    gripper = mujoco.MjSpec.from_file(str(ASSETS / "gripper_2f140.xml"))
    if robot == "arm":
        arm = mujoco.MjSpec.from_file(str(ASSETS / "ur5e.xml"))
        arm.site("attachment_site").attach_body(gripper.body("gripper_base"), "gripper/", "")
        # Rotate the base by 180 deg about z so that the zero configuration points along world +x.
        mount = spec.worldbody.add_site(name="robot_mount", pos=[0, 0, TABLE_Z], quat=[0, 0, 0, 1])
        mount.attach_body(arm.body("base"), "ur5e/", "")
    else:
        _add_free_gripper(spec, gripper)
    if scenario is not None:
        for obj in scenario.objects:
            _add_object(spec.worldbody, obj)
        if scenario.basket is not None:
            _add_basket(spec.worldbody, scenario.basket)
    return spec


def build_model(scenario: Scenario | None = None, robot: str = "arm") -> mujoco.MjModel:
    """Compile the cell for ``scenario`` (no objects and no basket when None)."""
    return build_spec(scenario, robot).compile()


class WorkCell:
    """A compiled cell with its state: arm and gripper commands, object access, safe stepping.

    Args:
        scenario: objects, target and basket; None gives an empty table.
        config: actuator settings.
        robot: ``"arm"`` (the UR5e with its gripper) or ``"gripper"`` (the gripper alone on a
            mocap body, parked out of view: :mod:`pushgraspthrow.sim.free_gripper` moves it).
    """

    def __init__(
        self,
        scenario: Scenario | None = None,
        config: CellConfig | None = None,
        robot: str = "arm",
        timestep: float | None = None,
    ) -> None:
        self.scenario = scenario
        self.config = config or CellConfig()
        self.robot = robot
        self.model = build_model(scenario, robot)
        if timestep is not None:
            self.model.opt.timestep = timestep
        self.data = mujoco.MjData(self.model)
        self._dt = float(self.model.opt.timestep)
        m = self.model
        grip = GRIPPER if robot == "arm" else FREE_GRIPPER
        if robot == "arm":
            jid = [m.joint(ARM + n).id for n in ARM_JOINTS]
            self._pos_act = np.array([m.actuator(f"{ARM}{n}_pos").id for n in ARM_JOINTS])
            self._vel_act = np.array([m.actuator(f"{ARM}{n}_vel").id for n in ARM_JOINTS])
            robot_root = m.body(ARM + "base").id
        else:
            jid, self._pos_act, self._vel_act = [], np.zeros(0, int), np.zeros(0, int)
            robot_root = m.body(PUSHER).id
        pusher = [m.joint(f"{PUSHER}_{n}").id for n in ("x", "y", "z", "yaw")] if robot == "gripper" else []
        self._pusher_qpos = np.array([m.jnt_qposadr[j] for j in pusher], dtype=int)
        self._pusher_dof = np.array([m.jnt_dofadr[j] for j in pusher], dtype=int)
        self._pusher_act = np.array(
            [m.actuator(f"{PUSHER}_{n}").id for n in ("x", "y", "z", "yaw")] if robot == "gripper" else [], dtype=int
        )
        slides = self._pusher_act[:3]
        #: kv / kp of the free gripper's slide servos: how far a reference leads to feed its velocity forward [s]
        self._pusher_lead = -m.actuator_biasprm[slides, 2] / m.actuator_gainprm[slides, 0] if len(slides) else None
        #: TCP below the free gripper's carrier [m] (it points straight down)
        self._tcp_drop = float(m.site_pos[m.site(grip + "tcp").id][2]) if robot == "gripper" else 0.0
        self.arm_qpos_adr = np.array([m.jnt_qposadr[j] for j in jid], dtype=int)
        self.arm_dof_adr = np.array([m.jnt_dofadr[j] for j in jid], dtype=int)
        self.arm_range = m.jnt_range[jid].copy()
        self._servo_gains = [
            (float(m.actuator_gainprm[p, 0]), float(m.actuator_gainprm[v, 0]))
            for p, v in zip(self._pos_act, self._vel_act)
        ]
        self._grip_act = m.actuator(grip + "gripper").id
        self._finger_qpos = m.jnt_qposadr[m.joint(grip + "left_finger_joint").id]
        fingers = [m.joint(grip + f"{side}_finger_joint").id for side in ("left", "right")]
        self.finger_qpos_adr = np.array([m.jnt_qposadr[j] for j in fingers])
        self._finger_dofs = np.array([m.jnt_dofadr[j] for j in fingers])
        self.tcp_site = m.site(grip + "tcp").id
        self.table_geom = m.geom("table").id
        self.pad_geoms = (m.geom(grip + "left_pad").id, m.geom(grip + "right_pad").id)
        self.robot_geoms = frozenset(g for g in range(m.ngeom) if _is_descendant(m, m.geom_bodyid[g], robot_root))
        self.gripper_geoms = frozenset(
            g for g in range(m.ngeom) if _is_descendant(m, m.geom_bodyid[g], m.body(grip + "gripper_base").id)
        )
        names = [o.name for o in scenario.objects] if scenario else []
        self.object_names = names
        self.object_bodies = np.array([m.body(f"obj/{n}").id for n in names], dtype=int)
        self.object_geoms = np.array([m.geom(f"obj/{n}").id for n in names], dtype=int)
        self.object_qpos_adr = np.array([m.jnt_qposadr[m.joint(f"obj/{n}").id] for n in names], dtype=int)
        self.object_dof_adr = np.array([m.jnt_dofadr[m.joint(f"obj/{n}").id] for n in names], dtype=int)
        self._robot_mask = np.isin(np.arange(m.ngeom), list(self.robot_geoms))
        self._environment_mask = (m.geom_bodyid == 0) | np.isin(
            m.geom_bodyid,
            [m.body("workspace").id]
            + ([m.body("basket").id] if scenario is not None and scenario.basket is not None else []),
        )
        self._gripper_mask = np.isin(np.arange(m.ngeom), list(self.gripper_geoms))
        self._object_index = np.full(m.ngeom, -1)
        self._object_index[self.object_geoms] = np.arange(len(self.object_geoms))
        self.recorder: Callable[[WorkCell], None] | None = None
        self.record_fps = 25.0
        self._grip_force = self.config.grip_force
        self.reset()

    # ------------------------------------------------------------------ state
    def reset(self, arm_q: np.ndarray = HOME_Q) -> None:
        """Put the arm at ``arm_q`` at rest with the gripper open and objects at their scenario poses."""
        mujoco.mj_resetData(self.model, self.data)
        if self.robot == "arm":
            self.data.qpos[self.arm_qpos_adr] = arm_q
            self.set_arm_command(arm_q)
        else:
            self._place_pusher(np.array(PARK_POS), 0.0)
        self.data.ctrl[self._grip_act] = 0.0
        self._grip_target = 0.0
        self._pending_grip: tuple[float, float] | None = None
        self._next_frame_time = 0.0
        self._unchecked = 0
        self.grip_force = self._grip_force
        mujoco.mj_forward(self.model, self.data)
        self._warnings0 = self._warning_count()

    @property
    def time(self) -> float:
        """Simulated time since reset [s]."""
        return self.data.time

    @property
    def dt(self) -> float:
        """Physics time step [s]."""
        return self._dt

    @contextmanager
    def timestep(self, dt: float) -> Iterator[None]:
        """Step with time step ``dt`` [s] inside the block, the cell's own outside it."""
        own = self._dt
        self.model.opt.timestep = self._dt = float(dt)
        try:
            yield
        finally:
            self.model.opt.timestep = self._dt = own

    def arm_q(self) -> np.ndarray:
        """Measured arm joint positions [rad]."""
        return self.data.qpos[self.arm_qpos_adr].copy()

    def arm_qd(self) -> np.ndarray:
        """Measured arm joint velocities [rad/s]."""
        return self.data.qvel[self.arm_dof_adr].copy()

    def tcp_pose(self) -> tuple[np.ndarray, np.ndarray]:
        """Tool centre point (between the pads): position and 3x3 rotation in the world frame."""
        return self.data.site_xpos[self.tcp_site].copy(), self.data.site_xmat[self.tcp_site].reshape(3, 3).copy()

    def object_pos(self, index: int) -> np.ndarray:
        """World position of object ``index``'s centre."""
        return self.data.xpos[self.object_bodies[index]].copy()

    def object_quat(self, index: int) -> np.ndarray:
        """World orientation (w, x, y, z) of object ``index``."""
        return self.data.xquat[self.object_bodies[index]].copy()

    def object_positions(self) -> np.ndarray:
        """(n, 3) world positions of all objects."""
        return self.data.xpos[self.object_bodies].copy()

    def set_arm_configuration(self, q: np.ndarray) -> None:
        """Place the arm at ``q`` at rest (kinematically), carrying a held object rigidly along.

        For resets: the held object keeps its pose relative to the gripper, so a grasp survives.
        """

        def move() -> None:
            self.data.qpos[self.arm_qpos_adr] = q
            self.data.qvel[:] = 0.0
            self.set_arm_command(q)

        self._carrying_held(move)
        mujoco.mj_forward(self.model, self.data)

    def _carrying_held(self, move: Callable[[], None]) -> None:
        """Make the robot's kinematic ``move``, a held object carried rigidly along (and at rest)."""
        held = self.held_object()
        grip = self.model.site_bodyid[self.tcp_site]
        rel = None if held is None else _relative_pose(self.data, grip, self.object_bodies[held])
        move()
        if rel is not None:
            mujoco.mj_kinematics(self.model, self.data)
            pos, quat = _compose(self.data, grip, *rel)
            adr, dof = self.object_qpos_adr[held], self.object_dof_adr[held]
            self.data.qpos[adr : adr + 3], self.data.qpos[adr + 3 : adr + 7] = pos, quat
            self.data.qvel[dof : dof + 6] = 0.0

    def move_basket(self, basket: BasketSpec) -> None:
        """Move the scenario's basket to a new pose without rebuilding the model."""
        if self.scenario is None or self.scenario.basket is None:
            raise ConfigError("this cell has no basket to move; build it from a scenario with a basket")
        b = self.model.body("basket")
        pos, quat = _basket_pose(basket)
        b.pos[:], b.quat[:] = pos, quat  # where reset() puts it
        mocap = self.model.body_mocapid[b.id]
        self.data.mocap_pos[mocap], self.data.mocap_quat[mocap] = pos, quat
        old = self.scenario.basket
        self.scenario.basket = BasketSpec(pos=basket.pos, yaw=basket.yaw, half_size=old.half_size, height=old.height)
        mujoco.mj_forward(self.model, self.data)

    # ------------------------------------------------------------------ commands
    def set_arm_command(self, q: np.ndarray, qd: np.ndarray | None = None) -> None:
        """Joint reference for the arm's servos, with optional velocity feed-forward [rad, rad/s]."""
        self.data.ctrl[self._pos_act] = q
        self.data.ctrl[self._vel_act] = 0.0 if qd is None else qd

    def set_gripper_pose(self, tcp: np.ndarray, yaw: float, velocity: np.ndarray | None = None) -> None:
        """Free gripper (``robot="gripper"``): servo reference of the TCP position [m] and the jaws'
        closing yaw [rad], pointing straight down; ``velocity`` (x, y, z [m/s]) is the reference's
        rate, fed forward through the servos' damping."""
        turned = float(self.data.qpos[self._pusher_qpos[3]])
        yaw = turned + math.remainder(yaw - turned, 2 * math.pi)  # never the long way round
        self.data.ctrl[self._pusher_act] = [tcp[0], tcp[1], tcp[2] + self._tcp_drop, yaw]
        if velocity is not None:  # kp (ref - q) + kv (v - qd) = kp (ref + kv / kp v - q) - kv qd
            self.data.ctrl[self._pusher_act[:3]] += self._pusher_lead * np.asarray(velocity)

    def _place_pusher(self, tcp: np.ndarray, yaw: float) -> None:
        yaw = math.remainder(yaw, 2 * math.pi)
        self.data.qpos[self._pusher_qpos] = [tcp[0], tcp[1], tcp[2] + self._tcp_drop, yaw]
        self.data.qvel[self._pusher_dof] = 0.0
        self.set_gripper_pose(tcp, yaw)

    def place_gripper(self, tcp: np.ndarray, yaw: float, carry: bool = False) -> None:
        """Free gripper: move the TCP to ``tcp`` at yaw ``yaw`` at once (kinematically, at rest) and
        update contacts; the objects do not move, but with ``carry`` a held object comes rigidly along."""

        def move() -> None:
            self._place_pusher(np.asarray(tcp, float), float(yaw))

        if carry:
            self._carrying_held(move)
        else:
            move()
        mujoco.mj_forward(self.model, self.data)

    def probe_gripper(self, tcp: np.ndarray, yaw: float) -> None:
        """Free gripper: put the TCP at ``tcp`` at once and find its contacts, positions only (no forces:
        what a guarded descent asks at each step; ``place_gripper`` at its end updates the rest)."""
        self._place_pusher(np.asarray(tcp, float), float(yaw))
        mujoco.mj_kinematics(self.model, self.data)
        mujoco.mj_collision(self.model, self.data)

    def set_jaws(self, width: float) -> None:
        """Free gripper: put the jaws at opening ``width`` [m] at once (kinematically)."""
        travel = float(np.clip((MAX_OPENING - width) / 2, 0.0, MAX_OPENING / 2))
        self.data.qpos[self.finger_qpos_adr] = travel
        self.data.qvel[self._finger_dofs] = 0.0
        self.data.ctrl[self._grip_act] = self._grip_target = travel
        self._pending_grip = None
        mujoco.mj_forward(self.model, self.data)

    def set_compliant(self, joints: list[int], compliant: bool = True) -> None:
        """Freedrive: switch the servos of arm joints (indices 0-5) off or back on.

        Gravity compensation stays on, so a compliant joint holds still until pushed (as in the
        UR's freedrive mode, with the other joints locked by their servos).
        """
        for j in joints:
            pos, vel = self._pos_act[j], self._vel_act[j]
            if compliant:
                self.model.actuator_gainprm[pos, 0] = self.model.actuator_biasprm[pos, 1] = 0.0
                self.model.actuator_gainprm[vel, 0] = self.model.actuator_biasprm[vel, 2] = 0.0
            else:
                kp, kv = self._servo_gains[j]
                self.model.actuator_gainprm[pos, 0], self.model.actuator_biasprm[pos, 1] = kp, -kp
                self.model.actuator_gainprm[vel, 0], self.model.actuator_biasprm[vel, 2] = kv, -kv

    @property
    def grip_force(self) -> float:
        """The gripper's force limit [N]."""
        return self._grip_force

    @grip_force.setter
    def grip_force(self, newtons: float) -> None:
        lo, hi = GRIP_FORCE_RANGE
        if not lo <= newtons <= hi:
            raise ConfigError(f"grip_force: expected newtons in [{lo}, {hi}], got {newtons}")
        self._grip_force = float(newtons)
        self.model.actuator_forcerange[self._grip_act] = (-newtons, newtons)

    def set_gripper_opening(self, width: float, delay: float = 0.0) -> None:
        """Command the jaw opening [m, clipped to 0..0.14], applied after ``delay`` seconds."""
        travel = float(np.clip((MAX_OPENING - width) / 2, 0.0, MAX_OPENING / 2))
        if delay > 0:
            self._pending_grip = (self.time + delay, travel)
        else:
            self._pending_grip, self._grip_target = None, travel

    def commanded_opening(self) -> float:
        """The jaw opening [m] last commanded (a delayed command included)."""
        travel = self._pending_grip[1] if self._pending_grip is not None else self._grip_target
        return float(MAX_OPENING - 2 * travel)

    def gripper_opening(self) -> float:
        """Measured jaw opening [m]."""
        return float(MAX_OPENING - 2 * self.data.qpos[self._finger_qpos])

    # ------------------------------------------------------------------ stepping
    def step(self, n: int = 1) -> None:
        """Advance physics by ``n`` steps; raises SimulationError if the state diverges."""
        rate = self.config.gripper_speed / 2 * self.dt  # finger travel per step
        ctrl, act, every = self.data.ctrl, self._grip_act, self.config.check_every
        while n > 0:
            if self._pending_grip is None and self.recorder is None and float(ctrl[act]) == self._grip_target:
                k = min(n, every - self._unchecked)  # jaws at rest, nothing to record: step in MuJoCo's loop
                mujoco.mj_step(self.model, self.data, k)
                n -= k
                self._unchecked += k
                if self._unchecked >= every:
                    self.check_physics()
                continue
            n -= 1
            if self._pending_grip is not None and self.time >= self._pending_grip[0]:
                self._grip_target, self._pending_grip = self._pending_grip[1], None
            c = float(ctrl[act])
            if self._grip_target < c:  # opening: start from the fingers, not the wound-up set point
                c = min(c, float(self.data.qpos[self._finger_qpos]) + 0.002)
            ctrl[act] = c + max(-rate, min(rate, self._grip_target - c))
            mujoco.mj_step(self.model, self.data)
            if self.recorder is not None and self.time >= self._next_frame_time:
                self._next_frame_time = self.time + 1.0 / self.record_fps
                self.recorder(self)
            self._unchecked += 1
            if self._unchecked >= every:
                self.check_physics()

    def run_for(self, seconds: float) -> None:
        """Step for ``seconds`` of simulated time with the current commands."""
        self.step(max(1, int(round(seconds / self.dt))))

    def object_speeds(self) -> np.ndarray:
        """Linear speed [m/s] of each object's centre (its free joint's world-frame velocity)."""
        return np.linalg.norm(self.data.qvel[self.object_dof_adr[:, None] + np.arange(3)], axis=-1)

    def settle(
        self, speed: float = 0.002, max_seconds: float = 2.0, every: float = 0.05, objects: list[int] | None = None
    ) -> float:
        """Step until no object (of ``objects``, indices; default all) moves faster than ``speed``
        [m/s] (what rolls after a push comes to rest before the camera looks), at most
        ``max_seconds``; returns the simulated time waited."""
        watched = slice(None) if objects is None else list(objects)
        waited = 0.0
        while waited < max_seconds - 1e-9 and self.object_speeds()[watched].max(initial=0.0) > speed:
            self.run_for(every)
            waited += every
        return waited

    def _warning_count(self) -> int:
        return int(self.data.warning.number @ _INSTABILITY_MASK)

    def check_physics(self) -> None:
        """Raise SimulationError on NaN/inf state, MuJoCo instability warnings, or lost objects."""
        self._unchecked = 0
        d = self.data
        # a sum is finite only if every term is (and a sum past 1e308 is divergence too): one pass each
        if not (math.isfinite(float(d.qpos.sum())) and math.isfinite(float(d.qvel.sum()))):
            raise SimulationError(f"simulation diverged at t={self.time:.3f}s: non-finite joint state")
        if self._warning_count() > self._warnings0:
            raise SimulationError(
                f"simulation unstable at t={self.time:.3f}s: MuJoCo reported bad accelerations or full "
                "contact/constraint buffers (state was reset by MuJoCo)"
            )
        if len(self.object_bodies):
            p = d.xpos[self.object_bodies]
            low, high = p.min(axis=0), p.max(axis=0)  # the common case, all inside, in two reductions
            if (low < _WORLD_LOW).any() or (high > _WORLD_HIGH).any():
                i = int(np.flatnonzero(((p < _WORLD_LOW) | (p > _WORLD_HIGH)).any(axis=1))[0])
                raise SimulationError(f"object {self.object_names[i]!r} left the world at {np.round(p[i], 3).tolist()}")
            if low[2] < TABLE_Z - MAX_PENETRATION:
                self._check_sunk(p)

    def _check_sunk(self, p: np.ndarray) -> None:
        """Raise where an object is inside or just under the table slab (not on the floor beneath it):
        tunnelled through it; checks run every few milliseconds, so a falling object is caught within the band."""
        tx0, tx1, ty0, ty1 = TABLE
        band = (p[:, 2] < TABLE_Z - MAX_PENETRATION) & (p[:, 2] > TABLE_Z - TABLE_THICKNESS - 0.15)
        sunk = band & (p[:, 0] > tx0) & (p[:, 0] < tx1) & (p[:, 1] > ty0) & (p[:, 1] < ty1)
        if sunk.any():
            raise SimulationError(f"object {self.object_names[int(np.flatnonzero(sunk)[0])]!r} fell through the table")

    # ------------------------------------------------------------------ contacts
    def contacts(self) -> np.ndarray:
        """Active contacts as an (n, 2) array of geom id pairs."""
        return self.data.contact.geom[: self.data.ncon]

    def robot_hits_environment(self) -> bool:
        """Whether any robot or gripper geom touches the static environment (table, walls, basket)."""
        pairs = self.contacts()
        env, robot = self._environment_mask[pairs], self._robot_mask[pairs]
        return bool((env[:, 0] & robot[:, 1]).any() or (env[:, 1] & robot[:, 0]).any())

    def gripper_touches_objects(self) -> bool:
        """Whether any gripper geom is in contact with an object."""
        pairs = self.contacts()
        grip, obj = self._gripper_mask[pairs], self._object_index[pairs] >= 0
        return bool((grip[:, 0] & obj[:, 1]).any() or (grip[:, 1] & obj[:, 0]).any())

    def held_object(self) -> int | None:
        """Index of the object touched by both pads (the grasped object), or None."""
        pairs = self.contacts()
        left, right = self.pad_geoms
        obj = self._object_index[pairs]
        on_left = set(obj[pairs[:, 1] == left, 0]) | set(obj[pairs[:, 0] == left, 1])
        on_right = set(obj[pairs[:, 1] == right, 0]) | set(obj[pairs[:, 0] == right, 1])
        both = sorted(i for i in on_left & on_right if i >= 0)
        return int(both[0]) if both else None

    # ------------------------------------------------------------------ snapshots
    def snapshot(self) -> CellSnapshot:
        """The full simulation state, including pending gripper commands, for :meth:`restore`."""
        spec = mujoco.mjtState.mjSTATE_INTEGRATION
        state = np.empty(mujoco.mj_stateSize(self.model, spec))
        mujoco.mj_getState(self.model, self.data, state, spec)
        return CellSnapshot(state, self._grip_target, self._pending_grip, self._grip_force, self._next_frame_time)

    def restore(self, snap: CellSnapshot) -> None:
        """Return to a state saved by :meth:`snapshot` (same cell)."""
        mujoco.mj_setState(self.model, self.data, snap.state, mujoco.mjtState.mjSTATE_INTEGRATION)
        self._grip_target, self._pending_grip, self._next_frame_time = (
            snap.grip_target,
            snap.pending_grip,
            snap.next_frame,
        )
        self.grip_force = snap.grip_force
        mujoco.mj_forward(self.model, self.data)
        self._warnings0 = self._warning_count()


@dataclass(frozen=True)
class CellSnapshot:
    """Saved state of a :class:`WorkCell` (see :meth:`WorkCell.snapshot`)."""

    state: np.ndarray
    grip_target: float
    pending_grip: tuple[float, float] | None
    grip_force: float
    next_frame: float


def _relative_pose(d: mujoco.MjData, frame: int, body: int) -> tuple[np.ndarray, np.ndarray]:
    """Pose of ``body`` in the frame of body ``frame``: (position, quaternion)."""
    inv_q = np.zeros(4)
    mujoco.mju_negQuat(inv_q, d.xquat[frame])
    pos, quat = np.zeros(3), np.zeros(4)
    mujoco.mju_rotVecQuat(pos, d.xpos[body] - d.xpos[frame], inv_q)
    mujoco.mju_mulQuat(quat, inv_q, d.xquat[body])
    return pos, quat


def _compose(d: mujoco.MjData, frame: int, pos: np.ndarray, quat: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """World pose of a pose given in the frame of body ``frame``."""
    wpos, wquat = np.zeros(3), np.zeros(4)
    mujoco.mju_rotVecQuat(wpos, pos, d.xquat[frame])
    mujoco.mju_mulQuat(wquat, d.xquat[frame], quat)
    return wpos + d.xpos[frame], wquat


def _is_descendant(m: mujoco.MjModel, body: int, root: int) -> bool:
    while body != 0:
        if body == root:
            return True
        body = m.body_parentid[body]
    return root == 0
