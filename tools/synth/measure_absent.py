#!/usr/bin/env python3
"""A lane-absent decision for the robust preset (docs/EVALUATION.md, "The robust preset: what
we tried"), replayed in Python over RONELDv2's output before it is built into the library.

    python tools/synth/measure_absent.py sample [CLIP_DIR]
    python tools/synth/measure_absent.py synth [SCENARIO ...] [--seeds N]

The rule: an ego lane the tracker did not see in this frame (it coasts) is not drawn when its
side's ego map shows nothing, that is fewer than N points above the frame's threshold
(``Result.n_points``, spec 2.2, before outlier removal): N = 1, an empty map; N = 4, too few
for a lane (a lane needs more than RONELD_MIN_STRAIGHT = 3 points, spec 2.3). The tracker's
state is not touched, so the replay is what a drawing-only knob would give. ``sample``: the
papers' active-lane accuracy and precision at IoU 0.3 / 0.4 / 0.5 of the ego pair and CULane
F1 of the ego pair on a CULane clip; ``synth``: accuracy and precision at 0.3 / 0.5 on every
named scenario (or those named), seeds 0..N-1, pooled per family.
"""

from __future__ import annotations

import sys
from collections.abc import Sequence
from functools import partial
from pathlib import Path

import numpy as np

from pyroneld import Result, TrackerConfig

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # tools/, run as a script
from synth import replay  # noqa: E402

#: Each rule: label and the fewest points an ego map must show for its coasting lane to be
#: drawn (0: always drawn, RONELDv2 itself).
RULES: tuple[tuple[str, int], ...] = (
    ("RONELDv2", 0),
    ("not drawn when its map is empty (N = 1)", 1),
    ("not drawn when its map has too few points for a lane (N = 4)", 4),
)
#: The configuration the replay's tracker runs (its ego maps name each side's map).
CONFIG = TrackerConfig.preset("roneldv2")


def drawn_ego(res: Result, config: TrackerConfig, min_points: int) -> list[np.ndarray]:
    """The ego lanes drawn under the rule (left first), as (N, 2) map-pixel polylines."""
    out = []
    for lane, ego_map in ((res.left, config.ego_maps[0]), (res.right, config.ego_maps[1])):
        if lane is None:
            continue
        shows_nothing = ego_map is not None and res.n_points[ego_map] < min_points
        if not lane.seen and shows_nothing:
            continue
        out.append(np.asarray(lane.polyline(), dtype=np.float64))
    return out


def _drawer(min_points: int) -> replay.Drawer:
    return partial(drawn_ego, config=CONFIG, min_points=min_points)


#: The rules as the replay takes them (the rule keeps no state across frames).
REPLAY_RULES: tuple[replay.Rule, ...] = tuple((label, partial(_drawer, n)) for label, n in RULES)


def run_sample(clip: Path) -> list[str]:
    return replay.run_sample(clip, REPLAY_RULES)


def run_synth(names: Sequence[str], seeds: Sequence[int]) -> list[str]:
    return replay.run_synth(names, seeds, REPLAY_RULES)


def main(argv: Sequence[str] | None = None) -> int:
    description = (__doc__ or "").split("\n")[0]
    return replay.main(argv, prog="measure_absent.py", description=description, rules=REPLAY_RULES)


if __name__ == "__main__":
    sys.exit(main())
