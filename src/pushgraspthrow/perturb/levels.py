"""The perturbations' names, levels and defaults (the package docstring has the table)."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

from pushgraspthrow.errors import ConfigError

#: Each perturbation's default level (the module docstring says what a level means and why).
DEFAULT_LEVELS = {
    "depth_noise": 1.0,
    "camera_pose": 1.0,
    "intrinsics": 1.0,
    "friction": 2.0,
    "mass": 2.0,
    "table_friction": 1.5,
    "control": 1.0,
    "latency": 1.0,
    "unseen_objects": 0.5,
}
#: Levels above these are refused: past them the perturbation is no longer a real cell's.
MAX_LEVELS = {
    "depth_noise": 5,
    "camera_pose": 5,
    "intrinsics": 5,
    "friction": 4,
    "mass": 4,
    "table_friction": 4,
    "control": 5,
    "latency": 5,
    "unseen_objects": 1,
}
#: What Throw-v0 perturbs: the held object and the release (it has no camera, push or table contact).
THROW_PERTURBATIONS = ("friction", "mass", "latency")
#: Scale perturbations are off at level 1 (x1), the others at 0.
SCALES = ("friction", "mass", "table_friction")


@dataclass(frozen=True)
class Perturbations:
    """The level of each perturbation (all off by default: the nominal cell)."""

    depth_noise: float = 0.0
    camera_pose: float = 0.0
    intrinsics: float = 0.0
    friction: float = 1.0
    mass: float = 1.0
    table_friction: float = 1.0
    control: float = 0.0
    latency: float = 0.0
    unseen_objects: float = 0.0

    def __post_init__(self) -> None:
        for name, value in self.levels().items():
            low = 1.0 if name in SCALES else 0.0
            if not isinstance(value, (int, float)) or isinstance(value, bool) or not low <= value <= MAX_LEVELS[name]:
                raise ConfigError(
                    f"perturbation {name}: expected a level in [{low:g}, {MAX_LEVELS[name]}], got {value!r}"
                )

    def levels(self) -> dict[str, float]:
        return dataclasses.asdict(self)

    @property
    def active(self) -> list[str]:
        """The perturbations that are on."""
        return [n for n, v in self.levels().items() if v != (1.0 if n in SCALES else 0.0)]

    @property
    def camera(self) -> bool:
        """Whether the camera sees other than a calibrated, noiseless one would (pose, intrinsics, depth)."""
        return bool(self.camera_pose or self.intrinsics or self.depth_noise)

    @classmethod
    def parse(cls, text: str) -> Perturbations:
        """``"depth_noise,friction=3"``: each named perturbation at the given or its default level."""
        levels: dict[str, float] = {}
        for item in filter(None, (part.strip() for part in text.split(","))):
            name, _, value = item.partition("=")
            if name not in DEFAULT_LEVELS:
                raise ConfigError(
                    f"perturbations: unknown perturbation {name!r}; expected one of {sorted(DEFAULT_LEVELS)}"
                )
            try:
                levels[name] = float(value) if value else DEFAULT_LEVELS[name]
            except ValueError:
                raise ConfigError(f"perturbations: {name}: expected a number after '=', got {value!r}") from None
        return cls(**levels)

    @classmethod
    def one(cls, name: str) -> Perturbations:
        """Only ``name``, at its default level."""
        return cls.parse(name)
