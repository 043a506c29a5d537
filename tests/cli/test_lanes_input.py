"""``pyroneld track`` / ``eval`` on a lane detector's points (``--lanes``, ``--tusimple``,
auto-detected ``.lines.txt``) and the ``.lines.txt`` export of every lane."""

from __future__ import annotations

import json
import shutil
from pathlib import Path
from types import ModuleType

import numpy as np

from pyroneld.cli import main
from pyroneld.detections import read_culane_lines

#: A tracked lane lies this close (camera px) to the hand-made line it follows.
ON_LINE_PX = 4.0


def _camera_line(kit: ModuleType, line, y: np.ndarray) -> np.ndarray:
    return line.x_at(y / kit.CAMERA_SCALE) * kit.CAMERA_SCALE


def _raw_lines(tmp_path: Path, make_clip) -> tuple[Path, Path]:
    clip = make_clip(tmp_path / "clip")
    lines = tmp_path / "lines"
    assert (
        main(
            [
                "track",
                str(clip),
                "--preset",
                "original",
                "--out",
                str(tmp_path / "raw.json"),
                "--lines-out",
                str(lines),
                "--no-progress",
            ]
        )
        == 0
    )
    return clip, lines


def test_lines_out_writes_every_frame_in_camera_pixels(tmp_path: Path, make_clip, kit) -> None:
    clip, lines = _raw_lines(tmp_path, make_clip)
    files = sorted(p.name for p in lines.glob("*.lines.txt"))
    assert files == [f"{name}.lines.txt" for name in kit.STANDARD_TRUTH]
    frame = read_culane_lines(lines / files[0])
    assert len(frame.lanes) == 2
    for points, line in zip(frame.lanes, (kit.LEFT, kit.RIGHT), strict=True):
        np.testing.assert_allclose(
            points[:, 0], _camera_line(kit, line, points[:, 1]), atol=ON_LINE_PX
        )


def test_track_lanes_dir_tracks_the_detector_points(tmp_path: Path, make_clip, kit) -> None:
    clip, lines = _raw_lines(tmp_path, make_clip)
    out = tmp_path / "lanes.json"
    size = f"{kit.CAMERA_W}x{kit.CAMERA_H}"
    assert (
        main(["track", str(clip), "--lanes", str(lines), "--frame-size", size, "--out", str(out)])
        == 0
    )
    doc = json.loads(out.read_text())
    lanes = doc["frames"]
    assert list(lanes) == list(kit.STANDARD_TRUTH)
    for entry in lanes.values():
        # lanes in frame (camera) pixels: map and image size are the frame's
        frame_size = {"width": kit.CAMERA_W, "height": kit.CAMERA_H}
        assert entry["map_size"] == entry["image_size"] == frame_size
        frame_lanes = entry["lanes"]
        assert [lane["position"] for lane in frame_lanes] == [-1, 1]  # left to right
        for lane, line in zip(frame_lanes, (kit.LEFT, kit.RIGHT), strict=True):
            pts = np.asarray(lane["points"])
            np.testing.assert_allclose(
                pts[:, 0], _camera_line(kit, line, pts[:, 1]), atol=ON_LINE_PX
            )
    # a folder of .lines.txt without maps is taken as lane input by itself
    alone = tmp_path / "alone"
    shutil.copytree(lines, alone)
    out2 = tmp_path / "lanes2.json"
    assert main(["track", str(alone), "--frame-size", size, "--out", str(out2)]) == 0
    assert json.loads(out2.read_text()) == doc


def test_track_tusimple_file(tmp_path: Path, kit) -> None:
    rows = list(range(300, 720, 20))
    records = [
        {
            "raw_file": f"clip/{i:02d}.jpg",
            "h_samples": rows,
            "lanes": [
                [round(500 - 0.8 * (y - 719), 1) if y > 320 else -2 for y in rows],
                [round(800 + 0.8 * (y - 719), 1) for y in rows],
            ],
        }
        for i in range(3)
    ]
    path = tmp_path / "pred.json"
    path.write_text("\n".join(json.dumps(r) for r in records) + "\n")
    out = tmp_path / "lanes.json"
    assert main(["track", str(tmp_path), "--tusimple", str(path), "--out", str(out)]) == 0
    lanes = json.loads(out.read_text())["frames"]
    assert list(lanes) == [r["raw_file"] for r in records]
    xs = [np.asarray(lane["points"])[0, 0] for lane in lanes["clip/02.jpg"]["lanes"]]
    assert len(xs) == 2 and xs[0] < xs[1]


def test_lane_input_errors(tmp_path: Path, make_clip) -> None:
    clip = make_clip(tmp_path / "clip")
    assert main(["track", str(clip), "--lanes", str(tmp_path / "none"), "--out", "x.json"]) == 2
    bad = tmp_path / "bad"
    bad.mkdir()
    (bad / "00000.lines.txt").write_text("1 2 3\n")
    assert main(["track", str(clip), "--lanes", str(bad), "--out", str(tmp_path / "x.json")]) == 1
    assert (
        main(
            [
                "track",
                str(clip),
                "--lanes",
                str(bad),
                "--frame-size",
                "12",
                "--out",
                str(tmp_path / "x.json"),
            ]
        )
        == 2
    )


def test_eval_lanes_runs_the_trackers_on_the_detector(tmp_path: Path, make_clip, capsys) -> None:
    clip, lines = _raw_lines(tmp_path, make_clip)
    data = clip.parent
    lanes_root = tmp_path / "pred"
    shutil.copytree(lines, lanes_root / clip.name)
    capsys.readouterr()
    assert (
        main(
            [
                "eval",
                str(data),
                "--lanes",
                str(lanes_root),
                "--methods",
                "original,roneldv2",
                "--metric",
                "active,culane-f1",
                "--jobs",
                "1",
                "--no-progress",
                "--out",
                str(tmp_path / "ev"),
            ]
        )
        == 0
    )
    text = capsys.readouterr().out
    assert "detector" in text and "roneldv2" in text and "CULane F1" in text
    table = json.loads((tmp_path / "ev" / "results.json").read_text())
    assert table  # written
