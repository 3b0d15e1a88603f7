"""PushGrasp-v0's one configuration object (envs/config.py)."""

from __future__ import annotations

import pytest

from pushgraspthrow.envs.config import PRESETS, PushGraspConfig, preset
from pushgraspthrow.errors import ConfigError
from pushgraspthrow.grasping.first_look import CLEAR_GRASP_THRESHOLD, PAPER_GRASP_THRESHOLD


def test_presets_are_the_papers_rule_and_the_evaluations() -> None:
    paper, evaluated = preset("paper"), preset("evaluated")
    assert paper == PushGraspConfig() and (paper.state, paper.action) == ("paper", "paper")
    assert (paper.jaw_check, paper.grasp_threshold) == (False, PAPER_GRASP_THRESHOLD)
    assert evaluated == paper.replace(jaw_check=True, grasp_threshold=CLEAR_GRASP_THRESHOLD)
    with pytest.raises(ConfigError, match="preset"):
        preset("fast")
    assert set(PRESETS) == {"paper", "evaluated"}


def test_a_config_round_trips_through_a_dict_and_is_frozen() -> None:
    config = preset("evaluated").replace(state="crop", beta="network", max_pushes=3)
    assert PushGraspConfig.from_dict(config.to_dict()) == config
    with pytest.raises(AttributeError):
        config.state = "paper"  # type: ignore[misc]


@pytest.mark.parametrize(
    ("change", "match"),
    [
        ({"state": "rgb"}, "state"),
        ({"action": "joint"}, "action"),
        ({"scenes": "shelf"}, "scenes"),
        ({"sim": "gazebo"}, "sim"),
        ({"beta": "mean"}, "beta"),
        ({"jaw_check": "yes"}, "jaw_check"),
        ({"max_pushes": 0}, "max_pushes"),
        ({"max_pushes": True}, "max_pushes"),
        ({"grasp_threshold": 1.0}, "grasp_threshold"),
        ({"grasp_threshold": float("nan")}, "grasp_threshold"),
        ({"grasp_core": 0.0}, "grasp_core"),
        ({"action_penalty": -0.1}, "action_penalty"),
        ({"jaw_check": True, "grasp_error_m": float("nan")}, "grasp_error_m"),
        ({"jaw_check": True, "grasp_error_deg": -1.0}, "grasp_error_deg"),
        ({"grasp_error_m": 0.003}, "needs jaw_check"),
        ({"thresold": 0.5}, "unknown setting"),
    ],
)
def test_bad_settings_are_one_line_errors(change: dict, match: str) -> None:
    with pytest.raises(ConfigError, match=match):
        PushGraspConfig().replace(**change)


def test_the_env_takes_a_config_a_preset_or_settings() -> None:
    from pushgraspthrow.envs.push_grasp import PushGraspEnv

    def net(*args):  # never called: no reset
        raise AssertionError

    assert PushGraspEnv(grasp_net=net).config == preset("paper")
    assert PushGraspEnv("evaluated", grasp_net=net).config == preset("evaluated")
    env = PushGraspEnv(preset("evaluated"), state="crop", grasp_net=net)
    assert env.config == preset("evaluated").replace(state="crop") and env.observation_space.shape == (523,)
    with pytest.raises(ConfigError, match="unknown setting"):
        PushGraspEnv(grasp_treshold=0.5, grasp_net=net)


def test_every_jaw_checked_policy_is_evaluated_with_a_grasp_that_withstands_the_arms_error() -> None:
    """The evaluation's configuration of each push policy picks its grasp for the arm's pose error (the
    robustness suite's control error); a configuration without the jaw check, or naming its own arm
    error, is left as it is."""
    from pushgraspthrow.envs.config import preset
    from pushgraspthrow.eval.push import policy_env_config, with_robust_grasp
    from pushgraspthrow.perturb.episode import CONTROL_DEG, CONTROL_M
    from pushgraspthrow.sim.primitives import ARM_ERROR_DEG, ARM_ERROR_M

    assert (ARM_ERROR_M, ARM_ERROR_DEG) == (CONTROL_M, CONTROL_DEG)
    for algo in ("heuristic", "random", "sac", "ddpg", "qmap"):
        config = policy_env_config(algo)
        assert config.jaw_check and (config.grasp_error_m, config.grasp_error_deg) == (ARM_ERROR_M, ARM_ERROR_DEG)
    assert with_robust_grasp(preset("paper")) == preset("paper")
    own = preset("evaluated").replace(grasp_error_m=0.005)
    assert with_robust_grasp(own) == own
