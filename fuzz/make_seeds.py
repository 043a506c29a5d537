#!/usr/bin/env python3
"""Writes the seed corpus of fuzz_roneld.c into fuzz/corpus/ (committed; rerun after a
change of the header layout). Each seed is the 16-byte header of fuzz_roneld.c followed by
map content: synthetic lane ridges, so that the fuzzer starts from inputs that reach the
whole pipeline (points, fits, tracking, curves) instead of only the argument checks."""

from __future__ import annotations

import math
import sys
from pathlib import Path

HEADER = 16  # FUZZ_HEADER in fuzz_roneld.c


def header(
    k: int,
    h: int,
    w: int,
    *,
    f32: bool = False,
    layout: int = 0,
    pad: int = 0,
    preset: int = 0,
    knobs: int = 0,
    frames: int = 2,
    enc: int = 0,
    big_h: bool = False,
    big_w: bool = False,
) -> bytes:
    """The header bytes that make fuzz_roneld.c pick these settings."""
    hb = [0] * HEADER
    hb[0] = k
    hb[1], hb[2] = (h - 1) & 0xFF, ((h - 1) >> 8) & 0x3F | (0xC0 if big_h else 0)
    hb[3], hb[4] = (w - 1) & 0xFF, ((w - 1) >> 8) & 0x3F | (0xC0 if big_w else 0)
    hb[5] = 1 if f32 else 0
    hb[6] = layout
    hb[7] = pad
    hb[8] = 5
    hb[9] = preset | knobs
    hb[10], hb[11], hb[12], hb[13] = 50, 16, 8, 0x0F
    hb[14] = frames - 1
    hb[15] = enc
    return bytes(hb)


def ridges(k: int, h: int, w: int) -> bytes:
    """K maps of H x W bytes, CHW, each a slanted Gaussian ridge (sigma 1.5 px)."""
    out = bytearray()
    for m in range(k):
        x_bottom = (0.1 + 0.8 * m / max(k - 1, 1)) * w
        for row in range(h):
            xc = x_bottom + (w / 2 - x_bottom) * (h - 1 - row) / h
            out.extend(int(230 * math.exp(-0.5 * ((c - xc) / 1.5) ** 2)) for c in range(w))
    return bytes(out)


def lanes_header(*, unknown_slots: bool = False, conf: int = 0x05, sigma: int = 0,
                 repeat_rows: bool = False, special: int = 0, frames: int = 4) -> bytes:
    """A header that puts fuzz_roneld.c in lanes-in mode: 4 lanes of a 1640 x 590 frame."""
    hb = [0] * HEADER
    hb[0] = 4
    hb[1], hb[2] = 589 & 0xFF, 589 >> 8
    hb[3], hb[4] = 1639 & 0xFF, 1639 >> 8
    hb[5] = 0x40
    hb[6] = 1 if unknown_slots else 0
    hb[7] = 1 if repeat_rows else 0
    hb[8] = 5
    hb[12], hb[13] = sigma, conf
    hb[14] = frames - 1
    hb[15] = special
    return bytes(hb)


def lane_bytes() -> bytes:
    """Four lanes as fuzz_lanes_fill() reads them: far-left to far-right, 30 points each."""
    out = bytearray()
    for slot, (x0, slope) in enumerate([(51, 40), (102, 80), (153, 176), (204, 216)]):
        out += bytes([29, 0, x0, slope, 8])
        out += bytes(100 + (7 * j + 3 * slot) % 90 for j in range(30))
        out.append(slot + 2)
    return bytes(out)


SEEDS = {
    "chw_u8_4x40x80": (header(4, 40, 80), ridges(4, 40, 80)),
    "hwc_f32_4x40x80": (header(4, 40, 80, f32=True, layout=1), ridges(4, 40, 80)),
    "padded_u8_2x30x60": (header(2, 30, 60, layout=2, pad=0x23), ridges(2, 30, 60)),
    "transposed_u8_1x24x48": (header(1, 24, 48, layout=4), ridges(1, 24, 48)),
    "zero_stride_u8_3x20x40": (header(3, 20, 40, layout=3, pad=1), ridges(3, 20, 40)),
    "roneld_preset_knobs": (header(4, 40, 80, preset=1, knobs=0x7E), ridges(4, 40, 80)),
    "f32_special_values": (header(2, 24, 40, f32=True, enc=0x4A), ridges(2, 24, 40)),
    "f32_raw_bits": (header(1, 8, 8, f32=True, enc=1), bytes(range(256))),
    "one_short_buffer": (header(2, 20, 20, layout=0x80), ridges(2, 20, 20)),
    "max_height": (header(1, 1, 16, big_h=True), ridges(1, 20, 16)),
    "max_width": (header(1, 20, 1, big_w=True), ridges(1, 20, 64)),
    "bad_dtype": (header(4, 20, 20)[:5] + bytes([0x83]) + header(4, 20, 20)[6:], b"\x80"),
    "empty": (b"", b""),
    "lanes_culane_4": (lanes_header(), lane_bytes()),
    "lanes_unknown_slots_sigma": (lanes_header(unknown_slots=True, sigma=0x0F), lane_bytes()),
    "lanes_repeated_row": (lanes_header(repeat_rows=True), lane_bytes()),
    "lanes_nan_point": (lanes_header(special=0x30), lane_bytes()),
}


def main(argv: list[str] | None = None) -> int:
    """Write every seed; returns 0."""
    out = Path(argv[0] if argv else Path(__file__).parent / "corpus")
    out.mkdir(parents=True, exist_ok=True)
    for name, (head, body) in SEEDS.items():
        (out / name).write_bytes(head + body)
    print(f"wrote {len(SEEDS)} seeds to {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
