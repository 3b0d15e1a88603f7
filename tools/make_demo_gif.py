"""Make docs/demo.gif (the README's animation) from a demo video: every k-th frame, half size.

Usage:
    pgt demo --out out/demo && python tools/make_demo_gif.py out/demo/demo.mp4 docs/demo.gif [--fps 5] [--scale 2]
"""

from __future__ import annotations

import argparse

import imageio.v2 as imageio
import numpy as np


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("video")
    parser.add_argument("out")
    parser.add_argument("--fps", type=float, default=5.0, help="frame rate of the GIF (it plays in real time)")
    parser.add_argument("--scale", type=int, default=2, help="keep every scale-th pixel in each direction")
    args = parser.parse_args()
    reader = imageio.get_reader(args.video)
    step = max(1, round(reader.get_meta_data().get("fps", 20) / args.fps))
    frames = [np.asarray(f)[:: args.scale, :: args.scale] for i, f in enumerate(reader) if i % step == 0]
    imageio.mimsave(args.out, frames, duration=1000 / args.fps, loop=0)
    print(f"wrote {args.out}: {len(frames)} frames at {args.fps} fps from {args.video}")


if __name__ == "__main__":
    main()
