"""SB3 training for every task: SAC or DDPG with checkpoints, resume, TensorBoard and a curve.

A run folder holds:

- ``config.yaml`` (resolved settings), ``meta.json`` (seed, git revision, versions, wall clock),
- ``checkpoint/`` (model with optimiser state, replay buffer, RNG states, step count; written
  atomically every ``checkpoint_every`` steps and at the end or on Ctrl-C),
- ``curve.csv`` and ``curve.png`` (evaluation success rate vs env steps), ``tb/`` (TensorBoard),
- ``model.zip`` (the final policy) and ``best_model.zip`` (the policy at the curve's best evaluation so
  far, the earliest of equals: the training-distribution episodes pick it, never the test seeds).

``resume=True`` continues from ``checkpoint/`` with nothing lost that it held.
"""

from __future__ import annotations

import csv
import dataclasses
import json
import os
import pickle
import random
import shutil
import signal
import threading
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import torch
import torch.nn.functional as F
import yaml
from stable_baselines3 import SAC, TD3
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.monitor import Monitor
from stable_baselines3.common.noise import NormalActionNoise
from stable_baselines3.common.policies import ContinuousCritic
from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv, VecEnv

from pushgraspthrow.errors import ConfigError
from pushgraspthrow.provenance import environment, git_revision, policy_sha256
from pushgraspthrow.rl.config import TrainConfig
from pushgraspthrow.rl.features import FEATURES, NormReLU
from pushgraspthrow.rl.overlap import OverlappedDDPG, OverlappedSAC, flush_updates, overlapping
from pushgraspthrow.rl.policies import POLICIES
from pushgraspthrow.rl.qmap import DoubleDQN

ALGO_CLASSES = {"sac": OverlappedSAC, "ddpg": OverlappedDDPG, "qmap": DoubleDQN}


def evaluate(model: Any, env: gym.Env, episodes: int, seed: int) -> dict[str, float]:
    """Deterministic-policy success rate and mean return over ``episodes`` seeded episodes."""
    successes, returns = [], []
    for i in range(episodes):
        obs, _ = env.reset(seed=seed + i)
        done, ret, info = False, 0.0, {}
        while not done:
            action, _ = model.predict(obs, deterministic=True)
            obs, reward, terminated, truncated, info = env.step(action)
            ret += float(reward)
            done = terminated or truncated
        successes.append(bool(info.get("success", False)))
        returns.append(ret)
    return {"success_rate": float(np.mean(successes)), "mean_return": float(np.mean(returns))}


def zero_actor(model: Any) -> None:
    """Make the actor output the zero action (SAC: mean 0, std 0.2), e.g. to start a residual
    policy as its base controller."""
    with torch.no_grad():
        if isinstance(model, SAC):
            for layer, bias in ((model.actor.mu, 0.0), (model.actor.log_std, float(np.log(0.2)))):
                layer.weight.zero_()
                layer.bias.fill_(bias)
        else:
            last = model.actor.mu[-2]
            last.weight.zero_()
            last.bias.zero_()
            model.actor_target.load_state_dict(model.actor.state_dict())


def _critic_weight_grads(critic: torch.nn.Module, needed: bool) -> None:
    for p in critic.parameters():
        p.requires_grad_(needed)


def _weight_grads_unless_actions_need_grads(critic: torch.nn.Module, inputs: tuple[torch.Tensor, ...]) -> None:
    # The critic's input actions need a gradient only in the actor's loss, which steps the actor alone:
    # the critic's weight gradients there would be thrown away (SAC's first layer is 2515 x 256).
    _critic_weight_grads(critic, not inputs[1].requires_grad)


def _q_value(q_net: torch.nn.Sequential, features: torch.Tensor, actions: torch.Tensor) -> torch.Tensor:
    # SB3's q_net(cat([features, actions])) with the first layer split at the action: where only the
    # action needs a gradient (the actor's loss) the state's part computes none (a 2511 x 256 product)
    first, n = q_net[0], features.shape[1]
    hidden = F.linear(features, first.weight[:, :n]) + F.linear(actions, first.weight[:, n:], first.bias)
    return q_net[1:](hidden)


def _split_first_layers(critic: ContinuousCritic) -> None:
    def forward(obs: torch.Tensor, actions: torch.Tensor) -> tuple[torch.Tensor, ...]:
        with torch.set_grad_enabled(not critic.share_features_extractor):
            features = critic.extract_features(obs, critic.features_extractor)
        return tuple(_q_value(q_net, features, actions) for q_net in critic.q_networks)

    def q1_forward(obs: torch.Tensor, actions: torch.Tensor) -> torch.Tensor:
        with torch.no_grad():
            features = critic.extract_features(obs, critic.features_extractor)
        return _q_value(critic.q_networks[0], features, actions)

    critic.forward, critic.q1_forward = forward, q1_forward


def speed_up_updates(model: Any) -> Any:
    """Make SB3's gradient steps cheaper without changing what they compute: the critic computes no
    weight gradients in the actor's loss (the same updates bit for bit), and SB3's own critic
    (``MlpPolicy``'s) computes its first layer in two parts, so that the actor's loss asks for no
    gradient of the state (the same updates up to float rounding). Hooks are not saved: call it on
    every new or loaded model."""
    critic = model.critic
    if type(critic) is ContinuousCritic:  # the push policies' critics read the action in more places
        _split_first_layers(critic)
    critic.register_forward_pre_hook(_weight_grads_unless_actions_need_grads)  # SAC's actor loss, every critic loss
    if isinstance(model, TD3):  # DDPG's (TD3's) actor loss calls q1_forward alone
        q1_forward = critic.q1_forward

        def q1_forward_without_weight_grads(obs: torch.Tensor, actions: torch.Tensor) -> torch.Tensor:
            _critic_weight_grads(critic, False)
            return q1_forward(obs, actions)

        critic.q1_forward = q1_forward_without_weight_grads
    return model


def policy_kwargs(cfg: TrainConfig) -> dict[str, Any]:
    """SB3 ``policy_kwargs`` for ``cfg``: its ``net_arch`` after its ``features`` extractor (qmap: the
    push-value map's width)."""
    # fused Adam: one kernel per tensor, same update up to float rounding, ~10% of a step
    if cfg.algo == "qmap":
        return {"width": cfg.qmap_width, "optimizer_kwargs": {"fused": True}}
    kwargs: dict[str, Any] = {"net_arch": list(cfg.net_arch), "optimizer_kwargs": {"fused": True}}
    extractor = FEATURES[cfg.features]
    if extractor is not None:
        kwargs["features_extractor_class"] = extractor
    if cfg.layer_norm:
        kwargs["activation_fn"] = NormReLU
    return kwargs


def _env_factory(cfg: TrainConfig) -> Callable[[], gym.Env]:
    def make() -> gym.Env:
        import pushgraspthrow  # noqa: F401  (a fresh subprocess registers the env ids)

        # Monitor: SB3 logs rollout/ep_rew_mean and rollout/success_rate (from info["is_success"])
        return Monitor(gym.make(cfg.env_id, **cfg.env_kwargs))

    return make


def make_vec_env(cfg: TrainConfig) -> VecEnv:
    """The training envs: ``n_envs`` of them, each in its own subprocess when more than one (SB3
    seeds env i with seed + i)."""
    if cfg.n_envs == 1:
        return DummyVecEnv([_env_factory(cfg)])
    return SubprocVecEnv([_env_factory(cfg) for _ in range(cfg.n_envs)], start_method="spawn")


def env_rng_states(env: VecEnv) -> list[dict]:
    """The random generator state of each training env (for an exact resume)."""
    return [g.bit_generator.state for g in env.get_attr("np_random")]


def set_env_rng_states(env: VecEnv, states: list[dict] | dict) -> None:
    """Put back :func:`env_rng_states` (a single dict: a checkpoint of a one-env run)."""
    states = [states] if isinstance(states, dict) else states
    if len(states) != env.num_envs:
        raise ConfigError(f"cannot resume: the checkpoint has {len(states)} env(s), the config {env.num_envs}")
    for i, state in enumerate(states):
        rng = np.random.default_rng()
        rng.bit_generator.state = state
        env.set_attr("np_random", rng, indices=[i])


class _Progress(BaseCallback):
    """Periodic evaluation (curve.csv/png, TensorBoard), atomic checkpoints, and the actor warm-up
    (the actor's weights are put back after every update, before the next action, until
    ``actor_warmup`` steps)."""

    def __init__(self, run: Run) -> None:
        super().__init__()
        self.run = run
        self.frozen: dict[str, torch.Tensor] | None = None
        self.last: int | None = None

    def _on_training_start(self) -> None:
        self.last = self.num_timesteps
        if self.num_timesteps < self.run.config.actor_warmup:
            self.frozen = {k: v.clone() for k, v in self.model.actor.state_dict().items()}

    def _restore_actor(self) -> None:
        if self.frozen is not None:
            self.model.actor.load_state_dict(self.frozen)
            if hasattr(self.model, "actor_target"):
                self.model.actor_target.load_state_dict(self.frozen)
            if self.num_timesteps >= self.run.config.actor_warmup:
                self.frozen = None

    def _on_rollout_start(self) -> None:
        self._restore_actor()

    def _on_training_end(self) -> None:
        flush_updates(self.model)
        self._restore_actor()

    def _on_step(self) -> bool:
        if overlapping(self.model):  # an update came between this step's action and now (``rl.overlap``)
            self._restore_actor()
        cfg, n = self.run.config, self.num_timesteps
        last, self.last = self.last, n  # with n envs the step count moves n at a time
        if last is None:
            return True
        evaluate = n // cfg.eval_every > last // cfg.eval_every
        checkpoint = n // cfg.checkpoint_every > last // cfg.checkpoint_every
        if evaluate or checkpoint:
            flush_updates(self.model)  # what is evaluated or saved has made every update asked for
        if evaluate:
            self.run.record_eval(self.model, self.logger)
        if checkpoint:
            self.run.save_checkpoint(self.model)
        return True


#: What a resumed run may change of its configuration: how long it runs, how often it is evaluated and
#: checkpointed, and on how many threads; not what it learns from or how.
RESCHEDULABLE = frozenset({"total_timesteps", "eval_every", "checkpoint_every", "torch_threads"})


class Run:
    """One training run in ``out_dir`` (see the module docstring)."""

    def __init__(self, config: TrainConfig, out_dir: str | Path) -> None:
        self.config = config
        self.out = Path(out_dir)
        self.ckpt = self.out / "checkpoint"
        self.curve: list[dict[str, float]] = []
        self.wall_before = 0.0  # wall clock spent in earlier (interrupted) sessions of this run
        self.eval_env = gym.make(config.env_id, **config.env_kwargs)

    # ---------------------------------------------------------------- model
    def _new_model(self, env: gym.Env) -> Any:
        cfg = self.config
        kwargs: dict[str, Any] = dict(
            learning_rate=cfg.learning_rate,
            buffer_size=cfg.buffer_size,
            learning_starts=cfg.learning_starts,
            batch_size=cfg.batch_size,
            tau=cfg.tau,
            gamma=cfg.gamma,
            train_freq=cfg.train_freq,
            gradient_steps=cfg.gradient_steps,
            policy_kwargs=policy_kwargs(cfg),
            replay_buffer_kwargs={"handle_timeout_termination": cfg.bootstrap_truncation},
            tensorboard_log=str(self.out / "tb"),
            seed=cfg.seed,
            device="cpu",
            verbose=0,
        )
        if cfg.algo == "sac":
            kwargs["target_update_interval"] = cfg.target_update_interval
            kwargs["ent_coef"] = cfg.ent_coef
            kwargs["target_entropy"] = cfg.target_entropy
        elif cfg.algo == "qmap":
            kwargs.update(
                target_update_interval=cfg.target_update_interval,
                exploration_fraction=cfg.exploration_fraction,
                exploration_initial_eps=cfg.exploration_initial_eps,
                exploration_final_eps=cfg.exploration_final_eps,
                n_steps=cfg.n_steps,
            )
            return ALGO_CLASSES["qmap"](POLICIES[cfg.policy]["qmap"], env, **kwargs)
        else:
            n = env.action_space.shape[0]
            kwargs["action_noise"] = NormalActionNoise(np.zeros(n), cfg.action_noise_sigma * np.ones(n))
        return speed_up_updates(ALGO_CLASSES[cfg.algo](POLICIES[cfg.policy][cfg.algo], env, **kwargs))

    def _load_checkpoint(self, env: gym.Env) -> Any:
        try:
            model = ALGO_CLASSES[self.config.algo].load(
                self.ckpt / "model.zip", env=env, device="cpu", tensorboard_log=str(self.out / "tb")
            )
            if self.config.algo != "qmap":
                speed_up_updates(model)
            model.load_replay_buffer(self.ckpt / "replay_buffer.pkl")
            with open(self.ckpt / "state.pkl", "rb") as f:
                state = pickle.load(f)
        except FileNotFoundError as err:
            raise ConfigError(f"cannot resume: {self.ckpt} is incomplete ({err.filename} missing)") from None
        except (pickle.UnpicklingError, EOFError, ValueError, KeyError) as err:
            raise ConfigError(f"cannot resume: checkpoint in {self.ckpt} is corrupt ({err})") from None
        torch.set_rng_state(state["torch"])
        np.random.set_state(state["numpy"])
        random.setstate(state["random"])
        set_env_rng_states(env, state["env"])
        self.curve, self.wall_before = state["curve"], state["wall_s"]
        return model

    def _check_resumed_config(self) -> None:
        """A run resumes with the configuration it was started with (its ``config.yaml``), its schedule
        (``RESCHEDULABLE``) aside: another one would train the rest of it on another MDP unnoticed."""
        saved_file = self.out / "config.yaml"
        if not saved_file.is_file():
            return
        saved = TrainConfig.load(saved_file)
        changed = [
            f"{f.name} {getattr(saved, f.name)!r} (given {getattr(self.config, f.name)!r})"
            for f in dataclasses.fields(saved)
            if f.name not in RESCHEDULABLE and getattr(saved, f.name) != getattr(self.config, f.name)
        ]
        if changed:
            raise ConfigError(f"cannot resume {self.out}: it was started with {'; '.join(changed)}")

    def save_checkpoint(self, model: Any) -> None:
        """Write model, optimiser, replay buffer and RNG states atomically."""
        tmp = self.out / "checkpoint.tmp"
        shutil.rmtree(tmp, ignore_errors=True)
        tmp.mkdir(parents=True)
        model.save(tmp / "model.zip")
        model.save_replay_buffer(tmp / "replay_buffer.pkl")
        state = {
            "torch": torch.get_rng_state(),
            "numpy": np.random.get_state(),
            "random": random.getstate(),
            "env": env_rng_states(model.get_env()),
            "curve": self.curve,
            "wall_s": self.wall_s,
            "num_timesteps": model.num_timesteps,
        }
        with open(tmp / "state.pkl", "wb") as f:
            pickle.dump(state, f)
        shutil.rmtree(self.ckpt, ignore_errors=True)
        os.replace(tmp, self.ckpt)

    # ---------------------------------------------------------------- curve
    @property
    def wall_s(self) -> float:
        return self.wall_before + (time.perf_counter() - self._t0)

    def record_eval(self, model: Any, logger: Any = None) -> dict[str, float]:
        cfg = self.config
        result = evaluate(model, self.eval_env, cfg.eval_episodes, cfg.eval_seed)
        row = {"env_steps": int(model.num_timesteps), "wall_s": round(self.wall_s, 1), **result}
        if all(row["success_rate"] > r["success_rate"] for r in self.curve):
            model.save(self.out / "best_model.zip")
        self.curve.append(row)
        if logger is not None:
            logger.record("eval/success_rate", result["success_rate"])
            logger.record("eval/mean_return", result["mean_return"])
        self._write_curve()
        return row

    def _write_curve(self) -> None:
        with open(self.out / "curve.csv", "w", newline="") as f:
            writer = csv.DictWriter(f, fieldnames=["env_steps", "wall_s", "success_rate", "mean_return"])
            writer.writeheader()
            writer.writerows(self.curve)
        plot_curve(
            self.curve,
            self.out / "curve.png",
            f"{self.config.env_id} {self.config.algo.upper()} (seed {self.config.seed})",
        )

    def steps_to_threshold(self) -> int | None:
        """Env steps at which the evaluation success first reached the threshold (None: never)."""
        hits = [r["env_steps"] for r in self.curve if r["success_rate"] >= self.config.success_threshold]
        return hits[0] if hits else None

    # ---------------------------------------------------------------- main
    def train(self, resume: bool = False, progress_bar: bool = True) -> Any:
        """Train to ``total_timesteps`` (continuing a checkpoint with ``resume``); returns the model."""
        cfg = self.config
        has_checkpoint = (self.ckpt / "model.zip").exists()
        if resume and not has_checkpoint:  # checked before anything is written: no empty run folder
            raise ConfigError(f"cannot resume: no checkpoint in {self.ckpt}")
        if not resume and has_checkpoint:
            raise ConfigError(f"{self.out} already holds a run; pass --resume to continue it or choose --out")
        if resume:
            self._check_resumed_config()
        torch.set_num_threads(cfg.torch_threads)
        self.out.mkdir(parents=True, exist_ok=True)
        env = make_vec_env(cfg)
        if resume:
            model = self._load_checkpoint(env)
            purge_tensorboard_after(self.out / "tb", model.num_timesteps)
            print(f"resumed from step {model.num_timesteps} ({self.ckpt})")
        else:
            random.seed(cfg.seed)
            np.random.seed(cfg.seed)
            torch.manual_seed(cfg.seed)
            model = self._new_model(env)
            if cfg.actor_init == "zero":
                zero_actor(model)
        if cfg.overlap_updates:
            model.overlap_with(model.get_env())
        (self.out / "config.yaml").write_text(yaml.safe_dump(cfg.to_dict(), sort_keys=False))
        self._git = git_revision()  # the code that trains, recorded before anything can change
        self._t0 = time.perf_counter()
        remaining = cfg.total_timesteps - model.num_timesteps
        try:
            with stop_signals_interrupt():
                if remaining > 0:
                    model.learn(
                        remaining,
                        callback=_Progress(self),
                        reset_num_timesteps=not resume,
                        progress_bar=progress_bar,
                        tb_log_name="run",
                    )
        except KeyboardInterrupt:
            flush_updates(model)
            self.save_checkpoint(model)
            print(f"\ninterrupted at {model.num_timesteps} steps; checkpoint saved, continue with --resume")
            raise
        if not self.curve or self.curve[-1]["env_steps"] != model.num_timesteps:
            self.record_eval(model)
        self.save_checkpoint(model)
        model.save(self.out / "model.zip")
        self._write_meta(model, policy_sha256(self.out / "model.zip"))
        env.close()
        return model

    def _write_meta(self, model: Any, weights: str) -> None:
        meta = {  # the package versions are in "environment" (the shipped policies' older JSONs name three at the top)
            "env_id": self.config.env_id,
            "algo": self.config.algo,
            "seed": self.config.seed,
            "env_steps": int(model.num_timesteps),
            "wall_s": round(self.wall_s, 1),
            "steps_to_threshold": self.steps_to_threshold(),
            "threshold": self.config.success_threshold,
            "final_eval": self.curve[-1],
            "best_eval": max(self.curve, key=lambda r: r["success_rate"]),  # best_model.zip's (the earliest of equals)
            "git": self._git,
            "date": time.strftime("%Y-%m-%d"),
            "policy_sha256": weights,  # provenance.policy_sha256: names the weights once model.zip is gone
            **env_config_entry(self.eval_env),
            "environment": environment(),
        }
        (self.out / "meta.json").write_text(json.dumps(meta, indent=2) + "\n")


def env_config_entry(env: gym.Env) -> dict[str, Any]:
    """``{"env_config": ...}``: the whole resolved configuration of an env that has one (PushGrasp-v0's
    ``envs.config.PushGraspConfig``), which evaluation reads back; ``{}`` for the others."""
    config = getattr(env.unwrapped, "config", None)
    return {"env_config": config.to_dict()} if config is not None else {}


@contextmanager
def stop_signals_interrupt() -> Iterator[None]:
    """While training, SIGTERM (a scheduler's or ``kill``'s stop) and SIGINT (also in a background
    job, whose shell ignores it) raise ``KeyboardInterrupt``, so the run saves its checkpoint."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def stop(signum: int, frame: Any) -> None:
        raise KeyboardInterrupt(signal.Signals(signum).name)

    saved = {sig: signal.signal(sig, stop) for sig in (signal.SIGTERM, signal.SIGINT)}
    try:
        yield
    finally:
        for sig, handler in saved.items():
            signal.signal(sig, handler)


def purge_tensorboard_after(tb_dir: Path, step: int) -> None:
    """Make TensorBoard drop what an interrupted session logged after its last checkpoint (``step``),
    which the resumed session logs again: a purge marker in each run folder (``SummaryWriter``'s
    ``purge_step``), read before the resumed session's events."""
    from torch.utils.tensorboard import SummaryWriter

    for run_dir in sorted(p for p in tb_dir.glob("*") if p.is_dir()):
        SummaryWriter(str(run_dir), purge_step=step + 1).close()


def plot_curve(curve: list[dict[str, float]], path: Path, title: str) -> None:
    """Success rate vs env steps."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 3.5), constrained_layout=True)
    ax.plot([r["env_steps"] for r in curve], [100 * r["success_rate"] for r in curve], marker="o", ms=3)
    ax.set_xlabel("env steps")
    ax.set_ylabel("eval success rate [%]")
    ax.set_ylim(-2, 102)
    ax.grid(alpha=0.3)
    ax.set_title(title)
    fig.savefig(path, dpi=100)
    plt.close(fig)
