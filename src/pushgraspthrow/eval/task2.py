"""Task 2 evaluation: throw into randomly placed baskets, learned policies beside baselines.

Policies: ``sac`` / ``ddpg`` (shipped or given files), ``kernel`` (the taught kernel, no
residual) and ``ballistic`` (projectile-motion baseline). Every policy sees the same baskets and
latencies (episode ``i`` uses seed ``seed + i``). Per-episode records are kept so tables and
plots can be rebuilt without rerunning.
"""

from __future__ import annotations

import inspect
import math
import time
from functools import partial
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

from pushgraspthrow.envs.throw import ThrowEnv
from pushgraspthrow.errors import ConfigError
from pushgraspthrow.eval.parallel import map_chunks
from pushgraspthrow.files import read_json, write_jsonl
from pushgraspthrow.perturb import THROW_PERTURBATIONS, Perturbations
from pushgraspthrow.policies.throw import make_throw_policy
from pushgraspthrow.sim.scenario import BasketSpec
from pushgraspthrow.weights import Policy


def load_baskets(path: str | Path) -> list[BasketSpec]:
    """Basket positions from a JSON file: ``{"baskets": [{"pos": [x, y], "yaw": 0.0}, ...]}``."""
    from pushgraspthrow.sim.scenario import Scenario, _parse_basket

    data = read_json(path, "scenarios", ConfigError)
    if isinstance(data, dict) and data.get("format") == "pushgraspthrow-scenario":
        scenario = Scenario.from_dict(data, source=str(path))
        if scenario.basket is None:
            raise ConfigError(f"{path}: the scenario has no basket")
        return [scenario.basket]
    if not isinstance(data, dict) or not isinstance(data.get("baskets"), list) or not data["baskets"]:
        raise ConfigError(f'{path}: expected {{"baskets": [{{"pos": [x, y]}}, ...]}} or a scenario file')
    return [_parse_basket(b, f"{path}.baskets[{i}]") for i, b in enumerate(data["baskets"])]


def run_episodes(policy: Policy, env: ThrowEnv, episodes: int | list[int], seed: int) -> list[dict[str, Any]]:
    """One record per throw (episodes ``0 .. episodes - 1``, or the listed ones): basket, latency,
    executed parameters, outcome. Episode i uses seed + i and the i-th of the env's fixed baskets."""
    records = []
    for i in range(episodes) if isinstance(episodes, int) else episodes:
        env._episode = i  # a fixed basket list is indexed by the episode
        obs, _ = env.reset(seed=seed + i)
        _, reward, _, _, info = env.step(policy(obs))
        b = info["basket"]
        rest = info.get("rest_pos")
        records.append(
            {
                "episode": i,
                "seed": seed + i,
                "object": info["object"],
                "basket": list(b.pos),
                "basket_distance": round(b.distance, 4),
                "latency": round(info["latency"], 4),
                "params": [round(p, 5) for p in info["params"]],
                "success": info["success"],
                "reward": round(float(reward), 5),
                "error": round(info.get("error", math.nan), 5),
                "landing_pos": info.get("landing_pos"),
                "rest_pos": rest,
            }
        )
    return records


def _by_object(records: list[dict[str, Any]]) -> dict[str, list[dict[str, Any]]]:
    """Records by the class of object thrown, classes in name order (records before the field: cubes)."""
    out: dict[str, list[dict[str, Any]]] = {}
    for r in records:
        out.setdefault(r.get("object", "cube"), []).append(r)
    return dict(sorted(out.items()))


def summarize(records: list[dict[str, Any]], algo: str, suite: str, wall_s: float) -> dict[str, Any]:
    """The DESIGN.md evaluation fields for one policy's records."""
    success = np.array([r["success"] for r in records])
    errors = np.array([r["error"] for r in records])
    by_object = {k: float(np.mean([r["success"] for r in recs])) for k, recs in _by_object(records).items()}
    return {
        "suite": suite,
        "algo": algo,
        "episodes": len(records),
        "success_rate": float(success.mean()),
        "avg_actions": 1.0,
        "avg_pushes": 0.0,
        "failures": {"throw_miss": int((~success).sum())},
        "landing_error_mean": float(np.nanmean(errors)),
        "landing_error_median": float(np.nanmedian(errors)),
        **({"success_by_object": by_object} if list(by_object) != ["cube"] else {}),
        "wall_s": round(wall_s, 2),
    }


def _throws(
    algo: str, policy_file: str | None, env_kwargs: dict[str, Any], seed: int, indices: list[int]
) -> list[dict[str, Any]]:
    """Throws ``indices`` of one policy in a fresh env (in a worker process or in this one)."""
    env: ThrowEnv = gym.make("pushgraspthrow/Throw-v0", **env_kwargs).unwrapped
    records = run_episodes(make_throw_policy(algo, env, policy_file), env, indices, seed)
    env.close()
    return records


def evaluate_task2(
    algos: list[str], episodes: int, seed: int, out_dir: str | Path | None = None, **settings: Any
) -> dict[str, Any]:
    """Evaluate each policy on the same throws (:func:`play_task2`, with its ``settings``) and write the
    records and plots to ``out_dir`` (records do not depend on ``workers``)."""
    report, all_records = play_task2(algos, episodes, seed, **settings)
    if out_dir is not None:
        out, suite = Path(out_dir), report["suite"]
        out.mkdir(parents=True, exist_ok=True)
        for algo, records in all_records.items():
            write_jsonl(out / f"{suite}_{algo}_seed{seed}.jsonl", records)
        half_size = report.get("throw_env", {}).get("basket_half_size", PAPER_THROW["basket_half_size"])
        plot_task2(all_records, out, suite, seed, half_size)
    return report


def play_task2(
    algos: list[str],
    episodes: int,
    seed: int,
    latency: bool = True,
    baskets: list[BasketSpec] | None = None,
    policy_files: dict[str, str] | None = None,
    workers: int = 1,
    progress: bool = False,
    ray: str | None = None,
    perturbations: Perturbations | None = None,
    throw_env: dict[str, Any] | None = None,
) -> tuple[dict[str, Any], dict[str, list[dict[str, Any]]]]:
    """Throw each policy on the same throws; nothing written: the report and the records by policy.
    ``workers`` / ``ray``: where the throws run (the records do not depend on it); ``perturbations``:
    Throw-v0's (``perturb.THROW_PERTURBATIONS``) on every throw; ``throw_env``: more Throw-v0 settings
    (``objects``, ``grasp_offset``, ``grasp_turn_deg``, ``basket_half_size``, ``state``), each named in the
    suite where it departs from the paper's."""
    settings = dict(throw_env or {})
    env_kwargs: dict[str, Any] = {"baskets": baskets, **({} if latency else {"latency": (0.0, 0.0)}), **settings}
    if perturbations is not None and perturbations.active:
        unused = sorted(set(perturbations.active) - set(THROW_PERTURBATIONS))
        if unused:
            raise ConfigError(f"--perturb: Throw-v0 perturbs only {list(THROW_PERTURBATIONS)}, not {unused}")
        env_kwargs["perturbations"] = perturbations
    suite = task2_suite_name(latency, settings)
    files = policy_files or {}
    for algo in algos:  # unknown names and unreadable files fail here, before any work starts
        if algo != "ballistic":
            make_throw_policy(algo, None, files.get(algo), settings.get("state"))
    results, all_records = [], {}
    for algo in algos:
        t0 = time.perf_counter()
        records = map_chunks(
            partial(_throws, algo, files.get(algo), env_kwargs, seed),
            list(range(episodes)),
            workers,
            f"{suite} {algo}",
            progress,
            unit="throw",
            ray=ray,
        )
        results.append(summarize(records, algo, suite, time.perf_counter() - t0))
        all_records[algo] = records
    perturbed = {"perturbations": perturbations.levels()} if perturbations is not None and perturbations.active else {}
    extra = {"throw_env": settings} if settings else {}
    report = {"suite": suite, "seed": seed, "episodes": episodes, "latency": latency, **perturbed, **extra}
    return {**report, "results": results}, all_records


#: The settings a Task 2 suite may change, at Throw-v0's defaults (the paper's configuration).
PAPER_THROW = {
    name: inspect.signature(ThrowEnv).parameters[name].default
    for name in ("objects", "grasp_offset", "grasp_turn_deg", "basket_half_size", "state")
}


def task2_suite_name(latency: bool, settings: dict[str, Any]) -> str:
    """``task2``, with ``-no-latency`` and each setting that departs from the paper's (``-household``,
    ``-basket0.10``, ``-offset0.010``, ``-turn15``, ``-informed``) appended."""
    unknown = set(settings) - set(PAPER_THROW)
    if unknown:
        raise ConfigError(f"throw_env: unknown settings {sorted(unknown)}; expected some of {sorted(PAPER_THROW)}")
    changed = {k: v for k, v in settings.items() if v != PAPER_THROW[k]}
    parts = ["task2", *([] if latency else ["no-latency"])]
    parts += [changed["objects"]] if "objects" in changed else []
    parts += [f"basket{changed['basket_half_size']:.2f}"] if "basket_half_size" in changed else []
    parts += [f"offset{changed['grasp_offset']:.3f}"] if "grasp_offset" in changed else []
    parts += [f"turn{changed['grasp_turn_deg']:g}"] if "grasp_turn_deg" in changed else []
    parts += [changed["state"]] if "state" in changed else []
    return "-".join(parts)


def plot_task2(
    all_records: dict[str, list[dict[str, Any]]], out: Path, suite: str, seed: int, basket_half_size: float = 0.15
) -> None:
    """Landing points relative to the basket, and success rate vs basket distance."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5), constrained_layout=True)
    ax = axes[0]
    for algo, records in all_records.items():
        rel = np.array([[r["rest_pos"][0] - r["basket"][0], r["rest_pos"][1] - r["basket"][1]] for r in records])
        ax.scatter(rel[:, 0], rel[:, 1], s=6, alpha=0.6, label=algo)
    ax.add_patch(plt.Circle((0, 0), basket_half_size, fill=False, color="k", lw=1.5))
    ax.set_xlim(-0.8, 0.8)
    ax.set_ylim(-0.8, 0.8)
    ax.set_aspect("equal")
    ax.set_xlabel("rest x - basket x [m]")
    ax.set_ylabel("rest y - basket y [m]")
    ax.set_title("where the object came to rest (circle: basket cylinder)")
    ax.legend()
    ax = axes[1]
    bins = np.linspace(1.0, 1.6, 7)
    for algo, records in all_records.items():
        d = np.array([r["basket_distance"] for r in records])
        s = np.array([r["success"] for r in records], dtype=float)
        idx = np.clip(np.digitize(d, bins) - 1, 0, len(bins) - 2)
        rates = [s[idx == k].mean() * 100 if np.any(idx == k) else np.nan for k in range(len(bins) - 1)]
        ax.plot((bins[:-1] + bins[1:]) / 2, rates, marker="o", label=algo)
    ax.set_xlabel("basket distance from the robot [m]")
    ax.set_ylabel("success rate [%]")
    ax.set_ylim(-2, 102)
    ax.grid(alpha=0.3)
    ax.set_title(f"{suite}, seed {seed}")
    ax.legend()
    fig.savefig(out / f"{suite}_seed{seed}.png", dpi=100)
    plt.close(fig)
    if len(_by_object([r for records in all_records.values() for r in records])) > 1:
        plot_errors_by_object(all_records, out / f"{suite}_seed{seed}_by_object.png", basket_half_size)


def plot_errors_by_object(all_records: dict[str, list[dict[str, Any]]], path: Path, basket_half_size: float) -> None:
    """Landing error (rest point to basket centre) per thrown object class, one box per policy and class."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    kinds = list(_by_object([r for records in all_records.values() for r in records]))
    fig, ax = plt.subplots(figsize=(max(6, 1.6 * len(kinds) * len(all_records)), 4.5), constrained_layout=True)
    width = 0.8 / len(all_records)
    for i, (algo, records) in enumerate(all_records.items()):
        classes = _by_object(records)
        errors = [[r["error"] for r in classes.get(k, [])] for k in kinds]
        rates = [np.mean([r["success"] for r in classes.get(k, [])]) for k in kinds]
        where = np.arange(len(kinds)) + (i - (len(all_records) - 1) / 2) * width
        box = ax.boxplot(errors, positions=where, widths=width * 0.9, patch_artist=True, showfliers=False)
        for patch in box["boxes"]:
            patch.set_facecolor(plt.cm.tab10(i))
        for x, rate, e in zip(where, rates, errors):
            ax.text(x, np.percentile(e, 75) + 0.01, f"{100 * rate:.0f}%", ha="center", fontsize=7)
        ax.plot([], [], "s", color=plt.cm.tab10(i), label=algo)
    ax.axhline(basket_half_size, color="k", lw=1, ls="--", label="basket half-width")
    ax.set_xticks(np.arange(len(kinds)), kinds)
    ax.set_yscale("log")  # a ball that misses rolls metres away; the basket's scale is centimetres
    ax.set_ylabel("landing error [m] (success rate above each box)")
    ax.legend(fontsize=8)
    fig.savefig(path, dpi=100)
    plt.close(fig)
