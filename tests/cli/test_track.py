"""``pyroneld track``: lanes.json in map pixels, left lane first, and the annotated MP4."""

from __future__ import annotations

import json
from pathlib import Path
from types import ModuleType

import cv2
import numpy as np
import pytest

from pyroneld.cli import main
from pyroneld.video import RAW_COLOUR, TRACKED_COLOUR, TRUTH_COLOUR

#: Polyline points lie on the ridge's centre line to within this (px): the maps are 8-bit
#: Gaussian ridges, so the fit is far better than a pixel; 1.5 px leaves room for rounding.
ON_LINE_PX = 1.5
#: MPEG-4 compression shifts colours; a channel within this of the drawn value matches.
COLOUR_TOLERANCE = 60
#: The stripes of one lane lie within this many camera pixels of its centre along a row
#: (truth stripe 12 px wide across a lane leaning 51 degrees: about 19 px along the row).
NEAR_PX = 15


def test_lanes_json_holds_each_frame_left_lane_first(
    tmp_path: Path, make_clip, kit: ModuleType
) -> None:
    clip = make_clip(tmp_path / "clip")
    out = tmp_path / "lanes.json"
    assert main(["track", str(clip), "--out", str(out), "--no-progress"]) == 0
    lanes = json.loads(out.read_text())
    assert list(lanes) == list(kit.STANDARD_TRUTH)  # every frame, in frame order
    for name, frame_lanes in lanes.items():
        assert len(frame_lanes) == 2, name
        for lane, line in zip(frame_lanes, (kit.LEFT, kit.RIGHT), strict=True):
            points = np.asarray(lane, dtype=np.float64)
            assert points.ndim == 2 and points.shape[1] == 2 and len(points) >= 2
            # map pixels (not camera pixels): on the known line, inside the map
            np.testing.assert_allclose(points[:, 0], line.x_at(points[:, 1]), atol=ON_LINE_PX)
            assert points[:, 1].max() <= kit.MAP_H and points[:, 1].min() >= kit.LANE_TOP - 2


def test_the_roneld_preset_also_tracks(tmp_path: Path, make_clip, kit: ModuleType) -> None:
    clip = make_clip(tmp_path / "clip")
    out = tmp_path / "lanes.json"
    assert main(["track", str(clip), "--out", str(out), "--preset", "roneld"]) == 0
    first = np.asarray(json.loads(out.read_text())["00000"][0])
    np.testing.assert_allclose(first[:, 0], kit.LEFT.x_at(first[:, 1]), atol=ON_LINE_PX)


def _near(pixel: np.ndarray, colour: tuple[int, int, int]) -> bool:
    return bool(np.all(np.abs(pixel.astype(int) - np.array(colour)) <= COLOUR_TOLERANCE))


def _count(pixels: np.ndarray, colour: tuple[int, int, int]) -> int:
    return int(
        np.all(np.abs(pixels.astype(int) - np.array(colour)) <= COLOUR_TOLERANCE, axis=-1).sum()
    )


def test_video_has_one_annotated_frame_per_tracked_frame(
    tmp_path: Path, make_clip, kit: ModuleType
) -> None:
    clip = make_clip(tmp_path / "clip")
    video = tmp_path / "out.mp4"
    args = ["track", str(clip), "--out", str(tmp_path / "l.json"), "--video", str(video)]
    assert main(args) == 0
    capture = cv2.VideoCapture(str(video))
    assert capture.isOpened()
    assert int(capture.get(cv2.CAP_PROP_FRAME_COUNT)) == len(kit.STANDARD_TRUTH)
    frames = []
    while True:
        ok, image = capture.read()
        if not ok:
            break
        frames.append(image)
    capture.release()
    assert len(frames) == len(kit.STANDARD_TRUTH)
    assert frames[0].shape == (kit.CAMERA_H, kit.CAMERA_W, 3)
    # the tracked left lane, scaled from map to camera pixels, is drawn in its colour, with
    # the raw and truth stripes (thicker, underneath) beside it; the grey road elsewhere
    y = 200
    x = round(kit.LEFT.x_at(y) * kit.CAMERA_SCALE)
    near = slice(x - NEAR_PX, x + NEAR_PX + 1)
    row = frames[0][y * kit.CAMERA_SCALE]
    for colour in (TRACKED_COLOUR, RAW_COLOUR, TRUTH_COLOUR):
        assert _count(row[near], colour) > 0, colour
    assert _count(row[: x - NEAR_PX], TRACKED_COLOUR) == 0  # nothing drawn left of it
    assert _near(row[x - 2 * NEAR_PX], (kit.CAMERA_GREY,) * 3)
    # frame 00020 has no ground truth: no green there
    row = frames[2][y * kit.CAMERA_SCALE]
    assert _count(row[near], TRACKED_COLOUR) > 0 and _count(row[near], TRUTH_COLOUR) == 0


def test_track_usage_and_nothing_processed(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["track", str(tmp_path / "nowhere"), "--out", "x.json"]) == 2
    assert "no such directory" in capsys.readouterr().err
    assert main(["track", str(tmp_path)]) == 2  # --out is required
    (tmp_path / "empty").mkdir()
    assert main(["track", str(tmp_path / "empty"), "--out", str(tmp_path / "x.json")]) == 1
    assert "no probability maps" in capsys.readouterr().err
    assert not (tmp_path / "x.json").exists()
