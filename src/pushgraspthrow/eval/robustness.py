"""The ``robustness`` suite: one push policy on the same episodes, nominally and under each perturbation.

Each perturbation (``perturb``, at its default level unless given) runs alone, on the very episodes
(scenes and seeds) of the nominal run, so a drop in success is the perturbation's doing:
``drop = nominal success rate - perturbed success rate``.
"""

from __future__ import annotations

from typing import Any

from pushgraspthrow.eval.push import check_evaluation, episode_plan, evaluate_push
from pushgraspthrow.perturb import DEFAULT_LEVELS, Perturbations


def evaluate_robustness(
    suite: str,
    algo: str,
    episodes: int,
    seed: int,
    perturbations: list[Perturbations] | None = None,
    **kwargs: Any,
) -> tuple[dict[str, Any], dict[str, list[dict[str, Any]]]]:
    """``algo`` on ``suite``, nominal and under each of ``perturbations`` (default: every perturbation
    alone at its default level); ``kwargs`` go to :func:`~pushgraspthrow.eval.push.evaluate_push`.
    Returns the summary (``nominal_success_rate``, per perturbation ``success_rate`` and ``drop``,
    ``max_drop``) and the per-episode records by run (``nominal`` and each perturbation's name)."""
    runs = perturbations or [Perturbations.one(name) for name in DEFAULT_LEVELS]
    check_evaluation(episodes, kwargs.get("residual_scope", "visible"), kwargs.get("grasp_threshold"))
    drawing = {k: kwargs[k] for k in ("scenarios", "workers", "progress", "ray") if k in kwargs}
    kwargs = {**kwargs, "plan": episode_plan(suite, episodes, seed, **drawing)}  # the scenes once, for every run
    nominal, records = evaluate_push(suite, [algo], episodes, seed, **kwargs)
    base = nominal["results"][0]
    all_records = {"nominal": records[algo]}
    rows: dict[str, dict[str, Any]] = {}
    for p in runs:
        name = "+".join(p.active)
        report, perturbed = evaluate_push(suite, [algo], episodes, seed, perturbations=p, **kwargs)
        result = report["results"][0]
        rows[name] = {
            "levels": {n: p.levels()[n] for n in p.active},
            "success_rate": result["success_rate"],
            "avg_actions": result["avg_actions"],
            "drop": round(base["success_rate"] - result["success_rate"], 6),
            "failures": result["failures"],
        }
        all_records[name] = perturbed[algo]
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
        "env": base["env"],
    }
    return summary, all_records
