"""A structured-light depth camera's errors, and calibration errors, applied to ideal RGB-D frames.

:class:`StructuredLightNoise` is the Kinect v1 / Asus Xtion class of sensor (Khoshelham & Elberink
2012; Nguyen, Izadi & Lovell 2012): axial noise growing with range, depth quantised in steps of
the disparity resolution (which grow with the square of range), no return where the projected
pattern is shadowed at depth edges or absorbed by dark surfaces, and a small range bias.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from pushgraspthrow.perception.camera import RGBDFrame


@dataclass(frozen=True)
class StructuredLightNoise:
    """The depth errors of one camera class, at ``level`` x their typical size (0: none)."""

    level: float = 1.0
    #: axial noise std sigma(z) = a + b (z - z0)^2 [m] (Nguyen et al. 2012, 10-60 deg surfaces)
    sigma_a: float = 0.0012
    sigma_b: float = 0.0019
    sigma_z0: float = 0.4
    #: depth comes from disparity f b / z [px], measured in steps of 1/8 px (580 px focal length, 7.5 cm
    #: baseline): depth steps of z^2 / (8 f b), 1.6 mm at 0.75 m
    focal_baseline: float = 580 * 0.075
    subpixel: int = 8
    edge_jump: float = 0.015  #: a jump in depth larger than this [m] between neighbours is an edge
    edge_dropout: float = 0.5  #: chance (x level) that a pixel at an edge has no return (shadowed pattern)
    dark_value: int = 40  #: pixels darker than this (all channels, 0-255) absorb the pattern...
    dark_dropout: float = 0.3  #: ...and have no return with this chance (x level)
    bias: float = 0.003  #: the range bias is uniform in +-bias (x level) per episode [m]

    def draw_bias(self, rng: np.random.Generator) -> float:
        """One episode's range bias [m]."""
        return float(rng.uniform(-1, 1) * self.bias * self.level)

    def sigma(self, z: np.ndarray) -> np.ndarray:
        """Axial noise std at z-depth ``z`` [m]."""
        return self.level * (self.sigma_a + self.sigma_b * (z - self.sigma_z0) ** 2)

    def apply(self, frame: RGBDFrame, rng: np.random.Generator, bias: float = 0.0) -> RGBDFrame:
        """``frame`` as this camera would have measured it (pixels without a return read 0)."""
        if self.level == 0:
            return frame
        z = np.asarray(frame.depth, dtype=np.float64)
        valid = z > 0
        noisy = z + bias + rng.normal(size=z.shape) * self.sigma(z)
        disparity = np.round(self.focal_baseline / np.where(noisy > 0, noisy, np.inf) * self.subpixel) / self.subpixel
        noisy = np.where(disparity > 0, self.focal_baseline / np.where(disparity > 0, disparity, 1.0), 0.0)
        lost = (
            valid & (rng.random(z.shape) < min(1.0, self.edge_dropout * self.level)) & _edges(z, valid, self.edge_jump)
        )
        dark = (np.asarray(frame.rgb) < self.dark_value).all(axis=-1)
        lost |= valid & dark & (rng.random(z.shape) < min(1.0, self.dark_dropout * self.level))
        depth = np.where(valid & ~lost & (noisy > 0), noisy, 0.0).astype(np.float32)
        return dataclasses.replace(frame, depth=depth)


def _edges(z: np.ndarray, valid: np.ndarray, jump: float) -> np.ndarray:
    """Pixels next to a depth jump larger than ``jump`` (between two pixels with a return)."""
    filled = np.where(valid, z, np.nan)
    edges = np.zeros(z.shape, bool)
    for axis in (0, 1):
        diff = np.abs(np.diff(filled, axis=axis)) > jump  # NaN compares False: no edge at a missing pixel
        pad = [(0, 0), (0, 0)]
        pad[axis] = (0, 1)
        edges |= np.pad(diff, pad)
        pad[axis] = (1, 0)
        edges |= np.pad(diff, pad)
    return ndimage.binary_dilation(edges) & valid


def pose_error(rng: np.random.Generator, translation: float, rotation_deg: float) -> np.ndarray:
    """A 4x4 rigid error: each axis' translation uniform in +-``translation`` [m] and rotation in
    +-``rotation_deg`` (small-angle, composed x-y-z)."""
    angles = np.radians(rng.uniform(-1, 1, 3) * rotation_deg)
    rot = np.eye(3)
    for axis, angle in enumerate(angles):
        c, s = math.cos(angle), math.sin(angle)
        i, j = [k for k in range(3) if k != axis]
        r = np.eye(3)
        r[i, i], r[i, j], r[j, i], r[j, j] = c, -s, s, c
        rot = rot @ r
    error = np.eye(4)
    error[:3, :3], error[:3, 3] = rot, rng.uniform(-1, 1, 3) * translation
    return error
