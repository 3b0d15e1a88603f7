"""Keep a training run's records in the repository, without its weights: config, curve and plot,
the TensorBoard scalars, and a progress file naming the checkpoint (the best evaluation's weights, and
any copies of earlier checkpoints in RUN/snapshots/) by its policy digest.

Usage:
    python tools/record_run.py RUN DEST [--status TEXT] [--git REV] [--started TEXT]

RUN is a ``pgt train`` output folder (checkpoints stay there, outside the repository); DEST a folder
under results/. The progress file says how far the checkpoint got (env steps, wall clock), the
sha256 of its policy tensors (``provenance.policy_sha256``: the same for the run's file and an
inference copy shipped from it) and the machine it ran on.
"""

from __future__ import annotations

import argparse
import json
import shutil
from pathlib import Path

from pushgraspthrow.files import write_json
from pushgraspthrow.provenance import environment, model_env_steps, policy_sha256


def tensorboard_scalars(tb: Path, max_points: int = 200) -> dict[str, list[list[float]]]:
    """Every scalar tag of a run's TensorBoard folder as ``[[step, value], ...]`` (all event files, in
    order), thinned evenly to at most ``max_points`` a tag (the last point always kept)."""
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    scalars: dict[str, list[list[float]]] = {}
    for events in sorted(tb.rglob("events.out.tfevents.*")):
        accumulator = EventAccumulator(str(events), size_guidance={"scalars": 0})
        accumulator.Reload()
        for tag in accumulator.Tags()["scalars"]:
            scalars.setdefault(tag, []).extend([e.step, round(e.value, 6)] for e in accumulator.Scalars(tag))
    return {tag: _thin(points, max_points) for tag, points in scalars.items()}


def _thin(points: list, max_points: int) -> list:
    if len(points) <= max_points:
        return points
    stride = -(-len(points) // max_points)
    return points[::stride] if (len(points) - 1) % stride == 0 else [*points[::stride], points[-1]]


def write_scalars(path: Path, scalars: dict[str, list[list[float]]]) -> None:
    """One line a tag: small and readable in a diff."""
    lines = [f"{json.dumps(tag)}: {json.dumps(points)}" for tag, points in scalars.items()]
    path.write_text("{\n" + ",\n".join(lines) + "\n}\n")


def checkpoint_progress(model: Path, name: str = "checkpoint") -> dict[str, object]:
    """Env steps and the policy digest of a model file, as ``<name>_env_steps`` / ``<name>_policy_sha256``."""
    return {f"{name}_env_steps": model_env_steps(model), f"{name}_policy_sha256": policy_sha256(model)}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("run", type=Path, help="the training run's output folder")
    parser.add_argument("dest", type=Path, help="where its records go (a folder under results/)")
    parser.add_argument("--status", default="running", help="what the run is doing (default: running)")
    parser.add_argument("--git", default=None, help="the git revision it was started from")
    parser.add_argument("--started", default=None, help="when it was started (UTC)")
    args = parser.parse_args()
    args.dest.mkdir(parents=True, exist_ok=True)
    for name in ("config.yaml", "curve.csv", "curve.png", "meta.json"):
        if (args.run / name).is_file():
            shutil.copy2(args.run / name, args.dest / name)
    if (args.run / "tb").is_dir():
        write_scalars(args.dest / "train_scalars.json", tensorboard_scalars(args.run / "tb"))
    progress = {"status": args.status, "git": args.git, "started": args.started}
    if (args.run / "checkpoint" / "model.zip").is_file():
        progress |= checkpoint_progress(args.run / "checkpoint" / "model.zip")
    if (args.run / "best_model.zip").is_file():  # the weights of the best evaluation, which a run may ship
        progress |= checkpoint_progress(args.run / "best_model.zip", "best")
    snapshots = sorted((args.run / "snapshots").glob("*.zip"), key=lambda f: f.stat().st_mtime)
    if snapshots:  # kept copies of earlier checkpoints, which a run may ship one of
        progress["snapshots"] = {f.name: checkpoint_progress(f, "snapshot") for f in snapshots}
    progress |= {"checkpoint_folder": f"{args.run} (outside the repository)", "environment": environment()}
    write_json(args.dest / "progress.json", progress)
    print(f"recorded {args.run} in {args.dest}")


if __name__ == "__main__":
    main()
