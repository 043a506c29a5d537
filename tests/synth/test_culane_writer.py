"""A scenario written in the CULane clip layout reads back: by hand and with pyroneld.culane."""

from __future__ import annotations

import re
from pathlib import Path

import cv2
import numpy as np
import pytest

from pyroneld.culane import load_maps, read_clip
from pyroneld.synth import Scenario, make_scenario, read_truth_sidecar, write_culane_clip
from pyroneld.synth.culane_writer import SIDECAR_NAME

FRAMES = [0, 3, 4]


@pytest.fixture(scope="module")
def clip(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Scenario]:
    sc = make_scenario("lane_change_right")
    out = write_culane_clip(sc, tmp_path_factory.mktemp("clip"), frames=FRAMES, name_step=30)
    return out, sc


def test_files_of_the_culane_layout(clip: tuple[Path, Scenario]) -> None:
    out, _ = clip
    names = sorted(p.name for p in out.iterdir())
    expected = {SIDECAR_NAME}
    for i in FRAMES:
        stem = f"{i * 30:05d}"
        expected |= {f"{stem}.jpg", f"{stem}.exist.txt", f"{stem}.lines.txt"}
        expected |= {f"{stem}_{k}_avg.png" for k in range(1, 5)}
    assert set(names) == expected
    img = cv2.imread(str(out / "00090.jpg"))
    assert img is not None and img.shape == (590, 1640, 3)
    assert re.fullmatch(r"([01] ){4}", (out / "00090.exist.txt").read_text())


def test_maps_lines_and_truth_read_back_by_hand(clip: tuple[Path, Scenario]) -> None:
    out, sc = clip
    _, truths = read_truth_sidecar(out)
    for i in FRAMES:
        stem = f"{i * 30:05d}"
        frame = sc.frame(i)
        for k in range(4):
            png = cv2.imread(str(out / f"{stem}_{k + 1}_avg.png"), cv2.IMREAD_GRAYSCALE)
            assert png is not None and np.array_equal(png, frame.maps[k])
        rows = (out / f"{stem}.lines.txt").read_text().split("\n")
        assert len(rows) == 2  # the ego lanes, left first
        for text, lane in zip(rows, frame.truth.ego_lanes, strict=True):
            pts = np.array(text.split(), dtype=np.float64).reshape(-1, 2)
            inside = (lane[:, 0] >= 0) & (lane[:, 0] <= 1639)
            assert np.allclose(pts, lane[inside], atol=5e-4)
        back = truths[stem]
        assert back.index == i and back.dlc_left == frame.truth.dlc_left
        assert back.map_markings == frame.truth.map_markings


def test_the_project_reader_reads_the_clip(clip: tuple[Path, Scenario]) -> None:
    out, sc = clip
    frames = read_clip(out)
    assert [f.name for f in frames] == [f"{i * 30:05d}" for i in FRAMES]
    for fr, i in zip(frames, FRAMES, strict=True):
        assert fr.exist == (True, True, True, True)
        assert fr.camera_size == (1640, 590)
        assert np.array_equal(load_maps(fr), sc.maps(i))
        assert fr.lanes is not None and len(fr.lanes) == 2


def test_sidecar_carries_the_scenario_events(clip: tuple[Path, Scenario]) -> None:
    out, sc = clip
    meta, _ = read_truth_sidecar(out)
    assert meta["name"] == "lane_change_right" and meta["fps"] == sc.fps
    assert meta["lane_changes"][0]["to_lane"] == 2
    assert meta["camera"] == sc.camera.to_dict()


def test_missing_sidecar_is_named(tmp_path: Path) -> None:
    with pytest.raises(FileNotFoundError, match=SIDECAR_NAME):
        read_truth_sidecar(tmp_path)
