"""Training configurations: typed dataclasses loaded from YAML (never eval()'d).

The shipped defaults (``rl/configs/<task>_<algo>.yaml``) use the paper's hyperparameters:
2 x 256 ReLU networks, Adam 3e-4, batch 256, gamma 0.99, tau 0.005, target update every step,
1 gradient step per env step; the replay buffer is capped to fit the machine's memory.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any

import yaml

from pushgraspthrow.errors import ConfigError

ALGOS = ("sac", "ddpg", "qmap")


@dataclass
class TrainConfig:
    """Everything that defines a training run."""

    env_id: str
    algo: str
    total_timesteps: int
    seed: int = 0
    env_kwargs: dict[str, Any] = field(default_factory=dict)
    learning_rate: float = 3e-4
    batch_size: int = 256
    gamma: float = 0.99
    buffer_size: int = 1_000_000
    tau: float = 0.005
    train_freq: int = 1
    gradient_steps: int = 1  #: per rollout; -1: one per env step collected (n_envs per rollout step)
    target_update_interval: int = 1
    learning_starts: int = 256
    net_arch: list[int] = field(default_factory=lambda: [256, 256])
    #: what the networks make of the observation before ``net_arch`` (``rl.features.FEATURES``):
    #: "flat" (SB3's flatten) or "push_cnn" (the paper's push state: a CNN on the grasp map, the
    #: 11 numbers in action units)
    features: str = "flat"
    #: hidden layers as ReLU after a parameter-free layer norm (``rl.features.NormReLU``) instead of ReLU
    layer_norm: bool = False
    #: "MlpPolicy" (SB3's), "paper_actor" (``rl.policies``: with ``time_in_state`` only the critic reads
    #: the push count; needs ``features: push_cnn``) or "paper_actor_relative" (its critic also reads the
    #: push relative to the target) or "push_frame" (its critic also sees the scene in the push's frame,
    #: its actor's push start is anchored at the target)
    policy: str = "MlpPolicy"
    action_noise_sigma: float = 0.1  #: DDPG exploration noise (Gaussian, in action units)
    #: SAC entropy coefficient: "auto" (learned from 1.0, the paper's SB3 default), "auto_X" (learned from X)
    #: or a fixed positive number
    ent_coef: str | float = "auto"
    #: SAC: the entropy the learned coefficient steers the policy to, "auto" (SB3's -dim(action)) or a
    #: number; lower asks for a sharper policy (attempt 10's spread ~3 cm at 30k: RESULTS.md, issue #33)
    target_entropy: str | float = "auto"
    #: "zero": the actor starts at the zero action (SAC: exploration std 0.2), so that a residual
    #: policy begins as its base controller; "default": SB3's initialisation
    actor_init: str = "default"
    actor_warmup: int = 0  #: env steps during which only the critic learns (the actor keeps its initialisation)
    eval_every: int = 1000  #: env steps between evaluations for the training curve
    eval_episodes: int = 50
    eval_seed: int = 1_000_000  #: evaluation-during-training seeds start here (never the test seeds)
    success_threshold: float = 0.95  #: reported: env steps until the curve first reaches this
    checkpoint_every: int = 2000
    torch_threads: int = 1
    n_envs: int = 1  #: training envs, each in its own subprocess when more than one
    #: with ``n_envs`` > 1: the learner's gradient steps run while the env subprocesses step (each
    #: update then sees the replay buffer one env step behind); False: SB3's turn-taking
    overlap_updates: bool = False
    #: True (SB3's default): a time-limit truncation bootstraps from the last state, as if the episode
    #: went on; False: it ends the return there, as the paper's "episode ends after 5 pushes" (with
    #: bootstrapping, SAC's entropy bonus compounds past the limit and outweighs the grasp's reward)
    bootstrap_truncation: bool = True
    #: qmap (DQN): epsilon-greedy exploration, from ``exploration_initial_eps`` down to
    #: ``exploration_final_eps`` over the first ``exploration_fraction`` of the run
    exploration_fraction: float = 0.1
    exploration_initial_eps: float = 1.0
    exploration_final_eps: float = 0.05
    n_steps: int = 1  #: qmap: n-step returns
    qmap_width: int = 32  #: qmap: channels of the push-value map's convolutions

    def __post_init__(self) -> None:
        if self.algo not in ALGOS:
            raise ConfigError(f"algo: expected one of {ALGOS}, got {self.algo!r}")
        positive = (
            "total_timesteps",
            "batch_size",
            "buffer_size",
            "train_freq",
            "eval_every",
            "eval_episodes",
            "checkpoint_every",
            "torch_threads",
            "n_envs",
            "n_steps",
            "qmap_width",
        )
        for name in positive:
            value = getattr(self, name)
            if not isinstance(value, int) or isinstance(value, bool) or value < 1:
                raise ConfigError(f"{name}: expected a positive integer, got {value!r}")
        steps = self.gradient_steps
        if not isinstance(steps, int) or isinstance(steps, bool) or not (steps >= 1 or steps == -1):
            raise ConfigError(f"gradient_steps: expected a positive integer or -1 (one per env step), got {steps!r}")
        for name, lo, hi in (
            ("learning_rate", 0, 1),
            ("gamma", 0, 1),
            ("tau", 0, 1),
            ("success_threshold", 0, 1),
            ("exploration_fraction", 0, 1),
            ("exploration_initial_eps", 0, 1),
            ("exploration_final_eps", -1e-12, 1),
        ):
            value = getattr(self, name)
            if not isinstance(value, (int, float)) or not lo < value <= hi:
                raise ConfigError(f"{name}: expected a number in ({lo}, {hi}], got {value!r}")
        if not _valid_ent_coef(self.ent_coef):
            raise ConfigError(
                f"ent_coef: expected 'auto', 'auto_X' (X > 0) or a positive number, got {self.ent_coef!r}"
            )
        if not _valid_target_entropy(self.target_entropy):
            raise ConfigError(f"target_entropy: expected 'auto' or a finite number, got {self.target_entropy!r}")
        if not isinstance(self.overlap_updates, bool):
            raise ConfigError(f"overlap_updates: expected true or false, got {self.overlap_updates!r}")
        if self.overlap_updates and self.n_envs < 2:
            raise ConfigError("overlap_updates: needs n_envs >= 2 (env subprocesses that step beside the learner)")
        if self.actor_init not in ("default", "zero"):
            raise ConfigError(f"actor_init: expected 'default' or 'zero', got {self.actor_init!r}")
        if not isinstance(self.actor_warmup, int) or isinstance(self.actor_warmup, bool) or self.actor_warmup < 0:
            raise ConfigError(f"actor_warmup: expected a non-negative integer, got {self.actor_warmup!r}")
        from pushgraspthrow.rl.policies import POLICIES

        if self.policy not in POLICIES:
            raise ConfigError(f"policy: expected one of {sorted(POLICIES)}, got {self.policy!r}")
        if (self.algo == "qmap") != (self.policy == "qmap"):
            raise ConfigError(
                f"policy: algo qmap and policy qmap go together, got algo {self.algo}, policy {self.policy}"
            )
        if self.algo == "qmap" and self.env_kwargs.get("action") != "candidates":
            raise ConfigError("algo qmap scores the dense push candidates: env_kwargs needs action: candidates")
        if self.policy not in ("MlpPolicy", "qmap") and self.features != "push_cnn":
            raise ConfigError(f"policy: {self.policy} needs features: push_cnn (its actor drops the push count there)")
        if self.policy in ("paper_actor_relative", "push_frame") and self.env_kwargs.get("action", "paper") != "paper":
            raise ConfigError(f"policy: {self.policy} reads the paper action (env_kwargs action: paper)")
        if not isinstance(self.layer_norm, bool):
            raise ConfigError(f"layer_norm: expected true or false, got {self.layer_norm!r}")
        if not isinstance(self.bootstrap_truncation, bool):
            raise ConfigError(f"bootstrap_truncation: expected true or false, got {self.bootstrap_truncation!r}")
        from pushgraspthrow.rl.features import FEATURES

        if self.features not in FEATURES:
            raise ConfigError(f"features: expected one of {sorted(FEATURES)}, got {self.features!r}")
        if not self.net_arch or not all(isinstance(n, int) and n > 0 for n in self.net_arch):
            raise ConfigError(f"net_arch: expected a list of positive layer widths, got {self.net_arch!r}")

    @classmethod
    def from_dict(cls, data: Any, source: str = "config") -> TrainConfig:
        """Build from a parsed YAML mapping; unknown or mistyped fields are a ConfigError."""
        if not isinstance(data, dict):
            raise ConfigError(f"{source}: expected a mapping of settings, got {type(data).__name__}")
        known = {f.name for f in dataclasses.fields(cls)}
        unknown = sorted(set(data) - known)
        if unknown:
            raise ConfigError(f"{source}: unknown setting(s) {unknown}; valid settings are {sorted(known)}")
        missing = [n for n in ("env_id", "algo", "total_timesteps") if n not in data]
        if missing:
            raise ConfigError(f"{source}: missing required setting(s) {missing}")
        try:
            return cls(**data)
        except ConfigError as err:
            raise ConfigError(f"{source}: {err}") from None

    @classmethod
    def load(cls, path: str | Path) -> TrainConfig:
        """Read a YAML config file."""
        try:
            data = yaml.safe_load(Path(path).read_text())
        except FileNotFoundError:
            raise ConfigError(f"{path}: no such config file") from None
        except yaml.YAMLError as err:
            raise ConfigError(f"{path}: not valid YAML ({err})") from None
        return cls.from_dict(data, source=str(path))

    @classmethod
    def default(cls, task: str, algo: str) -> TrainConfig:
        """The shipped default config for ``task`` (e.g. "throw") and ``algo``."""
        name = f"{task}_{algo}.yaml"
        try:
            text = resources.files("pushgraspthrow").joinpath("rl", "configs", name).read_text()
        except FileNotFoundError:
            raise ConfigError(f"no default config {name!r} for task {task!r} and algo {algo!r}") from None
        return cls.from_dict(yaml.safe_load(text), source=name)

    def to_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)

    def replace(self, **changes: Any) -> TrainConfig:
        """A copy with some settings changed (validated)."""
        return TrainConfig.from_dict({**self.to_dict(), **changes}, source="config")


def _valid_target_entropy(value: str | float) -> bool:
    """SB3's forms: "auto" or a finite number."""
    if isinstance(value, str):
        return value == "auto"
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


def _valid_ent_coef(value: str | float) -> bool:
    """SB3's forms: "auto", "auto_X" with X a positive number, or a positive number."""
    if isinstance(value, str):
        head, _, init = value.partition("_")
        if head != "auto":
            return False
        try:
            return not init or 0 < float(init) < float("inf")
        except ValueError:
            return False
    return isinstance(value, (int, float)) and not isinstance(value, bool) and 0 < value < float("inf")
