"""Spec 2.6-2.9: lane distance, matching, weights, merging and the lane cache."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import integrate

import pyroneld
from pyroneld import TrackerConfig, stages

V2 = TrackerConfig.preset("roneldv2")
RONELD = TrackerConfig.preset("roneld")
E_M10 = math.exp(-10)


@pytest.mark.parametrize(
    ("a1", "b1", "a2", "b2", "h"),
    [
        (0.5, 10, 0.5, 14, 351),
        (-1.2, 700, -0.9, 640, 351),
        (0.0, 0, 2.0, -300, 100),
        (1, 1, 1, 1, 50),
    ],
)
def test_lane_distance_closed_form_matches_numerical_integration(a1, b1, a2, b2, h) -> None:
    def sq(y: float) -> float:
        return ((a1 * y + b1) - (a2 * y + b2)) ** 2

    ref = math.sqrt(integrate.quad(sq, 0, h)[0] / h)
    assert stages.lane_distance(a1, b1, a2, b2, h) == pytest.approx(ref, rel=1e-5, abs=1e-4)


def _first_frame_overtaken(cfg: TrackerConfig) -> int:
    """The paper's figure: lane A of constant frame weight 1 from frame 1, lane B of
    constant weight 1.5 from frame 3; the first frame where B's weight reaches A's."""
    wa = stages.weight_next(cfg, "new", 0.0, 1.0)
    wb = None
    for frame in range(2, 20):
        wa = stages.weight_next(cfg, "matched", wa, 1.0)
        if frame == 3:
            wb = stages.weight_next(cfg, "new", 0.0, 1.5)
        elif wb is not None:
            wb = stages.weight_next(cfg, "matched", wb, 1.5)
        if wb is not None and wb >= wa:
            return frame
    raise AssertionError("never overtaken")


def test_ewma_and_linear_weight_sequences() -> None:
    ewma = V2.replace(alpha=0.5)
    seq = [stages.weight_next(ewma, "new", 0.0, 2.0)]
    for _ in range(3):
        seq.append(stages.weight_next(ewma, "matched", seq[-1], 2.0))
    # geometric: W_n = w (1 - (1 - alpha)^n), bounded by w
    np.testing.assert_allclose(seq, [1.0, 1.5, 1.75, 1.875])
    assert stages.weight_next(ewma, "unseen", 1.875, 0.0) == pytest.approx(0.9375)
    linear = RONELD
    seq = [stages.weight_next(linear, "new", 0.0, 2.0)]
    for _ in range(3):
        seq.append(stages.weight_next(linear, "matched", seq[-1], 2.0))
    np.testing.assert_allclose(seq, [2.0, 4.0, 6.0, 8.0])
    assert stages.weight_next(linear, "unseen", 8.0, 0.0) == pytest.approx(8.0 / math.e)


def test_paper_example_new_lane_overtakes_sooner_with_ewma() -> None:
    assert _first_frame_overtaken(V2.replace(alpha=0.5)) == 4
    # linear: 1.5 (f - 2) reaches f at frame 6 (a tie there; strictly ahead from frame 7)
    assert _first_frame_overtaken(RONELD) == 6


def test_zeta_formula() -> None:
    # zeta = w_f s_prev / (w_f s_prev + W_prev s_f)
    assert stages.merge_zeta(2.0, 3.0, 4.0, 1.5) == pytest.approx(2 * 1.5 / (2 * 1.5 + 4 * 3))
    assert stages.merge_zeta(0.0, 0.0, 0.0, 0.0) == 1.0  # degenerate: take the detection


def test_matched_lane_line_is_the_zeta_merge(ego_frame) -> None:
    maps1, _, _ = ego_frame(shift=0.0)
    maps2, _, _ = ego_frame(shift=1.0)  # moved by 1 px: matched within 2 sigma
    t = pyroneld.Tracker()
    t.update(maps1)
    before = {lane.map_index: lane for lane in t.tracks}
    _, raw = stages.threshold(maps2)
    r = t.update(maps2)
    for lane in (r.left, r.right):
        prev = before[lane.map_index]
        det = stages.lane_build(maps2, lane.map_index, raw, V2)
        assert lane.track_id == prev.track_id  # same track
        z = stages.merge_zeta(det.weight, det.sigma, prev.weight, prev.sigma)
        assert 0.0 < z < 1.0
        assert lane.r == pytest.approx(z * det.r + (1 - z) * prev.r, abs=1e-3)
        assert lane.theta == pytest.approx(z * det.theta + (1 - z) * prev.theta, abs=1e-6)
        assert lane.sigma == pytest.approx(z * det.sigma + (1 - z) * prev.sigma, abs=1e-4)
        assert lane.weight == pytest.approx(0.5 * det.weight + 0.5 * prev.weight, rel=1e-5)
        # the track's points are the detection's (quantised to 1/16 px in the cache)
        np.testing.assert_allclose(lane.points, det.points, atol=1 / 32)


def test_without_merge_the_track_takes_the_detected_line(ego_frame) -> None:
    t = pyroneld.Tracker(use_merge=False)
    t.update(ego_frame(shift=0.0)[0])
    maps2 = ego_frame(shift=1.0)[0]
    _, raw = stages.threshold(maps2)
    r = t.update(maps2)
    det = stages.lane_build(maps2, r.left.map_index, raw, t.config)
    assert (r.left.r, r.left.theta) == (pytest.approx(det.r), pytest.approx(det.theta))


def test_sigma_match_versus_fixed_width_match(ego_frame) -> None:
    # W = 320: RONELD matches within W / 200 = 1.6 px; RONELDv2 within 2 sigma (~6 px here)
    maps1 = ego_frame(sigma=3.0)[0]
    maps2 = ego_frame(sigma=3.0, shift=4.0)[0]
    ids = {}
    for preset in ("roneldv2", "roneld"):
        t = pyroneld.Tracker(preset=preset)
        a = t.update(maps1)
        b = t.update(maps2)
        ids[preset] = (a.left.track_id == b.left.track_id, a.right.track_id == b.right.track_id)
    assert ids["roneldv2"] == (True, True)
    assert ids["roneld"] == (False, False)


def test_a_track_takes_at_most_one_detection(maps_of, ridge) -> None:
    # two maps see the same line: the closer detection continues the track, the other
    # starts a new one
    t = pyroneld.Tracker(ego_maps=(None, None))
    t.update(maps_of([ridge(1, a=-0.9, b=250.0)]))
    r = t.update(maps_of([ridge(1, a=-0.9, b=250.5), ridge(2, a=-0.9, b=251.0)]))
    assert r.n_detected == 2
    tracks = t.tracks
    assert len(tracks) == 2
    assert tracks[0].track_id == 1 and tracks[0].map_index == 1  # the closer one (map 1)
    assert tracks[1].track_id == 2 and tracks[1].frames_tracked == 1


def test_unseen_lane_decays_and_is_removed_below_the_floor(ego_frame) -> None:
    maps = ego_frame()[0]
    empty = np.zeros_like(maps)
    t = pyroneld.Tracker()
    r = t.update(maps)
    w0 = r.left.weight
    # EWMA alpha 0.5: weight halves every unseen frame; removed once below e^-10
    frames_kept = math.floor(math.log(w0 / E_M10) / math.log(2.0))
    for k in range(1, frames_kept + 3):
        r = t.update(empty)
        expected = w0 * 0.5**k
        if expected >= E_M10:
            assert r.left is not None and not r.left.seen  # carried, not detected
            assert r.left.weight == pytest.approx(expected, rel=1e-5)
        else:
            assert r.left is None and len(t.tracks) == 0
            assert k == frames_kept + 1
            break
    else:
        raise AssertionError("lane never removed")


def test_eviction_at_capacity_drops_the_lowest_weight(maps_of, ridge) -> None:
    lanes = [ridge(k, a=-0.5, b=60.0 + 60 * k) for k in range(3)]
    t = pyroneld.Tracker(cache_capacity=3)  # maps 1 and 2 get psi = e^2, map 0 does not
    t.update(maps_of(lanes))
    assert [tr.map_index for tr in t.tracks] == [0, 1, 2]
    t.update(maps_of([ridge(3, a=0.5, b=-40.0)]))  # a new lane elsewhere; the others unseen
    assert [tr.map_index for tr in t.tracks] == [1, 2, 3]  # map 0's lane had the lowest weight


def test_eviction_ties_drop_the_oldest(maps_of, ridge) -> None:
    t = pyroneld.Tracker(cache_capacity=2, ego_maps=(None, None))  # psi = 1 for every map
    t.update(maps_of([ridge(0, a=-0.5, b=100.0), ridge(1, a=-0.5, b=200.0)]))
    oldest, newer = t.tracks
    assert oldest.weight == newer.weight  # identical lanes, identical weights
    t.update(maps_of([ridge(2, a=-0.5, b=300.0)]))
    assert [tr.track_id for tr in t.tracks] == [newer.track_id, 3]
