"""``pgt report``: rebuild the result tables of RESULTS.md and their plots from saved records.

Every evaluation writes per-episode records (JSONL) under ``results/``; this module reads them
back and writes the paper's tables with the paper's numbers beside ours. In RESULTS.md each
table lives between ``<!-- pgt report: NAME -->`` and ``<!-- pgt report end -->``; the report
replaces what is between the markers and leaves the prose around them alone (a missing block
is appended at the end). Plots go to ``results/plots/``.

Record files read (``S`` the evaluation's first seed, ``T`` a training seed):

- Task 1 / piles / Task 3: ``results/<suite>/<suite>_<algo>_seed<S>.jsonl`` (``pgt eval``,
  ``benchmarks/push_results.py``);
- Task 1 / piles per training seed of a push configuration:
  ``results/<suite>/seeds/<config>_seed<T>/<suite>_<algo>_seed<S>.jsonl`` (``pgt eval <suite> --algo <algo>
  --policy <algo>=<run>/model.zip --out results/<suite>/seeds/<config>_seed<T>``);
- Task 2: ``results/task2/<algo>_seed<T>/task2[-no-latency]_<algo>_seed<S>.jsonl`` for the
  learned policies (one folder per configuration and training seed) and ``results/task2/task2[-no-latency]_<algo>_seed<S>.jsonl``
  for the baselines (``benchmarks/task2_results.py``);
- grasping: ``results/grasp_summary.json`` (``benchmarks/grasp_results.py``);
- robustness: ``results/robustness/<suite>_<algo>_<run>_seed<S>.jsonl``, ``run`` being ``nominal`` or a
  perturbation's name (``pgt eval robustness``; ``suite`` ``task2-household`` for throws of household objects).
"""

from __future__ import annotations

import csv
import re
from pathlib import Path
from typing import Any

import numpy as np

from pushgraspthrow.errors import ConfigError
from pushgraspthrow.eval.push import FAILURES as PUSH_FAILURES
from pushgraspthrow.eval.push import summarize
from pushgraspthrow.eval.task2 import plot_task2
from pushgraspthrow.files import read_json, read_jsonl
from pushgraspthrow.paper import PAPER

ORDER = ("qmap", "sac", "ddpg", "heuristic", "random", "ballistic", "kernel")
FAILURES = PUSH_FAILURES[:4]  #: the paper's four classes (unstable simulation is ours, and rare)
BEGIN, END = "<!-- pgt report: {} -->", "<!-- pgt report end -->"


def _algos(names: Any) -> list[str]:
    return sorted(names, key=lambda a: (ORDER.index(a) if a in ORDER else len(ORDER), a))


def push_records(results: Path, suite: str) -> dict[str, list[dict[str, Any]]]:
    """Per-episode records of a push suite, per policy."""
    out: dict[str, list[dict[str, Any]]] = {}
    for path in sorted((results / suite).glob(f"{suite}_*_seed*.jsonl")):
        algo = re.fullmatch(rf"{suite}_(.+)_seed\d+", path.stem).group(1)
        out.setdefault(algo, []).extend(read_jsonl(path, "records", ConfigError))
    return {a: out[a] for a in _algos(out)}


#: The suites a training seed's records are read from (``results/<suite>/seeds/<config>_seed<N>/``).
SEED_SUITES = ("task1", "piles", "cubic", "task3")


def seed_records(results: Path) -> dict[str, dict[int, dict[str, list[dict[str, Any]]]]]:
    """The push suites' records of each training seed: {config: {seed: {suite: records}}}."""
    out: dict[str, dict[int, dict[str, list[dict[str, Any]]]]] = {}
    for suite in SEED_SUITES:
        for path in sorted((results / suite / "seeds").glob(f"*_seed*/{suite}_*_seed*.jsonl")):
            config, seed = re.fullmatch(r"(.+)_seed(\d+)", path.parent.name).groups()
            runs = out.setdefault(config, {}).setdefault(int(seed), {})
            runs.setdefault(suite, []).extend(read_jsonl(path, "records", ConfigError))
    return {c: dict(sorted(out[c].items())) for c in sorted(out)}


def _pct(x: float) -> str:
    return f"{100 * x:.1f}%"


def _rate(records: list[dict[str, Any]]) -> tuple[float, float]:
    table = summarize(records)
    return table["success_rate"], table["avg_actions"]


def task1_table(records: dict[str, list[dict[str, Any]]]) -> str:
    """Paper Table II: success and actions per task1 scenario and policy."""
    algos = list(records)
    rows = list(dict.fromkeys(r["row"] for recs in records.values() for r in recs))
    head = "| scenario | " + " | ".join(f"{a} success | {a} actions" for a in algos) + " |"
    lines = [head, "|---|" + "---|---|" * len(algos)]
    for row in rows + ["all"]:
        cells = []
        for a in algos:
            recs = [r for r in records[a] if row == "all" or r["row"] == row]
            ok, actions = _rate(recs) if recs else (np.nan, np.nan)
            cells.append(f"{_pct(ok)} | {actions:.2f}")
        name = "**all** (" + ", ".join(f"{a}: {len(records[a])}" for a in algos) + " episodes)" if row == "all" else row
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    paper = [
        f"{_pct(PAPER['task1'][a][0])} | {PAPER['task1'][a][1]:.2f}" if a in PAPER["task1"] else "- | -" for a in algos
    ]
    lines.append("| paper (real robot) | " + " | ".join(paper) + " |")
    return "\n".join(lines)


def _visibility_cells(records: list[dict[str, Any]]) -> list[str]:
    """Success, actions and episode count of a policy's pile records, per visibility class."""
    cells = []
    for v in ("full", "partial", "hidden"):
        sub = [r for r in records if r["row"] == v]
        ok, actions = _rate(sub) if sub else (np.nan, np.nan)
        cells.append(f"{_pct(ok)}, {actions:.2f} actions ({len(sub)})")
    return cells


def piles_table(records: dict[str, list[dict[str, Any]]]) -> str:
    """Paper Table III: success and actions per visibility class and policy."""
    lines = [
        "| policy | fully visible | partially visible | hidden | paper (sim): fully / partially / hidden |",
        "|---|---|---|---|---|",
    ]
    for a, recs in records.items():
        cells = _visibility_cells(recs)
        paper = PAPER["piles"].get(a)
        ref = (
            " / ".join(
                _pct(paper[v][0]) + (f", {paper[v][1]}" if paper[v][1] else "") for v in ("full", "partial", "hidden")
            )
            if paper
            else "-"
        )
        lines.append(f"| {a} | " + " | ".join(cells) + f" | {ref} |")
    return "\n".join(lines)


def task3_piles_table(records: dict[str, list[dict[str, Any]]], piles: dict[str, list[dict[str, Any]]]) -> str:
    """Task 3 from piles: success per visibility class, beside Task 1's piles of the same policy (the
    throw's cost is the difference)."""
    lines = [
        "| policy | fully visible | partially visible | hidden | Task 1 piles: fully / partially / hidden |",
        "|---|---|---|---|---|",
    ]
    for a, recs in records.items():
        task1 = []
        for v in ("full", "partial", "hidden"):
            same = [r for r in piles.get(a, []) if r["row"] == v]
            task1.append(_pct(_rate(same)[0]) if same else "-")
        lines.append(f"| {a} | " + " | ".join(_visibility_cells(recs)) + f" | {' / '.join(task1)} |")
    return "\n".join(lines)


def seeds_table(records: dict[str, dict[int, dict[str, list[dict[str, Any]]]]]) -> str:
    """Each push suite per training seed of each configuration, then mean +- std over its seeds (where it
    has two or more): success and actions (task1, piles: the paper's tables) or pushes (cubic, Task 3)."""
    columns = [
        ("task1", None, "avg_actions"),
        ("piles", "full", "avg_actions"),
        ("piles", "partial", "avg_actions"),
        ("piles", "hidden", "avg_actions"),
        ("cubic", None, "avg_pushes"),
        ("task3", None, "avg_pushes"),
    ]
    lines = [
        "| configuration | training seed | task1 success, actions | piles fully visible | piles partially visible "
        "| piles hidden | cubic success, pushes | Task 3 success, pushes |",
        "|---|---|---|---|---|---|---|---|",
    ]

    def rate(recs: list[dict[str, Any]], row: str | None, measure: str) -> tuple[float, float] | None:
        sub = [r for r in recs if row is None or r["row"] == row]
        if not sub:
            return None
        table = summarize(sub)
        return table["success_rate"], table[measure]

    for config, seeds in records.items():
        rates = {seed: [rate(runs.get(suite, []), row, m) for suite, row, m in columns] for seed, runs in seeds.items()}
        for seed, cells in rates.items():
            lines.append(
                f"| {config} | {seed} | "
                + " | ".join("-" if c is None else f"{_pct(c[0])}, {c[1]:.2f}" for c in cells)
                + " |"
            )
        if len(rates) < 2:
            continue  # a mean of one seed is that seed's row
        summary = []
        for k in range(len(columns)):
            got = [cells[k] for cells in rates.values() if cells[k] is not None]
            ok, count = np.array([g[0] for g in got]), np.array([g[1] for g in got])
            summary.append(
                "-"
                if not got
                else f"{_pct(ok.mean())} +- {100 * ok.std():.1f}, {count.mean():.2f} +- {count.std():.2f}"
            )
        lines.append(f"| **{config}: mean +- std** | {len(rates)} seeds | " + " | ".join(summary) + " |")
    return "\n".join(lines)


def suite_table(records: dict[str, list[dict[str, Any]]], paper: dict[str, tuple[float, float]]) -> str:
    """One row per policy: success, pushes, actions and failure classes (Task 3, cubic)."""
    lines = [
        "| push policy | episodes | success | pushes / episode | actions | "
        + " | ".join(FAILURES)
        + " | paper (sim): success, pushes |",
        "|---|---|---|---|---|" + "---|" * len(FAILURES) + "---|",
    ]
    for a, recs in records.items():
        t = summarize(recs)
        ref = f"{_pct(paper[a][0])}, {paper[a][1]}" if a in paper else "-"
        lines.append(
            f"| {a} | {t['episodes']} | {_pct(t['success_rate'])} | {t['avg_pushes']:.2f} | "
            f"{t['avg_actions']:.2f} | " + " | ".join(str(t["failures"][f]) for f in FAILURES) + f" | {ref} |"
        )
    return "\n".join(lines)


def task2_records(results: Path) -> dict[str, dict[str, list[list[dict[str, Any]]]]]:
    """Task 2 records: {algo: {"latency" | "no-latency": [records of each training seed]}}."""
    out: dict[str, dict[str, list[list[dict[str, Any]]]]] = {}
    folder = results / "task2"
    for path in sorted(folder.glob("*/task2*_seed*.jsonl")) + sorted(folder.glob("task2*_seed*.jsonl")):
        if path.parent.name in ("shipped", "training"):
            continue
        m = re.fullmatch(r"task2(-no-latency)?_(.+)_seed\d+", path.stem)
        if m is None:  # a suite beyond the paper's (household objects, a smaller basket): not this table
            continue
        key = "no-latency" if m.group(1) else "latency"
        # a learned run's folder names its configuration (its records name only the algorithm)
        algo = m.group(2) if path.parent == folder else re.fullmatch(r"(.+)_seed\d+", path.parent.name).group(1)
        out.setdefault(algo, {}).setdefault(key, []).append(read_jsonl(path, "records", ConfigError))
    return {a: out[a] for a in _algos(out)}


def task2_table(records: dict[str, dict[str, list[list[dict[str, Any]]]]]) -> str:
    """Task 2: success with and without release latency (mean +- std over training seeds)."""

    def cell(runs: list[list[dict[str, Any]]]) -> str:
        rates = [np.mean([r["success"] for r in recs]) for recs in runs]
        return _pct(float(np.mean(rates))) + (f" +- {100 * np.std(rates):.1f}" if len(rates) > 1 else "")

    lines = [
        "| policy | training seeds | throws per seed | success, latency 0-50 ms | success, no latency | "
        "median landing error | paper (sim) |",
        "|---|---|---|---|---|---|---|",
    ]
    for a, by in records.items():
        runs = by.get("latency", [])
        errors = [r["error"] for recs in runs for r in recs if r.get("error") is not None]
        paper = PAPER["task2"].get(a)
        lines.append(
            f"| {a} | {len(runs)} | {len(runs[0]) if runs else 0} | {cell(runs) if runs else '-'} | "
            f"{cell(by['no-latency']) if by.get('no-latency') else '-'} | "
            f"{100 * np.median(errors):.1f} cm | {_pct(paper) if paper else '-'} |"
        )
    return "\n".join(lines)


def grasp_table(summary: dict[str, Any]) -> str:
    """Grasping: top-grasp success of each grasper (mean +- std over seed blocks) and calibration."""
    suites = summary["suites"]
    graspers = list(next(iter(suites.values())))
    lines = [
        "| grasper | "
        + " | ".join(f"{s} ({summary['episodes'] * len(summary['seeds'])} trials)" for s in suites)
        + " |",
        "|---|" + "---|" * len(suites),
    ]
    for g in graspers:
        lines.append(
            f"| {g} | "
            + " | ".join(f"{_pct(suites[s][g]['mean'])} +- {100 * suites[s][g]['std']:.1f}" for s in suites)
            + " |"
        )
    cal = summary["calibration"]
    lines.append(
        f"\nCalibration: of {cal['n_q_gt_0.7']} grasps with predicted quality > 0.7 (of {cal['trials']} "
        f"drawn across the quality deciles), {_pct(cal['success_if_q_gt_0.7'])} succeeded"
    )
    if "n_q_gt_0.7_and_jaws_clear" in cal:  # what PushGrasp-v0 executes: q > 0.7 and the jaws come down clear
        lines[-1] += (
            f"; of the {cal['n_q_gt_0.7_and_jaws_clear']} of them whose jaws come down on free table "
            f"(the check PushGrasp-v0 makes), {_pct(cal['success_if_q_gt_0.7_and_jaws_clear'])}"
        )
    lines[-1] += "."
    return "\n".join(lines)


def training_table(runs: list[Path]) -> str:
    """Training cost per run folder (its ``meta.json`` and ``curve.csv``): env steps and wall clock
    to the run's success threshold (the first evaluation at or above it), and in all."""
    lines = [
        "| run | seed | threshold | env steps to threshold | wall clock to threshold | env steps | wall clock |",
        "|---|---|---|---|---|---|---|",
    ]
    for run in runs:
        meta = read_json(run / "meta.json", "training meta", ConfigError)
        with open(run / "curve.csv") as f:
            reached = next((r for r in csv.DictReader(f) if float(r["success_rate"]) >= meta["threshold"]), None)
        to = (
            ("not reached", "-")
            if reached is None
            else (f"{int(float(reached['env_steps'])):,}", f"{float(reached['wall_s']) / 60:.1f} min")
        )
        lines.append(
            f"| {run.name} | {meta['seed']} | {_pct(meta['threshold'])} | {to[0]} | {to[1]} | "
            f"{meta['env_steps']:,} | {meta['wall_s'] / 60:.1f} min |"
        )
    return "\n".join(lines)


def _runs(folder: Path) -> list[Path]:
    return sorted(p.parent for p in folder.glob("*/meta.json") if (p.parent / "curve.csv").is_file())


# ---------------------------------------------------------------------------------------------- plots
def plot_push(
    task1: dict[str, list[dict[str, Any]]], suites: dict[str, dict[str, list[dict[str, Any]]]], out: Path
) -> list[Path]:
    """Success per task1 scenario, the actions histogram, and failure classes per suite."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    written = []
    if task1:
        rows = list(dict.fromkeys(r["row"] for recs in task1.values() for r in recs))
        fig, ax = plt.subplots(figsize=(10, 3.8), constrained_layout=True)
        width = 0.8 / len(task1)
        for k, (a, recs) in enumerate(task1.items()):
            ok = [np.mean([r["success"] for r in recs if r["row"] == row]) * 100 for row in rows]
            ax.bar(np.arange(len(rows)) + k * width, ok, width, label=a)
        ax.set_xticks(
            np.arange(len(rows)) + 0.4 - width / 2,
            [r.replace("task1-", "#") for r in rows],
            rotation=30,
            ha="right",
            fontsize=8,
        )
        ax.set_ylabel("success [%]")
        ax.set_ylim(0, 105)
        ax.legend(fontsize=8, ncol=len(task1))
        ax.set_title("Task 1: success per scenario")
        written.append(out / "task1_success.png")
        fig.savefig(written[-1], dpi=100)
        plt.close(fig)

        fig, ax = plt.subplots(figsize=(6, 3.5), constrained_layout=True)
        bins = np.arange(0.5, 7.5)
        ax.hist([[r["actions"] for r in recs] for recs in task1.values()], bins=bins, label=list(task1))
        ax.set_xlabel("actions per episode (pushes + grasp)")
        ax.set_ylabel("episodes")
        ax.legend(fontsize=8)
        ax.set_title("Task 1: actions per episode")
        written.append(out / "task1_actions.png")
        fig.savefig(written[-1], dpi=100)
        plt.close(fig)

    present = {s: r for s, r in suites.items() if r}
    if present:
        fig, axes = plt.subplots(
            1, len(present), figsize=(4 * len(present), 3.5), constrained_layout=True, squeeze=False
        )
        for ax, (suite, records) in zip(axes[0], present.items()):
            bottom = np.zeros(len(records))
            for f in FAILURES:
                share = np.array([100 * np.mean([r["failure"] == f for r in recs]) for recs in records.values()])
                ax.bar(list(records), share, bottom=bottom, label=f.replace("_", " "))
                bottom += share
            ax.set_title(f"{suite}: failures")
            ax.set_ylim(0, 100)
            ax.set_ylabel("episodes [%]")
            ax.tick_params(axis="x", labelsize=8)
        axes[0][0].legend(fontsize=7)
        written.append(out / "failures.png")
        fig.savefig(written[-1], dpi=100)
        plt.close(fig)
    return written


def plot_landing(records: dict[str, dict[str, list[list[dict[str, Any]]]]], out: Path) -> Path | None:
    """Task 2: where the thrown cube came to rest and success against basket distance (first
    training seed of each learned policy, beside the baselines), as ``pgt eval task2`` draws it."""
    first = {a: by["latency"][0] for a, by in records.items() if by.get("latency")}
    if not first:
        return None
    plot_task2(first, out, "task2", 0)
    return out / "task2_seed0.png"


def plot_training(results: Path, out: Path) -> Path | None:
    """Task 1 training curves (eval success vs env steps) of every recorded attempt."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    # flat files of earlier attempts (<run>_curve.csv) and run folders (training_seeds/<run>/curve.csv)
    curves = sorted((results / "task1").glob("training*/*curve.csv")) + sorted(
        (results / "task1").glob("training*/*/curve.csv")
    )
    if not curves:
        return None
    fig, ax = plt.subplots(figsize=(8, 4), constrained_layout=True)
    ax.set_prop_cycle(color=plt.cm.tab20.colors)  # a colour per run (there are more than ten)
    for path in curves:
        with open(path) as f:
            rows = list(csv.DictReader(f))
        folder, run = (
            (path.parent.parent.name, path.parent.name)
            if path.stem == "curve"
            else (path.parent.name, path.stem.removesuffix("_curve"))
        )
        label = f"{folder}: {run}"
        ax.plot(
            [float(r["env_steps"]) for r in rows],
            [100 * float(r["success_rate"]) for r in rows],
            marker="o",
            ms=3,
            label=label.replace("training_", "").replace("training: ", "shipped: "),
        )
    ax.set_xlabel("env steps")
    ax.set_ylabel("eval success on cubic [%] (30 episodes)")
    ax.set_ylim(-2, 102)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=6)
    ax.set_title("Task 1 push-policy training")
    path = out / "task1_training.png"
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def plot_paper_mdp(results: Path, out: Path) -> Path | None:
    """The from-scratch paper-MDP runs (``results/task1/paper_mdp/<attempt>/curve.csv``), with random pushes'
    rate on the same episodes as a line (one a ``random_baseline*.json``: one per scene distribution the
    attempts trained on)."""
    folder = results / "task1" / "paper_mdp"
    baselines = []
    for path in sorted(folder.glob("random_baseline*.json")):
        data = read_json(path, "random baseline", ConfigError)
        rate, scenes = 100 * data["success_rate"], data.get("scenes", "")
        baselines.append((rate, f"random pushes ({rate:.0f}%{', ' + scenes if scenes else ''})"))
    title = "SAC and DDPG from scratch in the paper's MDP: success on 50 training-distribution episodes"
    return plot_curves(sorted(folder.glob("*/curve.csv")), baselines, title, out / "paper_mdp_training.png")


def plot_qmap(results: Path, out: Path) -> Path | None:
    """The push-value map's training runs (``results/task1/qmap/<run>/curve.csv``): its seeds and variants."""
    runs = sorted((results / "task1" / "qmap").glob("*/curve.csv"))
    title = "The push-value map from scratch: success on 50 training-distribution episodes"
    return plot_curves(runs, [], title, out / "qmap_training.png")


def plot_curves(runs: list[Path], baselines: list[tuple[float, str]], title: str, path: Path) -> Path | None:
    """Training curves (``curve.csv``: deterministic success on fixed training-distribution episodes)
    against env steps and against wall clock, each run's env steps/s in its label; ``baselines`` as
    horizontal lines (rate [%], label)."""
    if not runs:
        return None
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(12, 4.5), constrained_layout=True)
    for ax in axes:
        ax.set_prop_cycle(color=plt.cm.tab20.colors)
    for run in runs:
        with open(run) as f:
            rows = list(csv.DictReader(f))
        steps = [float(r["env_steps"]) for r in rows]
        hours = [float(r["wall_s"]) / 3600 for r in rows]
        success = [100 * float(r["success_rate"]) for r in rows]
        label = f"{run.parent.name} ({steps[-1] / max(hours[-1] * 3600, 1):.1f} steps/s)"
        axes[0].plot(steps, success, marker="o", ms=3, label=label)
        axes[1].plot(hours, success, marker="o", ms=3, label=label)
    for (rate, label), style in zip(baselines, ("--", ":", "-.")):
        for ax in axes:
            ax.axhline(rate, color="k", lw=1, ls=style, label=label)
    for ax, xlabel in zip(axes, ("env steps", "wall clock [h]")):
        ax.set_xlabel(xlabel)
        ax.set_ylabel("deterministic success [%]")
        ax.set_ylim(-2, 102)
        ax.grid(alpha=0.3)
    axes[1].legend(fontsize=6)
    fig.suptitle(title)
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def robustness_records(results: Path) -> dict[tuple[str, str], dict[str, list[dict[str, Any]]]]:
    """``{(suite, algo): {run: records}}`` of the robustness suite (``nominal`` first)."""
    from pushgraspthrow.eval.suites import PUSH_SUITES
    from pushgraspthrow.policies import push, throw

    algos = sorted(set(push.POLICIES) | set(throw.POLICIES))
    name = re.compile(rf"({'|'.join([*PUSH_SUITES, 'task2', 'task2-household'])})_({'|'.join(algos)})_(.+)_seed\d+")
    out: dict[tuple[str, str], dict[str, list[dict[str, Any]]]] = {}
    for path in sorted((results / "robustness").glob("*_seed*.jsonl")):
        match = name.fullmatch(path.stem)
        if match:
            suite, algo, run = match.groups()
            out.setdefault((suite, algo), {}).setdefault(run, []).extend(read_jsonl(path, "records", ConfigError))
    return {
        key: dict(sorted(runs.items(), key=lambda kv: (kv[0] != "nominal", kv[0])))
        for key, runs in sorted(out.items(), key=lambda kv: (kv[0][0], _algos([kv[0][1]])[0]))
        if "nominal" in runs
    }


def _success(records: list[dict[str, Any]]) -> float:
    """The share of successful episodes (push or throw records alike)."""
    return float(np.mean([r["success"] for r in records]))


def _drops(rates: dict[str, float]) -> dict[str, float]:
    """Each perturbation's drop from the nominal success rate (``rates`` by run, ``nominal`` among them)."""
    return {run: rates["nominal"] - rate for run, rate in rates.items() if run != "nominal"}


def robustness_table(records: dict[tuple[str, str], dict[str, list[dict[str, Any]]]]) -> str:
    """Success nominally and under each perturbation (its drop in points), and the largest drop."""
    runs = sorted({run for r in records.values() for run in r if run != "nominal"})
    lines = [
        "| policy | suite | episodes | nominal | " + " | ".join(runs) + " | max drop |",
        "|---|---|---|---|" + "---|" * len(runs) + "---|",
    ]
    for (suite, algo), by_run in records.items():
        rates = {run: _success(episodes) for run, episodes in by_run.items()}
        nominal = rates["nominal"]
        cells = [f"{_pct(rates[run])} ({100 * (rates[run] - nominal):+.1f})" if run in rates else "-" for run in runs]
        lines.append(
            f"| {algo} | {suite} | {len(by_run['nominal'])} | {_pct(nominal)} | "
            + " | ".join(cells)
            + f" | {100 * max(_drops(rates).values(), default=0.0):.1f} |"
        )
    return "\n".join(lines)


def plot_robustness(records: dict[tuple[str, str], dict[str, list[dict[str, Any]]]], out: Path) -> Path | None:
    """Bars: each policy's drop in success under each perturbation."""
    if not records:
        return None
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    runs = sorted({run for r in records.values() for run in r if run != "nominal"})
    fig, ax = plt.subplots(figsize=(max(5, 0.9 * len(runs) * len(records)), 3.5), constrained_layout=True)
    width = 0.8 / len(records)
    for i, ((suite, algo), by_run) in enumerate(records.items()):
        drops = _drops({run: _success(episodes) for run, episodes in by_run.items()})
        ax.bar(np.arange(len(runs)) + i * width, [100 * drops.get(run, np.nan) for run in runs], width,
               label=f"{algo} ({suite})")  # fmt: skip
    ax.axhline(3, color="grey", lw=0.8, ls="--")  # the bar: at most 3 points
    ax.set_xticks(np.arange(len(runs)) + width * (len(records) - 1) / 2, runs, rotation=20, fontsize=8)
    ax.set_ylabel("drop in success [points]")
    ax.set_title("Robustness: the same episodes, nominal minus perturbed")
    ax.legend(fontsize=7)
    path = out / "robustness.png"
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


# ---------------------------------------------------------------------------------------------- main
def build_tables(results: Path) -> dict[str, str]:
    """Every table the records allow, by block name."""
    tables = {}
    if task1 := push_records(results, "task1"):
        tables["task1"] = task1_table(task1)
    if piles := push_records(results, "piles"):
        tables["piles"] = piles_table(piles)
    if seeds := seed_records(results):
        tables["push_seeds"] = seeds_table(seeds)
    if runs := _runs(results / "task1" / "training_seeds"):
        tables["push_training_seeds"] = training_table(runs)
    if cubic := push_records(results, "cubic"):
        tables["cubic"] = suite_table(cubic, {})
    if task2 := task2_records(results):
        tables["task2"] = task2_table(task2)
    if runs := _runs(results / "task2" / "training"):
        tables["task2_training"] = training_table(runs)
    if task3 := push_records(results, "task3"):
        tables["task3"] = suite_table(task3, PAPER["task3"])
    if task3_piles := push_records(results, "task3-piles"):
        tables["task3_piles"] = task3_piles_table(task3_piles, push_records(results, "piles"))
    if robustness := robustness_records(results):
        tables["robustness"] = robustness_table(robustness)
    if (results / "grasp_summary.json").is_file():
        tables["grasping"] = grasp_table(read_json(results / "grasp_summary.json", "grasp summary", ConfigError))
    return tables


def update_markdown(text: str, tables: dict[str, str]) -> str:
    """Replace each table's block between its markers (append blocks that are missing)."""
    for name, table in tables.items():
        begin = BEGIN.format(name)
        block = f"{begin}\n{table}\n{END}"
        pattern = re.compile(re.escape(begin) + r".*?" + re.escape(END), re.S)
        if pattern.search(text):
            text = pattern.sub(lambda _, block=block: block, text, count=1)
        else:
            text = text.rstrip("\n") + f"\n\n## {name} (generated by `pgt report`)\n\n{block}\n"
    return text


def report(results: str | Path = "results", markdown: str | Path = "RESULTS.md") -> tuple[dict[str, str], list[Path]]:
    """Rebuild the tables in ``markdown`` and the plots in ``results/plots`` from the records."""
    results = Path(results)
    if not results.is_dir():
        raise ConfigError(f"{results}: no results folder (run an evaluation first, e.g. `pgt eval task1`)")
    tables = build_tables(results)
    if not tables:
        raise ConfigError(f"{results}: no evaluation records found")
    markdown = Path(markdown)
    text = markdown.read_text() if markdown.is_file() else "# Results\n"
    markdown.write_text(update_markdown(text, tables))
    plots = results / "plots"
    plots.mkdir(parents=True, exist_ok=True)
    suites = {s: push_records(results, s) for s in ("task1", "piles", "cubic", "task3")}
    written = plot_push(suites["task1"], suites, plots)
    extra = [
        plot_landing(task2_records(results), plots),
        plot_training(results, plots),
        plot_paper_mdp(results, plots),
        plot_qmap(results, plots),
        plot_robustness(robustness_records(results), plots),
    ]
    return tables, written + [p for p in extra if p]
