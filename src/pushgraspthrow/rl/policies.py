"""SB3 policies whose actor reads the paper's push state while the critic sees more.

``paper_actor``: with ``time_in_state`` the observation ends with the pushes made so far (PushGrasp-v0),
and with ``heightmap_in_state`` the heightmap; these policies give them to the critic alone (an asymmetric
actor-critic): the critic needs the first to tell a last push, after which the return ends, from a first,
and the second to see what the jaw check that decides a grasp sees; the actor stays a policy of the
paper's state.
``paper_actor_relative``: the critic also reads the push relative to the target (:class:`TargetRelativeCritic`).
``push_frame``: the critic also sees the scene around the target turned into the push's frame with the push
drawn in (:class:`PushFrameCritic`), and the actor's push start is anchored at the target it reads
(:class:`AnchoredSACActor`, :class:`AnchoredTD3Actor`).
"""

from __future__ import annotations

import math
from typing import Any

import torch
from stable_baselines3.common.policies import ContinuousCritic
from stable_baselines3.common.torch_layers import BaseFeaturesExtractor
from stable_baselines3.sac.policies import Actor as SACActor
from stable_baselines3.sac.policies import SACPolicy
from stable_baselines3.td3.policies import Actor as TD3Actor
from stable_baselines3.td3.policies import TD3Policy

from pushgraspthrow.rl.features import (
    CNN_FEATURES,
    MAP_SIDE,
    N_HEIGHTS,
    OUTSIDE_HEIGHT,
    TARGET_AT,
    PushStateFeatures,
    TargetCropFeatures,
    frame_cells,
    frame_cnn,
    frame_crop,
    has_heightmap,
    number_scaling,
)
from pushgraspthrow.rl.qmap import QMapPolicy
from pushgraspthrow.sim.layout import WORKSPACE

N_RELATIVE = 4  #: what :func:`target_relative` adds to the critic's input


def target_relative(obs: torch.Tensor, actions: torch.Tensor) -> torch.Tensor:
    """The paper action's push seen from the target: its start minus the target's position (in the
    action's units, [-1, 1] over the workspace) and the cosine and sine of its direction against the line
    from the start to the target. A grasp follows pushes that start 6-15 cm from the target heading at
    it; a critic given only absolute numbers has to learn that difference (RESULTS.md, attempt 7)."""
    centre, half = (torch.tensor(v[5:7], dtype=obs.dtype) for v in number_scaling())  # the target's x, y
    offset = actions[:, :2] - (obs[:, TARGET_AT : TARGET_AT + 2] - centre) / half
    to_target = torch.atan2(-offset[:, 1] * half[1], -offset[:, 0] * half[0])
    turn = actions[:, 2] * math.pi - to_target
    return torch.cat([offset, torch.cos(turn)[:, None], torch.sin(turn)[:, None]], dim=1)


class TargetRelativeCritic(ContinuousCritic):
    """SB3's critic whose q-networks read, beside the features and the action, the action seen from
    the target (:func:`target_relative`)."""

    def __init__(self, *args: Any, features_dim: int, **kwargs: Any) -> None:
        super().__init__(*args, features_dim=features_dim + N_RELATIVE, **kwargs)

    def _inputs(self, features: torch.Tensor, obs: torch.Tensor, actions: torch.Tensor) -> torch.Tensor:
        return torch.cat([features, target_relative(obs, actions), actions], dim=1)

    def forward(self, obs: torch.Tensor, actions: torch.Tensor) -> tuple[torch.Tensor, ...]:
        with torch.set_grad_enabled(not self.share_features_extractor):
            features = self.extract_features(obs, self.features_extractor)
        inputs = self._inputs(features, obs, actions)
        return tuple(q_net(inputs) for q_net in self.q_networks)

    def q1_forward(self, obs: torch.Tensor, actions: torch.Tensor) -> torch.Tensor:
        with torch.no_grad():
            features = self.extract_features(obs, self.features_extractor)
        return self.q_networks[0](self._inputs(features, obs, actions))


def paper_push(actions: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
    """The paper action's push: start x, y [m] (N, 2), direction [rad] and length [m] (N,), as
    ``PushGraspEnv.push_from_action`` makes them."""
    x0, x1, y0, y1 = WORKSPACE
    start = torch.stack([x0 + (actions[:, 0] + 1) / 2 * (x1 - x0), y0 + (actions[:, 1] + 1) / 2 * (y1 - y0)], dim=1)
    return start, actions[:, 2] * math.pi, (actions[:, 3] + 1) / 2 * 0.2


STROKE_WIDTH = 0.01  #: the drawn push's width (its profile's standard deviation) [m]: a finger's half width
N_FRAME_NUMBERS = 3  #: the push's start along and across its frame and its length, beside the crop


def push_frame(obs: torch.Tensor, actions: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
    """What a push meets: the heightmap (where the observation has it; 2 x dm, so a cube reads 1) and the
    grasp map cropped around the target, turned so that the push runs along the crop's rows, and one more
    channel with the push's stroke drawn in; and the push's start along and across that frame and its
    length (in 10 cm). Differentiable in the action, for the actor's gradient."""
    n_map = MAP_SIDE * MAP_SIDE
    target = obs[:, TARGET_AT : TARGET_AT + 2]
    start, direction, length = paper_push(actions)
    maps = [obs[:, :n_map]]
    outside = [0.0]
    if has_heightmap(obs.shape[1]):
        maps.insert(0, obs[:, -N_HEIGHTS:] * 2)
        outside.insert(0, OUTSIDE_HEIGHT * 2)
    image = torch.stack(maps, dim=1).reshape(len(obs), len(maps), MAP_SIDE, MAP_SIDE)
    crop = frame_crop(image, torch.tensor(outside), target, direction)
    rel = start - target
    cos, sin = torch.cos(direction), torch.sin(direction)
    along, across = rel[:, 0] * cos + rel[:, 1] * sin, -rel[:, 0] * sin + rel[:, 1] * cos
    cells = frame_cells(obs.dtype)
    u, v = cells[None, :, None], cells[None, None, :]
    a, c, ln = along[:, None, None], across[:, None, None], length[:, None, None]
    edge = STROKE_WIDTH / 2
    stroke = (
        torch.exp(-0.5 * ((v - c) / STROKE_WIDTH) ** 2)
        * torch.sigmoid((u - a) / edge)
        * torch.sigmoid((a + ln - u) / edge)
    )
    numbers = torch.stack([along, across, length], dim=1) / 0.1
    return torch.cat([crop, stroke[:, None]], dim=1), numbers


class PushFrameCritic(TargetRelativeCritic):
    """A :class:`TargetRelativeCritic` whose q-networks also read a CNN's features of :func:`push_frame`:
    which cubes a push runs into is then a local pattern in one image, the same wherever the target is
    and whichever way the push goes, not a relation between the absolute features of the map and the
    action's numbers that an MLP has to learn (RESULTS.md, issue #33, attempt 10)."""

    def __init__(self, *args: Any, features_dim: int, n_critics: int = 2, **kwargs: Any) -> None:
        extra = CNN_FEATURES + N_FRAME_NUMBERS
        super().__init__(*args, features_dim=features_dim + extra, n_critics=n_critics, **kwargs)
        channels = 3 if has_heightmap(self.observation_space.shape[0]) else 2
        # one CNN for the q-networks, as SB3 shares a critic's features extractor between them
        self.frame_cnn = frame_cnn(channels, CNN_FEATURES)

    def _inputs(self, features: torch.Tensor, obs: torch.Tensor, actions: torch.Tensor) -> torch.Tensor:
        crop, numbers = push_frame(obs, actions)
        return torch.cat([features, target_relative(obs, actions), self.frame_cnn(crop), numbers, actions], dim=1)


def target_anchor(obs: torch.Tensor) -> torch.Tensor:
    """(N, 4): the target's x, y in the action's units before the squashing tanh (0 for direction and
    length): added to an actor's output there, a zero output starts the push at the target and the network
    learns the push start's offset from it, not the target's position in absolute units."""
    centre, half = (torch.tensor(v[5:7], dtype=obs.dtype) for v in number_scaling())
    at = torch.atanh(((obs[:, TARGET_AT : TARGET_AT + 2] - centre) / half).clamp(-0.95, 0.95))
    return torch.cat([at, torch.zeros_like(at)], dim=1)


class AnchoredSACActor(SACActor):
    """SB3's SAC actor with its Gaussian's mean shifted by :func:`target_anchor`."""

    def get_action_dist_params(self, obs: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor, dict]:
        mean, log_std, kwargs = super().get_action_dist_params(obs)
        return mean + target_anchor(obs), log_std, kwargs


class AnchoredTD3Actor(TD3Actor):
    """SB3's DDPG (TD3) actor with its pre-tanh output shifted by :func:`target_anchor`."""

    def forward(self, obs: torch.Tensor) -> torch.Tensor:
        features = self.extract_features(obs, self.features_extractor)
        return torch.tanh(self.mu[:-1](features) + target_anchor(obs))  # mu ends with the Tanh


def _paper_features(policy: Any) -> BaseFeaturesExtractor:
    return policy.features_extractor_class(
        policy.observation_space, **{**policy.features_extractor_kwargs, "see_time": False, "see_heights": False}
    )


class _PaperActor:
    """Makes an SB3 policy's actor blind to the push count and the heightmap (``rl.features.PushStateFeatures``)."""

    def make_actor(self, features_extractor: BaseFeaturesExtractor | None = None) -> Any:
        return super().make_actor(features_extractor or _paper_features(self))


class _RelativeCritic:
    """Makes an SB3 policy's critic a :class:`TargetRelativeCritic`."""

    def make_critic(self, features_extractor: BaseFeaturesExtractor | None = None) -> TargetRelativeCritic:
        kwargs = self._update_features_extractor(self.critic_kwargs, features_extractor)
        return TargetRelativeCritic(**kwargs).to(self.device)


class _PushFrame:
    """Makes an SB3 policy's critic a :class:`PushFrameCritic` and its actor an anchored one reading the
    paper's state through :class:`~pushgraspthrow.rl.features.TargetCropFeatures`."""

    anchored_actor: type

    def make_actor(self, features_extractor: BaseFeaturesExtractor | None = None) -> Any:
        extractor = features_extractor or TargetCropFeatures(self.observation_space)
        kwargs = self._update_features_extractor(self.actor_kwargs, extractor)
        return self.anchored_actor(**kwargs).to(self.device)

    def make_critic(self, features_extractor: BaseFeaturesExtractor | None = None) -> PushFrameCritic:
        # the numbers (and push count) without the whole map: the push's frame shows what a push meets
        extractor = features_extractor or PushStateFeatures(self.observation_space, see_map=False)
        kwargs = self._update_features_extractor(self.critic_kwargs, extractor)
        return PushFrameCritic(**kwargs).to(self.device)


# ``algo``: saved in a model file (SB3 saves a class's own attributes only); ``weights.load_sb3`` names the
# kind of a file by it
class PaperActorSACPolicy(_PaperActor, SACPolicy):
    """SAC's policy, its actor blind to the push count."""

    algo = "sac"


class PaperActorTD3Policy(_PaperActor, TD3Policy):
    """DDPG's (SB3's TD3) policy, its actor blind to the push count."""

    algo = "ddpg"


class RelativeCriticSACPolicy(_RelativeCritic, PaperActorSACPolicy):
    """``paper_actor``'s SAC policy with a :class:`TargetRelativeCritic`."""

    algo = "sac"


class RelativeCriticTD3Policy(_RelativeCritic, PaperActorTD3Policy):
    """``paper_actor``'s DDPG policy with a :class:`TargetRelativeCritic`."""

    algo = "ddpg"


class PushFrameSACPolicy(_PushFrame, SACPolicy):
    """SAC's policy with a :class:`PushFrameCritic` and an :class:`AnchoredSACActor`."""

    algo = "sac"
    anchored_actor = AnchoredSACActor


class PushFrameTD3Policy(_PushFrame, TD3Policy):
    """DDPG's policy with a :class:`PushFrameCritic` and an :class:`AnchoredTD3Actor`."""

    algo = "ddpg"
    anchored_actor = AnchoredTD3Actor


#: ``policy`` setting of a training config -> the SB3 policy by algorithm
POLICIES = {
    "MlpPolicy": {"sac": "MlpPolicy", "ddpg": "MlpPolicy"},
    "paper_actor": {"sac": PaperActorSACPolicy, "ddpg": PaperActorTD3Policy},
    "paper_actor_relative": {"sac": RelativeCriticSACPolicy, "ddpg": RelativeCriticTD3Policy},
    "push_frame": {"sac": PushFrameSACPolicy, "ddpg": PushFrameTD3Policy},
    "qmap": {"qmap": QMapPolicy},  # the learned push-value map (rl.qmap)
}
