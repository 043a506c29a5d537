"""Do two ldw-demo runs give the same result? Frame by frame, warning by warning.

    python tools/ldw/same_output.py OUT_A OUT_B         # two --out folders of ldw-demo

Compares, in order, every frame of the two ``ldw_can.log`` files (id and data bytes; the
timestamps start at each run's wall clock and are ignored) and ``summary.json`` whole but for
what a run's machine and folder decide (``latency_ms``, ``outputs``, the log's path): every
string, integer and boolean must be equal, every float equal within ``--rel`` (default 1e-9
relative, 1e-12 absolute). Prints the frame count, how many differ, and the largest float
difference and where; exit status 0 when the runs agree, 1 when they do not.
"""

from __future__ import annotations

import argparse
import json
import math
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import Any

# summary.json keys that depend on the machine or the output folder, not on the LDW.
IGNORED_KEYS = frozenset({"latency_ms", "outputs", "log"})


def frames(log: Path) -> list[tuple[str, str]]:
    """(id, data hex) of every frame of a candump log, in order."""
    out = []
    for line in log.read_text(encoding="ascii").splitlines():
        parts = line.split()
        if len(parts) < 3:
            continue
        frame_id, _, data = parts[2].partition("#")
        out.append((frame_id, data))
    return out


def leaves(value: Any, path: str = "") -> Iterator[tuple[str, Any]]:
    """Every leaf of a JSON value with its path, ignoring IGNORED_KEYS."""
    if isinstance(value, dict):
        for key in sorted(value):
            if key not in IGNORED_KEYS:
                yield from leaves(value[key], f"{path}.{key}")
    elif isinstance(value, list):
        for k, item in enumerate(value):
            yield from leaves(item, f"{path}[{k}]")
    else:
        yield path, value


def compare_summaries(
    a: Any, b: Any, rel: float, abs_tol: float
) -> tuple[list[str], float, str | None]:
    """Differences (beyond the float tolerance), the largest float difference and its path."""
    la, lb = dict(leaves(a)), dict(leaves(b))
    problems = [f"only in one run: {p}" for p in sorted(set(la) ^ set(lb))]
    worst, where = 0.0, None
    for p in sorted(set(la) & set(lb)):
        va, vb = la[p], lb[p]
        if isinstance(va, float) and isinstance(vb, float):
            diff = abs(va - vb)
            if diff > worst or (math.isnan(va) != math.isnan(vb)):
                worst, where = diff, p
            if not math.isclose(va, vb, rel_tol=rel, abs_tol=abs_tol):
                problems.append(f"{p}: {va!r} != {vb!r}")
        elif type(va) is not type(vb) or va != vb:
            problems.append(f"{p}: {va!r} != {vb!r}")
    return problems, worst, where


def main(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("a", type=Path)
    p.add_argument("b", type=Path)
    p.add_argument("--rel", type=float, default=1e-9, help="relative tolerance of floats")
    p.add_argument("--abs", type=float, default=1e-12, help="absolute tolerance of floats")
    args = p.parse_args(argv)

    fa, fb = frames(args.a / "ldw_can.log"), frames(args.b / "ldw_can.log")
    differ = sum(1 for x, y in zip(fa, fb, strict=False) if x != y) + abs(len(fa) - len(fb))
    print(f"frames: {len(fa)} and {len(fb)}, {differ} differ")
    sa = json.loads((args.a / "summary.json").read_text(encoding="utf-8"))
    sb = json.loads((args.b / "summary.json").read_text(encoding="utf-8"))
    problems, worst, where = compare_summaries(sa, sb, args.rel, args.abs)
    print(
        f"summary.json: {len(problems)} differences; largest float difference {worst:.3g}"
        + (f" at {where}" if where else "")
    )
    for line in problems[:20]:
        print("  " + line)
    return 0 if differ == 0 and not problems else 1


if __name__ == "__main__":
    raise SystemExit(main())
