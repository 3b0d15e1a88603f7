"""A diverging simulation raises SimulationError with a clear message, never silent garbage."""

from __future__ import annotations

import numpy as np
import pytest

from pushgraspthrow.errors import PgtError, SimulationError
from pushgraspthrow.sim.cell import WorkCell
from pushgraspthrow.sim.scenario import single_object


@pytest.fixture
def cell() -> WorkCell:
    return WorkCell(single_object())


def test_nan_state_is_detected(cell: WorkCell) -> None:
    cell.data.qvel[cell.arm_dof_adr[0]] = np.nan
    with pytest.raises(SimulationError, match="non-finite|unstable"):
        cell.step(10)


def test_object_through_the_table_is_detected(cell: WorkCell) -> None:
    adr = cell.object_qpos_adr[0]
    cell.data.qpos[adr + 2] = -0.1  # inside the table slab
    with pytest.raises(SimulationError, match="fell through the table"):
        cell.step(10)


def test_object_flung_out_of_the_world_is_detected(cell: WorkCell) -> None:
    adr = cell.object_qpos_adr[0]
    cell.data.qpos[adr : adr + 3] = [50.0, 0.0, 1.0]
    with pytest.raises(SimulationError, match="left the world"):
        cell.step(10)


def test_simulation_error_is_a_pgt_error() -> None:
    assert issubclass(SimulationError, PgtError)


def test_snapshot_restore_reproduces_the_future(cell: WorkCell) -> None:
    cell.set_gripper_opening(0.05, delay=0.1)
    snap = cell.snapshot()
    cell.step(200)
    first = cell.data.qpos.copy()
    cell.restore(snap)
    cell.step(200)
    np.testing.assert_array_equal(cell.data.qpos, first)


def test_a_ball_rolled_off_the_table_stops_in_the_room() -> None:
    # Pushed over the workspace wall, a ball used to roll off the table and across the floor out of
    # the world, which ended the episode as an unstable simulation. The room keeps it.
    cell = WorkCell(single_object("sphere", (0.03,), xy=(0.45, 1.2)))
    dof = cell.model.jnt_dofadr[cell.model.body_jntadr[cell.object_bodies[0]]]
    cell.data.qvel[dof + 1] = 2.0  # rolling towards the table's edge at y = 1.3
    cell.run_for(6.0)  # no SimulationError
    pos = cell.object_pos(0)
    assert pos[2] < -0.6 and abs(pos[1]) < 3.4  # on the floor, inside the room
    assert np.linalg.norm(cell.data.qvel[dof : dof + 3]) < 0.05  # and at rest
