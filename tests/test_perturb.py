"""Perturbations change what they claim and nothing else, and stay deterministic under a seed."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pushgraspthrow.errors import ConfigError
from pushgraspthrow.perception.camera import CameraIntrinsics, RGBDFrame
from pushgraspthrow.perturb import DEFAULT_LEVELS, EpisodePerturbation, Perturbations
from pushgraspthrow.perturb.camera import StructuredLightNoise, pose_error
from pushgraspthrow.pushing.push import Push


def _plane(z: float = 0.75, size: int = 120, rgb: int = 200) -> RGBDFrame:
    k = CameraIntrinsics.from_fovy(size, size, 45.0)
    return RGBDFrame(np.full((size, size, 3), rgb, np.uint8), np.full((size, size), z, np.float32), k, np.eye(4))


def test_parse_names_levels_and_refuses_what_is_not_one() -> None:
    p = Perturbations.parse("depth_noise, friction=3")
    assert (
        p.depth_noise == DEFAULT_LEVELS["depth_noise"] and p.friction == 3.0 and p.active == ["depth_noise", "friction"]
    )
    assert Perturbations().active == [] and Perturbations.one("control").active == ["control"]
    for bad, match in (("lidar", "unknown perturbation"), ("mass=heavy", "expected a number"), ("mass=9", "mass")):
        with pytest.raises(ConfigError, match=match):
            Perturbations.parse(bad)


def test_depth_noise_has_the_models_statistics() -> None:
    noise, z = StructuredLightNoise(1.0), 0.75
    frame = _plane(z)
    noisy = noise.apply(frame, np.random.default_rng(0)).depth
    step = z**2 / (noise.subpixel * noise.focal_baseline)
    assert np.abs(noisy.std() - math.hypot(float(noise.sigma(np.array(z))), step / math.sqrt(12))) < 0.0004
    assert abs(float(noisy.mean()) - z) < 0.0003 and (noisy > 0).all()  # a flat lit plane: no bias drawn, no edge
    levels = np.unique(np.round(noisy, 5))
    assert len(levels) < 15  # quantised into disparity steps
    assert noise.apply(frame, np.random.default_rng(0), bias=0.003).depth.mean() - noisy.mean() == pytest.approx(
        0.003, abs=4e-4
    )
    assert np.array_equal(StructuredLightNoise(0.0).apply(frame, np.random.default_rng(0)).depth, frame.depth)
    assert all(abs(noise.draw_bias(np.random.default_rng(s))) <= noise.bias for s in range(20))


def test_depth_noise_loses_returns_at_edges_and_on_dark_surfaces_only() -> None:
    frame = _plane()
    frame.depth[:, 60:] = 0.70  # a 5 cm step: an edge down the middle
    frame.rgb[:30] = 10  # a dark band
    noisy = StructuredLightNoise(1.0).apply(frame, np.random.default_rng(1)).depth
    lost = noisy == 0
    assert lost[:, 58:62].mean() > 0.2 and lost[30:, :55].sum() == 0 and lost[30:, 65:].sum() == 0
    assert 0.15 < lost[:30, :55].mean() < 0.45  # dark: about dark_dropout of it


def test_a_calibration_error_is_rigid_and_within_its_bounds() -> None:
    for seed in range(10):
        error = pose_error(np.random.default_rng(seed), 0.01, 1.0)
        rot = error[:3, :3]
        assert np.allclose(rot @ rot.T, np.eye(3)) and np.abs(error[:3, 3]).max() <= 0.01
        assert math.degrees(math.acos(min(1.0, (np.trace(rot) - 1) / 2))) <= math.sqrt(3) * 1.0 + 1e-9


def test_each_episode_perturbation_changes_only_its_own_part() -> None:
    from pushgraspthrow.grasping.maps import Grasp
    from pushgraspthrow.scenes import sample_cubic

    scenario = sample_cubic(np.random.default_rng(0))
    push = Push(np.array([0.45, 0.0, 0.025]), 0.5, 0.1)
    grasp = Grasp(0.45, 0.0, 0.3, 0.08, 0.9)
    k = CameraIntrinsics.from_fovy(320, 240, 45.0)
    for name in DEFAULT_LEVELS:
        p = EpisodePerturbation.draw(Perturbations.one(name), np.random.default_rng(3))
        moved = p.scenario(scenario)
        changed = {
            "friction": [o.friction for o in moved.objects] != [o.friction for o in scenario.objects],
            "mass": [o.mass for o in moved.objects] != [o.mass for o in scenario.objects],
            "camera_pose": not np.array_equal(p.believed_pose(np.eye(4)), np.eye(4)),
            "intrinsics": p.believed_intrinsics(k) != k,
            "depth_noise": p.depth_bias != 0.0,
            "table_friction": p.table_friction_scale != 1.0,
            "control": not np.array_equal(p.push(push).start, push.start) and p.grasp(grasp) != grasp,
            "latency": p.release_latency is not None,
            "unseen_objects": [(o.shape, o.rgba) for o in moved.objects]
            != [(o.shape, o.rgba) for o in scenario.objects],
        }
        assert [n for n, c in changed.items() if c] == [name], name
        made = p.push(push)
        assert made.length == push.length and made.start[2] == push.start[2] and made.drag == push.drag
        # where things are stays (an unseen neighbour stands on the table at its own height)
        assert [o.pos[:2] for o in moved.objects] == [o.pos[:2] for o in scenario.objects]


def test_scales_stay_within_their_levels() -> None:
    for seed in range(20):
        p = EpisodePerturbation.draw(Perturbations(friction=2.0, mass=2.0), np.random.default_rng(seed))
        assert 0.5 <= p.friction_scale <= 2.0 and 0.5 <= p.mass_scale <= 2.0


def test_a_perturbed_episode_is_deterministic_and_a_nominal_one_untouched() -> None:
    from pushgraspthrow.envs.push_grasp import PushGraspEnv

    nominal = PushGraspEnv(jaw_check=True, grasp_threshold=0.1, sim="fast")
    untouched = PushGraspEnv(jaw_check=True, grasp_threshold=0.1, sim="fast", perturbations=Perturbations())
    every = Perturbations.parse(",".join(DEFAULT_LEVELS))
    perturbed = [PushGraspEnv(jaw_check=True, grasp_threshold=0.1, sim="fast", perturbations=every) for _ in range(2)]
    action = np.array([0.0, 0.1, 0.5, 0.0], np.float32)
    obs = [env.reset(seed=11)[0] for env in (nominal, untouched, *perturbed)]
    assert np.array_equal(obs[0], obs[1]) and untouched.perturbation is None
    assert np.array_equal(obs[2], obs[3]) and not np.array_equal(obs[0], obs[2])
    steps = [env.step(action)[0] for env in perturbed]
    assert np.array_equal(steps[0], steps[1])
    assert not np.array_equal(perturbed[0].reset(seed=12)[0], obs[2])
    with pytest.raises(ConfigError, match="perturbations"):
        PushGraspEnv(perturbations=["depth_noise"])
    with pytest.raises(ConfigError, match="unknown perturbation 'sunlight'"):
        PushGraspEnv(perturbations="sunlight")


def test_throws_take_the_cubes_mass_and_friction_and_a_longer_latency() -> None:
    import gymnasium as gym

    nominal = gym.make("pushgraspthrow/Throw-v0").unwrapped
    env = gym.make(
        "pushgraspthrow/Throw-v0", perturbations=Perturbations.parse("mass=3,friction=3,latency=2")
    ).unwrapped
    cube = env.cell.object_bodies[0]
    base_mass = float(env.cell.model.body_mass[cube])
    obs_nominal, info_nominal = nominal.reset(seed=4)
    obs, info = env.reset(seed=4)
    np.testing.assert_array_equal(obs, obs_nominal)  # the same basket, the same observation
    p = env.perturbation
    assert env.cell.model.body_mass[cube] == pytest.approx(base_mass * p.mass_scale) and p.mass_scale != 1.0
    assert info["latency"] == p.release_latency and 0.0 <= p.release_latency <= 0.15
    env.reset(seed=5)
    assert env.cell.model.body_mass[cube] == pytest.approx(base_mass * env.perturbation.mass_scale)  # not compounded
    latencies = [env.reset(seed=s)[1]["latency"] for s in range(40)]
    assert max(latencies) > 0.05  # beyond the trained range


def test_a_heavier_held_cube_flies_as_a_model_built_with_that_mass() -> None:
    """A mass changed in place must recompute the model's constants: stale ones once threw a 1.2x cube 11 m."""
    import gymnasium as gym

    env = gym.make("pushgraspthrow/Throw-v0", perturbations=Perturbations.parse("mass=2")).unwrapped
    cube = env.cell.object_bodies[0]
    weight0 = float(env.cell.model.body_invweight0[cube, 0])
    action = np.zeros(4, np.float32)
    for seed in range(3):
        env.reset(seed=seed)
        scale = env.perturbation.mass_scale
        assert scale != 1.0
        assert env.cell.model.body_invweight0[cube, 0] != pytest.approx(weight0)  # recomputed for the new mass
        _, _, _, _, info = env.step(action)  # runs to its end (an unstable step raises SimulationError)
        assert math.dist(info["rest_pos"][:2], info["basket"].pos) < 1.0, (seed, scale, info["rest_pos"])


def test_unseen_neighbours_keep_their_place_and_leave_the_target_alone() -> None:
    from pushgraspthrow.perturb.episode import unseen_neighbours
    from pushgraspthrow.scenes import sample_cubic
    from pushgraspthrow.sim.scenario import TARGET_RGBA

    scenario = sample_cubic(np.random.default_rng(0))
    moved = unseen_neighbours(scenario, 1.0, np.random.default_rng(1))
    assert moved.objects[0] == scenario.objects[0] and moved.objects[0].rgba == TARGET_RGBA
    for before, after in zip(scenario.objects[1:], moved.objects[1:]):
        assert (
            after.pos[:2] == before.pos[:2]
            and after.rgba != before.rgba
            and after.shape != "box"
            or after.size != before.size
        )
        assert after.pos[2] == after.half_height  # standing on the table
        footprint = after.size[0] if after.shape != "box" else max(after.size[:2])
        assert footprint <= 0.025  # within the cube it replaces: it touches nothing new
    assert unseen_neighbours(scenario, 1.0, np.random.default_rng(1)) == moved
    assert unseen_neighbours(scenario, 0.0, np.random.default_rng(1)) == scenario


def test_an_env_with_unseen_neighbours_runs_and_still_finds_its_target() -> None:
    from pushgraspthrow.envs.push_grasp import PushGraspEnv

    env = PushGraspEnv(jaw_check=True, grasp_threshold=0.1, perturbations=Perturbations(unseen_objects=1.0))
    env.reset(seed=4)
    shapes = {o.shape for o in env.cell.scenario.objects[1:]}
    assert shapes - {"box"} and env.view.target.visible


def test_domain_randomisation_is_the_perturbation_text_drawn_anew_each_episode() -> None:
    import gymnasium as gym

    from pushgraspthrow.perturb import active_levels
    from pushgraspthrow.rl.config import TrainConfig

    assert active_levels("latency") == Perturbations(latency=DEFAULT_LEVELS["latency"])
    assert active_levels("") is None  # nothing named: the nominal cell
    with pytest.raises(ConfigError, match="expected a Perturbations or its text"):
        active_levels(3)
    from importlib import resources

    config = TrainConfig.load(resources.files("pushgraspthrow").joinpath("rl", "configs", "throw_ddpg-latency.yaml"))
    env = gym.make("pushgraspthrow/Throw-v0", **config.env_kwargs).unwrapped
    env.reset(seed=0)
    latencies = [env.reset()[1]["latency"] for _ in range(40)]  # unseeded resets, as in training
    assert max(latencies) > 0.06 and len(set(latencies)) == 40  # beyond the nominal 0-50 ms, each its own
    nominal = gym.make("pushgraspthrow/Throw-v0").unwrapped
    nominal.reset(seed=0)
    assert max(nominal.reset()[1]["latency"] for _ in range(40)) <= 0.05
