"""pushgraspthrow: push, grasp and throw objects with a UR5e in MuJoCo (Kasaei & Kasaei, ICRA 2024)."""

import os

# Prefer headless EGL for optional colour rendering; the ray-cast camera needs no OpenGL at all.
os.environ.setdefault("MUJOCO_GL", "egl")

from pushgraspthrow.errors import ActionError, ConfigError, PgtError, ScenarioError, SimulationError

__version__ = "0.1.0"

__all__ = ["ActionError", "ConfigError", "PgtError", "ScenarioError", "SimulationError", "__version__"]
