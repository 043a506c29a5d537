"""Write a CULane-layout clip's maps as one raw file for tools/bench/roneld_bench.c.

Format: four little-endian uint32 (frames, maps, rows, columns), then every
frame's uint8 maps in CHW order. usage: dump_frames.py CLIP_DIR OUT_FILE
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from pyroneld import culane


def main(argv: list[str]) -> int:
    clip, out = Path(argv[1]), Path(argv[2])
    maps = np.stack([culane.load_maps(f) for f in culane.read_clip(clip)])
    n, k, h, w = maps.shape
    out.parent.mkdir(parents=True, exist_ok=True)
    with out.open("wb") as fh:
        fh.write(np.array([n, k, h, w], dtype="<u4").tobytes())
        fh.write(np.ascontiguousarray(maps).tobytes())
    print(f"{out}: {n} frames of {k}x{h}x{w}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
