"""Readers of lane-output detectors' files (pyroneld.detections): hand-made files and tensors."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from pyroneld.detections import (
    UFLD_CULANE_ROW_ANCHORS,
    DetectedFrame,
    DetectionFormatError,
    decode_ufld,
    parse_culane_lines,
    read_culane_lines,
    read_culane_lines_dir,
    read_tusimple,
)

# ---------------------------------------------------------------- CULane .lines.txt


def test_lines_file_gives_lanes_bottom_to_top_in_image_pixels(tmp_path: Path) -> None:
    path = tmp_path / "00030.lines.txt"
    # the second lane is written top to bottom, as LaneATT does
    path.write_text("100 589 110 569 120 549 \n300.5 529 310.25 549 320 569\n")
    frame = read_culane_lines(path)
    assert frame.name == "00030"
    assert len(frame) == 2
    np.testing.assert_array_equal(frame.lanes[0], [[100, 589], [110, 569], [120, 549]])
    np.testing.assert_array_equal(frame.lanes[1], [[320, 569], [310.25, 549], [300.5, 529]])
    assert all(lane.dtype == np.float64 for lane in frame.lanes)
    assert frame.slots == (None, None)  # two lanes in slot order: which two is not known
    assert not frame.has_slots


def test_four_lanes_in_slot_order_have_their_slots() -> None:
    text = "\n".join(f"{100 * k} 589 {100 * k + 5} 569" for k in range(1, 5))
    frame = parse_culane_lines(text)
    assert frame.slots == (0, 1, 2, 3) and frame.has_slots
    unordered = parse_culane_lines(text, in_slot_order=False)
    assert unordered.slots == (None,) * 4


def test_existence_flags_give_the_slots_when_they_match_the_lanes() -> None:
    text = "500 589 520 569\n1100 589 1080 569\n"
    frame = parse_culane_lines(text, exist=[False, True, True, False])
    assert frame.slots == (1, 2)
    # SCNN writes no line for a set flag whose map had fewer than two points
    mismatch = parse_culane_lines(text, exist=[True, True, True, False])
    assert mismatch.slots == (None, None)
    with pytest.raises(DetectionFormatError, match="3 existence flags"):
        parse_culane_lines(text, exist=[True, True, False])


def test_short_lanes_are_left_out_after_the_slots_are_assigned() -> None:
    text = "10 589\n500 589 520 569\n900 589 920 569\n1300 589 1320 569 1330 549\n"
    frame = parse_culane_lines(text)
    assert frame.slots == (1, 2, 3)
    assert [len(lane) for lane in frame.lanes] == [2, 2, 3]
    assert len(parse_culane_lines(text, min_points=3)) == 1


def test_an_empty_file_is_a_frame_without_lanes(tmp_path: Path) -> None:
    path = tmp_path / "a.lines.txt"
    path.write_text("\n  \n")
    frame = read_culane_lines(path)
    assert frame.lanes == () and frame.slots == ()


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("100 589 110\n", "line 1: odd number of values"),
        ("100 589 110 569\n100 x 3 4\n", "line 2: not a number"),
        ("100 589 nan 569\n", "line 1: non-finite"),
        ("\n\n100 589 inf 569\n", "line 3: non-finite"),
    ],
)
def test_a_bad_line_names_the_file_and_line(tmp_path: Path, text: str, message: str) -> None:
    path = tmp_path / "bad.lines.txt"
    path.write_text(text)
    with pytest.raises(DetectionFormatError, match=message) as caught:
        read_culane_lines(path)
    assert str(path) in str(caught.value)


def test_an_unreadable_or_binary_file_is_a_clear_error(tmp_path: Path) -> None:
    with pytest.raises(DetectionFormatError, match="cannot read"):
        read_culane_lines(tmp_path / "missing.lines.txt")
    binary = tmp_path / "binary.lines.txt"
    binary.write_bytes(b"\xff\xfe\x00\x89PNG")
    with pytest.raises(DetectionFormatError, match="not a text file"):
        read_culane_lines(binary)


def test_a_prediction_tree_is_read_by_relative_name(tmp_path: Path) -> None:
    clip = tmp_path / "driver_37_30frame" / "05181432_0203.MP4"
    clip.mkdir(parents=True)
    (clip / "00000.lines.txt").write_text("1 589 2 569\n")
    (clip / "00030.lines.txt").write_text("")
    (tmp_path / "top.lines.txt").write_text("5 589 6 569\n7 589 8 569\n")
    (clip / "00000.exist.txt").write_text("1 1 1 1")  # not read
    frames = read_culane_lines_dir(tmp_path)
    assert list(frames) == [
        "driver_37_30frame/05181432_0203.MP4/00000",
        "driver_37_30frame/05181432_0203.MP4/00030",
        "top",
    ]
    assert frames["top"].name == "top" and len(frames["top"]) == 2
    with pytest.raises(FileNotFoundError):
        read_culane_lines_dir(tmp_path / "nowhere")


# ---------------------------------------------------------------- TuSimple JSON


def _tusimple_line(**record: object) -> str:
    return json.dumps(record)


def test_tusimple_predictions_skip_missing_points(tmp_path: Path) -> None:
    path = tmp_path / "pred.json"
    rows = [240, 250, 260, 270]
    lines = [
        _tusimple_line(
            raw_file="clips/0530/1/20.jpg",
            h_samples=rows,
            lanes=[[-2, 600, 590, 580], [-2, -2, -2, -2], [700, -2, 720.5, 730]],
            run_time=10,
        ),
        "",
        _tusimple_line(raw_file="clips/0530/2/20.jpg", h_samples=rows, lanes=[]),
    ]
    path.write_text("\n".join(lines) + "\n")
    frames = read_tusimple(path)
    assert [f.name for f in frames] == ["clips/0530/1/20.jpg", "clips/0530/2/20.jpg"]
    first = frames[0]
    assert len(first) == 2  # the all -2 lane is left out
    np.testing.assert_array_equal(first.lanes[0], [[580, 270], [590, 260], [600, 250]])
    np.testing.assert_array_equal(first.lanes[1], [[730, 270], [720.5, 260], [700, 240]])
    assert first.slots == (None, None)
    assert frames[1].lanes == ()


@pytest.mark.parametrize(
    ("line", "message"),
    [
        ("{not json", "not JSON"),
        ("[1, 2]", "expected a JSON object"),
        (_tusimple_line(h_samples=[1, 2], lanes=[]), "no 'raw_file'"),
        (_tusimple_line(raw_file="a", lanes=[]), "no 'h_samples'"),
        (_tusimple_line(raw_file="a", h_samples=[1, 2]), "no 'lanes'"),
        (_tusimple_line(raw_file="a", h_samples=[1, 2], lanes=[[1, 2, 3]]), "3 values for 2"),
        (_tusimple_line(raw_file="a", h_samples=[1, "x"], lanes=[]), "not a number"),
        (_tusimple_line(raw_file="a", h_samples=[1, 2], lanes=[[1, None]]), "not a number"),
        (_tusimple_line(raw_file="a", h_samples=[1, 2], lanes=[[1, True]]), "not a number"),
        (_tusimple_line(raw_file="a", h_samples=[1, 2], lanes=5), "'lanes' must be a list"),
        (_tusimple_line(raw_file=3, h_samples=[1, 2], lanes=[]), "'raw_file' must be"),
        ('{"raw_file": "a", "h_samples": [1, NaN], "lanes": []}', "non-finite"),
    ],
)
def test_a_bad_tusimple_line_names_the_file_and_line(
    tmp_path: Path, line: str, message: str
) -> None:
    path = tmp_path / "pred.json"
    good = _tusimple_line(raw_file="ok.jpg", h_samples=[1, 2], lanes=[])
    path.write_text(good + "\n" + line + "\n")
    with pytest.raises(DetectionFormatError, match=message) as caught:
        read_tusimple(path)
    assert f"{path}, line 2" in str(caught.value)


def test_a_repeated_raw_file_is_an_error(tmp_path: Path) -> None:
    path = tmp_path / "pred.json"
    line = _tusimple_line(raw_file="a.jpg", h_samples=[1, 2], lanes=[])
    path.write_text(f"{line}\n{line}\n")
    with pytest.raises(
        DetectionFormatError, match="line 2: raw_file 'a.jpg' already given on line 1"
    ):
        read_tusimple(path)


# ---------------------------------------------------------------- UFLD row anchors


GRID = 200
ANCHORS = len(UFLD_CULANE_ROW_ANCHORS)


def _one_hot_output(
    cells: dict[tuple[int, int], int], lanes: int = 4, peak: float = 30.0
) -> np.ndarray:
    """UFLD logits where (anchor, lane) -> cell is certain; every other row says "no lane"."""
    out = np.zeros((GRID + 1, ANCHORS, lanes))
    out[GRID] = peak
    for (row, lane), cell in cells.items():
        out[GRID, row, lane] = 0.0
        out[cell, row, lane] = peak
    return out


def test_a_certain_cell_decodes_to_its_column_and_its_anchor_row() -> None:
    # cell index c (0-based) is location c + 1; x = (c + 1) * (799 / 199) * 1640 / 800 - 1
    cells = {(row, 1): 99 for row in range(ANCHORS)}
    frame = decode_ufld(_one_hot_output(cells))
    assert frame.slots == (1,)
    lane = frame.lanes[0]
    assert lane.shape == (ANCHORS, 2)
    np.testing.assert_allclose(lane[:, 0], 100 * (799 / 199) * 1640 / 800 - 1, atol=1e-6)
    expected_rows = [590 * a / 288 - 1 for a in reversed(UFLD_CULANE_ROW_ANCHORS)]
    np.testing.assert_allclose(lane[:, 1], expected_rows)
    assert lane[0, 1] == pytest.approx(590 * 287 / 288 - 1)  # bottom first


def test_the_expectation_sits_between_two_equally_likely_cells() -> None:
    out = _one_hot_output({(row, 2): 49 for row in range(ANCHORS)})
    out[50, :, 2] = out[49, :, 2]  # cells 49 and 50 tie: location (50 + 51) / 2
    lane = decode_ufld(out).lanes[0]
    np.testing.assert_allclose(lane[:, 0], 50.5 * (799 / 199) * 1640 / 800 - 1, atol=1e-6)


def test_the_no_lane_cell_removes_a_row_and_short_lanes_are_dropped() -> None:
    cells = {(row, 0): 10 for row in range(0, 6)}
    cells.update({(row, 3): 150 for row in (3, 9)})  # two points: UFLD needs three
    frame = decode_ufld(_one_hot_output(cells))
    assert frame.slots == (0,)
    assert len(frame.lanes[0]) == 6
    kept = [590 * UFLD_CULANE_ROW_ANCHORS[r] / 288 - 1 for r in range(5, -1, -1)]
    np.testing.assert_allclose(frame.lanes[0][:, 1], kept)
    assert decode_ufld(_one_hot_output(cells), min_points=2).slots == (0, 3)


def _reference_ufld(
    out: np.ndarray, img_w: int = 1640, img_h: int = 590
) -> list[list[tuple[int, int]]]:
    """UFLD's demo.py decoding, step by step (cfzd/Ultra-Fast-Lane-Detection demo.py, the
    row-anchor version): flip the anchors, softmax over the first griding_num cells,
    expectation of 1..griding_num, 0 where the arg-max is the last cell, keep lanes with
    more than two points, point (int(loc * col_w * img_w / 800) - 1,
    int(img_h * (anchor[17 - k] / 288)) - 1)."""
    griding = out.shape[0] - 1
    col_sample = np.linspace(0, 800 - 1, griding)
    col_w = col_sample[1] - col_sample[0]
    flipped = out[:, ::-1, :]
    logits = flipped[:-1]
    prob = np.exp(logits - logits.max(axis=0)) / np.exp(logits - logits.max(axis=0)).sum(axis=0)
    loc = np.sum(prob * (np.arange(griding) + 1).reshape(-1, 1, 1), axis=0)
    loc[np.argmax(flipped, axis=0) == griding] = 0
    lanes = []
    for i in range(loc.shape[1]):
        if np.sum(loc[:, i] != 0) > 2:
            lanes.append(
                [
                    (
                        int(loc[k, i] * col_w * img_w / 800) - 1,
                        int(img_h * (UFLD_CULANE_ROW_ANCHORS[ANCHORS - 1 - k] / 288)) - 1,
                    )
                    for k in range(loc.shape[0])
                    if loc[k, i] > 0
                ]
            )
    return lanes


def test_random_logits_decode_as_ufld_does() -> None:
    rng = np.random.default_rng(7)
    for _ in range(20):
        out = rng.normal(0.0, 3.0, size=(GRID + 1, ANCHORS, 4))
        out[GRID] += rng.normal(2.0, 4.0, size=(ANCHORS, 4))  # many rows say "no lane"
        frame = decode_ufld(out, integer=True)
        reference = _reference_ufld(out)
        assert [lane.astype(int).tolist() for lane in frame.lanes] == [
            [list(p) for p in lane] for lane in reference
        ]
        exact = decode_ufld(out)
        for lane, truncated in zip(exact.lanes, frame.lanes, strict=True):
            assert np.all(np.abs(lane - truncated) < 1.0)


def test_a_batch_of_one_is_accepted() -> None:
    out = _one_hot_output({(row, 1): 5 for row in range(ANCHORS)})
    a, b = decode_ufld(out), decode_ufld(out[None])
    assert a.slots == b.slots
    np.testing.assert_array_equal(a.lanes[0], b.lanes[0])


def test_other_row_anchors_and_sizes_can_be_given() -> None:
    anchors = (100, 200, 280)
    out = np.zeros((11, 3, 1))
    out[4] = 30.0
    frame = decode_ufld(out, row_anchors=anchors, image_size=(1280, 720), input_size=(800, 288))
    np.testing.assert_allclose(frame.lanes[0][:, 1], [720 * a / 288 - 1 for a in (280, 200, 100)])
    np.testing.assert_allclose(frame.lanes[0][:, 0], 5 * (799 / 9) * 1280 / 800 - 1, atol=1e-6)


@pytest.mark.parametrize(
    ("output", "message"),
    [
        (np.zeros((GRID + 1, ANCHORS)), "expected"),
        (np.zeros((2, 1, ANCHORS, 4)), "expected"),
        (np.zeros((2, ANCHORS, 4)), "at least 3"),
        (np.zeros((GRID + 1, 10, 4)), "10 row anchors but 18"),
        (np.full((GRID + 1, ANCHORS, 4), np.nan), "non-finite"),
    ],
)
def test_a_malformed_tensor_is_a_clear_error(output: np.ndarray, message: str) -> None:
    with pytest.raises(DetectionFormatError, match=message):
        decode_ufld(output)


def test_a_frame_needs_one_slot_per_lane() -> None:
    with pytest.raises(ValueError, match="1 slots for 2 lanes"):
        DetectedFrame(name="x", lanes=(np.zeros((2, 2)), np.zeros((2, 2))), slots=(0,))
