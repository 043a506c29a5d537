"""Bad input: every libroneld status reachable from Python, clear messages, nothing lost."""

from __future__ import annotations

import re
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

import pyroneld
from pyroneld import _core, _testhooks, errors, stages

REPO = Path(__file__).resolve().parents[2]


def test_the_status_enum_is_the_c_enum() -> None:
    assert _core.STATUS_CODES == {m.name: int(m) for m in pyroneld.Status}
    # every error status has its exception class, and only those
    assert set(errors.STATUS_EXCEPTIONS) == {m.name for m in pyroneld.Status} - {"OK"}
    header = (REPO / "libroneld" / "include" / "roneld.h").read_text()
    in_header = dict(re.findall(r"RONELD_(OK|ERR_\w+) = (-?\d+)", header))
    assert {k: int(v) for k, v in in_header.items()} == _core.STATUS_CODES
    for status in _core.STATUS_CODES.values():
        assert _core.status_str(status) != "unknown status"


def test_every_entry_point_rejects_null_pointers() -> None:
    statuses = _testhooks._null_pointer_statuses()
    assert statuses and set(statuses.values()) == {pyroneld.Status.ERR_NULL}, statuses


def _good(seed: int = 0) -> np.ndarray:
    maps = np.zeros((4, 60, 160), np.uint8)
    maps[1, :, 50 + seed] = 250
    maps[2, :, 110 - seed] = 250
    return maps


def _result_key(r: pyroneld.Result) -> tuple:
    return tuple(
        None if lane is None else (lane.track_id, lane.a, lane.b, lane.weight)
        for lane in r.ego_lanes
    )


BAD_INPUTS: list[tuple[str, Callable[[pyroneld.Tracker], object], type, str]] = [
    ("2-D", lambda t: t.update(np.zeros((60, 160), np.uint8)), pyroneld.MapShapeError, "3-D"),
    ("4-D", lambda t: t.update(np.zeros((1, 4, 60, 160), np.uint8)), pyroneld.MapShapeError, "3-D"),
    ("float64", lambda t: t.update(np.zeros((4, 60, 160))), pyroneld.MapDtypeError, "float64"),
    (
        "int16",
        lambda t: t.update(np.zeros((4, 60, 160), np.int16)),
        pyroneld.MapDtypeError,
        "uint8",
    ),
    (
        "K too large",
        lambda t: t.update(np.zeros((pyroneld.MAX_MAPS + 1, 60, 160), np.uint8)),
        pyroneld.MapShapeError,
        "RONELD_MAX_MAPS",
    ),
    ("K = 0", lambda t: t.update(np.zeros((0, 60, 160), np.uint8)), pyroneld.MapShapeError, "K=0"),
    (
        "empty rows",
        lambda t: t.update(np.zeros((4, 0, 160), np.uint8)),
        pyroneld.MapShapeError,
        "0 rows",
    ),
    (
        "too tall",
        lambda t: t.update(np.zeros((4, pyroneld.MAX_HEIGHT + 1, 8), np.uint8)),
        pyroneld.MapShapeError,
        "RONELD_MAX_HEIGHT",
    ),
    (
        "too wide",
        lambda t: t.update(np.zeros((1, 8, pyroneld.MAX_WIDTH + 1), np.uint8)),
        pyroneld.MapShapeError,
        "RONELD_MAX_WIDTH",
    ),
    ("bad layout", lambda t: t.update(_good(), layout="whc"), pyroneld.InvalidInputError, "layout"),
    (
        "strides past the buffer",
        lambda t: t.update_raw(bytes(100), "uint8", 4, 60, 160, 9600, 160, 1),
        pyroneld.StrideError,
        "strides",
    ),
    (
        "stride overflow",
        lambda t: t.update_raw(bytes(100), "uint8", 4, 2, 2, 2**62, 1, 1),
        pyroneld.StrideError,
        "overflow",
    ),
    (
        "unknown dtype",
        lambda t: t.update_raw(bytes(100), "int8", 1, 10, 10, 100, 10, 1),
        pyroneld.MapDtypeError,
        "element type",
    ),
]


def _nan_maps() -> np.ndarray:
    m = _good().astype(np.float32) / 255
    m[2, 7, 9] = np.nan
    return m


@pytest.mark.parametrize(
    ("what", "call", "exc", "words"), BAD_INPUTS, ids=[b[0] for b in BAD_INPUTS]
)
def test_bad_input_raises_a_clear_error_and_loses_nothing(what, call, exc, words) -> None:
    t, ref = pyroneld.Tracker(), pyroneld.Tracker()
    for tr in (t, ref):
        tr.update(_good(0))
    with pytest.raises(exc, match=words) as info:
        call(t)
    assert isinstance(info.value, ValueError)
    # the tracker keeps working and is exactly where it was
    assert t.frame == ref.frame == 1
    assert _result_key(t.update(_good(1))) == _result_key(ref.update(_good(1)))


@pytest.mark.parametrize("value", [np.nan, np.inf, -np.inf, -0.01, 1.5])
def test_bad_float_values_are_rejected_naming_the_place(value: float) -> None:
    t = pyroneld.Tracker()
    m = _good().astype(np.float32) / 255
    m[2, 7, 9] = value
    with pytest.raises(pyroneld.MapValueError, match=r"\[0, 1\].*\(2, 7, 9\)"):
        t.update(m)
    assert t.frame == 0
    assert t.update(_good().astype(np.float32) / 255).left is not None


def test_map_size_change_within_a_clip_needs_a_reset() -> None:
    t = pyroneld.Tracker()
    t.update(_good())
    # the message names both sizes: the new maps' and the clip's
    with pytest.raises(pyroneld.GeometryError, match=r"50x160 .* clip's are 60x160; call reset"):
        t.update(np.zeros((4, 50, 160), np.uint8))
    assert t.frame == 1
    t.reset()
    assert t.update(np.zeros((4, 50, 160), np.uint8)).frame == 1


def test_uninitialised_tracker_is_a_state_error() -> None:
    t = pyroneld.Tracker.__new__(pyroneld.Tracker)  # __init__ never ran
    with pytest.raises(pyroneld.StateError, match="not initialised"):
        t.update(_good())
    with pytest.raises(pyroneld.StateError):
        t.reset()
    with pytest.raises(pyroneld.StateError, match="not initialised"):
        t.tracks  # noqa: B018 (the property's read is the call under test)
    assert pyroneld.Tracker().tracks == []  # an initialised tracker with an empty cache


def test_stage_errors_buffer_and_arguments() -> None:
    maps = _good()
    with pytest.raises(errors.OutputBufferError, match="too small"):
        stages.extract_points(maps, 1, 85.0, capacity=3)
    with pytest.raises(pyroneld.MapShapeError, match="out of range"):
        stages.extract_points(maps, 4, 85.0)  # map index >= K
    with pytest.raises(errors.ArgumentError, match="out of range"):
        stages.extract_points(maps, 1, 0.0)  # threshold must be > 0
    with pytest.raises(errors.ArgumentError, match="out of range"):
        stages.fit_line([1, 2], [1, 2], [1, 0])  # weights must be > 0
    with pytest.raises(errors.ArgumentError):
        stages.point_sigma(maps, 1, 500.0, 10.0, 1.0, 0.0, 10.0)  # point outside the map
    with pytest.raises(errors.ArgumentError):
        stages.point_sigma(maps, 1, 50.0, 10.0, 2.0, 0.0, 10.0)  # normal not unit length
    with pytest.raises(errors.ArgumentError, match="event"):
        stages.weight_next(pyroneld.TrackerConfig.preset(), "lost", 1.0, 1.0)
    with pytest.raises(pyroneld.ConfigError):
        stages.lane_build(
            maps,
            1,
            85.0,
            pyroneld.TrackerConfig.preset().__class__(
                **{**pyroneld.TrackerConfig.preset().as_dict(), "alpha": 2.0}
            ),
        )


def test_lane_and_result_cannot_be_built_by_hand() -> None:
    with pytest.raises(TypeError):
        pyroneld.Lane()
    with pytest.raises(TypeError):
        pyroneld.Result()
