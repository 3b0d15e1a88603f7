"""SB3 policies whose actor reads the paper's push state while the critic sees more.

``paper_actor``: with ``time_in_state`` the observation ends with the pushes made so far (PushGrasp-v0),
and with ``heightmap_in_state`` the heightmap; these policies give them to the critic alone (an asymmetric
actor-critic): the critic needs the first to tell a last push, after which the return ends, from a first,
and the second to see what the jaw check that decides a grasp sees; the actor stays a policy of the
paper's state.
``paper_actor_relative``: the critic also reads the push relative to the target (:class:`TargetRelativeCritic`).
"""

from __future__ import annotations

import math
from typing import Any

import torch
from stable_baselines3.common.policies import ContinuousCritic
from stable_baselines3.common.torch_layers import BaseFeaturesExtractor
from stable_baselines3.sac.policies import SACPolicy
from stable_baselines3.td3.policies import TD3Policy

from pushgraspthrow.rl.features import MAP_SIDE, number_scaling
from pushgraspthrow.rl.qmap import QMapPolicy

N_RELATIVE = 4  #: what :func:`target_relative` adds to the critic's input
_TARGET = MAP_SIDE * MAP_SIDE + 5  #: the target's x in the push state (y follows)


def target_relative(obs: torch.Tensor, actions: torch.Tensor) -> torch.Tensor:
    """The paper action's push seen from the target: its start minus the target's position (in the
    action's units, [-1, 1] over the workspace) and the cosine and sine of its direction against the line
    from the start to the target. A grasp follows pushes that start 6-15 cm from the target heading at
    it; a critic given only absolute numbers has to learn that difference (RESULTS.md, attempt 7)."""
    centre, half = (torch.tensor(v[5:7], dtype=obs.dtype) for v in number_scaling())  # the target's x, y
    offset = actions[:, :2] - (obs[:, _TARGET : _TARGET + 2] - centre) / half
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


#: ``policy`` setting of a training config -> the SB3 policy by algorithm
POLICIES = {
    "MlpPolicy": {"sac": "MlpPolicy", "ddpg": "MlpPolicy"},
    "paper_actor": {"sac": PaperActorSACPolicy, "ddpg": PaperActorTD3Policy},
    "paper_actor_relative": {"sac": RelativeCriticSACPolicy, "ddpg": RelativeCriticTD3Policy},
    "qmap": {"qmap": QMapPolicy},  # the learned push-value map (rl.qmap)
}
