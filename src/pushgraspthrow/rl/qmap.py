"""The learned push-value map (``--algo qmap``): a fully convolutional Q-network over the dense push
candidates of :mod:`pushgraspthrow.pushing.candidates`, learned by double DQN (SB3's DQN).

The network reads the target-centred image (heights, target mask, grasp quality, workspace, push budget)
and gives a value to every candidate push at once: for each of the four quarter turns of the image it
computes, on the turned image, the values of the pushes heading within that quarter (4 directions x 2
kinds per start point, 3 with drags), and turns them back. A push is thus scored as the same push seen in a turned
scene would be, which physics honours and which makes each experience count four times (VPG rotates
its input for the same reason). Two coordinate channels (where each cell lies from the image's centre,
in the turned frame) tell the convolutions where the target is. Dilated convolutions give each start
point a view 24 cm across: the push's path and what it meets.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import torch
import torch.nn.functional as F
from gymnasium import spaces
from stable_baselines3 import DQN
from stable_baselines3.common.policies import BasePolicy
from stable_baselines3.dqn.policies import DQNPolicy
from torch import nn

from pushgraspthrow.pushing.candidates import CHANNELS, CROP, DIRECTIONS, GRID, n_candidates, n_kinds

QUARTERS = 4
PER_QUARTER = DIRECTIONS // QUARTERS  #: directions per quarter turn (22.5 deg apart)


class PushValueMap(nn.Module):
    """(B, C, CROP, CROP) uint8 images -> (B, kinds * PER_KIND) push values (module docstring); ``kinds``:
    of the candidate set (2, or 3 with drags)."""

    def __init__(self, width: int = 32, kinds: int = n_kinds(False)) -> None:
        super().__init__()
        self.kinds = kinds
        self.block = PER_QUARTER * kinds * GRID * GRID  #: candidates per quarter turn
        inputs = len(CHANNELS) + 2
        self.trunk = nn.Sequential(
            nn.Conv2d(inputs, width // 2, 3, padding=1),
            nn.ReLU(),
            nn.Conv2d(width // 2, width, 3, stride=2, padding=1),  # CROP -> GRID: one cell per start point
            nn.ReLU(),
            nn.Conv2d(width, width, 3, padding=1),
            nn.ReLU(),
            nn.Conv2d(width, width, 3, padding=2, dilation=2),
            nn.ReLU(),
            nn.Conv2d(width, width, 3, padding=4, dilation=4),
            nn.ReLU(),
            nn.Conv2d(width, PER_QUARTER * kinds, 1),
        )
        side = (torch.arange(CROP, dtype=torch.float32) - (CROP - 1) / 2) / (CROP / 2)
        self.register_buffer("coords", torch.stack(torch.meshgrid(side, side, indexing="ij")), persistent=False)

    def quarter(self, obs: torch.Tensor, k: int) -> torch.Tensor:
        """(B, block) values of the pushes heading within quarter turn ``k`` (directions k * PER_QUARTER ..)."""
        x = torch.rot90(obs.float() / 255.0, -k, dims=(2, 3))  # directions k * 90 deg .. now read 0 ..
        x = torch.cat([x, self.coords.expand(x.shape[0], -1, -1, -1)], dim=1)
        values = torch.rot90(self.trunk(x), k, dims=(2, 3))  # (B, PER_QUARTER * kinds, GRID, GRID), world frame
        return values.reshape(x.shape[0], self.block)

    def forward(self, obs: torch.Tensor) -> torch.Tensor:
        return torch.cat([self.quarter(obs, k) for k in range(QUARTERS)], dim=1)

    def chosen(self, obs: torch.Tensor, actions: torch.Tensor) -> torch.Tensor:
        """(B, 1) values of the candidates ``actions`` (B, 1): each image through the one turn its
        push's quarter needs (a quarter of :meth:`forward`'s work, for the loss's gradient)."""
        out = obs.new_zeros(actions.shape, dtype=torch.float32)
        quarter = actions.reshape(-1) // self.block
        for k in range(QUARTERS):
            rows = torch.nonzero(quarter == k).reshape(-1)
            if len(rows):
                out = out.index_put(
                    (rows,), torch.gather(self.quarter(obs[rows], k), 1, actions[rows] - k * self.block)
                )
        return out


class QMapNetwork(BasePolicy):
    """SB3's Q-network role (``DQNPolicy.q_net``) played by :class:`PushValueMap`."""

    def __init__(self, observation_space: spaces.Space, action_space: spaces.Discrete, width: int = 32) -> None:
        super().__init__(observation_space, action_space, normalize_images=False)
        sizes = {n_candidates(d): n_kinds(d) for d in (False, True)}
        if int(action_space.n) not in sizes:
            raise ValueError(
                f"qmap: {sorted(sizes)} candidate pushes (without, with drags), the env has {action_space.n}"
            )
        self.width = width
        self.q_net = PushValueMap(width, sizes[int(action_space.n)])

    def forward(self, obs: torch.Tensor) -> torch.Tensor:
        return self.q_net(obs)

    def _predict(self, observation: torch.Tensor, deterministic: bool = True) -> torch.Tensor:
        return self(observation).argmax(dim=1).reshape(-1)

    def _get_constructor_parameters(self) -> dict[str, Any]:
        return {**super()._get_constructor_parameters(), "width": self.width}


class QMapPolicy(DQNPolicy):
    """DQN's policy with :class:`QMapNetwork` as its Q-network and its target."""

    algo = "qmap"  #: read by ``weights._saved_algo`` to name the algorithm of a model file

    def __init__(self, *args: Any, width: int = 32, **kwargs: Any) -> None:
        self.width = width
        kwargs.pop("net_arch", None)  # the map's layers are fixed by the candidate set
        super().__init__(*args, **kwargs)

    def make_q_net(self) -> QMapNetwork:
        return QMapNetwork(self.observation_space, self.action_space, self.width).to(self.device)

    def _get_constructor_parameters(self) -> dict[str, Any]:
        return {**super()._get_constructor_parameters(), "width": self.width}


class DoubleDQN(DQN):
    """SB3's DQN with the double-DQN target (van Hasselt et al. 2016): the online network picks the next
    push, the target network values it. Over 8192 candidates the plain max of noisy values would
    over-rate every state."""

    def train(self, gradient_steps: int, batch_size: int = 100) -> None:
        self.policy.set_training_mode(True)
        self._update_learning_rate(self.policy.optimizer)
        losses = []
        for _ in range(gradient_steps):
            data = self.replay_buffer.sample(batch_size, env=self._vec_normalize_env)
            discounts = data.discounts if data.discounts is not None else self.gamma
            with torch.no_grad():  # bootstrapped only where the episode goes on
                going = torch.nonzero(data.dones.reshape(-1) == 0).reshape(-1)
                after = data.next_observations[going]
                next_q = torch.zeros_like(data.rewards)
                if len(going):
                    best = self.q_net(after).argmax(dim=1, keepdim=True)
                    next_q[going] = torch.gather(self.q_net_target(after), 1, best)
                target = data.rewards + (1 - data.dones) * discounts * next_q
            current = self.q_net.q_net.chosen(data.observations, data.actions.long())
            loss = F.smooth_l1_loss(current, target)
            losses.append(loss.item())
            self.policy.optimizer.zero_grad()
            loss.backward()
            torch.nn.utils.clip_grad_norm_(self.policy.parameters(), self.max_grad_norm)
            self.policy.optimizer.step()
        self._n_updates += gradient_steps
        self.logger.record("train/n_updates", self._n_updates, exclude="tensorboard")
        self.logger.record("train/loss", float(np.mean(losses)))
