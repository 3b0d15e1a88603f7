"""Make docs/demo_strip.png from a demo video: four frames across the episode, side by side.

Usage:
    pgt demo --out out/demo && python tools/make_demo_strip.py out/demo/demo.mp4 docs/demo_strip.png
"""

from __future__ import annotations

import sys

import imageio.v2 as imageio
import numpy as np


def main() -> None:
    video, out = sys.argv[1], sys.argv[2]
    reader = imageio.get_reader(video)
    frames = [frame for frame in reader]
    picks = [frames[int(k)] for k in np.linspace(0, len(frames) - 1, 4)]
    rows = [np.asarray(f)[::2, ::2] for f in picks]  # half size: the strip stays readable and small
    imageio.imwrite(out, np.vstack([np.hstack(rows[:2]), np.hstack(rows[2:])]))
    print(f"wrote {out} from {len(frames)} frames of {video}")


if __name__ == "__main__":
    main()
