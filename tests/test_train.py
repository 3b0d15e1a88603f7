"""Training: run folder contents, checkpoint + resume losing nothing, and config validation."""

from __future__ import annotations

import json
import pickle

import pytest

from pushgraspthrow.errors import ConfigError
from pushgraspthrow.provenance import policy_sha256
from pushgraspthrow.rl.config import TrainConfig
from pushgraspthrow.rl.train import Run, make_vec_env


def _tiny(algo: str, steps: int) -> TrainConfig:
    return TrainConfig.default("throw", algo).replace(
        total_timesteps=steps,
        learning_starts=40,
        batch_size=32,
        eval_every=60,
        eval_episodes=3,
        checkpoint_every=60,
        net_arch=[32, 32],
    )


def test_train_checkpoint_and_resume(tmp_path) -> None:
    out = tmp_path / "run"
    model = Run(_tiny("sac", 60), out).train(progress_bar=False)
    assert len(model.ep_success_buffer) > 0  # the training envs are monitored: rollout/success_rate is logged
    for name in (
        "config.yaml",
        "meta.json",
        "curve.csv",
        "curve.png",
        "model.zip",
        "checkpoint/model.zip",
        "checkpoint/replay_buffer.pkl",
        "checkpoint/state.pkl",
    ):
        assert (out / name).is_file(), name
    with open(out / "checkpoint/replay_buffer.pkl", "rb") as f:
        assert pickle.load(f).size() == 60
    assert (out / "best_model.zip").is_file()  # the best evaluation's policy (here the only one)
    meta = json.loads((out / "meta.json").read_text())  # the run's provenance, each version named once
    assert meta["best_eval"] == max(meta["final_eval"], meta["best_eval"], key=lambda r: r["success_rate"])
    assert meta["env_steps"] == 60 and meta["git"] and meta["environment"]["stable-baselines3"]
    assert meta["policy_sha256"] == policy_sha256(out / "model.zip")  # names the weights without the file
    assert meta["environment"]["torch"] and not {"torch", "stable_baselines3", "pushgraspthrow"} & set(meta)
    with pytest.raises(ConfigError, match="--resume"):
        Run(_tiny("sac", 120), out).train(progress_bar=False)
    _log_after_the_checkpoint(out / "tb" / "run_1", step=90)  # as a session killed before its next checkpoint
    run = Run(_tiny("sac", 120), out)
    model = run.train(resume=True, progress_bar=False)
    assert model.num_timesteps == 120
    assert model.replay_buffer.size() == 120  # the first 60 transitions were kept
    assert [r["env_steps"] for r in run.curve] == [60, 120]
    best = max(run.curve, key=lambda r: r["success_rate"])  # the earliest of equals, as best_model.zip's
    assert json.loads((out / "meta.json").read_text())["best_eval"] == best
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    logged = EventAccumulator(str(out / "tb" / "run_1"))
    logged.Reload()
    scalars = logged.Tags()["scalars"]
    assert "lost/marker" not in scalars or not logged.Scalars("lost/marker")  # logged past step 60: purged
    steps = [e.step for e in logged.Scalars("time/fps")]
    assert steps == sorted(set(steps)) and steps[-1] > 60  # each step once, the resumed session's included


def _log_after_the_checkpoint(run_dir, step: int) -> None:
    from torch.utils.tensorboard import SummaryWriter

    with SummaryWriter(str(run_dir)) as writer:
        writer.add_scalar("lost/marker", 1.0, step)


def test_resume_without_checkpoint_is_a_clear_error(tmp_path) -> None:
    with pytest.raises(ConfigError, match="no checkpoint"):
        Run(_tiny("ddpg", 60), tmp_path / "none").train(resume=True, progress_bar=False)
    assert not (tmp_path / "none").exists()  # nothing written for a run that never started


def test_a_run_resumes_only_with_its_own_config(tmp_path) -> None:
    """Resumed with another config (a sweep rerun with a changed file, the Python API), a run refuses
    and names what differs; its schedule (total_timesteps, ...) may change, to extend or finish it."""
    out = tmp_path / "run"
    Run(_tiny("ddpg", 60), out).train(progress_bar=False)
    with pytest.raises(ConfigError, match=r"started with batch_size 32 \(given 16\)"):
        Run(_tiny("ddpg", 120).replace(batch_size=16), out).train(resume=True, progress_bar=False)
    assert TrainConfig.load(out / "config.yaml") == _tiny("ddpg", 60)  # nothing written by the refusal


def test_corrupt_checkpoint_is_a_clear_error(tmp_path) -> None:
    out = tmp_path / "run"
    Run(_tiny("ddpg", 60), out).train(progress_bar=False)
    (out / "checkpoint/state.pkl").write_bytes(b"garbage")
    with pytest.raises(ConfigError, match="corrupt"):
        Run(_tiny("ddpg", 120), out).train(resume=True, progress_bar=False)


@pytest.mark.parametrize(
    ("change", "match"),
    [
        ({"algo": "ppo"}, "algo"),
        ({"batch_size": 0}, "batch_size"),
        ({"learning_rate": -1}, "learning_rate"),
        ({"nonsense": 1}, "unknown setting"),
        ({"bootstrap_truncation": "no"}, "bootstrap_truncation"),
        ({"ent_coef": "auto_zero"}, "ent_coef"),
        ({"ent_coef": "auto_-0.1"}, "ent_coef"),
        ({"ent_coef": float("nan")}, "ent_coef"),
        ({"target_entropy": "low"}, "target_entropy"),
        ({"target_entropy": float("-inf")}, "target_entropy"),
        ({"target_entropy": True}, "target_entropy"),
    ],
)
def test_bad_configs(change, match: str) -> None:
    with pytest.raises(ConfigError, match=match):
        TrainConfig.default("throw", "sac").replace(**change)


def test_sac_entropy_coefficient_forms() -> None:
    for value in ("auto", "auto_0.1", 0.05):
        assert TrainConfig.default("push", "sac").replace(ent_coef=value).ent_coef == value


def test_sac_target_entropy_reaches_sb3(tmp_path) -> None:
    """``target_entropy`` is SB3's: the default -dim(action), or the config's number."""
    for value in ("auto", -8):
        config = _tiny("sac", 60).replace(target_entropy=value)
        env = make_vec_env(config)
        want = -float(env.action_space.shape[0]) if value == "auto" else value
        assert Run(config, tmp_path / str(value))._new_model(env).target_entropy == pytest.approx(want)
        env.close()


def test_bad_config_file(tmp_path) -> None:
    (tmp_path / "c.yaml").write_text("env_id: [unclosed")
    with pytest.raises(ConfigError, match="not valid YAML"):
        TrainConfig.load(tmp_path / "c.yaml")
    with pytest.raises(ConfigError, match="no default config"):
        TrainConfig.default("push", "td3")


@pytest.mark.parametrize(("name", "obs_dim"), [("push_sac", 5012), ("push_ddpg", 5012)])
def test_push_configs_build_the_paper_env(name: str, obs_dim: int) -> None:
    """The paper's state, plus the push count and the heightmap that only the critic reads (``policy: push_frame``)."""
    import gymnasium as gym

    task, algo = name.split("_")
    config = TrainConfig.default(task, algo)
    assert (config.learning_rate, config.batch_size, config.gamma, config.tau, config.net_arch) == (
        3e-4,
        256,
        0.99,
        0.005,
        [256, 256],
    )  # the paper's hyperparameters
    env = gym.make(config.env_id, **config.env_kwargs)
    assert env.observation_space.shape == (obs_dim,) and config.policy == "push_frame"


def test_named_crop_config_is_compact() -> None:
    from importlib import resources

    import gymnasium as gym

    path = resources.files("pushgraspthrow").joinpath("rl", "configs", "push_sac-crop.yaml")
    config = TrainConfig.load(str(path))
    assert gym.make(config.env_id, **config.env_kwargs).observation_space.shape == (523,)


@pytest.mark.parametrize("algo", ["sac", "ddpg"])
def test_zero_actor_init_and_warmup_keep_the_actor_at_zero(tmp_path, algo: str) -> None:
    import numpy as np

    config = _tiny(algo, 60).replace(actor_init="zero", actor_warmup=100, learning_starts=20)
    run = Run(config, tmp_path / "run")
    model = run.train(progress_bar=False)
    obs, _ = run.eval_env.reset(seed=0)
    np.testing.assert_array_equal(model.predict(obs, deterministic=True)[0], np.zeros(4))  # still the base policy
    trained = Run(config.replace(actor_warmup=20, total_timesteps=60), tmp_path / "run2").train(progress_bar=False)
    assert np.abs(trained.predict(obs, deterministic=True)[0]).max() > 0  # after the warm-up the actor learns
    with pytest.raises(ConfigError, match="actor_init"):
        config.replace(actor_init="ones")


def test_residual_configs_start_from_the_rule() -> None:
    from importlib import resources

    import gymnasium as gym

    for algo in ("sac", "ddpg"):
        path = resources.files("pushgraspthrow").joinpath("rl", "configs", f"push_{algo}-residual.yaml")
        config = TrainConfig.load(str(path))
        assert config.env_kwargs["action"] == "residual" and config.actor_init == "zero"
        assert gym.make(config.env_id, **config.env_kwargs).observation_space.shape == (528,)


@pytest.mark.slow
def test_two_env_training_in_subprocesses_checkpoints_and_resumes(tmp_path) -> None:
    config = _tiny("ddpg", 80).replace(n_envs=2, gradient_steps=-1, eval_every=40, checkpoint_every=40)
    out = tmp_path / "run"
    Run(config, out).train(progress_bar=False)
    with open(out / "checkpoint/state.pkl", "rb") as f:
        assert len(pickle.load(f)["env"]) == 2  # each env's generator, for the resume
    run = Run(config.replace(total_timesteps=160), out)
    model = run.train(resume=True, progress_bar=False)
    assert model.num_timesteps == 160 and model.replay_buffer.size() * 2 == 160  # (buffer rows hold 2 envs)
    assert [r["env_steps"] for r in run.curve] == [40, 80, 120, 160]
    with pytest.raises(ConfigError, match="gradient_steps"):
        config.replace(gradient_steps=0)


def _pendulum_model(algo: str, fast: bool, learn: int = 60, own_critic: bool = False):
    """A small SB3 model learning Pendulum-v1; ``own_critic``: its critic is of a subclass of SB3's
    (as the push policies' are), which ``speed_up_updates`` leaves unsplit."""
    import gymnasium as gym
    import numpy as np
    from stable_baselines3 import DDPG, SAC
    from stable_baselines3.common.policies import ContinuousCritic

    from pushgraspthrow.rl.train import speed_up_updates

    np.random.seed(0)
    model = {"sac": SAC, "ddpg": DDPG}[algo](
        "MlpPolicy",
        gym.make("Pendulum-v1"),
        learning_starts=0,
        batch_size=16,
        seed=0,
        policy_kwargs={"net_arch": [16, 16]},
        device="cpu",
    )
    if own_critic:
        for critic in (model.critic, model.critic_target):
            critic.__class__ = type("OwnCritic", (ContinuousCritic,), {})
    if fast:
        speed_up_updates(model)
    if learn:
        model.learn(learn)
    return model


@pytest.mark.parametrize("algo", ["sac", "ddpg"])
def test_sped_up_gradient_steps_make_sb3s_updates(algo: str) -> None:
    import torch

    untrained = [p.detach().clone() for p in _pendulum_model(algo, False, learn=0).critic.parameters()]
    stock, fast = _pendulum_model(algo, False), _pendulum_model(algo, True)
    assert not any(torch.equal(a, b) for a, b in zip(untrained, fast.critic.parameters()))  # it learns
    for a, b in zip(stock.policy.parameters(), fast.policy.parameters(), strict=True):
        assert torch.allclose(a, b, atol=1e-6)  # the split first layer differs by float rounding only
    obs, actions = torch.randn(8, 3), torch.rand(8, 1, requires_grad=True)
    fast_actions = actions.detach().clone().requires_grad_(True)
    q_stock, q_fast = stock.critic.q1_forward(obs, actions), fast.critic.q1_forward(obs, fast_actions)
    assert torch.allclose(q_stock, q_fast, atol=1e-6)
    q_stock.sum().backward()
    q_fast.sum().backward()  # the actor's loss: the action's gradient, as SB3's critic gives it
    assert torch.allclose(actions.grad, fast_actions.grad, atol=1e-6) and actions.grad.abs().sum() > 0


@pytest.mark.parametrize("algo", ["sac", "ddpg"])
def test_skipped_critic_weight_grads_make_sb3s_updates_bit_for_bit(algo: str) -> None:
    """Without the split first layer (a critic of its own), the sped-up updates are SB3's exactly."""
    import torch

    stock, fast = _pendulum_model(algo, False, own_critic=True), _pendulum_model(algo, True, own_critic=True)
    untrained = _pendulum_model(algo, False, learn=0, own_critic=True)
    assert not all(torch.equal(a, b) for a, b in zip(untrained.policy.parameters(), fast.policy.parameters()))
    assert all(torch.equal(a, b) for a, b in zip(stock.policy.parameters(), fast.policy.parameters(), strict=True))


@pytest.mark.slow
def test_overlapped_updates_make_every_update_deterministically(tmp_path) -> None:
    """With ``overlap_updates`` a 2-env run makes as many gradient steps as SB3's turn-taking, the
    same ones each time, and resumes."""
    config = _tiny("sac", 80).replace(n_envs=2, gradient_steps=-1, eval_every=40, checkpoint_every=40)
    models = {
        name: Run(cfg, tmp_path / name).train(progress_bar=False)
        for name, cfg in (
            ("sync", config),
            ("overlap", config.replace(overlap_updates=True)),
            ("again", config.replace(overlap_updates=True)),
        )
    }
    assert models["overlap"]._n_updates == models["sync"]._n_updates == 80 - 40  # one per env step after 40
    same = zip(models["overlap"].policy.parameters(), models["again"].policy.parameters(), strict=True)
    assert all(a.equal(b) for a, b in same)  # deterministic under its seed
    differ = zip(models["overlap"].policy.parameters(), models["sync"].policy.parameters(), strict=True)
    assert not all(a.equal(b) for a, b in differ)  # the updates came one env step behind: not SB3's
    run = Run(config.replace(overlap_updates=True, total_timesteps=120), tmp_path / "overlap")
    assert run.train(resume=True, progress_bar=False)._n_updates == 120 - 40


def test_overlapped_updates_need_env_subprocesses() -> None:
    with pytest.raises(ConfigError, match="overlap_updates: needs n_envs >= 2"):
        _tiny("sac", 80).replace(overlap_updates=True)


@pytest.mark.slow
@pytest.mark.parametrize("stop", ["SIGTERM", "SIGINT"])
def test_a_stopped_background_run_saves_its_checkpoint(stop: str, tmp_path) -> None:
    """A run stopped by a scheduler or ``kill`` (SIGTERM; SIGINT, which a background job's shell
    ignores) saves its checkpoint and exits 130, ready for --resume."""
    import signal
    import subprocess
    import sys
    import time

    import yaml

    config = tmp_path / "tiny.yaml"
    config.write_text(yaml.safe_dump(_tiny("ddpg", 100_000).to_dict()))
    out = tmp_path / "run"
    argv = [
        sys.executable,
        "-m",
        "pushgraspthrow.cli",
        "train",
        "throw",
        "--config",
        str(config),
        "--out",
        str(out),
        "--no-progress",
    ]
    proc = subprocess.Popen(
        argv,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_IGN),
    )  # as a background job
    deadline = time.time() + 300
    while not (out / "checkpoint" / "state.pkl").exists() and time.time() < deadline:
        time.sleep(0.5)
    time.sleep(2)
    proc.send_signal(getattr(signal, stop))
    output, _ = proc.communicate(timeout=120)
    assert proc.returncode == 130, output
    assert "checkpoint saved, continue with --resume" in output
    with open(out / "checkpoint" / "state.pkl", "rb") as f:
        assert pickle.load(f)["num_timesteps"] > 60


@pytest.mark.parametrize("bootstrap", [True, False])
def test_bootstrap_truncation_sets_how_the_replay_buffer_treats_time_limits(bootstrap: bool, tmp_path) -> None:
    """False: a time-limit truncation ends the return (stored as done), as the paper's push limit does."""
    model = Run(_tiny("sac", 60).replace(bootstrap_truncation=bootstrap), tmp_path / "run").train(progress_bar=False)
    assert model.replay_buffer.handle_timeout_termination is bootstrap
    assert TrainConfig.default("push", "sac").bootstrap_truncation is False  # the paper configuration


def test_evaluation_rebuilds_the_env_config_a_run_trained_in(tmp_path) -> None:
    """The whole env config goes from the YAML to the env to the run's provenance, and evaluation reads
    it back identical (on the full arm)."""
    import gymnasium as gym

    from pushgraspthrow.eval.push import policy_env_config, with_robust_grasp

    config = TrainConfig.default("push", "ddpg").replace(
        total_timesteps=10, learning_starts=5, batch_size=4, eval_every=10, eval_episodes=1, checkpoint_every=10,
        net_arch=[8, 8], buffer_size=20,
        env_kwargs={**TrainConfig.default("push", "ddpg").env_kwargs, "grasp_threshold": 0.3, "max_pushes": 3},
    )  # fmt: skip
    out = tmp_path / "run"
    Run(config, out).train(progress_bar=False)
    trained = gym.make(config.env_id, **config.env_kwargs).unwrapped.config
    assert json.loads((out / "meta.json").read_text())["env_config"] == trained.to_dict()
    rebuilt = policy_env_config("ddpg", out / "model.zip")
    assert rebuilt == with_robust_grasp(trained.replace(sim="full"))  # and the evaluation's grasp pick
    assert rebuilt.grasp_threshold == 0.3 and rebuilt.max_pushes == 3


def test_evaluation_reads_a_running_runs_observation_settings(tmp_path) -> None:
    """A snapshot of a run still going (config.yaml, no meta.json yet) is evaluated with the observation it
    trained on: the push count and the heightmap of the paper-MDP configurations included."""
    import yaml

    from pushgraspthrow.eval.push import policy_env_config

    config = TrainConfig.default("push", "sac")
    assert config.env_kwargs["heightmap_in_state"] and config.env_kwargs["time_in_state"]
    (tmp_path / "snapshots").mkdir()
    (tmp_path / "config.yaml").write_text(yaml.safe_dump(config.to_dict(), sort_keys=False))
    rebuilt = policy_env_config("sac", tmp_path / "snapshots" / "step_5000.zip")
    assert rebuilt.heightmap_in_state and rebuilt.time_in_state and rebuilt.sim == "full"


def test_critic_probe_reads_each_pushs_return_and_index() -> None:
    """``benchmarks/critic_vs_returns.py``: the discounted return after each transition, episode by episode."""
    import importlib.util
    from pathlib import Path

    import numpy as np

    path = Path(__file__).resolve().parents[1] / "benchmarks" / "critic_vs_returns.py"
    spec = importlib.util.spec_from_file_location("critic_vs_returns", path)
    probe = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(probe)
    rewards, dones = np.array([-0.1, -0.1, 1.0, -0.1, 1.0]), np.array([0, 0, 1, 0, 1], bool)
    returns, index = probe.episode_returns(rewards, dones, 0.5)
    np.testing.assert_allclose(returns, [-0.1 - 0.05 + 0.25, -0.1 + 0.5, 1.0, -0.1 + 0.5, 1.0])
    assert index.tolist() == [0, 1, 2, 0, 1]


@pytest.mark.parametrize("algo", ["sac", "ddpg"])
def test_household_throw_configs_build_the_informed_env(algo: str) -> None:
    import gymnasium as gym

    config = TrainConfig.default("throw", f"{algo}-household")
    paper = TrainConfig.default("throw", algo)
    assert config.replace(env_kwargs={}) == paper  # only the env differs from the paper configuration
    assert config.env_kwargs["object_pool"] == 128
    env = gym.make(config.env_id, **{**config.env_kwargs, "object_pool": 2}).unwrapped  # a quick pool
    assert env.observation_space.shape == (16,) and env.objects == "household"


def test_a_snapshot_of_a_run_ships_with_its_provenance(tmp_path, monkeypatch, capsys) -> None:
    """``tools/ship_policy.py --snapshot`` ships a kept copy of an earlier checkpoint, naming its env steps
    and the curve's evaluation at them; a file outside the run's snapshots/ is refused."""
    import importlib.util
    import shutil
    import sys
    from pathlib import Path

    spec = importlib.util.spec_from_file_location("ship_policy", Path(__file__).parents[1] / "tools" / "ship_policy.py")
    ship_policy = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(ship_policy)
    monkeypatch.setattr(ship_policy, "POLICIES", tmp_path / "policies")
    (tmp_path / "policies").mkdir()
    out = tmp_path / "run"
    Run(_tiny("sac", 120), out).train(progress_bar=False)
    (out / "snapshots").mkdir()
    shutil.copy(out / "best_model.zip", out / "snapshots" / "best.zip")
    best = json.loads((out / "meta.json").read_text())["best_eval"]
    monkeypatch.setattr(
        sys, "argv", ["ship_policy", str(out), "throw_x", "--snapshot", str(out / "snapshots/best.zip")]
    )
    ship_policy.main()
    shipped = json.loads((tmp_path / "policies" / "throw_x.json").read_text())["shipped_weights"]
    assert shipped == {"file": "snapshots/best.zip", "env_steps": best["env_steps"], "eval": best}
    assert policy_sha256(tmp_path / "policies" / "throw_x.zip") == policy_sha256(out / "best_model.zip")
    monkeypatch.setattr(sys, "argv", ["ship_policy", str(out), "throw_x", "--snapshot", str(out / "model.zip")])
    with pytest.raises(SystemExit) as stop:
        ship_policy.main()
    assert stop.value.code == 2 and "--snapshot: " in capsys.readouterr().err  # argparse's one-line error


def _shipped_configs() -> list[str]:
    from importlib import resources

    return sorted(p.name for p in resources.files("pushgraspthrow").joinpath("rl", "configs").iterdir())


@pytest.mark.parametrize("name", _shipped_configs())
def test_every_shipped_config_loads(name: str) -> None:
    """Each named config's training settings are valid, and a push config's env settings build its env (a
    throw env takes ~30 s to build, too long to build each)."""
    from importlib import resources

    import gymnasium as gym

    config = TrainConfig.load(str(resources.files("pushgraspthrow").joinpath("rl", "configs", name)))
    if name.startswith("push_"):
        gym.make(config.env_id, **config.env_kwargs).close()
