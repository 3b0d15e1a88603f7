"""Perturbations of what the robot sees, does and touches: the reality gap, made measurable.

A :class:`Perturbations` names a level for each kind (0 or 1: off; the default levels in
``DEFAULT_LEVELS`` are a real cell's); :meth:`EpisodePerturbation.draw` makes one episode's concrete
perturbation from a generator, so
a perturbed episode is as deterministic under its seed as a nominal one. PushGrasp-v0 takes one
(``perturbations=``); ``pgt eval SUITE --perturb NAME[=LEVEL],...`` and the ``robustness`` suite
use them. ``unseen_objects`` gives a neighbour a colour no scene has and turns a 5 cm cube into a shape
no scene has (``episode.UNSEEN_SHAPES``: standing cylinders, balls, tiles, posts) within its footprint.

| name | level means | default | why |
|---|---|---|---|
| ``depth_noise`` | x the structured-light noise model (``camera.StructuredLightNoise``) | 1 | an Asus Xtion / Kinect-class camera |
| ``camera_pose`` | extrinsic error up to level x (1 cm, 1 deg) per axis | 1 | a hand-eye calibration's residual |
| ``intrinsics`` | focal lengths up to level x 1%, principal point up to level x 2 px off | 1 | a factory calibration |
| ``friction`` | every object's friction x s, log-uniform in [1/level, level] | 2 | unknown materials |
| ``mass`` | every object's mass x s, log-uniform in [1/level, level] | 2 | unknown contents |
| ``table_friction`` | the table's friction x s, log-uniform in [1/level, level] | 1.5 | another table top |
| ``control`` | push start / grasp position error std level x 3 mm, direction / jaw angle level x 2 deg | 1 | arm calibration and tracking |
| ``latency`` | the gripper's release latency uniform in 0 to (1 + level) x 50 ms (trained: 0-50 ms) | 1 | another gripper, a loaded controller |
| ``unseen_objects`` | each neighbour with probability level: another colour, a cube also a new shape | 0.5 | a real table's clutter |
"""

from pushgraspthrow.perturb.episode import EpisodePerturbation, active_levels, draw_for_episode
from pushgraspthrow.perturb.levels import DEFAULT_LEVELS, THROW_PERTURBATIONS, Perturbations

__all__ = [
    "DEFAULT_LEVELS",
    "THROW_PERTURBATIONS",
    "EpisodePerturbation",
    "Perturbations",
    "active_levels",
    "draw_for_episode",
]
