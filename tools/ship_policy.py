"""Copy a finished training run's policy into the package, with its provenance beside it.

Usage:
    python tools/ship_policy.py runs/throw_sac_seed0 throw_sac ["pgt train throw --algo sac --seed 0"]

Writes ``src/pushgraspthrow/policies/<name>.zip`` (the SB3 model without its optimisers' moment
estimates, which only training needs: continue a run from its folder's checkpoint, not from the
shipped file) and ``<name>.json``: the run's meta.json (env steps, wall clock, git revision,
versions, final evaluation, the env's whole configuration), its resolved config, the command, and
the whole training curve.
"""

from __future__ import annotations

import csv
import json
import sys
from pathlib import Path

import yaml

POLICIES = Path(__file__).resolve().parents[1] / "src" / "pushgraspthrow" / "policies"


def _save_for_inference(src: Path, dst: Path, algo: str) -> None:
    """Copy an SB3 model file with the optimiser states emptied (a few times smaller)."""
    from stable_baselines3 import DDPG, SAC

    model = {"sac": SAC, "ddpg": DDPG}[algo].load(src, device="cpu")
    optimisers = [model.actor.optimizer, model.critic.optimizer, getattr(model, "ent_coef_optimizer", None)]
    for optimiser in filter(None, optimisers):
        optimiser.state.clear()
    model.save(dst)


def main() -> None:
    run, name = Path(sys.argv[1]), sys.argv[2]
    command = sys.argv[3] if len(sys.argv) > 3 else ""
    meta = json.loads((run / "meta.json").read_text())
    meta["config"] = yaml.safe_load((run / "config.yaml").read_text())
    if "env_config" not in meta and meta["env_id"] == "pushgraspthrow/PushGrasp-v0":
        # a run from before meta.json held it: the env its env_kwargs built (the paper preset's defaults)
        from pushgraspthrow.envs.config import PushGraspConfig

        meta["env_config"] = PushGraspConfig().replace(**meta["config"].get("env_kwargs", {})).to_dict()
    meta["command"] = command
    with open(run / "curve.csv") as f:
        meta["curve"] = [{k: float(v) for k, v in row.items()} for row in csv.DictReader(f)]
    _save_for_inference(run / "model.zip", POLICIES / f"{name}.zip", meta["algo"])
    (POLICIES / f"{name}.json").write_text(json.dumps(meta, indent=1) + "\n")
    print(f"shipped {run} as policies/{name}.zip ({(POLICIES / f'{name}.zip').stat().st_size / 1e6:.1f} MB)")


if __name__ == "__main__":
    main()
