"""SB3 policies whose actor reads the paper's push state while the critic also reads the push count.

With ``time_in_state`` the observation ends with the pushes made so far (PushGrasp-v0); these
policies give it to the critic alone (an asymmetric actor-critic): the critic needs it to tell a last
push, after which the return ends, from a first, and the actor stays a policy of the paper's state.
"""

from __future__ import annotations

from typing import Any

from stable_baselines3.common.torch_layers import BaseFeaturesExtractor
from stable_baselines3.sac.policies import SACPolicy
from stable_baselines3.td3.policies import TD3Policy


def _paper_features(policy: Any) -> BaseFeaturesExtractor:
    return policy.features_extractor_class(
        policy.observation_space, **{**policy.features_extractor_kwargs, "see_time": False}
    )


class PaperActorSACPolicy(SACPolicy):
    """SAC's policy, its actor blind to the push count (``rl.features.PushStateFeatures``)."""

    algo = "sac"  #: saved in the model file: ``policies.load_sb3`` names the kind of a file by it

    def make_actor(self, features_extractor: BaseFeaturesExtractor | None = None) -> Any:
        return super().make_actor(features_extractor or _paper_features(self))


class PaperActorTD3Policy(TD3Policy):
    """DDPG's (SB3's TD3) policy, its actor blind to the push count."""

    algo = "ddpg"

    def make_actor(self, features_extractor: BaseFeaturesExtractor | None = None) -> Any:
        return super().make_actor(features_extractor or _paper_features(self))


#: ``policy`` setting of a training config -> the SB3 policy by algorithm
POLICIES = {
    "MlpPolicy": {"sac": "MlpPolicy", "ddpg": "MlpPolicy"},
    "paper_actor": {"sac": PaperActorSACPolicy, "ddpg": PaperActorTD3Policy},
}
