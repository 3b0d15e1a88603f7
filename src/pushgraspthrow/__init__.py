"""pushgraspthrow: push, grasp and throw objects with a UR5e in MuJoCo (Kasaei & Kasaei, ICRA 2024)."""

import os
import sys

# On Linux, prefer headless EGL for the optional OpenGL video renderer (must be set before mujoco
# is imported); elsewhere keep MuJoCo's default. The ray-cast camera needs no OpenGL at all.
if sys.platform.startswith("linux"):
    os.environ.setdefault("MUJOCO_GL", "egl")

from pushgraspthrow.errors import ActionError, ConfigError, PgtError, ScenarioError, SimulationError

__version__ = "0.1.0"

from gymnasium.envs.registration import register

# The time limits are the envs' own (one throw; 5 pushes, each step one push, the default max_pushes),
# declared so that outside trainers see them: with another max_pushes pass max_episode_steps too.
register(id="pushgraspthrow/Throw-v0", entry_point="pushgraspthrow.envs.throw:ThrowEnv", max_episode_steps=1)
register(
    id="pushgraspthrow/PushGrasp-v0", entry_point="pushgraspthrow.envs.push_grasp:PushGraspEnv", max_episode_steps=5
)
register(
    id="pushgraspthrow/PushGraspThrow-v0",
    entry_point="pushgraspthrow.envs.push_grasp_throw:PushGraspThrowEnv",
    max_episode_steps=5,
)

__all__ = ["ActionError", "ConfigError", "PgtError", "ScenarioError", "SimulationError", "__version__"]
