"""Training the grasp network on grasp-trial data (see :mod:`pushgraspthrow.grasping.dataset`).

Labels are sparse, as the trials are: around each executed grasp (a 3 x 3 cell patch) the
quality target is its outcome; where it succeeded, the angle and opening targets are the
executed ones. Cells far from every object (> 2.4 cm) are certain failures (nothing to close
on) and are labelled 0 with a small weight. Training augments with the 8 flips/rotations of
the square map, turning the angle targets with them.

A run folder holds ``data/`` and ``round2/`` (the shards), ``checkpoint_<round>.pt`` (model,
optimiser, epoch, RNG: ``--resume`` continues from it), ``curve_<round>.json`` (losses and
validation metrics per epoch), ``graspnet_round1.pt`` (the round-2 proposer), ``graspnet.pt`` and
``graspnet.json`` (final weights and provenance).
"""

from __future__ import annotations

import math
import time
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np
import torch
from scipy import ndimage
from torch import nn
from tqdm import tqdm

import pushgraspthrow
from pushgraspthrow.errors import ConfigError
from pushgraspthrow.files import write_json
from pushgraspthrow.grasping.dataset import ROUND2_PLAN, ROUND2_SEED_BASE, SHARD_SCENES, generate, join, load_shards
from pushgraspthrow.grasping.network import GGCNN, GraspNet, network_input
from pushgraspthrow.provenance import git_revision
from pushgraspthrow.sim.cell import MAX_OPENING


@dataclass
class GraspTrainConfig:
    """Data and optimisation settings of a grasp network run."""

    scenes: int = 1000  #: round-1 scenes (analytic proposals; trials per scene: see dataset.TrialPlan)
    round2_scenes: int = 600  #: round-2 scenes (the round-1 network's proposals); 0: one round
    epochs: int = 20
    batch_size: int = 32
    lr: float = 1e-3
    width: int = 16  #: channels of the first layer
    val_fraction: float = 0.1  #: last scenes held out for validation
    background_weight: float = 0.05
    seed: int = 0
    workers: int = 2  #: processes generating data


def label_maps(data: dict[str, np.ndarray], background_weight: float) -> dict[str, np.ndarray]:
    """Dense target and weight maps (S, H, W) from the trials of each scene."""
    heights = data["heights"]
    s, h, w = heights.shape
    q_sum, q_n = np.zeros((s, h, w), np.float32), np.zeros((s, h, w), np.float32)
    ang = np.zeros((s, 3, h, w), np.float32)  # cos 2t, sin 2t, width / MAX_OPENING
    a_n = np.zeros((s, h, w), np.float32)
    for i, (r, c) in enumerate(data["cell"]):
        k, patch = data["scene"][i], (slice(max(r - 1, 0), r + 2), slice(max(c - 1, 0), c + 2))
        ok = float(data["success"][i])
        q_sum[k][patch] += ok
        q_n[k][patch] += 1
        if ok:
            t = 2 * float(data["angle"][i])
            ang[k, :, patch[0], patch[1]] += np.array(
                [math.cos(t), math.sin(t), data["width"][i] / MAX_OPENING], np.float32
            )[:, None, None]
            a_n[k][patch] += 1
    quality = np.divide(q_sum, q_n, out=np.zeros_like(q_sum), where=q_n > 0)
    weight = (q_n > 0).astype(np.float32)
    far = ~ndimage.binary_dilation(heights > 0.01, structure=np.ones((1, 13, 13), bool))
    weight[far & (q_n == 0)] = background_weight
    ang = np.divide(ang, a_n[:, None], out=np.zeros_like(ang), where=a_n[:, None] > 0)
    return {"quality": quality, "q_weight": weight, "angle_width": ang, "a_weight": (a_n > 0).astype(np.float32)}


def augment(batch: dict[str, torch.Tensor], k: int) -> dict[str, torch.Tensor]:
    """Dihedral transform ``k`` (0..7) of maps (..., H, W), with the angle targets turned along.

    Rows are world x and columns world y: flipping rows maps the jaw yaw t to pi - t, flipping
    columns to -t (both negate sin 2t), transposing to pi/2 - t (negates cos 2t)."""
    out = dict(batch)
    flip_r, flip_c, transpose = k & 1, k & 2, k & 4
    for key, x in out.items():
        if flip_r:
            x = x.flip(-2)
        if flip_c:
            x = x.flip(-1)
        if transpose:
            x = x.transpose(-2, -1)
        out[key] = x
    aw = out["angle_width"].clone()
    if flip_r:
        aw[:, 1] *= -1
    if flip_c:
        aw[:, 1] *= -1
    if transpose:
        aw[:, 0] *= -1
    out["angle_width"] = aw
    return out


def losses(model: GGCNN, batch: dict[str, torch.Tensor]) -> tuple[torch.Tensor, dict[str, float]]:
    """Weighted quality BCE + angle/width regression on successful-trial cells."""
    out = model(batch["input"])
    qw = batch["q_weight"]
    bce = nn.functional.binary_cross_entropy_with_logits(out[:, 0], batch["quality"], reduction="none")
    l_q = (bce * qw).sum() / qw.sum().clamp(min=1.0)
    aw, target = batch["a_weight"], batch["angle_width"]
    pred = torch.cat([out[:, 1:3], torch.sigmoid(out[:, 3:4])], dim=1)
    l_a = (((pred - target) ** 2).sum(1) * aw).sum() / aw.sum().clamp(min=1.0)
    return l_q + l_a, {"quality": l_q.item(), "angle_width": l_a.item()}


def _tensors(data: dict[str, np.ndarray], labels: dict[str, np.ndarray], idx: np.ndarray) -> dict[str, torch.Tensor]:
    batch = {"input": network_input(data["heights"][idx])}
    for key, value in labels.items():
        batch[key] = torch.from_numpy(value[idx])
    return batch


def validation_metrics(model: GGCNN, data: dict[str, np.ndarray], scenes: np.ndarray) -> dict[str, float]:
    """Accuracy and calibration of the predicted quality at held-out trials."""
    trials = np.isin(data["scene"], scenes)
    if not trials.any():
        return {}
    model.eval()
    with torch.inference_mode():
        q = torch.sigmoid(model(network_input(data["heights"][scenes]))[:, 0]).numpy()
    model.train()
    index = {s: i for i, s in enumerate(scenes)}
    rows = np.array([index[s] for s in data["scene"][trials]])
    cells = data["cell"][trials]
    pred, truth = q[rows, cells[:, 0], cells[:, 1]], data["success"][trials]
    high = pred > 0.7
    return {
        "val_accuracy": float(((pred > 0.5) == truth).mean()),
        "val_success_if_q_gt_0.7": float(truth[high].mean()) if high.any() else float("nan"),
        "val_trials": int(trials.sum()),
    }


class GraspRun:
    """A grasp network training run in ``folder`` (data, checkpoints, curve, final weights)."""

    def __init__(self, config: GraspTrainConfig, folder: str | Path) -> None:
        if config.scenes < 2 or config.epochs < 1 or config.batch_size < 1:
            raise ConfigError("grasp training: scenes >= 2, epochs >= 1 and batch_size >= 1 are needed")
        self.cfg, self.folder = config, Path(folder)
        self.folder.mkdir(parents=True, exist_ok=True)

    def run(self, resume: bool = False, progress: bool = True) -> GraspNet:
        """Generate missing data, train (from the checkpoints with ``resume``), write the weights.

        Round 1 learns from the analytic proposals; with ``round2_scenes`` a second round labels
        the round-1 network's own proposals (across its quality range) and retrains on both, so
        that the quality it predicts is the success of the grasp it would execute."""
        cfg, t0, git = self.cfg, time.perf_counter(), git_revision()
        generate(self.folder / "data", cfg.scenes, workers=cfg.workers, progress=progress)
        data = load_shards(self.folder / "data", math.ceil(cfg.scenes / SHARD_SCENES))
        model, curve = self._fit(data, "round1", resume, progress)
        if cfg.round2_scenes:
            first = self.folder / "graspnet_round1.pt"
            GraspNet(model.eval()).save(first)
            generate(
                self.folder / "round2",
                cfg.round2_scenes,
                workers=cfg.workers,
                base_seed=ROUND2_SEED_BASE,
                progress=progress,
                plan=ROUND2_PLAN,
                proposer=str(first),
            )
            data = join(data, load_shards(self.folder / "round2", math.ceil(cfg.round2_scenes / SHARD_SCENES)))
            model, curve = self._fit(data, "round2", resume, progress)
        meta = {
            "config": asdict(cfg),
            "git": git,
            "pushgraspthrow": pushgraspthrow.__version__,
            "torch": str(torch.__version__),
            "scenes": int(len(data["heights"])),
            "trials": int(len(data["success"])),
            "trial_success_rate": float(data["success"].mean()),
            "final": curve[-1] if curve else {},
            "wall_s": round(time.perf_counter() - t0, 1),
            "command": f"pgt train grasp --scenes {cfg.scenes} --round2-scenes {cfg.round2_scenes} "
            f"--epochs {cfg.epochs} --seed {cfg.seed}",
        }
        net = GraspNet(model.eval(), meta)
        net.save(self.folder / "graspnet.pt")
        write_json(self.folder / "graspnet.json", meta)
        return net

    def _fit(
        self, data: dict[str, np.ndarray], stage: str, resume: bool, progress: bool
    ) -> tuple[GGCNN, list[dict[str, Any]]]:
        """Train a fresh network on ``data`` (the last ``val_fraction`` of its scenes held out),
        checkpointing every epoch to ``checkpoint_<stage>.pt``."""
        cfg, t0 = self.cfg, time.perf_counter()
        labels = label_maps(data, cfg.background_weight)
        n = len(data["heights"])
        n_val = max(1, int(round(n * cfg.val_fraction)))
        train_idx, val_idx = np.arange(n - n_val), np.arange(n - n_val, n)
        torch.manual_seed(cfg.seed)
        rng = np.random.default_rng(cfg.seed)
        model = GGCNN(cfg.width)
        opt = torch.optim.Adam(model.parameters(), lr=cfg.lr)
        curve: list[dict[str, Any]] = []
        start_epoch, wall0 = 0, 0.0
        ckpt = self.folder / f"checkpoint_{stage}.pt"
        if resume and ckpt.exists():
            state = torch.load(ckpt, map_location="cpu", weights_only=False)
            model.load_state_dict(state["model"])
            opt.load_state_dict(state["optimizer"])
            torch.set_rng_state(state["torch_rng"])
            rng.bit_generator.state = state["numpy_rng"]
            start_epoch, curve, wall0 = state["epoch"], state["curve"], state["wall_s"]
        bar = tqdm(range(start_epoch, cfg.epochs), desc=f"grasp net {stage} epochs", disable=not progress)
        for epoch in bar:
            order = rng.permutation(train_idx)
            sums: dict[str, float] = {}
            for b in range(0, len(order), cfg.batch_size):
                batch = augment(_tensors(data, labels, order[b : b + cfg.batch_size]), int(rng.integers(8)))
                loss, parts = losses(model, batch)
                opt.zero_grad()
                loss.backward()
                opt.step()
                for key, value in parts.items():
                    sums[key] = sums.get(key, 0.0) + value * len(batch["input"])
            row = {
                "stage": stage,
                "epoch": epoch + 1,
                **{f"train_{k}": v / len(order) for k, v in sums.items()},
                **validation_metrics(model, data, val_idx),
                "wall_s": wall0 + time.perf_counter() - t0,
            }
            curve.append(row)
            bar.set_postfix(loss=f"{row['train_quality']:.3f}", val_acc=f"{row.get('val_accuracy', 0):.3f}")
            torch.save(
                {
                    "model": model.state_dict(),
                    "optimizer": opt.state_dict(),
                    "epoch": epoch + 1,
                    "torch_rng": torch.get_rng_state(),
                    "numpy_rng": rng.bit_generator.state,
                    "curve": curve,
                    "wall_s": row["wall_s"],
                },
                ckpt,
            )
            write_json(self.folder / f"curve_{stage}.json", curve)
        return model, curve
