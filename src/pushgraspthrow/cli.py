"""The ``pgt`` command: demo and scenario tools (``pgt --help``, ``pgt <command> --help``)."""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

from pushgraspthrow import __version__
from pushgraspthrow.errors import PgtError


def _demo(args: argparse.Namespace) -> int:
    from pushgraspthrow.perception.camera import RayCastCamera
    from pushgraspthrow.scripted import run_episode
    from pushgraspthrow.sim.cell import WorkCell
    from pushgraspthrow.sim.primitives import Primitives
    from pushgraspthrow.sim.scenario import Scenario, sample_basket, sample_cubic
    from pushgraspthrow.viz import VideoRecorder, save_topdown

    wall0 = time.perf_counter()
    if args.scenario:
        scenario = Scenario.load(args.scenario)
    else:
        rng = np.random.default_rng(args.seed)
        scenario = sample_cubic(rng, basket=sample_basket(rng, "near"))
    if scenario.basket is None:
        raise PgtError("the demo needs a scenario with a basket (add a 'basket' entry to the file)")
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    cell = WorkCell(scenario)
    skills = Primitives(cell)
    frame = RayCastCamera(cell.model, "topdown").render(cell.data)
    topdown = save_topdown(frame, out / "topdown.png", title=f"scenario {scenario.name} (seed {args.seed})")
    recorder = None
    if not args.no_video:
        recorder = VideoRecorder(cell, camera="closeup", backend=args.render)
        cell.recorder = recorder
    print(f"pgt demo (scripted, privileged object poses): {len(scenario.objects)} objects, target "
          f"{scenario.target!r}, basket {scenario.basket.distance:.2f} m away")
    log = run_episode(skills)
    for i, (push, result) in enumerate(log.pushes, 1):
        print(f"  push {i}: from ({push.point[0]:.3f}, {push.point[1]:.3f}) m, direction "
              f"{np.degrees(push.direction):.0f} deg, length {push.length:.2f} m -> {result}")
    for name, result in (("grasp", log.grasp), ("place", log.place)):
        if result is not None:
            print(f"  {name}: {result}")
    written = [topdown]
    if recorder is not None:
        written.append(recorder.save(out / ("demo.gif" if args.gif else "demo.mp4")))
    outcome = "success" if log.success else "failure"
    print(f"{outcome}: {len(log.pushes)} push(es), grasp {'ok' if log.grasp and log.grasp.ok else 'failed'}, "
          f"place {'ok' if log.success else 'not done'}; {cell.time:.1f} s simulated in "
          f"{time.perf_counter() - wall0:.1f} s wall; wrote {', '.join(str(p) for p in written)}")
    return 0 if log.success else 1


def _scenario_sample(args: argparse.Namespace) -> int:
    from pushgraspthrow.sim.scenario import sample_basket, sample_cubic, single_object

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


def _scenario_check(args: argparse.Namespace) -> int:
    from pushgraspthrow.sim.cell import WorkCell
    from pushgraspthrow.sim.scenario import Scenario

    scenario = Scenario.load(args.file)
    cell = WorkCell(scenario)
    cell.run_for(1.0)  # settles the objects; raises SimulationError if the scene is unstable
    moved = np.linalg.norm(cell.object_positions() - np.array([o.pos for o in scenario.objects]), axis=1)
    print(f"{args.file}: valid, {len(scenario.objects)} objects, target {scenario.target!r}, "
          f"basket {'none' if scenario.basket is None else f'{scenario.basket.distance:.2f} m'}; "
          f"largest settling motion in 1 s: {moved.max() * 1000:.1f} mm")
    return 0


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``pgt``."""
    parser = argparse.ArgumentParser(prog="pgt", description="Push, grasp and throw with a simulated UR5e.")
    parser.add_argument("--version", action="version", version=f"pushgraspthrow {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)

    demo = sub.add_parser("demo", help="run one episode and write a video and a top-down picture",
                          description="Singulate, grasp and place a target cube on a sampled cubic scenario. "
                          "Until trained policies ship, the demo is scripted (it reads object poses from "
                          "the simulator); --scripted selects that mode explicitly.")
    demo.add_argument("--scripted", action="store_true", help="scripted pushes (currently the only mode)")
    demo.add_argument("--seed", type=int, default=0, help="scenario seed (default 0)")
    demo.add_argument("--scenario", metavar="FILE", help="scenario JSON file instead of a sampled one")
    demo.add_argument("--out", default="out/demo", help="output folder (default out/demo)")
    demo.add_argument("--no-video", action="store_true", help="skip the video")
    demo.add_argument("--gif", action="store_true", help="write a GIF instead of an MP4")
    demo.add_argument("--render", choices=["auto", "gl", "raycast"], default="auto",
                      help="video renderer: OpenGL (EGL) when available, or ray casting (no GL needed)")
    demo.set_defaults(func=_demo)

    scen = sub.add_parser("scenario", help="sample or check scenario files",
                          description="Scenario JSON files (format: see pushgraspthrow.sim.scenario).")
    scen_sub = scen.add_subparsers(dest="scenario_command", required=True)
    sample = scen_sub.add_parser("sample", help="write a sampled scenario as JSON",
                                 description="Sample a scenario and print it (or write it with --out).")
    sample.add_argument("kind", choices=["cubic", "single"], help="cubic: boxed-in target; single: one cube")
    sample.add_argument("--basket", choices=["near", "far", "none"], default="near", help="basket placement")
    sample.add_argument("--seed", type=int, default=0, help="sampler seed")
    sample.add_argument("--out", metavar="FILE", help="output file (default: print)")
    sample.set_defaults(func=_scenario_sample)
    check = scen_sub.add_parser("check", help="validate a scenario file and settle it in simulation",
                                description="Validate a scenario file, build it and simulate 1 s.")
    check.add_argument("file", help="scenario JSON file")
    check.set_defaults(func=_scenario_check)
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
