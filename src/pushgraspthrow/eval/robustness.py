"""The ``robustness`` suite: one policy on the same episodes, nominally and under each perturbation.

Each perturbation (``perturb``, at its default level unless given) runs alone, on the very episodes
(scenes and seeds, or throws) of the nominal run, so a drop in success is the perturbation's doing:
``drop = nominal success rate - perturbed success rate``. Over a push suite the policy is a push
policy and every perturbation runs; over ``task2`` it is a throw policy and only what Throw-v0 perturbs
(``perturb.THROW_PERTURBATIONS``) runs.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from pushgraspthrow.eval.push import check_evaluation, episode_plan, evaluate_push
from pushgraspthrow.eval.task2 import play_task2
from pushgraspthrow.perturb import DEFAULT_LEVELS, THROW_PERTURBATIONS, Perturbations

#: One run of the policy under some perturbations (None: nominal) -> (its result row, its records).
Play = Callable[[Perturbations | None], tuple[dict[str, Any], list[dict[str, Any]]]]


def evaluate_robustness(
    suite: str,
    algo: str,
    episodes: int,
    seed: int,
    perturbations: list[Perturbations] | None = None,
    **kwargs: Any,
) -> tuple[dict[str, Any], dict[str, list[dict[str, Any]]]]:
    """``algo`` on ``suite``, nominal and under each of ``perturbations`` (default: every perturbation
    the suite's env honours, alone at its default level); ``kwargs`` go to
    :func:`~pushgraspthrow.eval.push.evaluate_push` (or, over ``task2``, to
    :func:`~pushgraspthrow.eval.task2.play_task2`). Returns the summary (``nominal_success_rate``, per
    perturbation ``success_rate`` and ``drop``, ``max_drop``) and the per-episode records by run
    (``nominal`` and each perturbation's name)."""
    if suite == "task2":
        names = THROW_PERTURBATIONS
        play = _throws(algo, episodes, seed, kwargs)
    else:
        names = tuple(DEFAULT_LEVELS)
        play = _pushes(suite, algo, episodes, seed, kwargs)
    runs = perturbations or [Perturbations.one(name) for name in names]
    base, nominal = play(None)
    all_records = {"nominal": nominal}
    rows: dict[str, dict[str, Any]] = {}
    for p in runs:
        name = "+".join(p.active)
        result, all_records[name] = play(p)
        rows[name] = {
            "levels": {n: p.levels()[n] for n in p.active},
            "success_rate": result["success_rate"],
            "avg_actions": result["avg_actions"],
            "drop": round(base["success_rate"] - result["success_rate"], 6),
            "failures": result["failures"],
        }
    summary = {
        "suite": "robustness",
        "over": suite,
        "algo": algo,
        "episodes": base["episodes"],
        "seed": seed,
        "nominal_success_rate": base["success_rate"],
        "nominal_avg_actions": base["avg_actions"],
        "perturbations": rows,
        "max_drop": max(r["drop"] for r in rows.values()),
        **({"env": base["env"]} if "env" in base else {}),
    }
    return summary, all_records


def _pushes(suite: str, algo: str, episodes: int, seed: int, kwargs: dict[str, Any]) -> Play:
    check_evaluation(
        episodes, kwargs.get("residual_scope", "visible"), kwargs.get("grasp_threshold"), kwargs.get("grasp_error")
    )
    drawing = {k: kwargs[k] for k in ("scenarios", "workers", "progress", "ray") if k in kwargs}
    kwargs = {**kwargs, "plan": episode_plan(suite, episodes, seed, **drawing)}  # the scenes once, for every run

    def play(p: Perturbations | None) -> tuple[dict[str, Any], list[dict[str, Any]]]:
        report, records = evaluate_push(suite, [algo], episodes, seed, perturbations=p, **kwargs)
        return report["results"][0], records[algo]

    return play


def _throws(algo: str, episodes: int, seed: int, kwargs: dict[str, Any]) -> Play:
    def play(p: Perturbations | None) -> tuple[dict[str, Any], list[dict[str, Any]]]:
        report, records = play_task2([algo], episodes, seed, perturbations=p, **kwargs)
        return report["results"][0], records[algo]

    return play
