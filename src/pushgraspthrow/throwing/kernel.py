"""The throwing kernel: a taught shoulder swing (j_i -> j_f in tau seconds, release at t_r).

Kernel file format (JSON, version 1)::

    {
      "format": "pushgraspthrow-throw-kernel", "version": 1,
      "j_i": -3.0, "j_f": -1.2,           # shoulder-lift start/end angle [rad]
      "tau": 1.25, "t_r": 0.62,           # swing duration and release time after swing start [s]
      "pose": [0.0, 0.0, 1.5708, 0.0],    # elbow, wrist 1-3 held during the swing [rad]
      "source": "how it was made",        # free text: command, seed, date
      "recording": {"t": [...], "q": [[6 joints], ...], "release_time": 0.9}   # optional raw demo
    }

Residual policies act on (j_i, j_f, tau, t_r); the swing itself is the throw primitive's
minimum-jerk profile, whose peak speed must stay within the 180 deg/s joint limit.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from pushgraspthrow.errors import ActionError, ConfigError
from pushgraspthrow.files import read_json
from pushgraspthrow.sim.cell import JOINT_SPEED_LIMIT
from pushgraspthrow.sim.trajectory import MIN_JERK_PEAK

FORMAT = "pushgraspthrow-throw-kernel"
DEFAULT_KERNEL = "throw_kernel.json"


@dataclass
class ThrowKernel:
    """Throw parameters (the paper's j_i, j_f, tau, t_r) plus the pose of the other joints."""

    j_i: float
    j_f: float
    tau: float
    t_r: float
    pose: tuple[float, float, float, float] = (0.0, 0.0, math.pi / 2, 0.0)
    source: str = ""
    recording: dict[str, Any] | None = field(default=None, repr=False)

    def __post_init__(self) -> None:
        for name in ("j_i", "j_f", "tau", "t_r"):
            if not math.isfinite(getattr(self, name)):
                raise ConfigError(f"kernel {name}: expected a finite number, got {getattr(self, name)}")
        if not 0.1 < self.tau <= 2.0:
            raise ConfigError(f"kernel tau: expected seconds in (0.1, 2], got {self.tau}")
        if not 0.0 <= self.t_r < self.tau:
            raise ConfigError(f"kernel t_r: expected seconds in [0, tau={self.tau}), got {self.t_r}")
        if len(self.pose) != 4 or not all(math.isfinite(p) for p in self.pose):
            raise ConfigError(f"kernel pose: expected 4 finite joint angles, got {list(self.pose)}")

    @property
    def peak_speed(self) -> float:
        """Peak shoulder speed of the swing [rad/s]."""
        return MIN_JERK_PEAK * abs(self.j_f - self.j_i) / self.tau

    @property
    def feasible(self) -> bool:
        """Whether the swing respects the joint speed limit."""
        return self.peak_speed <= JOINT_SPEED_LIMIT + 1e-9

    def params(self) -> np.ndarray:
        """(j_i, j_f, tau, t_r) as an array."""
        return np.array([self.j_i, self.j_f, self.tau, self.t_r])

    def apply_residual(self, action: Any, scale: np.ndarray) -> tuple[float, float, float, float]:
        """Executable (j_i, j_f, tau, t_r) for a residual ``action`` in [-1, 1]^4 times ``scale``.

        Finite values outside [-1, 1] are clipped; NaN/inf raise ActionError. tau is clipped to
        [0.3, 2] s and stretched to the fastest swing within the joint speed limit, t_r to
        [0, tau - 10 ms].
        """
        a = np.asarray(action, dtype=float).reshape(-1)
        if a.shape != (4,):
            raise ActionError(f"throw residual: expected 4 numbers, got shape {np.shape(action)}")
        if not np.isfinite(a).all():
            raise ActionError(f"throw residual: expected finite numbers, got {a.tolist()}")
        j_i, j_f, tau, t_r = self.params() + np.clip(a, -1.0, 1.0) * scale
        tau = float(np.clip(tau, 0.3, 2.0))
        tau = max(tau, MIN_JERK_PEAK * abs(j_f - j_i) / JOINT_SPEED_LIMIT * (1 + 1e-6))
        return float(j_i), float(j_f), tau, float(np.clip(t_r, 0.0, tau - 0.01))

    def residual_for(self, params: Any, scale: np.ndarray) -> np.ndarray:
        """The residual action (clipped to [-1, 1]) that asks for ``params`` = (j_i, j_f, tau, t_r)."""
        return np.clip((np.asarray(params, dtype=float) - self.params()) / scale, -1.0, 1.0).astype(np.float32)

    def to_dict(self) -> dict[str, Any]:
        out: dict[str, Any] = {
            "format": FORMAT,
            "version": 1,
            "j_i": self.j_i,
            "j_f": self.j_f,
            "tau": self.tau,
            "t_r": self.t_r,
            "pose": list(self.pose),
            "source": self.source,
        }
        if self.recording is not None:
            out["recording"] = self.recording
        return out

    def save(self, path: str | Path) -> None:
        """Write the kernel as JSON."""
        Path(path).write_text(json.dumps(self.to_dict(), indent=1) + "\n")

    @classmethod
    def load(cls, path: str | Path | None = None) -> ThrowKernel:
        """Read a kernel file; without a path, the shipped default kernel."""
        where = str(path or resources.files("pushgraspthrow").joinpath("assets", DEFAULT_KERNEL))
        data = read_json(where, "kernel", ConfigError)
        if not isinstance(data, dict) or data.get("format") != FORMAT:
            raise ConfigError(f"{where}: not a throw kernel file (format must be {FORMAT!r})")
        try:
            return cls(
                j_i=float(data["j_i"]),
                j_f=float(data["j_f"]),
                tau=float(data["tau"]),
                t_r=float(data["t_r"]),
                pose=tuple(float(p) for p in data.get("pose", (0.0, 0.0, math.pi / 2, 0.0))),
                source=str(data.get("source", "")),
                recording=data.get("recording"),
            )
        except KeyError as err:
            raise ConfigError(f"{where}: missing field {err.args[0]!r}") from None
        except (TypeError, ValueError) as err:
            raise ConfigError(f"{where}: {err}") from None


def fit_kernel(
    times: np.ndarray,
    q: np.ndarray,
    release_time: float,
    shoulder: int = 1,
    speed_threshold: float = 0.05,
    source: str = "",
) -> ThrowKernel:
    """Fit kernel parameters to a recorded demonstration.

    Args:
        times: (n,) sample times [s].
        q: (n, 6) arm joint angles [rad].
        release_time: when the demonstrator pressed "release" [s, same clock as ``times``].
        shoulder: index of the swinging joint.
        speed_threshold: the swing is where the shoulder moves faster than this [rad/s].

    j_i / j_f are the shoulder angles where its speed first/last exceeds the threshold; tau and
    the swing's start are those of the minimum-jerk profile with the demonstrated peak speed at
    the demonstrated time; the other joints' median angles become the held pose. A demonstration
    faster than the joint limit gets its duration stretched to the fastest feasible one.
    """
    times, q = np.asarray(times, float), np.asarray(q, float)
    if len(times) < 10 or q.shape != (len(times), 6):
        raise ConfigError(f"recording: expected >= 10 samples of 6 joints, got {q.shape}")
    speed = np.abs(np.gradient(q[:, shoulder], times))
    moving = np.flatnonzero(speed > speed_threshold)
    if len(moving) < 2:
        raise ConfigError("recording: the shoulder never moved; nothing to fit")
    start, end = moving[0], moving[-1]
    j_i, j_f = float(q[start, shoulder]), float(q[end, shoulder])
    # A minimum-jerk swing peaks at 1.875 x its mean speed, halfway through: the duration and
    # start that reproduce the demonstrated peak speed and its timing (robust to slow tails).
    peak = int(np.argmax(speed))
    tau = max(MIN_JERK_PEAK * abs(j_f - j_i) / float(speed[peak]), MIN_JERK_PEAK * abs(j_f - j_i) / JOINT_SPEED_LIMIT)
    t_r = float(release_time - (times[peak] - tau / 2))
    if not 0.0 <= t_r < tau:
        raise ConfigError(f"recording: release at {t_r:.3f} s is outside the swing (0 .. {tau:.3f} s)")
    others = [i for i in range(6) if i not in (0, shoulder)]
    pose = tuple(float(np.median(q[start : end + 1, i])) for i in others)
    rec = {"t": np.round(times, 4).tolist(), "q": np.round(q, 5).tolist(), "release_time": round(release_time, 4)}
    return ThrowKernel(j_i=j_i, j_f=j_f, tau=tau, t_r=t_r, pose=pose, source=source, recording=rec)
