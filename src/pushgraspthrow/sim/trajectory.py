"""Joint-space trajectories that respect the UR5e's joint position and speed limits.

A :class:`JointPath` is a polyline through joint waypoints traversed with a minimum-jerk time
scaling: it starts and ends at rest, and its duration is the shortest one for which no joint
exceeds its speed limit (and, optionally, the tool stays under a Cartesian speed).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pushgraspthrow.errors import ActionError

#: Peak of d/du of the minimum-jerk profile 10u^3 - 15u^4 + 6u^5 (at u = 1/2).
MIN_JERK_PEAK = 1.875


def min_jerk(u: float | np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Minimum-jerk profile s(u) and its derivative ds/du for u in [0, 1] (clipped outside)."""
    u = np.clip(u, 0.0, 1.0)
    return 10 * u**3 - 15 * u**4 + 6 * u**5, 30 * u**2 - 60 * u**3 + 30 * u**4


@dataclass
class JointPath:
    """Joint waypoints (m, n) visited in ``duration`` seconds with a minimum-jerk time scaling."""

    waypoints: np.ndarray
    duration: float

    def __post_init__(self) -> None:
        self.waypoints = np.atleast_2d(np.asarray(self.waypoints, dtype=float))
        seg = np.linalg.norm(np.diff(self.waypoints, axis=0), axis=1)
        total = seg.sum()
        self._knots = np.concatenate([[0.0], np.cumsum(seg) / total]) if total > 0 else np.zeros(len(self.waypoints))
        span = np.diff(self._knots)[:, None]
        self._slopes = np.divide(
            np.diff(self.waypoints, axis=0), span, out=np.zeros_like(span * self.waypoints[1:]), where=span > 0
        )
        self._still = len(self.waypoints) == 1 or self.duration <= 0 or total == 0

    def sample(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """Reference joint position and velocity at time ``t`` (held at the ends)."""
        w = self.waypoints
        if self._still:
            return w[-1].copy(), np.zeros(w.shape[1])
        u = min(1.0, max(0.0, t / self.duration))
        s, ds = 10 * u**3 - 15 * u**4 + 6 * u**5, 30 * u**2 - 60 * u**3 + 30 * u**4
        k = min(max(int(self._knots.searchsorted(s, side="right")) - 1, 0), len(w) - 2)
        slope = self._slopes[k]
        return w[k] + (s - self._knots[k]) * slope, slope * (ds / self.duration)

    def peak_speed(self) -> np.ndarray:
        """Largest joint speed along the path [rad/s], per joint."""
        if self._still:
            return np.zeros(self.waypoints.shape[1])
        return np.abs(self._slopes).max(axis=0) * MIN_JERK_PEAK / self.duration


def plan(
    waypoints: np.ndarray,
    speed_limit: float | np.ndarray,
    joint_range: np.ndarray | None = None,
    *,
    min_duration: float = 0.0,
) -> JointPath:
    """The fastest minimum-jerk path through ``waypoints`` under per-joint ``speed_limit`` [rad/s].

    Raises ActionError if a waypoint lies outside ``joint_range`` ((n, 2) limits).
    """
    w = np.atleast_2d(np.asarray(waypoints, dtype=float))
    if not np.isfinite(w).all():
        raise ActionError("trajectory waypoints contain NaN or inf")
    if joint_range is not None:
        bad = (w < joint_range[:, 0] - 1e-9) | (w > joint_range[:, 1] + 1e-9)
        if bad.any():
            i, j = np.argwhere(bad)[0]
            raise ActionError(f"waypoint {i} puts joint {j} at {w[i, j]:.3f} rad, outside {joint_range[j].tolist()}")
    probe = JointPath(w, 1.0)
    duration = float(np.max(probe.peak_speed() / np.asarray(speed_limit)))
    return JointPath(w, max(duration, min_duration))
