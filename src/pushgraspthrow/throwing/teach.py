"""Kinesthetic teaching of the throwing kernel, in simulation.

The robot holds a cube at the throwing pose with its shoulder-lift joint in freedrive (servo
off, gravity compensated; the other joints locked, as UR's freedrive allows). A demonstrator
swings the arm through a throw and presses "release"; the joint trajectory is recorded at
100 Hz and :func:`~pushgraspthrow.throwing.kernel.fit_kernel` turns it into a kernel.

- headless (:func:`teach_headless`, ``pgt teach``): a scripted demonstrator's hand grips the tool and pulls it
  along a swing with a spring-damper, as a person's arm would; no display needed.
- interactive (:func:`teach_interactive`): the MuJoCo viewer; drag the arm with Ctrl + right
  mouse button, press Space to release, close the window to finish.
"""

from __future__ import annotations

import time

import mujoco
import numpy as np

from pushgraspthrow.errors import PgtError
from pushgraspthrow.sim.cell import MAX_OPENING, WorkCell
from pushgraspthrow.sim.primitives import SHOULDER, Primitives
from pushgraspthrow.sim.scenario import BasketSpec, single_object
from pushgraspthrow.sim.trajectory import JointPath
from pushgraspthrow.throwing.kernel import ThrowKernel, fit_kernel

RECORD_HZ = 100.0
TEACH_BASKET = BasketSpec(pos=(1.3, 0.0))


def _ready_cell(start_shoulder: float) -> tuple[WorkCell, Primitives]:
    """A cell with the cube grasped and the arm at the throwing pose, shoulder in freedrive."""
    cell = WorkCell(single_object(basket=TEACH_BASKET))
    skills = Primitives(cell)
    if not skills.grasp(0.45, 0.0, 0.0, 0.1).ok:
        raise PgtError("teaching set-up failed: could not grasp the cube")
    skills.move_joints(skills.throw_configuration(start_shoulder, TEACH_BASKET), speed_fraction=0.6, settle=0.3)
    cell.set_compliant([SHOULDER])
    return cell, skills


def teach_headless(
    start: float = -3.0,
    end: float = -1.2,
    duration: float = 1.25,
    release_at: float = 0.5,
    stiffness: float = 3000.0,
    damping: float = 150.0,
) -> ThrowKernel:
    """Record a scripted kinesthetic demonstration and fit a kernel to it.

    The demonstrator's hand follows a minimum-jerk swing of the shoulder from ``start`` to
    ``end`` [rad] in ``duration`` seconds, pulling the tool with a spring (``stiffness`` N/m,
    ``damping`` N s/m), and presses release at ``release_at`` x ``duration``.
    """
    cell, skills = _ready_cell(start)
    q0 = cell.arm_q()
    goal = q0.copy()
    goal[SHOULDER] = end
    intent = JointPath(np.stack([q0, goal]), duration)
    body = cell.model.body("ur5e/gripper/gripper_base").id
    times, qs, release_time = [], [], None
    t0, next_sample = cell.time, 0.0
    force_buffer = np.zeros(cell.model.nv)
    while cell.time - t0 < duration + 0.3:
        t = cell.time - t0
        q_des, qd_des = intent.sample(t)
        hand, _ = skills.ik.forward(q_des)
        hand_next, _ = skills.ik.forward(q_des + qd_des * 1e-3)
        tcp, _ = cell.tcp_pose()
        force = stiffness * (hand - tcp) + damping * ((hand_next - hand) / 1e-3 - _site_velocity(cell))
        force_buffer[:] = 0.0
        mujoco.mj_applyFT(cell.model, cell.data, force, np.zeros(3), tcp, body, force_buffer)
        cell.data.qfrc_applied[:] = force_buffer
        if release_time is None and t >= release_at * duration:
            cell.set_gripper_opening(MAX_OPENING)
            release_time = t
        if t >= next_sample:
            times.append(t)
            qs.append(cell.arm_q())
            next_sample += 1.0 / RECORD_HZ
        cell.step()
    cell.data.qfrc_applied[:] = 0.0
    source = (
        f"pgt teach --headless --start {start} --end {end} --duration {duration} --release-at {release_at} "
        f"(scripted kinesthetic demonstration, spring {stiffness} N/m, damper {damping} N s/m)"
    )
    return fit_kernel(np.array(times), np.array(qs), release_time, source=source)


def _site_velocity(cell: WorkCell) -> np.ndarray:
    vel = np.zeros(6)
    mujoco.mj_objectVelocity(cell.model, cell.data, mujoco.mjtObj.mjOBJ_SITE, cell.tcp_site, vel, 0)
    return vel[3:]


def _require_display() -> None:
    """The viewer exits the process when it finds no display: check first, and say what to do."""
    import warnings

    try:
        import glfw
    except ImportError as err:
        raise PgtError(f"interactive teaching needs GLFW ({err}); use `pgt teach` (headless)") from None
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        ok = glfw.init()
    if not ok:
        raise PgtError("interactive teaching needs a display (GLFW could not start); use `pgt teach` (headless)")
    glfw.terminate()


def teach_interactive(start: float = -2.6) -> ThrowKernel:
    """Record a demonstration in the MuJoCo viewer (needs a display) and fit a kernel to it."""
    _require_display()
    import mujoco.viewer

    cell, _ = _ready_cell(start)
    times, qs = [], []
    state = {"release": None}
    t0 = cell.time

    def on_key(key: int) -> None:
        if key == 32 and state["release"] is None:  # space bar
            state["release"] = cell.time - t0
            cell.set_gripper_opening(MAX_OPENING)

    viewer = mujoco.viewer.launch_passive(cell.model, cell.data, key_callback=on_key)
    print("Drag the arm with Ctrl + right mouse button, press Space to release, close the window to finish.")
    with viewer:
        while viewer.is_running():
            tick = time.perf_counter()
            with viewer.lock():
                cell.step(int(round(1.0 / RECORD_HZ / cell.dt)))
                times.append(cell.time - t0)
                qs.append(cell.arm_q())
            viewer.sync()
            time.sleep(max(0.0, 1.0 / RECORD_HZ - (time.perf_counter() - tick)))
    if state["release"] is None:
        raise PgtError("no release was recorded: press Space during the swing")
    return fit_kernel(np.array(times), np.array(qs), state["release"], source="pgt teach --interactive")
