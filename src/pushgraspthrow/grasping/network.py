"""The object-agnostic grasp network: a small GG-CNN-style fully-convolutional net.

Input: a top-down heightmap (H, W) in metres. Output, per cell: grasp quality (0..1), jaw angle
as (cos 2theta, sin 2theta) (a parallel jaw is symmetric under theta + pi), and opening
(0..``MAX_OPENING``). Like GG-CNN (Morrison et al., 2018) it predicts every cell in one pass;
unlike GG-CNN's single-stride encoder it downsamples twice and uses dilated convolutions, so
each cell sees about 12 cm around it (enough to tell a free object from one boxed in) for
~35k parameters and a few milliseconds per 100 x 100 map on one CPU core.

:class:`GraspNet` wraps a trained model behind the same call as the analytic scorer:
``net(heightmap) -> GraspMaps``.
"""

from __future__ import annotations

import math
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np
import torch
from torch import nn

from pushgraspthrow.errors import ConfigError
from pushgraspthrow.grasping.maps import GraspMaps
from pushgraspthrow.perception.heightmap import Heightmap
from pushgraspthrow.sim.cell import MAX_OPENING

#: Heights are divided by this before entering the network (objects are a few cm tall).
HEIGHT_SCALE = 0.1


def _conv(cin: int, cout: int, k: int = 3, stride: int = 1, dilation: int = 1) -> nn.Sequential:
    return nn.Sequential(nn.Conv2d(cin, cout, k, stride, padding=dilation * (k // 2), dilation=dilation), nn.ReLU())


class GGCNN(nn.Module):
    """Encoder (2 x stride-2, dilated context) -> decoder (2 x transposed conv) -> 4 heads."""

    def __init__(self, width: int = 16) -> None:
        super().__init__()
        w = width
        self.encoder = nn.Sequential(
            _conv(1, w, 5),
            _conv(w, 2 * w, 3, stride=2),
            _conv(2 * w, 2 * w, 3, stride=2),
            _conv(2 * w, 2 * w, 3, dilation=2),
            _conv(2 * w, 2 * w, 3, dilation=4),
        )
        self.decoder = nn.Sequential(
            nn.ConvTranspose2d(2 * w, w, 4, stride=2, padding=1),
            nn.ReLU(),
            nn.ConvTranspose2d(w, w, 4, stride=2, padding=1),
            nn.ReLU(),
        )
        self.heads = nn.Conv2d(w + 1, 4, 3, padding=1)  # sees the input again: sharp object edges

    def forward(self, heights: torch.Tensor) -> torch.Tensor:
        """(B, 1, H, W) scaled heights -> (B, 4, H, W): quality logit, cos 2t, sin 2t, width logit.

        H and W must be multiples of 4."""
        x = self.decoder(self.encoder(heights))
        return self.heads(torch.cat([x, heights], dim=1))


def network_input(height: np.ndarray) -> torch.Tensor:
    """Heightmap [m] (H, W) or (B, H, W) -> the network's (B, 1, H, W) input tensor."""
    h = np.asarray(height, dtype=np.float32)
    if h.ndim == 2:
        h = h[None]
    return torch.from_numpy(np.clip(h / HEIGHT_SCALE, 0.0, 3.0)).unsqueeze(1)


def decode(out: torch.Tensor) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Network output (B, 4, H, W) -> quality (0..1), angle [rad, 0..pi), width [m], each (B, H, W)."""
    quality = torch.sigmoid(out[:, 0])
    angle = 0.5 * torch.atan2(out[:, 2], out[:, 1]) % math.pi
    width = torch.sigmoid(out[:, 3]) * MAX_OPENING
    return quality.numpy(), angle.numpy(), width.numpy()


class GraspNet:
    """A trained :class:`GGCNN` as a grasp predictor: ``net(heightmap) -> GraspMaps``.

    Load with :meth:`load` (a weights file written by :meth:`save`, e.g. the shipped one via
    :meth:`shipped`). Inference runs under ``torch.inference_mode`` in channels-last layout.
    """

    def __init__(self, model: GGCNN, meta: dict[str, Any] | None = None) -> None:
        # channels-last convolutions are ~30% faster on one CPU core (same outputs to 1e-6)
        self.model = model.eval().to(memory_format=torch.channels_last)
        self.meta = meta or {}

    def __call__(self, heightmap: Heightmap, target_mask: np.ndarray | None = None) -> GraspMaps:
        """Grasp maps of a heightmap. ``target_mask`` is accepted for the scorers' common call
        and not used: the network is object-agnostic (the target's quality is read from the map)."""
        h = np.asarray(heightmap.height)
        if h.ndim != 2 or h.shape[0] % 4 or h.shape[1] % 4:
            raise ConfigError(f"heightmap: expected a 2-D map with sides divisible by 4, got shape {h.shape}")
        if not np.isfinite(h).all():
            raise ConfigError(
                "heightmap: contains NaN or inf heights (build it with HeightmapBuilder, which fills holes)"
            )
        with torch.inference_mode():
            q, a, w = decode(self.model(network_input(h).contiguous(memory_format=torch.channels_last)))
        return GraspMaps(quality=q[0], angle=a[0].astype(np.float32), width=w[0], grid=heightmap.grid)

    def save(self, path: str | Path) -> None:
        """Write the weights and their provenance (``meta``) to one file."""
        torch.save(
            {
                "format": "pushgraspthrow-graspnet",
                "width": self.model.encoder[0][0].out_channels,
                "state_dict": self.model.state_dict(),
                "meta": self.meta,
            },
            Path(path),
        )

    @classmethod
    def load(cls, path: str | Path) -> GraspNet:
        """Load a weights file, with a clear error when it is missing, corrupt or not a grasp net."""
        path = Path(path)
        if not path.is_file():
            raise ConfigError(f"{path}: no such grasp network weights file")
        try:
            blob = torch.load(path, map_location="cpu", weights_only=True)
            if not isinstance(blob, dict) or blob.get("format") != "pushgraspthrow-graspnet":
                raise ValueError("not a pushgraspthrow grasp network file")
            model = GGCNN(int(blob["width"]))
            model.load_state_dict(blob["state_dict"])
        except Exception:  # torch raises assorted errors (with advice not meant for us) on foreign files
            raise ConfigError(f"{path}: not pushgraspthrow grasp network weights (a corrupt or foreign file)") from None
        return cls(model, blob.get("meta"))

    @classmethod
    def shipped(cls) -> GraspNet:
        """The grasp network that ships with the package."""
        return cls.load(shipped_weights())


def shipped_weights() -> Path:
    """Path of the shipped grasp network weights (its provenance is ``graspnet.json`` beside it)."""
    return Path(str(resources.files("pushgraspthrow").joinpath("policies", "graspnet.pt")))
