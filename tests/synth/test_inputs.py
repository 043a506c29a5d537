"""Bad parameters get a clear error naming the problem; the response can be swapped."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pytest

from pyroneld.synth import make_scenario, unfamiliar_response, with_response
from pyroneld.synth.nuisances import MarkingMiss, Nuisances
from pyroneld.synth.render import ResponseModel
from pyroneld.synth.road import MarkingStyle, Road, Segment, straight
from pyroneld.synth.scenarios import drift, lane_change
from pyroneld.vehicle import VehicleParams


@pytest.mark.parametrize(
    ("build", "message"),
    [
        (lambda: Nuisances(worn_prob=1.5), "worn_prob must be a probability"),
        (lambda: Nuisances(pixel_noise=-0.1), "pixel_noise must be >= 0"),
        (lambda: Nuisances(noise_cell_px=0), "noise_cell_px must be >= 1"),
        (lambda: MarkingStyle(width=0.5), "marking width must be within 0.1-0.3 m"),
        (lambda: Road(straight(100.0), n_lanes=5), "n_lanes must be 2 to 4"),
        (lambda: Road(()), "at least one segment"),
        (lambda: Segment(-1.0), "segment length must be positive"),
        (lambda: VehicleParams(track_width=5.0), "track_width must be within"),
        (lambda: ResponseModel(box=4), "box filter size must be odd"),
        (lambda: ResponseModel(peak=1.5), "response peak must be in"),
        (lambda: drift("up", 0.5, 100.0), "side must be 'left' or 'right'"),
        (lambda: drift("left", 0.0, 100.0), "drift rate must be positive"),
        (lambda: MarkingMiss(1, 2.0, 2.0), "marking miss must end after it starts"),
        (lambda: MarkingMiss(-1, 1.0, 2.0), "missed marking index must be >= 0"),
        (lambda: lane_change("left", lateral_speed=3.0), r"lateral_speed must be in \(0, 2.4\]"),
        (lambda: lane_change("left", lateral_speed=0.0), "lateral_speed must be in"),
        (lambda: lane_change("left", after_s=0.0), "after_s must be positive"),
    ],
)
def test_bad_parameters_are_named(build: Callable[[], object], message: str) -> None:
    with pytest.raises(ValueError, match=message):
        build()


def test_a_drive_seen_by_the_unfamiliar_network_keeps_its_truth() -> None:
    sc = make_scenario("lane_keeping")
    weak = with_response(sc, unfamiliar_response())
    i = 50
    assert weak.truth(i).dlc_left == sc.truth(i).dlc_left
    strong_peak = sc.maps(i)[1:3].max()
    weak_peak = weak.maps(i)[1:3].max()
    # unfamiliar_response: peak x 0.55, times exp(-distance / 35 m) for the far-field decay; the
    # highest point of a map lies within 10 m of the vehicle, so between the two factors.
    assert 0.55 * np.exp(-10.0 / 35.0) * strong_peak <= weak_peak <= 0.55 * strong_peak + 1
    assert np.count_nonzero(weak.maps(i)[1] > 0) > np.count_nonzero(sc.maps(i)[1] > 0)
