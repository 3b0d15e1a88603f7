"""Task 1 evaluation: singulate and grasp the target on the ``cubic``, ``task1`` and ``piles`` suites.

Push policies: ``sac`` / ``ddpg`` (shipped as ``policies/push_<algo>.zip`` with the env
configuration they were trained in, or given files), ``random`` and ``heuristic`` (see
:mod:`pushgraspthrow.policies.push`). Every policy sees the same episodes. Per-episode
records keep the row (scenario or visibility class), pushes, grasps, outcome and failure class,
so the paper's Tables II/III can be rebuilt without rerunning.
"""

from __future__ import annotations

import time
from collections import Counter
from collections.abc import Callable
from functools import partial
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from pushgraspthrow.envs.config import MAX_GRASP_ERROR_DEG, MAX_GRASP_ERROR_M, PushGraspConfig, preset
from pushgraspthrow.errors import ConfigError
from pushgraspthrow.eval.parallel import map_chunks
from pushgraspthrow.eval.suites import suite_plan, suite_scenes
from pushgraspthrow.files import read_json
from pushgraspthrow.policies.push import LEARNED, check_residual_scope, make_push_policy
from pushgraspthrow.sim.primitives import ARM_ERROR_DEG, ARM_ERROR_M
from pushgraspthrow.sim.scenario import Scenario
from pushgraspthrow.weights import Policy, load_sb3, shipped_path

if TYPE_CHECKING:  # the envs pull in the grasp network (torch); `pgt report` needs only summarize
    from pushgraspthrow.envs.push_grasp import PushGraspEnv
    from pushgraspthrow.perturb import Perturbations
    from pushgraspthrow.pushing.push import Push
    from pushgraspthrow.pushing.view import View
    from pushgraspthrow.sim.primitives import PrimitiveResult

FAILURES = ("target_out_of_workspace", "inaccurate_grasp", "push_budget_exhausted", "throw_miss", "unstable_simulation")
#: Every evaluation grasps only where the jaws come down clear (the ``evaluated`` preset, with the
#: clear grasp's threshold calibrated in RESULTS.md; PushGrasp-v0's own ``paper`` preset is the paper's
#: rule alone). A learned policy acts in the configuration its provenance names.
EVALUATED = preset("evaluated")
#: Where a learned policy file without provenance is taken to act (the first runs' compact state
#: and target-relative action).
NO_PROVENANCE_ENV = EVALUATED.replace(state="crop", action="target")
#: Where the baselines act: random pushes start 3-12 cm from the target; the rule acts through the
#: residual action, whose zero action is exactly its push (the target action would clip it).
BASELINE_ENV = {"random": NO_PROVENANCE_ENV, "heuristic": EVALUATED.replace(state="crop", action="residual")}


def policy_env_config(algo: str, policy_file: str | Path | None = None) -> PushGraspConfig:
    """The env configuration a policy acts in: for a learned one, the one it was trained in, read
    whole from its provenance (the JSON beside a shipped file, or the ``meta.json`` / ``config.yaml``
    of the training run whose folder, or checkpoint folder, holds the file), on the full arm; for a
    baseline, ``BASELINE_ENV``. Where it is jaw-checked and names no arm error, its grasp is picked
    to withstand the arm's (:func:`with_robust_grasp`)."""
    return with_robust_grasp(_acting_config(algo, policy_file))


def with_robust_grasp(config: PushGraspConfig) -> PushGraspConfig:
    """``config`` with the executed grasp picked to withstand the arm's pose error (``ARM_ERROR_M`` /
    ``ARM_ERROR_DEG``): the grasp decision is the same; the arm goes to the clear grasp whose jaws stay
    clear under most error draws. Training keeps its own (cheaper) best-rated pick."""
    if not config.jaw_check or config.grasp_error_m or config.grasp_error_deg:
        return config
    return config.replace(grasp_error_m=ARM_ERROR_M, grasp_error_deg=ARM_ERROR_DEG)


def _acting_config(algo: str, policy_file: str | Path | None) -> PushGraspConfig:
    """:func:`policy_env_config` before the robust grasp."""
    if algo in BASELINE_ENV:
        return BASELINE_ENV[algo]
    path = Path(policy_file or shipped_path("push", algo))
    if path.with_suffix(".json").is_file():
        meta = read_json(path.with_suffix(".json"), "policy provenance", ConfigError)
        return _trained_env_config(meta.get("env_config"), meta.get("config", {}).get("env_kwargs", {}), path)
    run = _training_run(path)
    if run is None:
        return NO_PROVENANCE_ENV
    meta = read_json(run / "meta.json", "run meta", ConfigError) if (run / "meta.json").is_file() else {}
    return _trained_env_config(meta.get("env_config"), _run_env_kwargs(run), path)


def _training_run(path: Path) -> Path | None:
    """The training run folder holding a policy file (or its checkpoint folder): where its config.yaml is."""
    return next((f for f in (path.parent, path.parent.parent) if (f / "config.yaml").is_file()), None)


def _check_policy_file(suite: str, algo: str, policy_file: str | Path | None, config: PushGraspConfig) -> None:
    """A one-line error for a missing, corrupt or wrong-kind policy file, naming where provenance is
    looked for when there was none."""
    path = Path(policy_file or shipped_path("push", algo))
    try:
        load_sb3(path, algo, make_env(suite, config))
    except ConfigError as err:
        if path.is_file() and not path.with_suffix(".json").is_file() and _training_run(path) is None:
            raise ConfigError(
                f"{err} (no provenance found: the configuration a policy acts in is read from the .json "
                "beside it, or from the config.yaml of the training run whose folder holds it)"
            ) from None
        raise


def _run_env_kwargs(run: Path) -> dict[str, Any]:
    from pushgraspthrow.rl.config import TrainConfig

    return TrainConfig.load(run / "config.yaml").env_kwargs


#: What of a training run's env_kwargs an evaluation keeps where the provenance predates the whole
#: ``env_config`` (or a run still going, which writes it at its end): what shapes the policy's observations,
#: its actions and the grasp decision.
LEGACY_ENV_KEYS = (
    "state",
    "action",
    "drags",
    "jaw_check",
    "grasp_threshold",
    "beta",
    "grasp_core",
    "time_in_state",
    "heightmap_in_state",
    "max_pushes",
)


def _trained_env_config(whole: dict | None, env_kwargs: dict[str, Any], path: Path) -> PushGraspConfig:
    """The whole config a run wrote (evaluated on the full arm), or, for older provenance that holds
    only the settings it named, those over ``NO_PROVENANCE_ENV`` (and, jaw-checked with no threshold
    named, the evaluated one)."""
    if whole is not None:
        return PushGraspConfig.from_dict(whole, f"{path}: env_config").replace(sim="full")
    named = {k: env_kwargs[k] for k in LEGACY_ENV_KEYS if k in env_kwargs}
    config = NO_PROVENANCE_ENV.replace(**{"grasp_threshold": PushGraspConfig().grasp_threshold, **named})
    if config.jaw_check and "grasp_threshold" not in named:
        config = config.replace(grasp_threshold=EVALUATED.grasp_threshold)
    return config


def make_env(suite: str, config: PushGraspConfig, perturbations: Perturbations | None = None) -> PushGraspEnv:
    """PushGraspThrow-v0 for the Task 3 suites, PushGrasp-v0 for the others, in env configuration
    ``config`` (under ``perturbations``, if given)."""
    from pushgraspthrow.envs.push_grasp import PushGraspEnv
    from pushgraspthrow.envs.push_grasp_throw import PushGraspThrowEnv
    from pushgraspthrow.eval.suites import THROW_SUITES

    env_class = PushGraspThrowEnv if suite in THROW_SUITES else PushGraspEnv
    return env_class(config, perturbations=perturbations)


def run_episode(
    env: PushGraspEnv,
    policy: Policy,
    scenario: Scenario | None,
    seed: int | None = None,
    on_step: Callable[[View, Push | None], None] | None = None,
) -> dict[str, Any]:
    """One episode on ``scenario`` (None: one the env draws from its scenes with ``seed``): pushes
    until the env grasps, truncates or loses the target.
    Its record: success, pushes, grasps, actions, failure class, how much of the target was seen
    at the start, and, where it grasped, what the grasp was (:func:`_grasp_record`).
    ``on_step(view, push)``, if given, is called after each step with the view the policy acted
    on and the push or drag made from it (None where the step only grasped)."""
    obs, info = env.reset(seed=seed, options={"scenario": scenario})
    start_visibility = info["visibility"]
    done = False
    while not done:
        view, before = env.view, env.executed
        obs, _, terminated, truncated, info = env.step(policy(obs))
        if on_step is not None:
            on_step(view, env.executed if env.executed is not before else None)
        done = terminated or truncated
    grasps = int(info.get("grasp") is not None)
    record = {
        "success": bool(info["success"]),
        "pushes": int(info["pushes"]),
        "grasps": grasps,
        "actions": int(info["pushes"]) + grasps,
        "failure": info.get("failure"),
        "start_visibility": round(float(start_visibility), 3),
    }
    if grasps:
        record.update(_grasp_record(info))
    delivery = info.get("delivery")
    if delivery is not None:
        record.update(
            basket_distance=round(env.cell.scenario.basket.distance, 4),
            latency=round(info["latency"], 4),
            throw_error=round(float(delivery.info.get("error", np.nan)), 4),
        )
    return record


def grasp_failure(result: PrimitiveResult, held: bool) -> str | None:
    """Why a grasp did not hold the target: the grasp primitive's reason (``blocked``,
    ``nothing_grasped``, ``dropped``, ...), ``other_object`` where it held something else; None if held."""
    if held:
        return None
    return "other_object" if result.reason is None else result.reason.value


def _grasp_record(info: dict[str, Any]) -> dict[str, Any]:
    """What an episode's grasp was: the look it was made from (how much of the target was seen),
    its rating, how far the jaws turned from the network's angle [rad], its opening [m], and why it
    failed (the grasp primitive's reason, or ``other_object`` where it held something else)."""
    grasp, why = info["target_grasp"], grasp_failure(info["grasp"], info["grasped"])
    return {
        "grasp_visibility": round(float(info["visibility"]), 3),
        "grasp_quality": round(grasp.quality, 4),
        "grasp_turn": round(grasp.turn, 4),
        "grasp_width": round(grasp.width, 4),
        "grasp_failure": why,
    }


def _run_chunk(
    suite: str,
    algo: str,
    config: PushGraspConfig,
    policy_file: str | None,
    residual_scope: str,
    perturbations: Perturbations | None,
    episodes: list[tuple[int, str, int, Scenario]],
) -> list[dict[str, Any]]:
    """Episodes of one policy in a fresh env (in a worker process or in this one)."""
    env = make_env(suite, config, perturbations)
    policy = make_push_policy(algo, env, policy_file=policy_file, residual_scope=residual_scope)
    return [
        {"episode": i, "row": row, "seed": seed, **run_episode(env, policy, scenario, seed)}
        for i, row, seed, scenario in episodes
    ]


def check_evaluation(
    episodes: int,
    residual_scope: str = "visible",
    grasp_threshold: float | None = None,
    grasp_error: tuple[float, float] | None = None,
) -> None:
    """Raise a ConfigError for a bad episode count, residual scope, grasp threshold or grasp error."""
    if episodes < 1:
        raise ConfigError(f"--episodes: expected a positive number, got {episodes}")
    check_residual_scope(residual_scope)
    if grasp_threshold is not None and not 0.0 < grasp_threshold < 1.0:
        raise ConfigError(f"--grasp-threshold: expected a number between 0 and 1, got {grasp_threshold}")
    if grasp_error is not None:
        m, deg = grasp_error
        if not (0.0 <= m <= MAX_GRASP_ERROR_M and 0.0 <= deg <= MAX_GRASP_ERROR_DEG):
            raise ConfigError(
                f"--grasp-error: expected M,DEG with M in [0, {MAX_GRASP_ERROR_M}] and DEG in "
                f"[0, {MAX_GRASP_ERROR_DEG:g}], got {m},{deg}"
            )


def grasp_settings(grasp_threshold: float | None, grasp_error: tuple[float, float] | None) -> dict[str, float]:
    """The env settings an evaluation's grasp options change in every policy's configuration."""
    settings = {} if grasp_threshold is None else {"grasp_threshold": float(grasp_threshold)}
    if grasp_error is not None:
        settings.update(grasp_error_m=float(grasp_error[0]), grasp_error_deg=float(grasp_error[1]))
    return settings


def episode_plan(
    suite: str,
    episodes: int,
    seed: int,
    scenarios: list[Scenario] | None = None,
    workers: int = 1,
    progress: bool = True,
    ray: str | None = None,
) -> list[tuple[str, int, Scenario]]:
    """``(row, episode seed, scenario)`` of each episode: ``episodes`` per given scenario, or the suite's
    (drawn over ``workers`` or Ray tasks: a pile takes a second to drop and settle)."""
    if scenarios:
        return [(s.name or f"scenario-{i}", seed + k, s) for i, s in enumerate(scenarios) for k in range(episodes)]
    plan = suite_plan(suite, episodes, seed)
    return map_chunks(partial(suite_scenes, suite), plan, workers, f"{suite} scenes", progress, unit="scene", ray=ray)


def evaluate_push(
    suite: str,
    algos: list[str],
    episodes: int,
    seed: int,
    scenarios: list[Scenario] | None = None,
    policy_files: dict[str, str] | None = None,
    env_config: PushGraspConfig | None = None,
    progress: bool = True,
    workers: int = 1,
    residual_scope: str = "visible",
    grasp_threshold: float | None = None,
    grasp_error: tuple[float, float] | None = None,
    ray: str | None = None,
    perturbations: Perturbations | None = None,
    plan: list[tuple[str, int, Scenario]] | None = None,
) -> tuple[dict[str, Any], dict[str, list[dict[str, Any]]]]:
    """Evaluate push policies on a suite (``episodes`` per row: per scenario for task1, per
    visibility class for piles). Returns the report and the per-episode records per algo.
    ``residual_scope``: where a learned residual's correction is used (``RESIDUAL_SCOPES``);
    ``grasp_threshold``: grasp above this target quality instead of the policy configuration's;
    ``grasp_error``: (m, deg), the arm's pose error the executed grasp is picked to withstand
    (``PushGraspConfig.grasp_error_m`` / ``grasp_error_deg``) instead of the configuration's
    (:func:`policy_env_config`: the arm's; (0, 0): the best-rated clear grasp);
    ``perturbations``: the cell's errors every episode runs under (``perturb``; the same episodes);
    ``plan``: the episodes (:func:`episode_plan`), when already drawn.

    Episode records are the same for any number of ``workers`` (each episode resets with its seed)."""
    check_evaluation(episodes, residual_scope, grasp_threshold, grasp_error)  # before any worker starts
    grasping = grasp_settings(grasp_threshold, grasp_error)
    files = policy_files or {}
    configs = {algo: (env_config or policy_env_config(algo, files.get(algo))).replace(**grasping) for algo in algos}
    for algo in algos:  # a missing, corrupt or wrong-kind policy file fails here, before any work starts
        if algo in LEARNED:
            _check_policy_file(suite, algo, files.get(algo), configs[algo])
    if plan is None:
        plan = episode_plan(suite, episodes, seed, scenarios, workers=workers, progress=progress, ray=ray)
    numbered = [(i, row, s, scenario) for i, (row, s, scenario) in enumerate(plan)]
    results, all_records = [], {}
    for algo in algos:
        config = configs[algo]
        t0 = time.perf_counter()
        records = map_chunks(
            partial(_run_chunk, suite, algo, config, files.get(algo), residual_scope, perturbations),
            numbered,
            workers,
            f"{suite} {algo}",
            progress,
            ray=ray,
        )
        rows = {
            row: summarize([r for r in records if r["row"] == row]) for row in dict.fromkeys(r["row"] for r in records)
        }
        scope = {"residual_scope": residual_scope} if algo in LEARNED and config.action == "residual" else {}
        results.append(
            {
                "suite": suite,
                "algo": algo,
                **summarize(records),
                "rows": rows,
                "env": config.to_dict(),
                **({"perturbations": perturbations.levels()} if perturbations and perturbations.active else {}),
                **scope,
                "wall_s": round(time.perf_counter() - t0, 2),
                "workers": workers,
                **({"ray": ray} if ray else {}),
            }
        )
        all_records[algo] = records
    return {"suite": suite, "seed": seed, "episodes": episodes, "results": results}, all_records


def summarize(records: list[dict[str, Any]]) -> dict[str, Any]:
    """Success rate, average actions and pushes, and failure counts of a set of episodes."""
    ok = np.array([r["success"] for r in records])
    counts = Counter(r["failure"] for r in records if r["failure"])
    return {
        "episodes": len(records),
        "success_rate": float(ok.mean()),
        "avg_actions": float(np.mean([r["actions"] for r in records])),
        "avg_pushes": float(np.mean([r["pushes"] for r in records])),
        "failures": {f: int(counts.get(f, 0)) for f in FAILURES},
    }
