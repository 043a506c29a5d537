"""Every lane's place in ``lanes.json`` and ``.lines.txt``: ``position`` is the library's
``Lane.slot`` (-1 ego-left, -2 the next to its left, +1 ego-right, ...), ``slot`` its CULane
slot 0..3 where it has one, and the lanes run left to right whatever order they come in."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from pyroneld.culane import ImageSize
from pyroneld.lanes_out import (
    CULANE_POSITIONS,
    SlottedLane,
    TrackedFrame,
    write_culane_lines,
    write_lanes_json,
)

MAP = ImageSize(width=100, height=50)
IMAGE = ImageSize(width=200, height=100)


def _lane(x: float) -> np.ndarray:
    return np.array([[x, 49.0], [x + 1.0, 30.0]])


@pytest.mark.parametrize(
    ("position", "slot", "name", "side"),
    [
        (-3, None, "left-3", "left"),
        (-2, 0, "far-left", "left"),
        (-1, 1, "ego-left", "left"),
        (1, 2, "ego-right", "right"),
        (2, 3, "far-right", "right"),
        (3, None, "right-3", "right"),
    ],
)
def test_a_position_names_its_culane_slot(
    position: int, slot: int | None, name: str, side: str
) -> None:
    lane = SlottedLane(position, _lane(10.0))
    assert (lane.slot, lane.slot_name, lane.side) == (slot, name, side)


def test_culane_positions_are_the_four_slots_in_order() -> None:
    assert [SlottedLane(p, _lane(0.0)).slot for p in CULANE_POSITIONS] == [0, 1, 2, 3]


def test_lanes_json_and_lines_txt_hold_six_lanes_left_to_right(tmp_path: Path) -> None:
    positions = [3, -1, 2, -3, 1, -2]  # shuffled on purpose
    lanes = tuple(SlottedLane(p, _lane(50.0 + 10.0 * p)) for p in positions)
    frames = {"00000": TrackedFrame(lanes, MAP, IMAGE)}
    doc = json.loads(write_lanes_json(tmp_path / "lanes.json", frames).read_text())
    written = doc["frames"]["00000"]["lanes"]
    # lanes.json keeps the order it is given (the tracker's, left to right) and every place
    assert [lane["position"] for lane in written] == positions
    assert [lane["slot"] for lane in written] == [None, 1, 3, None, 2, 0]
    (file,) = write_culane_lines(tmp_path / "lines", frames)
    rows = [list(map(float, line.split())) for line in file.read_text().splitlines()]
    # .lines.txt: left to right, image pixels (x2 here), bottom point first
    assert [row[0] for row in rows] == [2.0 * (50.0 + 10.0 * p) for p in sorted(positions)]
    assert all(row[1] == 98.0 for row in rows)
