"""What the actor and the critic make of the paper's push state (PushGrasp-v0, ``state="paper"``).

The state stays the paper's 2511 numbers; only the networks' first stage differs from SB3's
flatten. :class:`PushStateFeatures` reads the 50 x 50 grasp-quality map with a small CNN (an MLP's
2500 x 256 first layer over-fits it: on a replay buffer of the paper-MDP runs a 2 x 256 MLP given
the flat map predicted a grasp worse than the base rate, RESULTS.md, issue #33, attempt 4) and
rescales the 11 numbers so that positions read in the action's own units: the target's x, y in
[-1, 1] where the action's push start x, y is (the flat state gives them in metres, ~5 cm of
spread around 0.45 m). SB3's ``net_arch`` MLP follows, as before.
"""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import torch
from stable_baselines3.common.torch_layers import BaseFeaturesExtractor
from torch import nn

from pushgraspthrow.errors import ConfigError
from pushgraspthrow.sim.layout import WALL_HEIGHT, WORKSPACE

MAP_SIDE = 50  #: the paper's grasp-quality map is MAP_SIDE x MAP_SIDE
N_NUMBERS = 11  #: the numbers after the map (envs.push_grasp, "Observation space")
N_HEIGHTS = MAP_SIDE * MAP_SIDE  #: the heightmap that ``heightmap_in_state`` appends
TARGET_AT = MAP_SIDE * MAP_SIDE + 5  #: the target's x in the push state (y follows)
CNN_FEATURES = 64  #: what the CNN hands on to the MLP, beside the 11 numbers


def number_scaling() -> tuple[np.ndarray, np.ndarray]:
    """``(offset, scale)`` with ``(numbers - offset) / scale`` the 11 numbers in action units:
    push start and target x, y as the action's start x, y ([-1, 1] over the workspace), heights in
    5 cm (a cube's side), the direction in units of pi and the length as the action's a[3]; the
    qualities (already in [0, 1]) unchanged."""
    x0, x1, y0, y1 = WORKSPACE
    cx, cy, hx, hy = (x0 + x1) / 2, (y0 + y1) / 2, (x1 - x0) / 2, (y1 - y0) / 2
    offset = np.array([cx, cy, 0.0, 0.0, 0.1, cx, cy, 0.0, 0.0, 0.0, 0.0])
    scale = np.array([hx, hy, 0.05, math.pi, 0.1, hx, hy, 0.05, 1.0, 1.0, 1.0])
    return offset, scale


class PushStateFeatures(BaseFeaturesExtractor):
    """The paper's push state -> CNN features of the grasp map + the 11 numbers in action units (+ the
    push count of ``time_in_state``, where the observation has it and ``see_time``; the heightmap of
    ``heightmap_in_state`` as the CNN's second channel, where it has it and ``see_heights``; without
    ``see_map`` the numbers alone)."""

    def __init__(
        self, observation_space: gym.spaces.Box, see_time: bool = True, see_heights: bool = True, see_map: bool = True
    ) -> None:
        paper = MAP_SIDE * MAP_SIDE + N_NUMBERS
        extra = observation_space.shape[0] - paper if len(observation_space.shape) == 1 else -1
        has_heights = has_heightmap(observation_space.shape[0])
        has_time = extra - N_HEIGHTS * has_heights == 1
        if extra - N_HEIGHTS * has_heights not in (0, 1):
            raise ConfigError(
                f"features: push_cnn reads the paper's {paper}-number push state (PushGrasp-v0 with state: paper, "
                f"action: paper; +1 with time_in_state, +{N_HEIGHTS} with heightmap_in_state), "
                f"got shape {observation_space.shape}"
            )
        self.n_read = N_NUMBERS + int(see_time and has_time)
        self.heights_at = paper + int(has_time) if see_heights and has_heights else None
        super().__init__(observation_space, CNN_FEATURES * see_map + self.n_read)
        # the best grasp in each 16 mm cell first: a third of the cost of convolving 8 mm cells,
        # and as good a predictor of a push's grasp on the replay data (RESULTS.md, attempt 4)
        self.cnn = (
            None
            if not see_map
            else nn.Sequential(
                nn.MaxPool2d(2),  # 25 x 25
                nn.Conv2d(1 + int(self.heights_at is not None), 8, 3, stride=2, padding=1),
                nn.ReLU(),  # 13 x 13
                nn.Conv2d(8, 16, 3, stride=2, padding=1),
                nn.ReLU(),  # 7 x 7
                nn.Flatten(),
                nn.Linear(16 * 7 * 7, CNN_FEATURES),
                nn.ReLU(),
            )
        )
        offset, scale = number_scaling()
        offset, scale = np.append(offset, 0.0)[: self.n_read], np.append(scale, 1.0)[: self.n_read]
        self.register_buffer("offset", torch.as_tensor(offset, dtype=torch.float32))
        self.register_buffer("scale", torch.as_tensor(scale, dtype=torch.float32))

    def forward(self, observations: torch.Tensor) -> torch.Tensor:
        n_map = MAP_SIDE * MAP_SIDE
        numbers = (observations[:, n_map : n_map + self.n_read] - self.offset) / self.scale
        if self.cnn is None:
            return numbers
        image = observations[:, :n_map].reshape(-1, 1, MAP_SIDE, MAP_SIDE)
        if self.heights_at is not None:  # the heightmap as a second channel, cell by cell under the grasp map
            heights = observations[:, self.heights_at : self.heights_at + N_HEIGHTS]
            image = torch.cat([image, heights.reshape(-1, 1, MAP_SIDE, MAP_SIDE)], dim=1)
        return torch.cat([self.cnn(image), numbers], dim=1)


FRAME_CELLS = 24  #: a frame crop is FRAME_CELLS x FRAME_CELLS cells (of 1.33 cm)
FRAME_HALF = 0.16  #: half a frame crop's side [m]: pushes worth making start within ~15 cm of the target
OUTSIDE_HEIGHT = WALL_HEIGHT * 10  #: what the heightmap [dm] reads beyond the workspace: its walls


def has_heightmap(width: int) -> bool:
    """Whether a push state ``width`` numbers long ends with the heightmap of ``heightmap_in_state``."""
    return width >= MAP_SIDE * MAP_SIDE + N_NUMBERS + N_HEIGHTS


def frame_cells(dtype: torch.dtype = torch.float32) -> torch.Tensor:
    """The centres of a frame crop's cells along either side [m], from its middle."""
    return (torch.arange(FRAME_CELLS, dtype=dtype) + 0.5) * (2 * FRAME_HALF / FRAME_CELLS) - FRAME_HALF


def frame_crop(
    maps: torch.Tensor, outside: torch.Tensor, centre: torch.Tensor, direction: torch.Tensor
) -> torch.Tensor:
    """``maps`` (N, C, MAP_SIDE, MAP_SIDE) over the workspace (rows along world x) resampled (bilinear,
    differentiable in ``centre`` and ``direction``) on a FRAME_CELLS-square grid centred on ``centre`` (N, 2)
    [m], its rows along ``direction`` (N,) [rad] and its columns 90 degrees to the left; beyond the
    workspace channel c reads ``outside[c]``."""
    x0, x1, y0, y1 = WORKSPACE
    cells = frame_cells(maps.dtype)
    along, across = cells[None, :, None], cells[None, None, :]
    cos, sin = torch.cos(direction)[:, None, None], torch.sin(direction)[:, None, None]
    x = centre[:, 0, None, None] + along * cos - across * sin
    y = centre[:, 1, None, None] + along * sin + across * cos
    # grid_sample's (x, y) index a map's columns (world y) and rows (world x), -1..1 edge to edge
    grid = torch.stack([(2 * y - y0 - y1) / (y1 - y0), (2 * x - x0 - x1) / (x1 - x0)], dim=-1)
    level = outside.to(maps.dtype)[None, :, None, None]
    return nn.functional.grid_sample(maps - level, grid, align_corners=False) + level


def frame_cnn(in_channels: int, n_out: int) -> nn.Module:
    """A small CNN from a FRAME_CELLS-square crop to ``n_out`` features."""
    side = math.ceil(FRAME_CELLS / 8)
    return nn.Sequential(
        nn.Conv2d(in_channels, 8, 5, stride=2, padding=2),
        nn.ReLU(),  # 12 x 12
        nn.Conv2d(8, 16, 3, stride=2, padding=1),
        nn.ReLU(),  # 6 x 6
        nn.Conv2d(16, 32, 3, stride=2, padding=1),
        nn.ReLU(),  # 3 x 3
        nn.Flatten(),
        nn.Linear(32 * side * side, n_out),
        nn.ReLU(),
    )


class TargetCropFeatures(PushStateFeatures):
    """:class:`PushStateFeatures` of the paper's state (no push count, no heightmap) + a CNN's features of
    the grasp map cropped around the target (:func:`frame_crop`, rows along world x): what lies beside the
    target, whichever cell of the workspace it sits in, for an actor whose push starts near it."""

    def __init__(self, observation_space: gym.spaces.Box) -> None:
        super().__init__(observation_space, see_time=False, see_heights=False)
        self.crop_cnn = frame_cnn(1, CNN_FEATURES)
        self._features_dim += CNN_FEATURES

    def forward(self, observations: torch.Tensor) -> torch.Tensor:
        n_map = MAP_SIDE * MAP_SIDE
        grasp_map = observations[:, :n_map].reshape(-1, 1, MAP_SIDE, MAP_SIDE)
        target = observations[:, TARGET_AT : TARGET_AT + 2]
        crop = frame_crop(grasp_map, torch.zeros(1), target, torch.zeros(len(observations)))
        return torch.cat([super().forward(observations), self.crop_cnn(crop)], dim=1)


class NormReLU(nn.Module):
    """ReLU after a layer normalisation without parameters: SB3's ``activation_fn`` for hidden layers
    whose output scale the norm bounds. A critic built of these cannot extrapolate to values larger
    than its last layer's weights allow (Ball et al. 2023, RLPD: layer norm against the critic's
    divergence when an actor exploits its extrapolation; RESULTS.md, issue #33, attempt 4)."""

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return torch.relu(nn.functional.layer_norm(x, x.shape[-1:]))


#: ``features`` setting of a training config -> SB3 features extractor (None: SB3's flatten)
FEATURES = {"flat": None, "push_cnn": PushStateFeatures}
