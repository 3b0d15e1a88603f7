"""PushGrasp-v0's settings as one frozen, validated object, with named presets.

A :class:`PushGraspConfig` is what defines the MDP an env instance is (state, action, scenes,
grasp decision, reward's beta, simulator); the env's other arguments (fixed scenarios, a sampler,
a grasp network, motion settings, render mode) say how it runs, not what it is. Training writes the
resolved config whole into a run's ``meta.json`` (``env_config``) and a shipped policy's JSON, and
evaluation reads it back whole (``eval.push.policy_env_config``).

Presets: ``paper`` (the env's defaults: the paper's state, action, reward and its 0.7 grasp
threshold on the network's quality) and ``evaluated`` (the same with the grasp decision of every
``pgt eval``: clear, jaw-checked grasps above ``CLEAR_GRASP_THRESHOLD``, calibrated in RESULTS.md).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any

from pushgraspthrow.errors import ConfigError
from pushgraspthrow.grasping.first_look import CLEAR_GRASP_THRESHOLD, PAPER_GRASP_THRESHOLD
from pushgraspthrow.grasping.maps import CORE_FRACTION
from pushgraspthrow.scenes import SCENE_KINDS

STATES = ("paper", "crop", "candidates")
ACTIONS = ("paper", "target", "residual", "candidates")
#: What the reward's and the state's target quality (beta) is: "grasp", the quality the grasp
#: decision uses (jaw-checked with ``jaw_check``); "network", the network's best target quality,
#: as the paper's beta (the same without the jaw check).
BETAS = ("grasp", "network")
SIMS = ("full", "fast")
#: The largest arm error (std per axis [m], about the vertical [deg]) a robust grasp is picked for.
MAX_GRASP_ERROR_M, MAX_GRASP_ERROR_DEG = 0.02, 15.0


@dataclass(frozen=True)
class PushGraspConfig:
    """The settings of one PushGrasp-v0 MDP (the env's docstring, "Arguments", says what each does)."""

    state: str = "paper"
    action: str = "paper"
    scenes: str = "cubic"
    max_pushes: int = 5
    grasp_threshold: float = PAPER_GRASP_THRESHOLD
    jaw_check: bool = False
    beta: str = "grasp"
    grasp_core: float = CORE_FRACTION
    action_penalty: float = 0.0
    sim: str = "full"
    time_in_state: bool = False
    heightmap_in_state: bool = False
    drags: bool = False
    grasp_error_m: float = 0.0
    grasp_error_deg: float = 0.0

    def __post_init__(self) -> None:
        for name, allowed in (
            ("state", STATES),
            ("action", ACTIONS),
            ("scenes", SCENE_KINDS),
            ("beta", BETAS),
            ("sim", SIMS),
        ):
            if getattr(self, name) not in allowed:
                raise ConfigError(f"{name}: expected one of {allowed}, got {getattr(self, name)!r}")
        for name in ("jaw_check", "time_in_state", "heightmap_in_state", "drags"):
            if not isinstance(getattr(self, name), bool):
                raise ConfigError(f"{name}: expected true or false, got {getattr(self, name)!r}")
        if self.state == "candidates" and (self.time_in_state or self.heightmap_in_state):
            raise ConfigError(
                "state 'candidates' shows the push budget and the heights itself: "
                "time_in_state and heightmap_in_state must be false"
            )
        if self.drags and self.action != "candidates":
            raise ConfigError(f"drags: only with action 'candidates' (the candidate set), got action={self.action!r}")
        if (self.state == "candidates") != (self.action == "candidates"):
            raise ConfigError(
                f"state and action 'candidates' go together (the image the candidates are placed on), "
                f"got state={self.state!r}, action={self.action!r}"
            )
        if not isinstance(self.max_pushes, int) or isinstance(self.max_pushes, bool) or self.max_pushes < 1:
            raise ConfigError(f"max_pushes: expected a positive integer, got {self.max_pushes!r}")
        checks = (
            ("grasp_threshold", lambda v: 0.0 < v < 1.0, "a number in (0, 1)"),
            ("grasp_core", lambda v: 0.0 < v <= 1.0, "a fraction in (0, 1]"),
            ("action_penalty", lambda v: 0.0 <= v <= 1.0, "a number in [0, 1]"),
            ("grasp_error_m", lambda v: 0.0 <= v <= MAX_GRASP_ERROR_M, f"a std in [0, {MAX_GRASP_ERROR_M}] m"),
            (
                "grasp_error_deg",
                lambda v: 0.0 <= v <= MAX_GRASP_ERROR_DEG,
                f"a std in [0, {MAX_GRASP_ERROR_DEG:g}] deg",
            ),
        )
        for name, ok, expected in checks:
            value = getattr(self, name)
            if not isinstance(value, (int, float)) or isinstance(value, bool) or not ok(value):
                raise ConfigError(f"{name}: expected {expected}, got {value!r}")
        if (self.grasp_error_m or self.grasp_error_deg) and not self.jaw_check:
            raise ConfigError(
                "grasp_error_m / grasp_error_deg: a grasp robust to the arm's error needs jaw_check: true"
            )

    @classmethod
    def from_dict(cls, data: Any, source: str = "env config") -> PushGraspConfig:
        """Build from a mapping of settings; an unknown or bad setting is a one-line ConfigError."""
        if not isinstance(data, dict):
            raise ConfigError(f"{source}: expected a mapping of settings, got {type(data).__name__}")
        known = [f.name for f in dataclasses.fields(cls)]
        unknown = sorted(set(data) - set(known))
        if unknown:
            raise ConfigError(f"{source}: unknown setting(s) {unknown}; valid settings are {known}")
        return cls(**data)

    def to_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)

    def replace(self, **changes: Any) -> PushGraspConfig:
        """A copy with some settings changed (validated as :meth:`from_dict`)."""
        return PushGraspConfig.from_dict({**self.to_dict(), **changes})


PRESETS = {
    "paper": PushGraspConfig(),
    "evaluated": PushGraspConfig(jaw_check=True, grasp_threshold=CLEAR_GRASP_THRESHOLD),
}


def preset(name: str) -> PushGraspConfig:
    """The named preset (``PRESETS``)."""
    if name not in PRESETS:
        raise ConfigError(f"env config preset: expected one of {sorted(PRESETS)}, got {name!r}")
    return PRESETS[name]
