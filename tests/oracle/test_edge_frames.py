"""Hand-made frames that sit on a decision of the method, checked against the reference.

The agreement grid runs real and synthetic maps, where some rules never bite; these frames
are built so that one rule decides the result, and each test first checks (with the
reference alone) that the rule really changes the answer on its frame, so that agreement is
a statement about that rule.
"""

from __future__ import annotations

import agreement
import numpy as np
import pytest
import roneld_ref
from test_agreement import TOL, TOL_LANES

import pyroneld

H, W, STEP = 200, 320, 11


def _sigma_floor_frame() -> np.ndarray:
    """Single dots (sigma ~0.39 px) and two-pixel dots (sigma ~0.89 px) on one lane: the
    median sigma is below the 0.5 px floor, so the floor sets the singles' weights."""
    maps = np.zeros((4, H, W), np.uint8)
    for k in range(7):
        y = STEP * k
        if k % 2 == 0:
            maps[0, y, 100] = 255
        else:
            maps[0, y, 103:105] = 255
    return maps


def test_sigma_floor_of_the_refit() -> None:
    maps = _sigma_floor_frame()
    cfg = pyroneld.TrackerConfig.preset("roneldv2").replace(ego_maps=(None, None))
    (det,) = roneld_ref.Reference(cfg).update(maps).detections
    sig = det.point_sigma
    med = roneld_ref.median(list(sig))
    assert med < roneld_ref.SIGMA_FLOOR < sig.max()
    # sensitivity: a floor of 1 px would give another line
    s = np.maximum(np.maximum(sig, med), 1.0)
    x, y = det.points[:, 0], det.points[:, 1]
    a1, b1 = roneld_ref.fit(x, y, det.point_confidence / (s * s))
    assert max(abs(a1 * yy + b1 - det.x_at(yy)) for yy in (0.0, H - 1.0)) > 50 * TOL["line_px"]
    out = agreement.run([maps, maps], cfg)
    assert not out.mismatches, out.mismatches
    assert out.worst["line_px"] <= TOL["line_px"]
    assert out.worst["sigma_px"] <= TOL["sigma_px"]


# ----------------------------------------------------------------------------- lanes in / out
LW, LH = 1640, 590
ROWS10 = np.linspace(300.0, 589.0, 10)  # ten rows, top to bottom


def _line(x_bottom: float, slope: float, bend: bool = False) -> np.ndarray:
    """Ten points of x = x_bottom + slope (y - (H - 1)); with ``bend`` the top three are
    pushed left (40, 20, 8 px), which makes a curve (r^2 of all below r^2 of the rest)."""
    x = x_bottom + slope * (ROWS10 - (LH - 1))
    if bend:
        x[:3] -= (40.0, 20.0, 8.0)
    return np.c_[x, ROWS10]


def test_reported_lane_weight_ties_go_to_the_older_track() -> None:
    """Two far-left lanes 20 px apart (one marking: within W/20 = 82 px) with the same points
    count and confidence weigh exactly the same; the heaviest-first pick takes the older
    track (inserted first), and the other is its duplicate."""
    a, b = _line(150.0, -1.6), _line(170.0, -1.6)
    frame = ([a, b, _line(600.0, -0.9), _line(1040.0, 0.9)], [None] * 4, [None] * 4, [None] * 4)
    cfg = pyroneld.TrackerConfig.preset("roneldv2")
    exp = roneld_ref.Reference(cfg).update_lanes(frame[0], LW, LH)
    da, db = exp.detections[0], exp.detections[1]
    assert da.weight == db.weight  # the tie is exact: same points, confidence 1, no psi
    assert roneld_ref.lane_distance(da.a, da.b, db.a, db.b, LH) < roneld_ref.REPORT_DUP_RATIO * LW
    res = pyroneld.Tracker(config=cfg).update_lanes(frame[0], width=LW, height=LH)
    far = [lane for lane in res.lanes if lane.slot == -2]
    assert len(far) == 1 and far[0].track_id == 1  # lane a, the first inserted
    out = agreement.run_lanes([frame], cfg, width=LW, height=LH, hints="none")
    assert not out.mismatches, out.mismatches


def test_far_lane_with_ten_points_is_drawn_as_a_curve_in_curve_mode() -> None:
    """Four curve lanes of exactly ten points: after eight frames of two curve ego lanes the
    history reaches 16 >= 15 and curve mode is on; a lane with more than 9 points is then
    drawn as a curve, the reported far lanes as well as the ego lanes (ALGORITHM.md 6)."""
    lanes = [_line(xb, s, bend=True) for xb, s in ((150, -1.6), (600, -0.9), (1040, 0.9))]
    lanes.append(_line(1490.0, 1.6, bend=True))
    frames = [(lanes, [None] * 4, [None] * 4, [None] * 4)] * 9
    cfg = pyroneld.TrackerConfig.preset("roneldv2")
    tracker = pyroneld.Tracker(config=cfg)
    for lanes_, *_ in frames:
        res = tracker.update_lanes(lanes_, width=LW, height=LH)
    assert res.curve_mode
    far = [lane for lane in res.lanes if abs(lane.slot) == 2]
    assert len(far) == 2
    assert all(lane.n_points == 10 and lane.is_curve and lane.drawn_as_curve for lane in far)
    out = agreement.run_lanes(frames, cfg, width=LW, height=LH, hints="none")
    assert not out.mismatches, out.mismatches
    assert out.worst["line_px"] <= TOL_LANES["line_px"]


def test_report_share_is_of_the_heavier_ego_lane_even_when_one_is_missing() -> None:
    """Only an ego-left lane (7 points kept of 10); on the right the heaviest track (15 of 20
    points, psi as the lane nearest the centre line) leans the wrong way to be ego-right. A
    far-left lane of 7 points at confidence 0.2 weighs between the share of the ego-left lane
    and the share of that heaviest track: it is reported, because the share is of the heavier
    ego lane, and the heaviest track stands in only when there is no ego lane at all."""
    rows20 = np.linspace(300.0, 589.0, 20)
    wrong_way = np.c_[1040.0 - 0.9 * (rows20 - (LH - 1)), rows20]  # leans right going up
    lanes = [_line(150.0, -1.6), _line(600.0, -0.9), wrong_way]
    confs = [np.full(10, 0.2), None, None]
    frame = (lanes, [None] * 3, confs, [None] * 3)
    cfg = pyroneld.TrackerConfig.preset("roneldv2")
    exp = roneld_ref.Reference(cfg).update_lanes(lanes, LW, LH, None, confs, None)
    assert exp.left is not None and exp.right is None
    far, heaviest = exp.tracks[0], max(exp.tracks, key=lambda t: t.weight)
    share = roneld_ref.REPORT_WEIGHT_SHARE
    assert share * exp.left.weight <= far.weight < share * heaviest.weight
    assert share == pytest.approx(pyroneld._core.REPORT_WEIGHT_SHARE)  # the library's own
    res = pyroneld.Tracker(config=cfg).update_lanes(lanes, width=LW, height=LH, confidences=confs)
    assert [lane.slot for lane in res.lanes] == [-2, -1, 1]
    assert res.lanes[0].track_id == far.track_id
    out = agreement.run_lanes([frame], cfg, width=LW, height=LH, hints="none")
    assert not out.mismatches, out.mismatches
