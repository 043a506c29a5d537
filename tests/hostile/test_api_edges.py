"""The Python API at its edges: misaligned arrays, extreme polyline steps, r2 and
lane_distance with huge or non-finite arguments, config values of the wrong type."""

from __future__ import annotations

from types import ModuleType

import numpy as np
import pytest

from pyroneld import ArgumentError, ConfigError, Tracker, TrackerConfig, _core, stages


def _misaligned_f32(maps: np.ndarray) -> np.ndarray:
    raw = np.zeros(maps.size * 4 + 1, dtype=np.uint8)
    arr = raw[1:].view(np.float32).reshape(maps.shape)
    arr[...] = maps
    return arr


def test_misaligned_c_contiguous_float32_is_copied(kit: ModuleType) -> None:
    ref_maps = kit.ridge_maps().astype(np.float32) / 255.0
    arr = _misaligned_f32(ref_maps)
    assert arr.flags.c_contiguous and not arr.flags.aligned
    got = Tracker().update(arr)  # before: StrideError
    ref = Tracker().update(ref_maps)
    assert (got.left.a, got.left.b, got.right.a, got.right.b) == (
        ref.left.a,
        ref.left.b,
        ref.right.a,
        ref.right.b,
    )
    hwc = _misaligned_f32(np.ascontiguousarray(ref_maps.transpose(1, 2, 0)))
    assert Tracker().update(hwc, layout="hwc").left.b == ref.left.b


@pytest.fixture
def lane(kit: ModuleType):  # type: ignore[no-untyped-def]
    lane = Tracker().update(kit.ridge_maps()).left
    assert lane is not None
    return lane


@pytest.mark.parametrize("step", [1e-6, 1e-30, 1e-45, float("nan"), float("inf"), -1.0, 0.0])
def test_polyline_step_out_of_range_is_an_argument_error(lane, step: float) -> None:  # type: ignore[no-untyped-def]
    # before: 1e-6 allocated 1.2 GB; 1e-45 cast a float beyond size_t (undefined behaviour)
    with pytest.raises(ArgumentError, match="row_step"):
        lane.polyline(row_step=step)


def test_polyline_at_the_point_bound(lane) -> None:  # type: ignore[no-untyped-def]
    span = lane.bottom_y - lane.top_y
    step = span / (_core.POLYLINE_MAX_POINTS - 4)
    pts = lane.polyline(row_step=step)
    assert len(pts) <= _core.POLYLINE_MAX_POINTS
    assert np.isfinite(pts).all()
    assert pts[0, 1] == pytest.approx(lane.bottom_y) and pts[-1, 1] == pytest.approx(lane.top_y)


@pytest.mark.parametrize("scale", [1e18, 1e30, 3e38])
def test_r2_of_large_finite_points_is_in_range(scale: float) -> None:
    # before: NaN (or inf) with status OK; r^2 does not change with scale
    x = np.array([0.0, 1.0, 2.2, 2.9], dtype=np.float32)
    y = np.array([0.0, 1.1, 1.9, 3.0], dtype=np.float32)
    ref = stages.r2(x, y)
    xs = (x / 3.0 * np.float32(scale)).astype(np.float32)
    ys = (y / 3.0 * np.float32(scale)).astype(np.float32)
    got = stages.r2(xs, ys)
    assert 0.0 <= got <= 1.0
    assert got == pytest.approx(ref, abs=1e-4)


def test_r2_of_non_finite_points_is_an_error() -> None:
    with pytest.raises(ArgumentError):
        stages.r2([0.0, float("nan"), 2.0], [0.0, 1.0, 2.0])
    with pytest.raises(ArgumentError):
        stages.r2([0.0, float("inf"), 2.0], [0.0, 1.0, 2.0])


@pytest.mark.parametrize("bad", [float("nan"), float("inf"), -float("inf"), 1e300])
@pytest.mark.parametrize("pos", range(5))
def test_lane_distance_of_non_finite_arguments_is_an_error(bad: float, pos: int) -> None:
    args = [0.1, 10.0, 0.2, 12.0, 288.0]
    args[pos] = bad
    with pytest.raises(ArgumentError):  # before: NaN gave 0, "a perfect match"
        stages.lane_distance(*args)


def test_lane_distance_of_finite_arguments_is_unchanged() -> None:
    da, db, h = -0.1, -2.0, 288.0
    want = np.sqrt(da * da * h * h / 3 + da * db * h + db * db)
    assert stages.lane_distance(0.1, 10.0, 0.2, 12.0, h) == pytest.approx(want, rel=1e-5)
    with pytest.raises(ArgumentError):
        stages.lane_distance(0.1, 10.0, 0.2, 12.0, -1.0)


BAD_SETTINGS = [
    ("use_variance", 0.5, "bool"),
    ("use_merge", 0.9, "bool"),
    ("use_subpixel", 1, "bool"),
    ("use_row_walk", "yes", "bool"),
    ("cache_capacity", 2.9, "int"),
    ("cache_capacity", True, "int"),
    ("cache_capacity", "4", "int"),
    ("alpha", "0.5", "real number"),
    ("alpha", True, "real number"),
    ("alpha", None, "real number"),
    ("match_sigma", [1.0], "real number"),
    ("weighting", 1, "string"),
    ("ego_maps", (-1, 2), "map index"),
    ("ego_maps", (1, 99), "map index"),
    ("ego_maps", (1.0, 2), "map index"),
    ("ego_maps", (1,), "pair"),
    ("ego_maps", 12, "pair"),
]


@pytest.mark.parametrize(("name", "value", "why"), BAD_SETTINGS)
def test_config_values_are_not_coerced(name: str, value: object, why: str) -> None:
    with pytest.raises(ConfigError, match=rf"{name}=.*{why}.*valid: "):
        Tracker(**{name: value})
    with pytest.raises(ConfigError, match=rf"{name}=.*{why}"):
        TrackerConfig.preset().replace(**{name: value})


@pytest.mark.parametrize(("name", "value", "why"), BAD_SETTINGS)
def test_tracker_with_a_bad_config_names_the_field(name: str, value: object, why: str) -> None:
    import dataclasses

    bad = dataclasses.replace(TrackerConfig.preset(), **{name: value})
    with pytest.raises(ConfigError, match=rf"{name}=.*valid: "):
        Tracker(config=bad)


def test_tracker_with_an_out_of_range_config_names_field_and_range() -> None:
    import dataclasses

    bad = dataclasses.replace(TrackerConfig.preset(), alpha=1.5)
    with pytest.raises(ConfigError, match=r"alpha=1\.5 \(valid: \(0, 1\]\)"):
        Tracker(config=bad)
    with pytest.raises(TypeError, match="TrackerConfig"):
        Tracker(config={"alpha": 0.5})  # type: ignore[arg-type]


def test_good_config_values_of_numpy_types_are_accepted() -> None:
    t = Tracker(
        alpha=np.float32(0.5),
        cache_capacity=np.int64(4),
        use_merge=np.bool_(False),
        ego_maps=(np.int64(1), 2),
    )
    assert t.config.alpha == np.float32(0.5)
