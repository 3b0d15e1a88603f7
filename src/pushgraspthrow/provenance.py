"""What a result was measured with: the package versions and the machine.

Simulated piles are chaotic: a last-bit difference in MuJoCo's or NumPy's arithmetic (another CPU's
vector instructions, another release) settles a pile differently, and the episode goes another way.
Records replay exactly only with the same versions on the same kind of CPU, so every evaluation
summary and training run says which ones it had (:func:`environment`).
"""

from __future__ import annotations

import hashlib
import json
import os
import platform
import subprocess
import zipfile
from importlib import metadata
from pathlib import Path

#: The distributions whose versions decide what a simulated episode does.
PACKAGES = ("pushgraspthrow", "mujoco", "numpy", "scipy", "torch", "gymnasium", "stable-baselines3")


def cpu_model() -> str:
    """The CPU's model name (from ``/proc/cpuinfo`` on Linux; else what ``platform`` says)."""
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def environment() -> dict[str, object]:
    """Python, the versions of :data:`PACKAGES` (None where one is not installed), the CPU and its cores."""
    versions: dict[str, object] = {"python": platform.python_version()}
    for name in PACKAGES:
        try:
            versions[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            versions[name] = None
    return {**versions, "cpu": cpu_model(), "cores": os.cpu_count()}


def policy_sha256(model_file: str | Path) -> str:
    """A digest of an SB3 model file's policy tensors (names, dtypes, shapes, values): the same for a
    training run's ``model.zip`` and the inference-only copy shipped from it, whose files differ."""
    from stable_baselines3.common.save_util import load_from_zip_file

    _, params, _ = load_from_zip_file(model_file, device="cpu", load_data=False)
    digest = hashlib.sha256()
    for name, tensor in sorted(params["policy"].items()):
        digest.update(f"{name}:{tensor.dtype}:{tuple(tensor.shape)}".encode())
        digest.update(tensor.detach().contiguous().numpy().tobytes())
    return digest.hexdigest()


def model_env_steps(model_file: str | Path) -> int:
    """The env steps an SB3 model file was saved at (its ``num_timesteps``)."""
    with zipfile.ZipFile(model_file) as archive:
        return int(json.loads(archive.read("data"))["num_timesteps"])


def git_revision() -> str:
    """The source tree's git revision (with "-dirty" when it has uncommitted changes), or "unknown"."""
    root = Path(__file__).resolve().parents[2]
    try:
        rev = subprocess.run(
            ["git", "rev-parse", "--short", "HEAD"], cwd=root, capture_output=True, text=True, check=True
        ).stdout.strip()
        dirty = subprocess.run(
            ["git", "status", "--porcelain", "--untracked-files=no"], cwd=root, capture_output=True, text=True
        ).stdout.strip()
        return rev + ("-dirty" if dirty else "")
    except (OSError, subprocess.CalledProcessError):
        return "unknown"
