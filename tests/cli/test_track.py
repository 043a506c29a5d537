"""``pyroneld track``: lanes.json (map pixels, every lane's side and slot, the sizes), CULane
``.lines.txt`` export in image pixels, and the annotated MP4 (H.264, or mp4v without PyAV)."""

from __future__ import annotations

import json
from pathlib import Path
from types import ModuleType

import cv2
import numpy as np
import pytest

from pyroneld.cli import main
from pyroneld.detections import read_culane_lines
from pyroneld.lanes_out import LANES_SCHEMA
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
    doc = json.loads(out.read_text())
    assert doc["schema"] == LANES_SCHEMA and doc["preset"] == "roneldv2"
    lanes = doc["frames"]
    assert list(lanes) == list(kit.STANDARD_TRUTH)  # every frame, in frame order
    for name, entry in lanes.items():
        assert entry["map_size"] == {"width": kit.MAP_W, "height": kit.MAP_H}
        assert entry["image_size"] == {"width": kit.CAMERA_W, "height": kit.CAMERA_H}
        frame_lanes = entry["lanes"]
        assert [(lane["side"], lane["slot"], lane["slot_name"]) for lane in frame_lanes] == [
            ("left", 1, "ego-left"),
            ("right", 2, "ego-right"),
        ], name
        for lane, line in zip(frame_lanes, (kit.LEFT, kit.RIGHT), strict=True):
            points = np.asarray(lane["points"], dtype=np.float64)
            assert points.ndim == 2 and points.shape[1] == 2 and len(points) >= 2
            # map pixels (not camera pixels): on the known line, inside the map
            np.testing.assert_allclose(points[:, 0], line.x_at(points[:, 1]), atol=ON_LINE_PX)
            assert points[:, 1].max() <= kit.MAP_H and points[:, 1].min() >= kit.LANE_TOP - 2


def test_the_roneld_preset_also_tracks(tmp_path: Path, make_clip, kit: ModuleType) -> None:
    clip = make_clip(tmp_path / "clip")
    out = tmp_path / "lanes.json"
    assert main(["track", str(clip), "--out", str(out), "--preset", "roneld"]) == 0
    first = np.asarray(json.loads(out.read_text())["frames"]["00000"]["lanes"][0]["points"])
    np.testing.assert_allclose(first[:, 0], kit.LEFT.x_at(first[:, 1]), atol=ON_LINE_PX)


def test_culane_lines_export_reads_back_in_image_pixels(
    tmp_path: Path, make_clip, kit: ModuleType
) -> None:
    clip = make_clip(tmp_path / "clip")
    out, lines_dir = tmp_path / "lanes.json", tmp_path / "lines"
    args = ["track", str(clip), "--out", str(out), "--lines-out", str(lines_dir)]
    assert main(args + ["--no-progress"]) == 0
    frames = json.loads(out.read_text())["frames"]
    assert sorted(p.name for p in lines_dir.iterdir()) == [
        f"{name}.lines.txt" for name in kit.STANDARD_TRUTH
    ]
    for name, entry in frames.items():
        # both ego slots present: the existence flags give the slots back (SCNN's convention)
        detected = read_culane_lines(
            lines_dir / f"{name}.lines.txt", exist=[False, True, True, False]
        )
        assert detected.name == name and detected.slots == (1, 2)
        for lane, line, points in zip(
            entry["lanes"], (kit.LEFT, kit.RIGHT), detected.lanes, strict=True
        ):
            in_map = np.asarray(lane["points"])
            # the same points, scaled to the camera image (2 decimals), bottom to top
            expected = in_map[np.argsort(-in_map[:, 1], kind="stable")] * kit.CAMERA_SCALE
            np.testing.assert_allclose(points, expected, atol=0.01)
            # in image pixels: on the known line scaled to the camera frame
            np.testing.assert_allclose(
                points[:, 0] / kit.CAMERA_SCALE,
                line.x_at(points[:, 1] / kit.CAMERA_SCALE),
                atol=ON_LINE_PX,
            )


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
