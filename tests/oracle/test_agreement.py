"""libroneld against the independent float64 reference (roneld_ref), frame by frame.

Every case of agreement.GRID runs the library (pyroneld.Tracker, public API only) and the
reference side by side on the CULane sample and on synthetic drives and asserts:

- the same tracks in the cache every frame (ids, map, point counts, curve flags, seen), the
  same ego lanes, drawn the same way, and the same curve mode;
- the continuous values within three times the largest float32 vs float64 difference
  measured over the whole grid (docs/TESTING.md has the table):
  line x at the top and bottom rows, sigma, confidence and relative weight; lane points
  within the cache's quantisation (1/32 px, half of its 1/16 px step) plus the same margin.
"""

from __future__ import annotations

import agreement
import numpy as np
import pytest
from agreement import GRID, LANE_GRID, Case, LaneCase

from pyroneld import culane

# Largest differences measured over the whole grid (python tests/oracle/agreement.py):
# line 1.3e-3 px, sigma 2.7e-5 px, confidence 1.7e-6, relative weight 6.7e-7. Tolerances
# are about three times these.
TOL = {
    "line_px": 4e-3,
    "sigma_px": 1e-4,
    "conf": 5e-6,
    "weight_rel": 2e-6,
    # cache points are stored in 1/16 px: rounding moves them by up to 1/32 px
    "point_px": 1.0 / 32.0 + 4e-3,
    "top_px": 1.0 / 32.0 + 4e-3,
}


@pytest.fixture(scope="module")
def sample_frames() -> list[np.ndarray]:
    found = culane.default_sample_dir()
    if found is None:
        pytest.skip(
            f"CULane sample not found: set ${culane.SAMPLE_DIR_ENV} or place it at "
            "<repo>/../shared/data/culane-sample"
        )
    return [culane.load_maps(f) for f in culane.read_clip(found)]


_DATA_CACHE: dict[str, list[np.ndarray]] = {}


def _frames(data: str, request: pytest.FixtureRequest) -> list[np.ndarray]:
    if data.startswith("sample"):
        return agreement.load_data(data, request.getfixturevalue("sample_frames"))
    if data not in _DATA_CACHE:
        _DATA_CACHE[data] = agreement.load_data(data, None)
    return _DATA_CACHE[data]


PARAMS = [
    pytest.param(
        case,
        data,
        id=f"{case.name}-{data}".replace(" ", "_"),
        marks=[pytest.mark.sample] if data.startswith("sample") else [],
    )
    # real maps first, then every config's short run, then the synthetic drives (rendered
    # once per session): a changed behaviour fails early under `pytest -x`
    for data_kind in ("sample", "sample30", "synth")
    for case in GRID
    for data in case.data
    if (data if data.startswith("sample") else "synth") == data_kind
]


@pytest.mark.parametrize(("case", "data"), PARAMS)
def test_library_agrees_with_the_reference(case: Case, data: str, request) -> None:
    frames = _frames(data, request)
    out = agreement.run(frames, case.config())
    assert not out.mismatches, "\n".join(out.mismatches)
    assert out.frames == len(frames)
    assert out.lanes > 0
    for name, tol in TOL.items():
        assert out.worst[name] <= tol, f"{name}: {out.worst[name]:.3g} > {tol:.3g}"


# The lanes-in entry (docs/ALGORITHM.md 5) and every reported lane (6), over LANE_GRID.
# Largest differences measured (python tests/oracle/agreement.py lanes): line 2.5e-3 px,
# sigma 2.4e-5 px, confidence 5.3e-6, relative weight 7.2e-7; no map is sampled, so the
# differences are those of the float32 fits and sums. Tolerances about three times these.
TOL_LANES = {
    "line_px": 8e-3,
    "sigma_px": 1e-4,
    "conf": 2e-5,
    "weight_rel": 2.5e-6,
    "point_px": 1.0 / 32.0 + 8e-3,
    "top_px": 1.0 / 32.0 + 8e-3,
}

_LANE_DATA: dict[str, tuple] = {}


def _lane_frames(data: str, request: pytest.FixtureRequest) -> tuple:
    if data not in _LANE_DATA:
        sample = request.getfixturevalue("sample_dir") if data.startswith("sample") else None
        _LANE_DATA[data] = agreement.load_lane_data(data, sample)
    return _LANE_DATA[data]


LANE_PARAMS = [
    pytest.param(
        case,
        data,
        id=f"{case.name}-{data}".replace(" ", "_"),
        marks=[pytest.mark.sample] if data.startswith("sample") else [],
    )
    for case in LANE_GRID
    for data in case.data
]


@pytest.mark.parametrize(("case", "data"), LANE_PARAMS)
def test_lanes_in_agrees_with_the_reference(case: LaneCase, data: str, request) -> None:
    frames, width, height = _lane_frames(data, request)
    out = agreement.run_lanes(frames, case.config(), width=width, height=height, hints=case.hints)
    # A structural mismatch right after an outlier cut or curve test decided by less than
    # the float32 error (~1e-3 px) is a near-tie, not a disagreement of the method: the
    # message says how close the closest one was (the data sets are chosen without one).
    assert not out.mismatches, "\n".join(
        [
            *out.mismatches,
            f"closest outlier cut {out.cut_margin:.2e} px, r^2 {out.curve_margin:.2e}",
        ]
    )
    assert out.frames == len(frames)
    assert out.lanes > 0 and out.reported > 0
    for name, tol in TOL_LANES.items():
        assert out.worst[name] <= tol, f"{name}: {out.worst[name]:.3g} > {tol:.3g}"


def test_lanes_in_grid_covers_the_entry() -> None:
    """Both presets; no, all and only the ego slot hints; with and without per-point
    confidences and sigmas; subsampled lanes (more than 20 points); the horizon of 6."""
    assert {c.preset for c in LANE_GRID} == {"roneldv2", "roneld", "robust"}
    assert {c.hints for c in LANE_GRID} == set(agreement.HINTS)
    datas = {d for c in LANE_GRID for d in c.data}
    assert any(d.startswith("sample") for d in datas)
    assert any(d.endswith(agreement.WITH_POINT_VALUES) for d in datas)
    assert any(agreement.LANE_DRIVES[d.removesuffix("+cs")][4] < 10 for d in datas if "det" in d)
    knobs = {(k, v) for case in LANE_GRID for k, v in case.knobs}
    assert ("use_variance", False) in knobs
    assert any(k == "lane_ratio" for k, _ in knobs)


def test_the_grid_covers_the_issue_list() -> None:
    """alpha 0.25/0.5/0.75/1, k 0..3, merge, variance and sub-pixel on and off, both presets,
    curves and straights, capacity limits: every one is in the grid."""
    knobs = {(k, v) for case in GRID for k, v in case.knobs}
    for alpha in (0.25, 0.75, 1.0):
        assert ("alpha", alpha) in knobs
    for k in (0.0, 1.0, 3.0):
        assert ("match_sigma", k) in knobs
    for name in ("use_merge", "use_variance", "use_subpixel"):
        assert (name, False) in knobs
    assert any(k == "cache_capacity" for k, _ in knobs)
    assert {c.preset for c in GRID} == {"roneldv2", "roneld", "robust"}
    for name in ("use_own_top", "use_bias_correction"):
        assert (name, True) in knobs
    assert {v for k, v in knobs if k == "coast_limit"} >= {1, 3}
    assert {v for k, v in knobs if k == "merge_gate"} >= {0.25, 1.0}
    assert {v for k, v in knobs if k == "absent_points"} >= {4}
    datas = {d for c in GRID for d in c.data}
    assert {"straight", "curve", "sample"} <= datas


def test_the_reference_is_not_the_library() -> None:
    """The oracle must stay independent: it imports nothing but the standard library and numpy."""
    import ast
    import inspect

    import roneld_ref

    tree = ast.parse(inspect.getsource(roneld_ref))
    imported = {
        a.name.split(".")[0] for n in ast.walk(tree) if isinstance(n, ast.Import) for a in n.names
    }
    imported |= {
        n.module.split(".")[0] for n in ast.walk(tree) if isinstance(n, ast.ImportFrom) and n.module
    }
    assert imported <= {"__future__", "math", "dataclasses", "typing", "numpy"}, imported
