"""Copy a finished training run's policy into the package, with its provenance beside it.

Usage:
    python tools/ship_policy.py RUN NAME [--command "pgt train throw --algo sac --seed 0"] [--weights best]
    python tools/ship_policy.py RUN NAME --snapshot RUN/snapshots/best_58000.zip

Writes ``src/pushgraspthrow/policies/<NAME>.zip`` (the SB3 model without its optimisers' moment
estimates, which only training needs: continue a run from its folder's checkpoint, not from the
shipped file) and ``<NAME>.json``: the run's meta.json (env steps, wall clock, git revision,
versions, final and best evaluation, the env's whole configuration), its resolved config, the
command, the whole training curve, which weights were shipped and their policy digest.
``--weights best`` ships the run's ``best_model.zip``, the weights of its best evaluation on the
training distribution (the run's own validation scenes, never an evaluation suite's).
``--snapshot FILE`` ships a copy the run kept of an earlier checkpoint or best model (in ``RUN/snapshots/``):
the weights that were the run's best when the evaluation suites measured them, before it went on.
"""

from __future__ import annotations

import argparse
import csv
import json
from pathlib import Path

import yaml

from pushgraspthrow.provenance import model_env_steps, policy_sha256
from pushgraspthrow.weights import load_sb3

POLICIES = Path(__file__).resolve().parents[1] / "src" / "pushgraspthrow" / "policies"
WEIGHTS = {"final": "model.zip", "best": "best_model.zip"}


def _save_for_inference(src: Path, dst: Path, algo: str) -> None:
    """Copy an SB3 model file with the optimiser states emptied (a few times smaller)."""
    model = load_sb3(src, algo)
    if algo == "qmap":  # one optimiser for the push-value map (its target copy has none)
        optimisers = [model.policy.optimizer]
    else:
        optimisers = [model.actor.optimizer, model.critic.optimizer, getattr(model, "ent_coef_optimizer", None)]
    for optimiser in filter(None, optimisers):
        optimiser.state.clear()
    model.save(dst)


def _shipped_weights(meta: dict, weights: str) -> dict:
    """Which of the run's weights are shipped, with their env steps and evaluation."""
    row = meta["best_eval"] if weights == "best" else meta["final_eval"]
    return {"file": WEIGHTS[weights], "env_steps": int(row["env_steps"]), "eval": row}


def _snapshot_weights(run: Path, snapshot: Path, curve: list[dict]) -> dict:
    """Which snapshot is shipped, with its env steps and the curve's evaluation at them."""
    if snapshot.resolve().parent != (run / "snapshots").resolve() or not snapshot.is_file():
        raise ValueError(f"--snapshot: {snapshot} is not a file in {run}/snapshots/")
    steps = model_env_steps(snapshot)
    row = next((r for r in curve if int(r["env_steps"]) == steps), None)
    if row is None:
        raise ValueError(f"--snapshot: the run's curve has no evaluation at {steps} env steps")
    return {"file": f"snapshots/{snapshot.name}", "env_steps": steps, "eval": {**row, "env_steps": steps}}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("run", type=Path, help="a finished `pgt train` run folder (with meta.json)")
    parser.add_argument("name", help="the shipped name, e.g. push_sac")
    parser.add_argument("--command", default="", help="the command that trained the run")
    parser.add_argument("--weights", choices=sorted(WEIGHTS), default="final", help="final or best (default final)")
    parser.add_argument("--snapshot", type=Path, help="a file in RUN/snapshots/ to ship instead (module docstring)")
    args = parser.parse_args()
    run: Path = args.run
    if not (run / "meta.json").is_file():
        parser.error(f"{run}: no meta.json (an unfinished run: finish it with `pgt train ... --resume --steps N`)")
    meta = json.loads((run / "meta.json").read_text())
    meta["config"] = yaml.safe_load((run / "config.yaml").read_text())
    if "env_config" not in meta and meta["env_id"] == "pushgraspthrow/PushGrasp-v0":
        # a run from before meta.json held it: the env its env_kwargs built (the paper preset's defaults)
        from pushgraspthrow.envs.config import PushGraspConfig

        meta["env_config"] = PushGraspConfig().replace(**meta["config"].get("env_kwargs", {})).to_dict()
    meta["command"] = args.command
    with open(run / "curve.csv") as f:
        meta["curve"] = [{k: float(v) for k, v in row.items()} for row in csv.DictReader(f)]
    source = run / WEIGHTS[args.weights]
    if args.snapshot is not None:
        try:
            meta["shipped_weights"] = _snapshot_weights(run, args.snapshot, meta["curve"])
        except ValueError as err:
            parser.error(str(err))
        source = args.snapshot
    elif "best_eval" in meta:
        meta["shipped_weights"] = _shipped_weights(meta, args.weights)
    elif args.weights == "best":
        parser.error(f"{run}/meta.json names no best_eval: ship its final weights")
    dst = POLICIES / f"{args.name}.zip"
    _save_for_inference(source, dst, meta["algo"])
    meta["policy_sha256"] = policy_sha256(dst)
    (POLICIES / f"{args.name}.json").write_text(json.dumps(meta, indent=1) + "\n")
    print(f"shipped {source} as policies/{args.name}.zip ({dst.stat().st_size / 1e6:.1f} MB)")


if __name__ == "__main__":
    main()
