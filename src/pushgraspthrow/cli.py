"""The ``pgt`` command: demo and scenario tools (``pgt --help``, ``pgt <command> --help``)."""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from pushgraspthrow import __version__
from pushgraspthrow.errors import PgtError
from pushgraspthrow.files import write_json, write_jsonl

if TYPE_CHECKING:
    from pushgraspthrow.rl.config import TrainConfig


def _demo(args: argparse.Namespace) -> int:
    import gymnasium as gym

    from pushgraspthrow.envs.push_grasp_throw import PushGraspThrowEnv
    from pushgraspthrow.eval.push import policy_env_config
    from pushgraspthrow.perception.camera import RayCastCamera
    from pushgraspthrow.pipeline import run_pipeline
    from pushgraspthrow.policies.push import make_push_policy
    from pushgraspthrow.policies.throw import PIPELINE_THROW, pipeline_thrower
    from pushgraspthrow.scenes import sample_cubic
    from pushgraspthrow.sim.cell import WorkCell
    from pushgraspthrow.sim.scenario import Scenario, sample_basket
    from pushgraspthrow.viz import SlowMotionThrows, VideoRecorder, perception_panel, save_topdown
    from pushgraspthrow.weights import shipped_path

    wall0 = time.perf_counter()
    rng = np.random.default_rng(args.seed)
    if args.scenario:
        scenario = Scenario.load(args.scenario)
    else:
        scenario = sample_cubic(rng, basket=sample_basket(rng, args.basket))
    if scenario.basket is None:
        raise PgtError("the demo needs a scenario with a basket (add a 'basket' entry to the file)")
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    args.throw_policy = args.throw_policy or PIPELINE_THROW
    throw_env = gym.make("pushgraspthrow/Throw-v0").unwrapped if args.throw_policy == "ballistic" else None
    thrower = pipeline_thrower(args.throw_policy, throw_env)
    if not args.no_video:
        thrower = SlowMotionThrows(thrower)  # the flight at a quarter speed in the video
    push_name = args.push_policy or ("sac" if shipped_path("push", "sac").is_file() else "heuristic")
    config = policy_env_config(push_name)
    env = PushGraspThrowEnv(config, thrower=thrower)
    push_policy = make_push_policy(push_name, env)
    throws = not scenario.basket.reachable
    first_look = WorkCell(scenario)
    frame = RayCastCamera(first_look.model, "topdown").render(first_look.data)
    topdown = save_topdown(frame, out / "topdown.png", title=f"scenario {scenario.name} (seed {args.seed})")
    recorders: list[VideoRecorder] = []

    def attach(cell: WorkCell) -> None:
        if not args.no_video:
            recorders.append(
                VideoRecorder(cell, camera="throw_side" if throws else "closeup", backend=args.render, overlay=True)
            )
            cell.recorder = recorders[-1]

    def show_grasp(view) -> None:
        """A view the robot will grasp from goes into the video with the chosen grasp."""
        if recorders and view.quality > env.grasp_threshold:
            recorders[-1].panel = perception_panel(view, grasp=view.grasp, threshold=env.grasp_threshold)

    def decide(obs: np.ndarray) -> np.ndarray:
        """The push policy's action, with the perception panel of this push put in the video."""
        action = push_policy(obs)
        if recorders and env.view.quality <= env.grasp_threshold:
            push = env.push_from_action(np.clip(np.asarray(action, float), -1, 1))
            recorders[-1].panel = perception_panel(env.view, push=push, threshold=env.grasp_threshold)
        else:
            show_grasp(env.view)  # graspable from the start: the env grasps without pushing
        return action

    env.on_look = show_grasp

    how = f"throw ({args.throw_policy})" if throws else "place"
    print(
        f"pgt demo: {len(scenario.objects)} objects, target {scenario.target!r}, basket "
        f"{scenario.basket.distance:.2f} m away -> perception + grasp network, pushes by {push_name}, grasp when "
        f"the target's grasp quality > {env.grasp_threshold}, {how}"
    )
    log = run_pipeline(env, scenario, decide, seed=args.seed, on_start=attach)
    for i, p in enumerate(log.pushes, 1):
        print(
            f"  target grasp quality {p.quality_before:.2f} -> {'drag' if p.drag else 'push'} {i}: "
            f"from ({p.point[0]:.3f}, {p.point[1]:.3f}) m, "
            f"direction {np.degrees(p.direction):.0f} deg, length {p.length:.2f} m -> {p.result}; "
            f"quality now {p.quality_after:.2f}"
        )
    if log.grasp is not None:
        print(f"  target grasp quality {log.grasp_quality:.2f} > {env.grasp_threshold} -> grasp: {log.grasp}")
    if log.delivery is not None and not throws:
        print(f"  place: {log.delivery}")
    elif log.delivery is not None:
        j_i, j_f, tau, t_r = log.delivery.info.get("params", (np.nan,) * 4)
        rest = log.delivery.info.get("rest_pos", [np.nan] * 3)
        print(
            f"  throw: j_i={j_i:.2f} rad, j_f={j_f:.2f} rad, tau={tau:.2f} s, t_r={t_r:.2f} s, release latency "
            f"{log.latency * 1000:.0f} ms -> {log.delivery} "
            f"(came to rest {log.delivery.info.get('error', np.nan) * 100:.0f} cm from the basket centre at "
            f"({rest[0]:.2f}, {rest[1]:.2f}))"
        )
    written = [topdown]
    if recorders:
        written.append(recorders[-1].save(out / ("demo.gif" if args.gif else "demo.mp4")))
    outcome = "success" if log.success else f"failure ({log.failure})"
    last = "throw" if throws else "place"
    drags = sum(record.drag for record in log.pushes)
    pushes = len(log.pushes) - drags
    moves = " and ".join([f"{pushes} push(es)"] * bool(pushes or not drags) + [f"{drags} drag(s)"] * bool(drags))
    print(
        f"{outcome}: {moves}, grasp {'ok' if log.grasp and log.grasp.ok else 'failed'}, "
        f"{last} {'ok' if log.success else 'missed' if log.delivery else 'not done'}; {env.cell.time:.1f} s "
        f"simulated in {time.perf_counter() - wall0:.1f} s wall; wrote {', '.join(str(p) for p in written)}"
    )
    return 0  # the demo ran; its outcome is printed above


def _scenario_sample(args: argparse.Namespace) -> int:
    from pushgraspthrow.scenes import sample_cubic
    from pushgraspthrow.sim.scenario import sample_basket, single_object

    rng = np.random.default_rng(args.seed)
    basket = None if args.basket == "none" else sample_basket(rng, args.basket)
    scenario = sample_cubic(rng, basket=basket) if args.kind == "cubic" else single_object(basket=basket)
    text = json.dumps(scenario.to_dict(), indent=2)
    if args.out:
        Path(args.out).write_text(text + "\n")
        print(f"wrote {args.out}")
    else:
        print(text)
    return 0


#: How far a valid scenario's objects may move while settling [m] (resting cubes move < 1 mm).
SETTLING_TOLERANCE = 0.005


def _scenario_check(args: argparse.Namespace) -> int:
    from pushgraspthrow.errors import ScenarioError
    from pushgraspthrow.sim.cell import WorkCell
    from pushgraspthrow.sim.layout import WORKSPACE, in_workspace
    from pushgraspthrow.sim.scenario import Scenario

    scenario = Scenario.load(args.file)
    outside = [o.name for o in scenario.objects if not in_workspace(o.pos[:2])]
    if outside:
        raise ScenarioError(f"{args.file}: outside the workspace (x, y in {WORKSPACE}): {', '.join(outside)}")
    cell = WorkCell(scenario)
    cell.run_for(1.0)  # settles the objects; raises SimulationError if the scene is unstable
    moved = np.linalg.norm(cell.object_positions() - np.array([o.pos for o in scenario.objects]), axis=1)
    moving = [f"{o.name} ({m * 1000:.0f} mm)" for o, m in zip(scenario.objects, moved) if m > SETTLING_TOLERANCE]
    if moving:
        raise ScenarioError(
            f"{args.file}: objects overlap or float, they moved while settling 1 s: {', '.join(moving)}"
        )
    print(
        f"{args.file}: valid, {len(scenario.objects)} objects, target {scenario.target!r}, "
        f"basket {'none' if scenario.basket is None else f'{scenario.basket.distance:.2f} m'}; "
        f"largest settling motion in 1 s: {moved.max() * 1000:.1f} mm"
    )
    return 0


def _seed_list(text: str) -> list[int]:
    """A --seeds value: comma-separated non-negative integers."""
    parts = [part.strip() for part in text.split(",") if part.strip()]
    if not parts or not all(part.isdigit() for part in parts):
        raise argparse.ArgumentTypeError(f"expected comma-separated non-negative integers, got {text!r}")
    return [int(part) for part in parts]


def _train_sweep(args: argparse.Namespace, config) -> int:
    from pushgraspthrow.rl.sweep import sweep

    if args.resume:
        raise PgtError("--seeds/--ray: runs resume on their own from their checkpoints; leave out --resume")
    seeds = args.seeds if args.seeds is not None else [config.seed]
    out = Path(args.out or "runs")
    where = "here, one after another" if args.ray is None else f"on Ray ({args.ray})"
    print(f"training {config.algo.upper()} on {config.env_id}, seeds {seeds}, {where} -> {out}")
    try:
        folders = sweep(config, seeds, out, f"{args.task}_{config.algo}", ray=args.ray)  # as a single run's
    except KeyboardInterrupt:
        return 130
    for folder in folders:
        meta = json.loads((folder / "meta.json").read_text())
        print(
            f"{folder}: {meta['env_steps']} env steps, final eval success {meta['final_eval']['success_rate'] * 100:.0f}%"
        )
    return 0


def _resumed_config(out: Path, changes: dict[str, object], config: TrainConfig) -> TrainConfig:
    """The configuration the run in ``out`` was started with (its ``config.yaml``), not today's shipped
    ``config``, with the command line's ``changes`` (``Run`` refuses any but ``--steps``). Without a run
    there, ``config`` (training then says there is nothing to resume)."""
    from pushgraspthrow.rl.config import TrainConfig

    saved_file = out / "config.yaml"
    if not saved_file.is_file():
        return config
    saved = TrainConfig.load(saved_file)
    return saved.replace(**changes)


def _train(args: argparse.Namespace) -> int:
    if args.task == "grasp":
        return _train_grasp(args)
    from pushgraspthrow.rl.config import TrainConfig
    from pushgraspthrow.rl.train import Run

    config = TrainConfig.load(args.config) if args.config else TrainConfig.default(args.task, args.algo or "sac")
    changes = {
        k: v for k, v in (("seed", args.seed), ("total_timesteps", args.steps), ("algo", args.algo)) if v is not None
    }
    config = config.replace(**changes) if changes else config
    if args.seeds is not None or args.ray is not None:
        return _train_sweep(args, config)
    out = Path(args.out or f"runs/{args.task}_{config.algo}_seed{config.seed}")
    if args.resume and not args.config:
        config = _resumed_config(out, changes, config)
    print(f"training {config.algo.upper()} on {config.env_id} for {config.total_timesteps} env steps -> {out}")
    try:
        run = Run(config, out)
        run.train(resume=args.resume, progress_bar=not args.no_progress)
    except KeyboardInterrupt:
        return 130
    meta = json.loads((out / "meta.json").read_text())
    print(
        f"done: {meta['env_steps']} env steps in {meta['wall_s']:.0f} s; final eval success "
        f"{meta['final_eval']['success_rate'] * 100:.0f}%; steps to {meta['threshold'] * 100:.0f}%: "
        f"{meta['steps_to_threshold']}; curve: {out / 'curve.png'}"
    )
    return 0


def _train_grasp(args: argparse.Namespace) -> int:
    from pushgraspthrow.grasping.train import GraspRun, GraspTrainConfig

    config = GraspTrainConfig(
        **{
            k: v
            for k, v in (
                ("scenes", args.scenes),
                ("round2_scenes", args.round2_scenes),
                ("epochs", args.epochs),
                ("seed", args.seed),
                ("workers", args.workers),
            )
            if v is not None
        }
    )
    out = Path(args.out or f"runs/grasp_seed{config.seed}")
    print(
        f"grasp network: {config.scenes} + {config.round2_scenes} scenes of grasp trials, {config.epochs} epochs "
        f"per round -> {out}"
    )
    try:
        net = GraspRun(config, out).run(resume=args.resume, progress=not args.no_progress)
    except KeyboardInterrupt:
        return 130
    final = net.meta["final"]
    print(
        f"done: {net.meta['trials']} trials ({net.meta['trial_success_rate'] * 100:.0f}% succeeded); validation "
        f"accuracy {final.get('val_accuracy', float('nan')) * 100:.1f}%; weights {out / 'graspnet.pt'}"
    )
    return 0


def _teach(args: argparse.Namespace) -> int:
    from pushgraspthrow.throwing.teach import teach_headless, teach_interactive

    if args.interactive:
        kernel = teach_interactive()
    else:
        kernel = teach_headless(start=args.start, end=args.end, duration=args.duration, release_at=args.release_at)
    kernel.save(args.out)
    print(
        f"wrote {args.out}: j_i={kernel.j_i:.3f} rad, j_f={kernel.j_f:.3f} rad, tau={kernel.tau:.3f} s, "
        f"t_r={kernel.t_r:.3f} s (peak shoulder speed {np.degrees(kernel.peak_speed):.0f} deg/s)"
    )
    return 0


#: Policies evaluated when --algo is not given.
DEFAULT_EVAL_ALGOS = {
    "task2": "sac,ddpg,kernel,ballistic",
    "grasp-isolated": "network,analytic",
    "grasp-clutter": "network,analytic",
    "cubic": "qmap,sac,ddpg,random,heuristic",
    "task1": "qmap,sac,ddpg,random,heuristic",
    "piles": "qmap,sac,ddpg,random,heuristic",
    "task3": "qmap,sac,ddpg,random,heuristic",
    "task3-piles": "qmap,sac,ddpg,random,heuristic",
    "robustness": "qmap",
}
#: The throw policy ``pgt eval robustness`` runs over task2 without --algo.
ROBUSTNESS_THROW_ALGOS = "ddpg"


def default_eval_algos(args: argparse.Namespace) -> str:
    """The policies ``pgt eval`` runs without --algo: the suite's, a throw policy for robustness over task2."""
    if args.suite == "robustness" and _throw_evaluation(args):
        return ROBUSTNESS_THROW_ALGOS
    return DEFAULT_EVAL_ALGOS[args.suite]


def _eval_grasping(args: argparse.Namespace) -> int:
    from pushgraspthrow.eval.grasping import GRASPERS, evaluate_grasping
    from pushgraspthrow.sim.scenario import Scenario

    algos = _algo_list(args.algo, GRASPERS)
    scenarios = [Scenario.load(args.scenarios)] if args.scenarios else None
    report, records = evaluate_grasping(
        args.suite, algos, args.episodes, args.seed, scenarios, weights=args.weights, workers=args.workers, ray=args.ray
    )
    out = Path(args.out or f"results/{args.suite}")
    for algo, recs in records.items():
        write_jsonl(out / f"{args.suite}_{algo}_seed{args.seed}.jsonl", recs)
    print(f"{args.suite}: {args.episodes} scenes, seed {args.seed}; records in {out}")
    print("| grasper | success | success if q > 0.7 | wall [s] |\n|---|---|---|---|")
    for r in report["results"]:
        confident = "-" if r["success_if_q_gt_0.7"] is None else f"{r['success_if_q_gt_0.7'] * 100:.1f}%"
        print(f"| {r['algo']} | {r['success_rate'] * 100:.1f}% | {confident} | {r['wall_s']:.0f} |")
    if args.json:
        _write_summary(args.json, report["results"][0] if len(algos) == 1 else report)
    return 0


def _grasp_error(text: str) -> tuple[float, float]:
    """``M,DEG`` of ``--grasp-error``, as two numbers (the ranges are checked with the evaluation)."""
    try:
        m, deg = (float(v) for v in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected M,DEG (two numbers, e.g. 0.003,2), got {text!r}") from None
    return m, deg


def _perturbations(text: str | None):  # -> Perturbations | None (imported lazily: --help stays fast)
    from pushgraspthrow.perturb import Perturbations

    return Perturbations.parse(text) if text else None


def _eval_push(args: argparse.Namespace) -> int:
    from pushgraspthrow.eval.push import evaluate_push
    from pushgraspthrow.policies.push import LEARNED, POLICIES
    from pushgraspthrow.report import plot_push
    from pushgraspthrow.sim.scenario import Scenario

    algos = _algo_list(args.algo, POLICIES)
    scenarios = [Scenario.load(args.scenarios)] if args.scenarios else None
    report, records = evaluate_push(
        args.suite,
        algos,
        args.episodes,
        args.seed,
        scenarios,
        policy_files=_policy_files(args.policy, LEARNED, algos),
        workers=args.workers,
        ray=args.ray,
        residual_scope=args.residual_scope,
        grasp_threshold=args.grasp_threshold,
        grasp_error=args.grasp_error,
        perturbations=_perturbations(args.perturb),
    )
    out = Path(args.out or f"results/{args.suite}")
    for algo, recs in records.items():
        write_jsonl(out / f"{args.suite}_{algo}_seed{args.seed}.jsonl", recs)
    plots = plot_push(records if args.suite == "task1" else {}, {args.suite: records}, out)
    print(
        f"{args.suite}: {args.episodes} episodes per row, seed {args.seed}; records and plots "
        f"({', '.join(p.name for p in plots)}) in {out}"
    )
    print(
        "| policy | row | success | actions | pushes | out of workspace | inaccurate grasp | push budget | throw miss |"
    )
    print("|---|---|---|---|---|---|---|---|---|")
    for r in report["results"]:
        for row, t in {**r["rows"], "all": r}.items():
            f = t["failures"]
            print(
                f"| {r['algo']} | {row} | {t['success_rate'] * 100:.1f}% | {t['avg_actions']:.2f} | "
                f"{t['avg_pushes']:.2f} | {f['target_out_of_workspace']} | {f['inaccurate_grasp']} | "
                f"{f['push_budget_exhausted']} | {f['throw_miss']} |"
            )
    if args.json:
        _write_summary(args.json, report["results"][0] if len(algos) == 1 else report)
    return 0


def _eval_robustness(args: argparse.Namespace) -> int:
    from pushgraspthrow.eval.robustness import evaluate_robustness
    from pushgraspthrow.perturb import Perturbations
    from pushgraspthrow.policies import push, throw

    throws = _throw_evaluation(args)
    policies = throw if throws else push
    kind = "throw" if throws else "push"
    if len(_algo_list(args.algo, policies.POLICIES)) != 1:
        raise PgtError(f"robustness: --algo names one {kind} policy of {list(policies.POLICIES)}, got {args.algo!r}")
    runs = [Perturbations.parse(item) for item in args.perturb.split(",")] if args.perturb else None
    settings: dict[str, object] = (
        {"latency": not args.no_latency, "throw_env": _throw_settings(args)}
        if throws
        else {"grasp_threshold": args.grasp_threshold, "grasp_error": args.grasp_error}
    )
    summary, records = evaluate_robustness(
        args.over,
        args.algo,
        args.episodes,
        args.seed,
        runs,
        policy_files=_policy_files(args.policy, policies.LEARNED, [args.algo]),
        workers=args.workers,
        ray=args.ray,
        progress=True,
        **settings,
    )
    out = Path(args.out or "results/robustness")
    household = throws and settings["throw_env"].get("objects") == "household"
    suite = f"{args.over}-household" if household else args.over  # its rows apart from the cubes'
    for name, recs in records.items():
        write_jsonl(out / f"{suite}_{args.algo}_{name}_seed{args.seed}.jsonl", recs)
    print(
        f"robustness of {args.algo} on {args.over}: {summary['episodes']} episodes each, seed {args.seed}; records in {out}"
    )
    print("| run | success | drop |\n|---|---|---|")
    print(f"| nominal | {summary['nominal_success_rate'] * 100:.1f}% | - |")
    for name, row in summary["perturbations"].items():
        print(f"| {name} | {row['success_rate'] * 100:.1f}% | {row['drop'] * 100:+.1f} |")
    if args.json:
        _write_summary(args.json, summary)
    return 0


def _write_summary(path: str, summary: dict) -> None:
    """An evaluation's summary JSON, with what it was measured with (``provenance.environment``)."""
    from pushgraspthrow.provenance import environment

    write_json(path, {**summary, "environment": environment()})


def _policy_files(items: list[str] | None, learned: tuple[str, ...], algos: list[str]) -> dict[str, str]:
    """--policy ALGO=FILE options as a dict; each ALGO must be one of the evaluated ``algos``."""
    files = {}
    for item in items or []:
        algo, sep, path = item.partition("=")
        if not sep or algo not in learned:
            raise PgtError(f"--policy: expected ALGO=FILE with ALGO in {list(learned)}, got {item!r}")
        if algo not in algos:
            raise PgtError(f"--policy {item}: {algo} is not evaluated (--algo {','.join(algos)}); add it to --algo")
        files[algo] = path
    return files


def _algo_list(text: str, valid: tuple[str, ...]) -> list[str]:
    """A comma-separated --algo list, checked against ``valid``."""
    algos = [a.strip() for a in text.split(",") if a.strip()]
    if not algos or any(a not in valid for a in algos):
        raise PgtError(f"--algo: expected a comma-separated subset of {list(valid)}, got {text!r}")
    return algos


def _throw_evaluation(args: argparse.Namespace) -> bool:
    """Whether ``pgt eval`` throws: task2, or the robustness suite over it."""
    return args.suite == "task2" or (args.suite == "robustness" and args.over == "task2")


def _throw_settings(args: argparse.Namespace) -> dict[str, object]:
    """Throw-v0 settings given on the command line (task2), the paper's where not given."""
    names = ("objects", "grasp_offset", "grasp_turn_deg", "basket_half_size", "throw_state")
    given = {n: getattr(args, n) for n in names if getattr(args, n, None) is not None}
    if "throw_state" in given:
        given["state"] = given.pop("throw_state")
    if given and not _throw_evaluation(args):
        raise PgtError(
            f"--objects, --grasp-offset, --grasp-turn-deg, --basket-half-size, --throw-state: task2 only, not {args.suite}"
        )
    return given


def _eval(args: argparse.Namespace) -> int:
    from pushgraspthrow.eval.suites import PUSH_SUITES
    from pushgraspthrow.eval.task2 import evaluate_task2, load_baskets
    from pushgraspthrow.policies.throw import LEARNED, POLICIES

    if args.episodes < 1:
        raise PgtError(f"--episodes: expected a positive number, got {args.episodes}")
    if args.algo is None:
        args.algo = default_eval_algos(args)
    if args.perturb and args.suite.startswith("grasp-"):
        raise PgtError(f"--perturb: only for the push suites, task2 and robustness, not {args.suite}")
    if args.grasp_error is not None and (_throw_evaluation(args) or args.suite.startswith("grasp-")):
        suite = "robustness over task2" if args.suite == "robustness" else args.suite
        raise PgtError(f"--grasp-error: only for the push suites and robustness over them, not {suite}")
    if args.suite.startswith("grasp-"):
        return _eval_grasping(args)
    if args.suite in PUSH_SUITES:
        return _eval_push(args)
    if args.suite == "robustness":
        return _eval_robustness(args)

    algos = _algo_list(args.algo, POLICIES)
    files = _policy_files(args.policy, LEARNED, algos)
    baskets = load_baskets(args.scenarios) if args.scenarios else None
    out = Path(args.out or f"results/{args.suite}")
    report = evaluate_task2(
        algos,
        args.episodes,
        args.seed,
        latency=not args.no_latency,
        baskets=baskets,
        policy_files=files,
        out_dir=out,
        workers=args.workers,
        progress=True,
        ray=args.ray,
        perturbations=_perturbations(args.perturb),
        throw_env=_throw_settings(args),
    )
    print(f"{report['suite']}: {args.episodes} throws per policy, seed {args.seed}")
    print("| policy | success | landing error (median) | wall s |")
    print("|---|---|---|---|")
    for r in report["results"]:
        print(
            f"| {r['algo']} | {r['success_rate'] * 100:.1f}% | {r['landing_error_median'] * 100:.1f} cm | {r['wall_s']:.0f} |"
        )
        for kind, rate in r.get("success_by_object", {}).items():
            print(f"|   {kind} | {rate * 100:.1f}% | | |")
    payload = report["results"][0] if len(report["results"]) == 1 else report
    if args.json:
        _write_summary(args.json, payload)
    print(f"records and plots in {out}")
    return 0


def _report(args: argparse.Namespace) -> int:
    from pushgraspthrow.report import report

    t0 = time.perf_counter()
    tables, plots = report(args.results, args.markdown)
    print(
        f"rebuilt {len(tables)} tables ({', '.join(tables)}) in {args.markdown} and {len(plots)} plots in "
        f"{Path(args.results) / 'plots'} from the records in {args.results} ({time.perf_counter() - t0:.1f} s)"
    )
    return 0


def _seed(text: str) -> int:
    """A --seed value: a non-negative integer (numpy's and Gymnasium's generators take no other)."""
    try:
        seed = int(text)
    except ValueError:
        seed = -1
    if seed < 0:
        raise argparse.ArgumentTypeError(f"expected a non-negative integer, got {text!r}")
    return seed


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``pgt``."""
    from pushgraspthrow.throwing.held import HELD_OBJECTS, THROW_STATES

    parser = argparse.ArgumentParser(prog="pgt", description="Push, grasp and throw with a simulated UR5e.")
    parser.add_argument("--version", action="version", version=f"pushgraspthrow {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)

    demo = sub.add_parser(
        "demo",
        help="run one episode and write a video and a top-down picture",
        description="The whole pipeline on a sampled cubic scenario: the top-down RGB-D camera "
        "and the grasp network rate the target; until it has a clear grasp (open jaws free of other "
        "objects) rated above 0.1, the pipeline's calibrated threshold, the push policy pushes "
        "(shipped SAC by default), then the robot grasps it and throws it into a "
        "basket beyond reach with the shipped throw policy (or places it into a near basket). "
        "Prints every decision and writes a video and a top-down picture; exits 0 whenever the "
        "episode ran, whatever its outcome.",
    )
    demo.add_argument(
        "--push-policy",
        choices=["sac", "ddpg", "qmap", "heuristic", "random"],
        help="push policy (default: the shipped SAC policy, else the heuristic baseline; qmap: the learned "
        "push-value map)",
    )
    demo.add_argument(
        "--basket",
        choices=["near", "far"],
        default="far",
        help="far (default): beyond reach, thrown into; near: reachable, placed into",
    )
    demo.add_argument(
        "--throw-policy",
        choices=["sac", "ddpg", "ballistic", "kernel"],
        help="throw policy for a far basket (default: the pipeline's, ddpg; a learned one throws with its "
        "weights learned on household objects, reading what the robot measured of what it holds)",
    )
    demo.add_argument(
        "--seed",
        type=_seed,
        default=15,
        help="scenario seed (default 15: a boxed-in target that the shipped SAC frees in three pushes; it frees "
        "fewer of such scenes than the rule does: success rates over many scenes are in RESULTS.md)",
    )
    demo.add_argument("--scenario", metavar="FILE", help="scenario JSON file instead of a sampled one")
    demo.add_argument("--out", default="out/demo", help="output folder (default out/demo)")
    demo.add_argument("--no-video", action="store_true", help="skip the video")
    demo.add_argument("--gif", action="store_true", help="write a GIF instead of an MP4")
    demo.add_argument(
        "--render",
        choices=["auto", "gl", "raycast"],
        default="auto",
        help="video renderer: OpenGL (EGL) when available, or ray casting (no GL needed)",
    )
    demo.set_defaults(func=_demo)

    scen = sub.add_parser(
        "scenario",
        help="sample or check scenario files",
        description="Scenario JSON files (format: see pushgraspthrow.sim.scenario).",
    )
    scen_sub = scen.add_subparsers(dest="scenario_command", required=True)
    sample = scen_sub.add_parser(
        "sample",
        help="write a sampled scenario as JSON",
        description="Sample a scenario and print it (or write it with --out).",
    )
    sample.add_argument("kind", choices=["cubic", "single"], help="cubic: boxed-in target; single: one cube")
    sample.add_argument("--basket", choices=["near", "far", "none"], default="near", help="basket placement")
    sample.add_argument("--seed", type=_seed, default=0, help="sampler seed")
    sample.add_argument("--out", metavar="FILE", help="output file (default: print)")
    sample.set_defaults(func=_scenario_sample)
    check = scen_sub.add_parser(
        "check",
        help="validate a scenario file and settle it in simulation",
        description="Validate a scenario file, build it and simulate 1 s.",
    )
    check.add_argument("file", help="scenario JSON file")
    check.set_defaults(func=_scenario_check)

    train = sub.add_parser(
        "train",
        help="train a policy with SB3 (SAC, DDPG, or DQN for the push-value map)",
        description="Train a policy; checkpoints, TensorBoard logs and a training curve go to "
        "the run folder, and --resume continues an interrupted run.",
    )
    train.add_argument(
        "task",
        choices=["push", "throw", "grasp"],
        help="push: the Task 1 push policy (PushGrasp-v0); throw: the Task 2 throw policy "
        "(Throw-v0); grasp: generate grasp-trial data and train the grasp network",
    )
    train.add_argument(
        "--algo",
        choices=["sac", "ddpg", "qmap"],
        help="push/throw: algorithm (default: the config's, else sac; qmap: the learned push-value map, push only)",
    )
    train.add_argument("--config", metavar="FILE", help="push/throw: YAML config (default: the shipped paper config)")
    train.add_argument("--seed", type=_seed, help="override the config's seed")
    train.add_argument("--steps", type=int, help="push/throw: override the config's total env steps")
    train.add_argument(
        "--scenes", type=int, help="grasp: round-1 scenes of grasp trials (default 1000, 16 trials each)"
    )
    train.add_argument(
        "--round2-scenes",
        type=int,
        help="grasp: round-2 scenes labelling the round-1 network's own proposals (default 600; 0: one round)",
    )
    train.add_argument("--epochs", type=int, help="grasp: training epochs per round (default 20)")
    train.add_argument("--workers", type=int, help="grasp: processes generating data (default 2)")
    train.add_argument(
        "--out", metavar="DIR", help="run folder (default runs/<task>_<algo>_seed<seed>, runs/grasp_seed<seed>)"
    )
    train.add_argument("--resume", action="store_true", help="continue the run in --out from its checkpoint")
    train.add_argument(
        "--seeds",
        type=_seed_list,
        metavar="S,S,...",
        help="push/throw: one run per seed, in --out (default runs/)/<task>_<algo>_seed<S>; a run with a "
        "checkpoint there continues from it",
    )
    train.add_argument(
        "--ray",
        nargs="?",
        const="local",
        metavar="ADDRESS",
        help="push/throw: run the seeds as Ray tasks, one core each, on a Ray started here (no ADDRESS) "
        "or a running cluster (auto, ray://HEAD:10001); a task whose worker dies resumes from its "
        "checkpoint",
    )
    train.add_argument("--no-progress", action="store_true", help="no progress bar")
    train.set_defaults(func=_train)

    ev = sub.add_parser(
        "eval",
        help="evaluate policies on a task suite",
        description="Evaluate policies on a suite; all policies see the same episodes (episode i "
        "uses seed SEED + i). Writes per-episode records (JSONL) and plots to --out, and a JSON "
        "summary to --json: one object for one policy, or {suite, seed, episodes, results: [...]} "
        "for several.",
    )
    ev.add_argument(
        "suite",
        choices=[
            "cubic",
            "task1",
            "piles",
            "task2",
            "task3",
            "task3-piles",
            "grasp-isolated",
            "grasp-clutter",
            "robustness",
        ],
        help="cubic / task1 / piles: push until the target is graspable and grasp it (PushGrasp-v0; "
        "cubic: the training distribution, task1: ten fixed cubic scenes, piles: 10 household objects "
        "with the target fully / partially visible / hidden; --episodes per scene or class); "
        "task3: the same, then throw the target into a basket beyond reach (PushGraspThrow-v0, shipped "
        "household DDPG throw policy); task3-piles: the piles of the same seeds, thrown likewise; "
        "task2: throw into a randomly placed basket (Throw-v0); grasp-isolated / grasp-clutter: "
        "execute the top-ranked grasp on one / six household-like objects; robustness: one push policy "
        "on the --over suite's episodes, nominally and under each --perturb perturbation alone (default: "
        "each at its default level)",
    )
    ev.add_argument(
        "--algo",
        help="cubic/task1/piles/task3: comma-separated push policies: qmap (the learned push-value map), "
        "sac, ddpg (shipped or --policy), random, heuristic (default all five); robustness: one of them "
        "(default qmap; over task2 ddpg); "
        "task2: comma-separated policies: sac, ddpg (shipped or --policy), "
        "kernel, ballistic (default sac,ddpg,kernel,ballistic); grasp suites: network (the grasp network, "
        "shipped or --weights), analytic (the jaw-fit scorer) (default network,analytic)",
    )
    ev.add_argument("--episodes", type=int, default=100, help="episodes per policy (default 100)")
    ev.add_argument("--seed", type=_seed, default=0, help="first episode seed (default 0)")
    ev.add_argument("--json", metavar="FILE", help="write the summary JSON here")
    ev.add_argument(
        "--scenarios",
        metavar="FILE",
        help='task2: basket positions {"baskets": [{"pos": [x, y]}, ...]}; other suites: a scenario file',
    )
    ev.add_argument(
        "--policy",
        action="append",
        metavar="ALGO=FILE",
        help="evaluate this SB3 model file instead (a push policy acts in the configuration it was trained in: "
        "read from the .json beside the file, or from the config.yaml of the training run whose folder holds it)",
    )
    ev.add_argument(
        "--weights", metavar="FILE", help="grasp suites: grasp network weights to use instead of the shipped ones"
    )
    ev.add_argument(
        "--workers",
        type=int,
        default=1,
        help="processes (default 1; 2 uses both cores of a 2-core machine; the records do not depend on it)",
    )
    ev.add_argument(
        "--ray",
        nargs="?",
        const="local",
        metavar="ADDRESS",
        help="run the episodes as Ray tasks: on a Ray started here (no ADDRESS), or on a running "
        "cluster (auto, or ray://HEAD:10001); needs pip install -e '.[ray]'; the records do not depend "
        "on it",
    )
    ev.add_argument("--no-latency", action="store_true", help="no gripper-release latency")
    ev.add_argument(
        "--objects",
        choices=HELD_OBJECTS,
        help="task2: what is thrown (default cube, the paper's; household: sponges, blocks, cans, balls)",
    )
    ev.add_argument(
        "--grasp-offset", type=float, metavar="M", help="task2: grasps up to M metres off the object's centre (0-0.03)"
    )
    ev.add_argument("--grasp-turn-deg", type=float, metavar="DEG", help="task2: grasps turned by up to DEG (0-45)")
    ev.add_argument(
        "--basket-half-size", type=float, metavar="M", help="task2: the basket's inner half-width (default 0.15 m)"
    )
    ev.add_argument(
        "--throw-state",
        choices=THROW_STATES,
        help="task2: the policy's state (informed: also what the robot measured of the held object)",
    )
    ev.add_argument(
        "--residual-scope",
        choices=["visible", "all"],
        default="visible",
        help="push suites: where a policy trained in a residual configuration (--policy FILE) corrects the rule: "
        "only while the target is fully visible and the rule pushes straight (default, as every residual result in "
        "RESULTS.md was measured), or everywhere",
    )
    ev.add_argument(
        "--grasp-threshold",
        type=float,
        metavar="Q",
        help="push suites: grasp once the target's clear grasp is rated above Q (default: the policy "
        "configuration's; with the jaw check 0.1, calibrated in RESULTS.md; 0.7 is the paper's)",
    )
    ev.add_argument(
        "--grasp-error",
        type=_grasp_error,
        metavar="M,DEG",
        help="push suites: send the arm to the clear grasp that best withstands a pose error of this std (M "
        "metres per axis, DEG degrees about the vertical), its rating times the share of fixed error draws its "
        "jaws stay clear under (default: 0.003,2, the arm's error and the robustness suite's control error; "
        "0,0: the best-rated clear grasp)",
    )
    ev.add_argument(
        "--perturb",
        metavar="NAME[=LEVEL],...",
        help="push suites, task2: run every episode under these perturbations together; robustness: run each "
        "alone (depth_noise, camera_pose, intrinsics, friction, mass, table_friction, control, latency, "
        "unseen_objects; task2: friction, mass, latency; "
        "perturb/__init__.py lists the levels, their defaults and why)",
    )
    ev.add_argument(
        "--over",
        default="task1",
        choices=["cubic", "task1", "piles", "task3", "task3-piles", "task2"],
        help="robustness: the suite (default task1; task2: --algo names a throw policy, and only friction, "
        "mass and latency apply)",
    )
    ev.add_argument("--out", help="folder for records and plots (default results/<suite>)")
    ev.set_defaults(func=_eval)

    rep = sub.add_parser(
        "report",
        help="rebuild the result tables and plots from saved records",
        description="Rebuild the paper's tables (Task 1 per scenario, piles by visibility, Task 2, "
        "Task 3, grasping) with the paper's numbers beside ours, from the per-episode records that "
        "`pgt eval` and the benchmarks/ scripts save under results/. Tables replace the blocks "
        "between '<!-- pgt report: NAME -->' and '<!-- pgt report end -->' in the markdown file "
        "(missing blocks are appended); plots go to results/plots/.",
    )
    rep.add_argument("--results", default="results", help="records folder (default results)")
    rep.add_argument("--markdown", default="RESULTS.md", help="markdown file to update (default RESULTS.md)")
    rep.set_defaults(func=_report)

    teach = sub.add_parser(
        "teach",
        help="record a throwing kernel by kinesthetic teaching",
        description="Kinesthetic teaching of the throwing kernel: the shoulder is put in "
        "freedrive and a demonstration is recorded and fitted. Headless by default (a scripted "
        "demonstrator); --interactive opens the MuJoCo viewer (needs a display): drag the arm "
        "with Ctrl + right mouse button, press Space to release, close the window to finish.",
    )
    mode = teach.add_mutually_exclusive_group()
    mode.add_argument("--headless", action="store_true", help="scripted demonstrator, no display (default)")
    mode.add_argument("--interactive", action="store_true", help="demonstrate in the MuJoCo viewer")
    teach.add_argument("--start", type=float, default=-3.0, help="headless: shoulder start angle [rad]")
    teach.add_argument("--end", type=float, default=-1.2, help="headless: shoulder end angle [rad]")
    teach.add_argument("--duration", type=float, default=1.25, help="headless: swing duration [s]")
    teach.add_argument("--release-at", type=float, default=0.5, help="headless: release at this fraction of it")
    teach.add_argument("--out", default="throw_kernel.json", help="kernel file to write")
    teach.set_defaults(func=_teach)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Entry point of ``pgt``."""
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except PgtError as err:
        print(f"pgt: error: {err}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
