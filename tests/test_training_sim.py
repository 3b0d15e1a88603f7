"""The fast training simulator (``sim="fast"``), the scene criteria and the one-thread setting."""

from __future__ import annotations

import math

import numpy as np
import pytest
import torch
from threadpoolctl import threadpool_info

from pushgraspthrow.envs.push_grasp import PushGraspEnv
from pushgraspthrow.errors import ConfigError
from pushgraspthrow.grasping.first_look import CLEAR_GRASP_THRESHOLD, PAPER_GRASP_THRESHOLD, first_look
from pushgraspthrow.perception.camera import RayCastCamera, SceneCachedCamera
from pushgraspthrow.perception.heightmap import HeightmapBuilder
from pushgraspthrow.pushing.push import Push
from pushgraspthrow.scenes import sample_cubic
from pushgraspthrow.sim.cell import WorkCell
from pushgraspthrow.sim.free_gripper import FAST_TIMESTEP, STROKE_TIMESTEP, FreeGripperPrimitives
from pushgraspthrow.sim.primitives import Failure, Primitives
from pushgraspthrow.sim.scenario import draw_cubic, single_object


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_cubic_scenes_are_ungraspable_at_the_envs_first_look_by_both_criteria(seed: int) -> None:
    scenario = sample_cubic(np.random.default_rng(seed))
    paper = PushGraspEnv(jaw_check=False)
    paper.reset(seed=0, options={"scenario": scenario})
    assert paper.view.quality <= PAPER_GRASP_THRESHOLD
    pipeline = PushGraspEnv(jaw_check=True, grasp_threshold=CLEAR_GRASP_THRESHOLD)
    pipeline.reset(seed=0, options={"scenario": scenario})
    assert pipeline.view.quality <= CLEAR_GRASP_THRESHOLD


def test_the_sampler_redraws_graspable_scenes_deterministically() -> None:
    # seed 6's first raw draw is graspable at the first look: sample_cubic must not return it
    raw = draw_cubic(np.random.default_rng(6), None, None)
    assert first_look(raw).graspable
    drawn = sample_cubic(np.random.default_rng(6))
    assert drawn.to_dict() != raw.to_dict() and not first_look(drawn).graspable
    assert drawn.to_dict() == sample_cubic(np.random.default_rng(6)).to_dict()
    assert sample_cubic(np.random.default_rng(6), ungraspable=False).to_dict() == raw.to_dict()


def test_fast_and_full_envs_have_the_same_spaces() -> None:
    for kwargs in ({}, {"state": "crop", "action": "residual"}):
        full, fast = PushGraspEnv(**kwargs), PushGraspEnv(sim="fast", **kwargs)
        assert full.observation_space == fast.observation_space
        assert full.action_space == fast.action_space
    with pytest.raises(ConfigError, match="sim: expected one of"):
        PushGraspEnv(sim="gpu")


def test_fast_env_is_deterministic() -> None:
    def episode() -> list:
        env = PushGraspEnv(sim="fast", jaw_check=True, grasp_threshold=0.1)
        obs, _ = env.reset(seed=3)
        out, done, rng = [obs], False, np.random.default_rng(0)
        while not done:
            obs, reward, terminated, truncated, _ = env.step(rng.uniform(-1, 1, 4).astype(np.float32))
            out += [obs, reward]
            done = terminated or truncated
        return out

    a, b = episode(), episode()
    assert len(a) == len(b) and all(np.array_equal(x, y) for x, y in zip(a, b))


@pytest.mark.parametrize("seed", [30, 33])
def test_the_rules_push_ends_the_same_in_both_simulators(seed: int) -> None:
    # the rule's first move on these scenes (a drag out) frees the target in the full simulator
    outcomes = []
    scenario = sample_cubic(np.random.default_rng(seed))
    for sim in ("full", "fast"):
        env = PushGraspEnv(sim=sim, state="crop", action="residual", jaw_check=True, grasp_threshold=0.1)
        env.reset(seed=0, options={"scenario": scenario})
        _, reward, terminated, truncated, info = env.step(np.zeros(4, np.float32))
        outcomes.append((reward, terminated, truncated, info["success"]))
    assert outcomes[0] == outcomes[1] == (1.0, True, False, True)


def test_free_gripper_push_moves_a_cube_as_the_arm_does() -> None:
    ends = []
    for robot, skills in (("arm", Primitives), ("gripper", FreeGripperPrimitives)):
        cell = WorkCell(single_object(xy=(0.45, 0.0)), robot=robot, timestep=None if robot == "arm" else 0.004)
        cell.run_for(0.3)
        result = skills(cell).push([0.38, 0.0, 0.025], 0.0, 0.1)
        assert result.ok, result
        ends.append(cell.object_pos(0))
    assert np.linalg.norm(ends[0] - ends[1]) < 0.005


def test_free_gripper_grasps_lifts_and_shakes_a_cube_and_reports_a_blocked_descent() -> None:
    cell = WorkCell(single_object(xy=(0.45, 0.0)), robot="gripper", timestep=0.004)
    cell.run_for(0.3)
    skills = FreeGripperPrimitives(cell)
    assert skills.grasp(0.45, 0.0, 0.0, 0.1).ok
    assert cell.held_object() == 0 and cell.object_pos(0)[2] > 0.15
    cell = WorkCell(single_object(xy=(0.45, 0.0)), robot="gripper", timestep=0.004)
    cell.run_for(0.3)
    blocked = FreeGripperPrimitives(cell).push([0.45, 0.0, 0.025], 0.0, 0.1)  # starts on the cube
    assert blocked.reason is Failure.BLOCKED
    with pytest.raises(ConfigError, match="cannot throw"):
        FreeGripperPrimitives(cell).throw(0.0, 1.0, 0.5, 0.2)
    with pytest.raises(ConfigError, match="robot='gripper'"):
        FreeGripperPrimitives(WorkCell(single_object()))


def test_free_gripper_strokes_at_their_time_step_and_grasps_at_the_fast_one() -> None:
    cell = WorkCell(single_object(xy=(0.45, 0.0)), robot="gripper", timestep=FAST_TIMESTEP)
    cell.run_for(0.3)
    stepped_at, step = [], cell.step
    cell.step = lambda n=1: (stepped_at.append(cell.dt), step(n))[1]
    skills = FreeGripperPrimitives(cell)
    assert skills.push([0.38, 0.0, 0.025], 0.0, 0.05).ok
    assert set(stepped_at) == {STROKE_TIMESTEP} and cell.dt == cell.model.opt.timestep == FAST_TIMESTEP
    stepped_at.clear()
    assert skills.grasp(*cell.object_pos(0)[:2], 0.0, 0.1).ok
    assert set(stepped_at) == {FAST_TIMESTEP}
    with pytest.raises(RuntimeError), cell.timestep(0.001):  # the cell's own step again, whatever the block raises
        raise RuntimeError
    assert cell.dt == cell.model.opt.timestep == FAST_TIMESTEP


def test_a_carried_lift_keeps_the_held_cube_where_the_jaws_hold_it() -> None:
    cell = WorkCell(single_object(xy=(0.45, 0.0)), robot="gripper", timestep=0.004)
    cell.run_for(0.3)
    skills = FreeGripperPrimitives(cell)
    assert skills.grasp(0.45, 0.0, 0.0, 0.1).ok
    tcp, _ = cell.tcp_pose()
    offset = cell.object_pos(0) - tcp
    cell.place_gripper(tcp + [0.05, -0.02, 0.1], 0.3, carry=True)
    moved, _ = cell.tcp_pose()
    assert np.allclose(moved, tcp + [0.05, -0.02, 0.1], atol=1e-6) and cell.held_object() == 0
    turn = np.array([[math.cos(0.3), -math.sin(0.3), 0], [math.sin(0.3), math.cos(0.3), 0], [0, 0, 1]])
    assert np.allclose(cell.object_pos(0) - moved, turn @ offset, atol=1e-6)
    cell.place_gripper(moved + [0.0, 0.0, 0.05], 0.3)  # not carrying: the cube stays
    assert np.allclose(cell.object_pos(0) - moved, turn @ offset, atol=1e-6)


def test_the_fast_env_corrects_the_cloud_only_for_a_camera_that_needs_it() -> None:
    scenario = sample_cubic(np.random.default_rng(2))
    env = PushGraspEnv(sim="fast")
    env.reset(seed=0, options={"scenario": scenario})
    assert not env.builder.level and not env.builder.register  # the calibrated camera: nothing to find
    corrected = HeightmapBuilder(env.builder.k)
    frame = env.camera.render(env.cell.data, corrected.pixels(env.camera.world_from_camera(env.cell.data)))
    assert np.array_equal(corrected.build(frame).height, env.view.heightmap.height)
    for perturbation, corrects in (("camera_pose", True), ("depth_noise", True), ("friction", False)):
        env = PushGraspEnv(sim="fast", perturbations=perturbation)
        env.reset(seed=0, options={"scenario": scenario})
        assert env.builder.level == env.builder.register == corrects
    full = PushGraspEnv(sim="full")
    full.reset(seed=0, options={"scenario": scenario})
    assert full.builder.level and full.builder.register  # the evaluated robot never assumes its calibration


def test_scene_cached_and_roi_frames_equal_the_full_ray_cast() -> None:
    cell = WorkCell(sample_cubic(np.random.default_rng(4), ungraspable=False), robot="gripper", timestep=0.004)
    cell.run_for(0.3)
    skills = FreeGripperPrimitives(cell)
    full = RayCastCamera(cell.model, geom_groups=(0, 2))
    cached = SceneCachedCamera(cell.model, geom_groups=(0, 2))
    builder = HeightmapBuilder(full.intrinsics)
    pixels = builder.pixels(full.world_from_camera(cell.data))
    for angle in (0.0, 2.0):
        x, y, _ = cell.object_pos(0)
        skills.push([x - 0.08 * math.cos(angle), y - 0.08 * math.sin(angle), 0.025], angle, 0.1)
        cell.settle()
        whole, roi, fast = full.render(cell.data), full.render(cell.data, pixels), cached.render(cell.data, pixels)
        assert np.array_equal(roi.depth, fast.depth) and np.array_equal(roi.rgb, fast.rgb)
        assert np.array_equal(builder.build(whole).height, builder.build(roi).height)


def test_envs_set_one_compute_thread() -> None:
    torch.set_num_threads(2)
    PushGraspEnv(sim="fast")
    assert torch.get_num_threads() == 1
    assert all(pool["num_threads"] == 1 for pool in threadpool_info())


@pytest.mark.parametrize("seed", [4, 5, 11])
def test_the_gripper_only_cell_looks_as_the_arms_cell_does(seed: int) -> None:
    # the samplers check the first look in the cheaper cell: it must rate the target the same
    scenario = draw_cubic(np.random.default_rng(seed), None, None)
    assert first_look(scenario) == first_look(scenario, robot="gripper")


def test_play_push_is_the_step_of_the_action_that_asks_for_it() -> None:
    # the benchmark plays the rule's push in both simulators through play_push: the same step as the action's
    scenario = sample_cubic(np.random.default_rng(5))
    action = np.array([0.1, -0.2, 0.3, 0.0], np.float32)
    env = PushGraspEnv(sim="fast", jaw_check=True, grasp_threshold=0.1)
    env.reset(seed=0, options={"scenario": scenario})
    stepped = env.step(action)
    push = env.executed
    env.reset(seed=0, options={"scenario": scenario})
    played = env.play_push(push)
    assert np.array_equal(stepped[0], played[0]) and stepped[1:4] == played[1:4]
    assert env.executed == push


def test_play_push_names_what_it_expects() -> None:
    env = PushGraspEnv(sim="fast")
    with pytest.raises(ConfigError, match="reset"):
        env.play_push(Push(np.zeros(3), 0.0, 0.1))
    env.reset(seed=0)
    with pytest.raises(ConfigError, match="play_push: expected a pushing.push.Push"):
        env.play_push(np.zeros(4))
