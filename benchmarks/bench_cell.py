"""Throughput of the work cell: physics steps per second and wall-clock cost of each primitive.

Usage:
    python benchmarks/bench_cell.py [--repeats 20] [--json benchmarks/results/cell.json]

Runs pinned to one CPU core. Prints a markdown table (for BENCHMARKS.md) and writes raw numbers
as JSON. Real-time factor = simulated seconds / wall seconds.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import time
from datetime import date
from pathlib import Path

import mujoco
import numpy as np
from pushgraspthrow.scripted import plan_grasp_axis, plan_push

from pushgraspthrow.scenes import sample_cubic
from pushgraspthrow.sim.cell import WorkCell
from pushgraspthrow.sim.primitives import Primitives
from pushgraspthrow.sim.scenario import BasketSpec, Scenario, sample_basket, single_object


def ten_object_scenario(seed: int) -> Scenario:
    """A cubic scenario topped up with free cubes to exactly 10 objects."""
    for s in range(seed, seed + 100):
        rng = np.random.default_rng(s)
        scenario = sample_cubic(rng, basket=sample_basket(rng, "near"), n_distractors=10)
        if len(scenario.objects) >= 10:
            scenario.objects = scenario.objects[:10]
            return scenario
    raise RuntimeError("could not sample 10 objects")


def bench_steps(repeats: int) -> dict:
    """Raw mj_step rate with resting objects asleep (the default) and with sleeping disabled."""
    out = {}
    for label, sleep in (("resting", True), ("awake", False)):
        cell = WorkCell(ten_object_scenario(0))
        if not sleep:
            cell.model.opt.enableflags &= ~int(mujoco.mjtEnableBit.mjENBL_SLEEP)
        cell.run_for(0.5)  # let the objects settle into resting contact
        m, d = cell.model, cell.data
        n = 5000
        rates = []
        for _ in range(repeats):
            t = time.perf_counter()
            for _ in range(n):
                mujoco.mj_step(m, d)
            rates.append(n / (time.perf_counter() - t))
        out[label] = {
            "objects": len(cell.object_names),
            "contacts": int(d.ncon),
            "timestep_s": m.opt.timestep,
            "steps_per_s": float(np.median(rates)),
            "rtf": float(np.median(rates) * m.opt.timestep),
        }
    return out


def _timed(fn) -> tuple[float, float, object]:
    t = time.perf_counter()
    result = fn()
    return time.perf_counter() - t, result.sim_time, result


def _summary(walls: list[float], sims: list[float], oks: list[bool]) -> dict:
    w, s = np.array(walls), np.array(sims)
    return {
        "n": len(w),
        "wall_ms_median": float(np.median(w) * 1e3),
        "wall_ms_p90": float(np.percentile(w, 90) * 1e3),
        "sim_s_median": float(np.median(s)),
        "rtf_median": float(np.median(s / w)),
        "ok_rate": float(np.mean(oks)),
    }


def bench_push_grasp(repeats: int) -> dict:
    """Scripted singulation in 10-object cubic scenes: every push and the final grasp are timed."""
    push, grasp = ([], [], []), ([], [], [])
    for i in range(repeats):
        scenario = ten_object_scenario(i)
        skills = Primitives(WorkCell(scenario))
        cell, target = skills.cell, scenario.target_index
        for _ in range(3):
            if plan_grasp_axis(cell, target) is not None or (p := plan_push(cell, target)) is None:
                break
            for lst, v in zip(push, _timed(lambda: skills.push(p.point, p.direction, p.length))):
                lst.append(v if not hasattr(v, "ok") else v.ok)
        angle = plan_grasp_axis(cell, target)
        if angle is not None:
            x, y, _ = cell.object_pos(target)
            for lst, v in zip(grasp, _timed(lambda: skills.grasp(x, y, angle, 0.09))):
                lst.append(v if not hasattr(v, "ok") else v.ok)
    return {"push": _summary(*push), "grasp": _summary(*grasp)}


def bench_throw(repeats: int) -> dict:
    basket = BasketSpec(pos=(1.3, 0.0))
    skills = Primitives(WorkCell(single_object(basket=basket)))
    cell = skills.cell
    assert skills.grasp(0.45, 0.0, 0.0, 0.1).ok
    held = cell.snapshot()
    carry = ([], [], [])
    swing = ([], [], [])
    for i in range(repeats):
        tau = 1.2 + 0.1 * (i % 3)
        cell.restore(held)  # from the lift pose: carry to the throwing pose, swing, fly, settle
        for lst, v in zip(carry, _timed(lambda: skills.throw(-3.0, -1.2, tau, tau / 2))):
            lst.append(v if not hasattr(v, "ok") else v.ok)
    start = skills.throw_configuration(-3.0, basket)
    cell.restore(held)
    skills.move_joints(start, speed_fraction=0.6, settle=0.2)
    ready = cell.snapshot()
    for i in range(repeats):
        tau = 1.2 + 0.1 * (i % 3)
        cell.restore(ready)  # from the throwing pose: swing, release, flight, settle
        for lst, v in zip(swing, _timed(lambda: skills.throw(-3.0, -1.2, tau, tau / 2))):
            lst.append(v if not hasattr(v, "ok") else v.ok)
    return {"throw_from_pose": _summary(*swing), "throw_with_carry": _summary(*carry)}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=20)
    parser.add_argument("--json", default="benchmarks/results/cell.json")
    args = parser.parse_args()
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {sorted(os.sched_getaffinity(0))[0]})
    results = {"steps": bench_steps(5), **bench_push_grasp(args.repeats), **bench_throw(args.repeats)}
    rev = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True).stdout.strip()
    results["meta"] = {
        "date": date.today().isoformat(),
        "machine": f"{platform.processor() or platform.machine()}, {os.cpu_count()} cores (pinned to 1)",
        "python": platform.python_version(),
        "mujoco": mujoco.__version__,
        "git": rev,
        "repeats": args.repeats,
    }
    Path(args.json).parent.mkdir(parents=True, exist_ok=True)
    Path(args.json).write_text(json.dumps(results, indent=2) + "\n")
    for label, s in results["steps"].items():
        print(
            f"physics ({label}): {s['objects']} objects, {s['contacts']} active contacts, dt "
            f"{s['timestep_s'] * 1e3:.0f} ms: {s['steps_per_s']:.0f} steps/s ({s['rtf']:.0f}x real time)"
        )
    print()
    print("| primitive | n | wall ms (median) | wall ms (p90) | simulated s | real-time factor | ok |")
    print("|---|---|---|---|---|---|---|")
    for name in ("push", "grasp", "throw_from_pose", "throw_with_carry"):
        r = results[name]
        print(
            f"| {name} | {r['n']} | {r['wall_ms_median']:.0f} | {r['wall_ms_p90']:.0f} | {r['sim_s_median']:.2f} | "
            f"{r['rtf_median']:.0f}x | {r['ok_rate'] * 100:.0f}% |"
        )


if __name__ == "__main__":
    main()
