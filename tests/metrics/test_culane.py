"""Tests of the CULane / ENet-SAD clip reader (spec section 5) on clips written here."""

from __future__ import annotations

import re
from collections.abc import Callable
from pathlib import Path

import cv2
import numpy as np
import numpy.typing as npt
import pytest

from pyroneld.culane import (
    CULANE_CAMERA_SIZE,
    SAMPLE_DIR_ENV,
    ClipFormatError,
    ImageSize,
    default_sample_dir,
    find_clips,
    load_maps,
    map_size,
    read_clip,
)

FrameWriter = Callable[..., Path]  # the write_frame fixture (see conftest.py)


def maps_of(seed: int, height: int = 6, width: int = 8) -> npt.NDArray[np.uint8]:
    """Four distinct deterministic 8-bit maps."""
    return np.random.default_rng(seed).integers(0, 256, (4, height, width), dtype=np.uint8)


def test_read_clip(write_frame: FrameWriter) -> None:
    first, second, third = maps_of(1), maps_of(2), maps_of(3)
    clip = write_frame(
        "00030",
        second,
        exist="1 1 0 0\n",
        lines="1.5 590 2 580.25 \n\n10 590 11 580 12 570\n",
        camera_size=None,
    )
    write_frame("00000", first, exist="0 1 1 0", lines="", camera_size=(40, 20))
    write_frame("00060", third, exist=None, lines=None, camera_size=(32, 16))
    frames = read_clip(clip)
    assert [frame.name for frame in frames] == ["00000", "00030", "00060"]
    f0, f1, f2 = frames
    assert f0.exist == (False, True, True, False)
    assert f0.lanes == [] and f0.has_ground_truth
    assert f0.camera_size == ImageSize(40, 20)
    assert f1.exist == (True, True, False, False)
    assert f1.lanes is not None and len(f1.lanes) == 2
    np.testing.assert_array_equal(f1.lanes[0], [[1.5, 590.0], [2.0, 580.25]])
    np.testing.assert_array_equal(f1.lanes[1], [[10.0, 590.0], [11.0, 580.0], [12.0, 570.0]])
    assert f1.camera_size == CULANE_CAMERA_SIZE == ImageSize(1640, 590)
    assert f2.exist is None and f2.lanes is None and not f2.has_ground_truth
    assert f2.map_paths == tuple(clip / f"00060_{k}_avg.png" for k in range(1, 5))
    for frame, maps in zip(frames, (first, second, third), strict=True):
        loaded = load_maps(frame)
        assert loaded.dtype == np.uint8 and loaded.shape == (4, 6, 8)
        assert map_size(loaded) == map_size(loaded[0]) == ImageSize(width=8, height=6)
        np.testing.assert_array_equal(loaded, maps)


def test_frame_is_immutable(write_frame: FrameWriter) -> None:
    frame = read_clip(write_frame("00000", maps_of(1)))[0]
    with pytest.raises(AttributeError):
        frame.name = "x"  # type: ignore[misc]


def test_map_written_in_colour_is_read_as_grey(write_frame: FrameWriter, tmp_path: Path) -> None:
    maps = maps_of(4)
    clip = write_frame("00000", maps)
    colour = np.repeat(maps[2][:, :, None], 3, axis=2)
    assert cv2.imwrite(str(clip / "00000_3_avg.png"), colour)
    np.testing.assert_array_equal(load_maps(read_clip(clip)[0]), maps)


def _error_names(error: pytest.ExceptionInfo[ClipFormatError], path: Path) -> bool:
    return str(path) in str(error.value)


def test_corrupt_map(write_frame: FrameWriter) -> None:
    clip = write_frame("00000", maps_of(1))
    bad = clip / "00000_2_avg.png"
    bad.write_bytes(b"\x89PNG\r\n\x1a\n this is not a PNG")
    frame = read_clip(clip)[0]
    with pytest.raises(ClipFormatError, match="cannot decode") as error:
        load_maps(frame)
    assert _error_names(error, bad)
    assert isinstance(error.value, ValueError)


def test_missing_map(write_frame: FrameWriter) -> None:
    clip = write_frame("00000", maps_of(1))
    write_frame("00030", maps_of(2))
    missing = clip / "00030_1_avg.png"
    missing.unlink()
    frames = read_clip(clip)
    assert [frame.name for frame in frames] == ["00000", "00030"]
    with pytest.raises(ClipFormatError, match="missing") as error:
        load_maps(frames[1])
    assert _error_names(error, missing)


def test_maps_of_mismatched_sizes(write_frame: FrameWriter) -> None:
    clip = write_frame("00000", maps_of(1))
    odd = clip / "00000_4_avg.png"
    assert cv2.imwrite(str(odd), np.zeros((7, 8), dtype=np.uint8))
    with pytest.raises(ClipFormatError, match=re.escape("is 8x7 but 00000_1_avg.png is 8x6")) as e:
        load_maps(read_clip(clip)[0])
    assert _error_names(e, odd)


@pytest.mark.parametrize(
    ("exist", "lines", "bad_file", "message"),
    [
        ("0 1 1", "", "00000.exist.txt", "expected 4 existence flags"),
        ("0 1 2 0", "", "00000.exist.txt", "expected 4 existence flags"),
        ("0 1 1 0", "1 2 3\n", "00000.lines.txt", "line 1: odd number of coordinates"),
        ("0 1 1 0", "1 2\n1 x\n", "00000.lines.txt", "line 2: not a number"),
        ("0 1 1 0", "1 2 nan 4\n", "00000.lines.txt", "line 1: non-finite"),
    ],
)
def test_malformed_text_files(
    write_frame: FrameWriter, exist: str, lines: str, bad_file: str, message: str
) -> None:
    clip = write_frame("00000", maps_of(1), exist=exist, lines=lines)
    with pytest.raises(ClipFormatError, match=message) as error:
        read_clip(clip)
    assert _error_names(error, clip / bad_file)


def test_corrupt_camera_frame(write_frame: FrameWriter) -> None:
    clip = write_frame("00000", maps_of(1))
    jpg = clip / "00000.jpg"
    jpg.write_bytes(b"not a jpeg")
    with pytest.raises(ClipFormatError, match="cannot decode the camera frame") as error:
        read_clip(clip)
    assert _error_names(error, jpg)


def test_folder_without_maps(tmp_path: Path) -> None:
    with pytest.raises(ClipFormatError, match="no probability maps"):
        read_clip(tmp_path)
    with pytest.raises(ClipFormatError, match="not a directory"):
        read_clip(tmp_path / "nowhere")


def test_find_clips(write_frame: FrameWriter, tmp_path: Path) -> None:
    root = tmp_path / "data"
    write_frame("00000", maps_of(1), folder=root / "driver_b" / "clip2")
    write_frame("00000", maps_of(1), folder=root / "driver_a" / "clip1")
    write_frame("00000", maps_of(1), folder=root / "driver_a" / "clip1" / "nested")
    (root / "driver_a" / "notes").mkdir()
    (root / "driver_a" / "notes" / "00000_2_avg.png").write_bytes(b"")  # no map 1
    expected = [
        root / "driver_a" / "clip1",
        root / "driver_a" / "clip1" / "nested",
        root / "driver_b" / "clip2",
    ]
    assert find_clips(root) == expected
    # a data dir that is itself a clip counts
    assert find_clips(root / "driver_b" / "clip2") == [root / "driver_b" / "clip2"]
    with pytest.raises(FileNotFoundError, match="does not exist"):
        find_clips(tmp_path / "nowhere")


def test_default_sample_dir(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    monkeypatch.setenv(SAMPLE_DIR_ENV, str(tmp_path))
    assert default_sample_dir() == tmp_path
    monkeypatch.setenv(SAMPLE_DIR_ENV, str(tmp_path / "absent"))
    assert default_sample_dir() is None
    monkeypatch.delenv(SAMPLE_DIR_ENV)
    repo = Path(__file__).resolve().parents[2]
    repo_default = (repo.parent / "shared/data/culane-sample").resolve()
    monkeypatch.chdir(repo)  # found beside the repository, however the package is installed
    assert default_sample_dir() == (repo_default if repo_default.is_dir() else None)


def test_sample_layout(sample_dir: Path) -> None:
    frames = read_clip(sample_dir)
    assert len(frames) == 90
    assert frames[0].name == "00000" and frames[-1].name == "02670"
    assert all(frame.camera_size == CULANE_CAMERA_SIZE for frame in frames)
    assert map_size(load_maps(frames[0])) == ImageSize(width=976, height=351)
    assert find_clips(sample_dir) == [sample_dir]


def test_map_size_rejects_other_shapes() -> None:
    with pytest.raises(ValueError, match=r"\(K, H, W\) or \(H, W\)"):
        map_size(np.zeros(5))
