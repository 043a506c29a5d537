#!/usr/bin/env python3
"""A top row tracked per track for the robust preset (docs/EVALUATION.md, "The robust preset:
what we tried"), replayed in Python over RONELDv2's output before anything is built into the
library.

    python tools/synth/measure_top.py sample [CLIP_DIR]
    python tools/synth/measure_top.py synth [SCENARIO ...] [--seeds N]

RONELDv2 draws both straight ego lanes up to the shared top (the higher of the two lanes' top
points, spec 2.12), so the lane whose marking ends lower is drawn too far. The library's
``use_own_top`` draws each up to its own top point instead, which fails where a degraded
network loses a lane's far end for a frame while the marking runs on (docs/EVALUATION.md).
The rules replayed here keep, per track (``Lane.track_id``), a top row that follows the
track's own top over the frames it is seen, and draw the lane up to the lower of that row and
the shared top (never past what RONELDv2 draws):

- ``own top``: the track's own top point this frame (what ``use_own_top`` draws; the replay
  checks it against the library's knob, tests/synth/test_top.py);
- ``EWMA a``: an exponentially weighted mean of the own top over the frames the track is seen,
  weight ``a`` for the newest;
- ``rise at once, recede k``: the row follows a top that rises (reaches further) at once and
  one that recedes by at most ``k`` map rows per seen frame.

Curve-drawn lanes (drawn between their own top and bottom points already) are not changed.
``sample``: the papers' active-lane accuracy and precision at IoU 0.3 / 0.4 / 0.5 of the ego
pair and its CULane F1 on a CULane clip; ``synth``: accuracy and precision at 0.3 / 0.5 on
every named scenario (or those named), seeds 0..N-1, pooled per family.
"""

from __future__ import annotations

import sys
from collections.abc import Callable, Sequence
from functools import partial
from pathlib import Path

import numpy as np

from pyroneld import Lane, Result

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # tools/, run as a script
from synth import replay  # noqa: E402

#: One frame's update of a track's top row: (the row so far or None, the own top) -> row.
TopUpdate = Callable[[float | None, float], float]


def _ewma(weight: float) -> TopUpdate:
    return lambda row, own: own if row is None else weight * own + (1.0 - weight) * row


def _rise_at_once(recede_rows: float) -> TopUpdate:
    return lambda row, own: own if row is None else min(own, row + recede_rows)


#: Each rule: label and its update (None: RONELDv2's shared top).
RULES: tuple[tuple[str, TopUpdate | None], ...] = (
    ("RONELDv2 (shared top)", None),
    ("own top", lambda row, own: own),
    ("EWMA 0.5", _ewma(0.5)),
    ("EWMA 0.25", _ewma(0.25)),
    ("rise at once, recede 0.5", _rise_at_once(0.5)),
    ("rise at once, recede 1", _rise_at_once(1.0)),
    ("rise at once, recede 2", _rise_at_once(2.0)),
    ("rise at once, recede 8", _rise_at_once(8.0)),
)


def own_top(lane: Lane) -> float:
    """The row of the track's top point (its points run bottom to top by row)."""
    return float(np.min(lane.points[:, 1]))


def cut_at(lane: Lane, top: float) -> np.ndarray:
    """The lane's polyline (map pixels, bottom to top) drawn up to row ``top`` instead."""
    line = np.asarray(lane.polyline(), dtype=np.float64)
    if top <= lane.top_y:
        return line
    kept = line[line[:, 1] > top]
    end = np.array([[float(lane.x_at(top)), top]])
    return np.vstack([kept, end])


class TopReplay:
    """One rule over one clip: the tracks' top rows and the ego lanes drawn under it."""

    def __init__(self, update: TopUpdate | None) -> None:
        self.update = update
        self.rows: dict[int, float] = {}

    def drawn(self, res: Result) -> list[np.ndarray]:
        out = []
        for lane in (res.left, res.right):
            if lane is None:
                continue
            if self.update is None or lane.drawn_as_curve:
                out.append(np.asarray(lane.polyline(), dtype=np.float64))
                continue
            row = self.rows.get(lane.track_id)
            if lane.seen or row is None:
                row = self.update(row, own_top(lane))
                self.rows[lane.track_id] = row
            out.append(cut_at(lane, max(row, lane.top_y)))
        return out


def _drawer(update: TopUpdate | None) -> replay.Drawer:
    return TopReplay(update).drawn


#: The rules as the replay takes them (a fresh set of top rows per clip).
REPLAY_RULES: tuple[replay.Rule, ...] = tuple(
    (label, partial(_drawer, update)) for label, update in RULES
)


def main(argv: Sequence[str] | None = None) -> int:
    description = (__doc__ or "").split("\n")[0]
    return replay.main(argv, prog="measure_top.py", description=description, rules=REPLAY_RULES)


if __name__ == "__main__":
    sys.exit(main())
