"""The robust preset's fixes (docs/ALGORITHM.md section 7), each alone on RONELDv2 and in
the preset: what each changes, on hand-made maps whose answer is known, and that the
papers' presets keep every fix off."""

from __future__ import annotations

import pytest

import pyroneld
from pyroneld import TrackerConfig

H, W = 120, 320  # centre line at x = 160; blocks of 6 rows (H / 20), a point every 7 rows
LEFT_A, LEFT_B = -0.8, 150.0  # ego-left: x = 55 at the bottom row, leaning right going up
RIGHT_A, RIGHT_B = 0.8, 170.0  # ego-right: x = 265 at the bottom row


def _key(lane: pyroneld.Lane | None) -> tuple | None:
    """Everything a caller sees of a lane, comparable with ==."""
    if lane is None:
        return None
    return (
        lane.track_id,
        lane.a,
        lane.b,
        lane.top_y,
        lane.bottom_y,
        lane.seen,
        lane.weight,
        lane.points.tobytes(),
    )


def _keys(results) -> list:
    return [(_key(r.left), _key(r.right), tuple(_key(x) for x in r.lanes)) for r in results]


def _frame(
    maps_of,
    ridge,
    *,
    left: bool = True,
    left_b: float = LEFT_B,
    left_peak=0.98,
    left_top: int = 0,
    right_top: int = 0,
):
    ridges = [ridge(2, a=RIGHT_A, b=RIGHT_B, top=right_top)]
    if left:
        ridges.append(ridge(1, a=LEFT_A, b=left_b, peak=left_peak, top=left_top))
    return maps_of(ridges, h=H, w=W)


@pytest.mark.parametrize("preset", ["roneld", "roneldv2"])
def test_the_papers_presets_keep_every_fix_off(preset: str) -> None:
    cfg = TrackerConfig.preset(preset)
    assert (cfg.use_own_top, cfg.use_bias_correction, cfg.coast_limit) == (False, False, 0)
    assert cfg.merge_gate == 0.0 and cfg.absent_points == 0


def test_the_robust_preset_is_roneldv2_with_the_kept_fixes() -> None:
    """The fixes that passed the selection rule (docs/EVALUATION.md): the merge gate of 1.5
    sigmas, the coasting limit of 10 frames and the lane-absent decision at 1 point; own top
    and bias correction are off (each cost on a scenario family)."""
    robust = TrackerConfig.preset("robust")
    v2 = TrackerConfig.preset("roneldv2")
    assert (robust.use_own_top, robust.use_bias_correction, robust.coast_limit) == (
        False,
        False,
        10,
    )
    assert robust.merge_gate == 1.5
    assert robust.absent_points == 1
    assert robust.replace(coast_limit=0, merge_gate=0.0, absent_points=0) == v2
    assert pyroneld.Tracker(preset="robust").config == robust


def test_own_top_draws_each_lane_to_its_own_top(maps_of, ridge) -> None:
    """Spec 2.12 draws both straight ego lanes up to the higher of their tops; with
    use_own_top the right lane, whose marking starts 30 rows lower, stops at its own top."""
    maps = _frame(maps_of, ridge, left_top=40, right_top=70)
    shared = pyroneld.Tracker(preset="roneldv2").update(maps)
    own = pyroneld.Tracker(preset="roneldv2", use_own_top=True).update(maps)
    left_top = float(own.left.points[0, 1])
    right_top = float(own.right.points[0, 1])
    assert 40.0 <= left_top < 47.0 and 70.0 <= right_top < 77.0
    assert shared.left.top_y == shared.right.top_y == left_top
    assert own.left.top_y == left_top and own.right.top_y == right_top
    assert own.right.polyline()[-1, 1] == pytest.approx(right_top)
    # everything else is the same lane
    assert own.right.a == shared.right.a and own.right.b == shared.right.b
    assert own.left.top_y == shared.left.top_y


def _stale_against_fresh(maps_of, ridge, **knobs) -> tuple[pyroneld.Result, list]:
    """Ten frames of the ego pair, then the ego-left marking 40 px to the right (no match:
    a new track) and a little weaker (peak 0.9 against 0.98). Returns the last result and
    the tracks after it."""
    tracker = pyroneld.Tracker(preset="roneldv2", **knobs)
    for _ in range(10):
        tracker.update(_frame(maps_of, ridge))
    result = tracker.update(_frame(maps_of, ridge, left_b=LEFT_B + 40.0, left_peak=0.9))
    return result, [_key(t) for t in tracker.tracks]


def test_bias_correction_lets_a_fresh_detection_beat_a_stale_track(maps_of, ridge) -> None:
    """The EWMA starts a track at alpha * w: the fresh lane (0.5 x 0.92 w) loses to the old
    track unseen for one frame (0.5 x w) in RONELDv2; divided by 1 - (1 - alpha)^n (n = 1
    for the new track, 10 for the old) they are 0.92 w against 0.50 w."""
    paper, paper_tracks = _stale_against_fresh(maps_of, ridge)
    assert not paper.left.seen and paper.left.b == pytest.approx(LEFT_B, abs=1.0)
    fixed, fixed_tracks = _stale_against_fresh(maps_of, ridge, use_bias_correction=True)
    assert fixed.left.seen and fixed.left.b == pytest.approx(LEFT_B + 40.0, abs=1.0)
    assert fixed.left.frames_tracked == 1
    # the old track is heavier by its stored weight (the paper's choice) ...
    assert paper.left.weight > fixed.left.weight > 0.5 * paper.left.weight
    # ... and the stored weights are the paper's: only the selection divides them
    assert fixed_tracks == paper_tracks


def test_bias_correction_is_a_no_op_for_linear_weights(maps_of, ridge) -> None:
    cfg = TrackerConfig.preset("roneld")
    a = _results(maps_of, ridge, cfg)
    b = _results(maps_of, ridge, cfg.replace(use_bias_correction=True))
    assert _keys(a) == _keys(b)


def _results(maps_of, ridge, cfg: TrackerConfig) -> list[pyroneld.Result]:
    tracker = pyroneld.Tracker(config=cfg)
    frames = [_frame(maps_of, ridge)] * 5 + [_frame(maps_of, ridge, left=False)] * 3
    frames.append(_frame(maps_of, ridge, left_b=LEFT_B + 40.0, left_peak=0.9))
    return [tracker.update(m) for m in frames]


@pytest.mark.parametrize("limit", [1, 2, 3])
def test_coast_limit_stops_drawing_an_unseen_track(maps_of, ridge, limit: int) -> None:
    """Five frames of the pair, then the ego-left marking gone: the paper keeps drawing the
    old track (it decays but stays the only candidate); with coast_limit N it is drawn while
    unseen for fewer than N frames."""
    frames = [_frame(maps_of, ridge)] * 5 + [_frame(maps_of, ridge, left=False)] * 4
    paper = pyroneld.Tracker(preset="roneldv2")
    coasting = pyroneld.Tracker(preset="roneldv2", coast_limit=limit)
    for i, maps in enumerate(frames):
        p, c = paper.update(maps), coasting.update(maps)
        unseen = max(0, i - 4)
        assert p.left is not None and p.left.seen == (unseen == 0)
        assert (c.left is not None) == (unseen < limit)
        assert _key(c.right) == _key(p.right)
    # the cache is the paper's: only the selection differs
    assert [_key(t) for t in coasting.tracks] == [_key(t) for t in paper.tracks]


def test_coast_limit_zero_is_the_paper(maps_of, ridge) -> None:
    frames = [_frame(maps_of, ridge)] * 3 + [_frame(maps_of, ridge, left=False)] * 3
    a = pyroneld.Tracker(preset="roneldv2")
    b = pyroneld.Tracker(preset="roneldv2", coast_limit=0)
    assert _keys([a.update(m) for m in frames]) == _keys([b.update(m) for m in frames])


@pytest.mark.parametrize("value", [-1, 256, 2.5, True])
def test_coast_limit_out_of_range_is_a_config_error(value) -> None:
    with pytest.raises(pyroneld.ConfigError, match="coast_limit"):
        pyroneld.Tracker(coast_limit=value)


def _moved(maps_of, ridge, shift: float, **knobs) -> pyroneld.Result:
    """Five frames of the pair, then the ego-left marking shifted by ``shift`` px."""
    tracker = pyroneld.Tracker(preset="roneldv2", **knobs)
    for _ in range(5):
        first = tracker.update(_frame(maps_of, ridge))
    moved = tracker.update(_frame(maps_of, ridge, left_b=LEFT_B + shift))
    assert moved.left.track_id == first.left.track_id  # matched: within 2 sigma (6 px)
    return moved


def test_merge_gate_keeps_the_detection_when_the_lane_moved(maps_of, ridge) -> None:
    """Sigma 3 px: a 4.5 px move is matched (k = 2) but beyond a gate of 1 sigma, so the
    track takes the detection's line; the paper merges it with the old line."""
    paper = _moved(maps_of, ridge, 4.5)
    gated = _moved(maps_of, ridge, 4.5, merge_gate=1.0)
    alone = pyroneld.Tracker(preset="roneldv2").update(_frame(maps_of, ridge, left_b=LEFT_B + 4.5))
    assert gated.left.b == pytest.approx(alone.left.b, abs=1e-4)
    assert gated.left.a == pytest.approx(alone.left.a, abs=1e-6)
    assert LEFT_B < paper.left.b < alone.left.b - 0.5  # pulled back towards the old line
    # within the gate (2 sigma here) the merge is the paper's
    wide = _moved(maps_of, ridge, 4.5, merge_gate=2.0)
    assert _key(wide.left) == _key(paper.left)


@pytest.mark.parametrize("value", [-0.25, 100.5, float("nan")])
def test_merge_gate_out_of_range_is_a_config_error(value: float) -> None:
    with pytest.raises(pyroneld.ConfigError, match="merge_gate"):
        pyroneld.Tracker(merge_gate=value)


# ---------------------------------------------------------------- 7.6 lane-absent decision
def _absent_run(maps_of, ridge, frames, **knobs) -> tuple[list[pyroneld.Result], list]:
    tracker = pyroneld.Tracker(preset="roneldv2", **knobs)
    results = [tracker.update(m) for m in frames]
    return results, [_key(t) for t in tracker.tracks]


def test_absent_points_hides_a_coasting_lane_over_an_empty_map(maps_of, ridge) -> None:
    """Five frames of the pair, three with the ego-left map empty, then the pair again: the
    paper draws the coasting left lane; with absent_points=1 it is not drawn (nor listed in
    lanes) while its map is empty, and comes back as the same track. Only the drawing
    differs: the cache is the paper's, and the right lane is the same lane."""
    frames = [_frame(maps_of, ridge)] * 5 + [_frame(maps_of, ridge, left=False)] * 3
    frames += [_frame(maps_of, ridge)]
    paper, paper_tracks = _absent_run(maps_of, ridge, frames)
    absent, absent_tracks = _absent_run(maps_of, ridge, frames, absent_points=1)
    assert absent_tracks == paper_tracks
    for i, (p, a) in enumerate(zip(paper, absent, strict=True)):
        empty = 5 <= i < 8
        assert p.n_points[1] == 0 if empty else p.n_points[1] > 3
        assert p.left is not None and p.left.seen == (not empty)
        assert (a.left is None) == empty
        assert [x.slot for x in a.lanes] == ([1] if empty else [-1, 1])
        assert (a.right.track_id, a.right.a, a.right.b) == (p.right.track_id, p.right.a, p.right.b)
    assert absent[-1].left.track_id == paper[-1].left.track_id == absent[4].left.track_id
    # the shared top of spec 2.12 is taken over the drawn lanes only
    assert absent[5].right.top_y == pytest.approx(float(absent[5].right.points[0, 1]))


@pytest.mark.parametrize(("limit", "drawn"), [(1, True), (8, False)])
def test_absent_points_counts_the_points_the_map_shows(maps_of, ridge, limit, drawn) -> None:
    """A left map showing only the bottom 12 rows of its marking: too few points for a lane
    (the track coasts) but more than none, so N = 1 draws the lane and N = 8 does not."""
    stub = _frame(maps_of, ridge, left_top=H - 12)
    frames = [_frame(maps_of, ridge)] * 5 + [stub]
    results, _ = _absent_run(maps_of, ridge, frames, absent_points=limit)
    last = results[-1]
    assert 1 <= last.n_points[1] < 8
    assert last.n_detected == 1  # the stub is no lane: the left track coasts
    assert (last.left is not None) == drawn


def test_absent_points_leaves_a_seen_lane_alone(maps_of, ridge) -> None:
    frames = [_frame(maps_of, ridge)] * 4
    a, _ = _absent_run(maps_of, ridge, frames)
    b, _ = _absent_run(maps_of, ridge, frames, absent_points=255)
    assert _keys(a) == _keys(b)


def _lane(a: float, b: float) -> list[tuple[float, float]]:
    return [(a * y + b, float(y)) for y in range(20, H, 8)]


def test_absent_points_in_lanes_in_reads_the_side_s_ego_lane() -> None:
    """Lanes in: a side shows the points of its ego lane. With the ego-left lane gone and
    slot hints, nothing is on the left, so the coasting left lane is not drawn; without
    hints a far-left lane nearest the centre on that side is what the side shows."""
    import numpy as np

    ego_l, ego_r = np.array(_lane(LEFT_A, LEFT_B)), np.array(_lane(RIGHT_A, RIGHT_B))
    far_l = np.array(_lane(LEFT_A, LEFT_B - 30.0))
    for hints, gone, expect_drawn in (
        ([1, 2], ([ego_r], [2]), False),
        (None, ([far_l, ego_r], None), True),
    ):
        tracker = pyroneld.Tracker(preset="roneldv2", absent_points=1)
        for _ in range(5):
            first = tracker.update_lanes([ego_l, ego_r], width=W, height=H, slots=hints)
        lanes, slots = gone
        res = tracker.update_lanes(lanes, width=W, height=H, slots=slots)
        if expect_drawn:
            assert res.left is not None
        else:
            assert res.left is None
            paper = pyroneld.Tracker(preset="roneldv2")
            for _ in range(5):
                paper.update_lanes([ego_l, ego_r], width=W, height=H, slots=hints)
            coasting = paper.update_lanes(lanes, width=W, height=H, slots=slots).left
            assert coasting is not None and not coasting.seen
            assert coasting.track_id == first.left.track_id


@pytest.mark.parametrize("value", [-1, 256, 2.5, True])
def test_absent_points_out_of_range_is_a_config_error(value) -> None:
    with pytest.raises(pyroneld.ConfigError, match="absent_points"):
        pyroneld.Tracker(absent_points=value)
