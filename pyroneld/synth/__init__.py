"""pyroneld.synth: a synthetic drive with ground truth, for tests, benchmarks and the LDW demo.

It renders what a CULane-trained lane network would output (K = 4 probability maps, far-left,
ego-left, ego-right, far-right, 976 x 351 by default) for a vehicle driving a clothoid road seen
by one pinhole camera model, with every nuisance on its own knob, and the ground truth of each
frame in image pixels and metres. docs/SYNTH.md describes the model and its calibration against
the real maps of the CULane sample.

Typical use::

    from pyroneld.synth import make_scenario
    sc = make_scenario("drift_left_0.5mps_100kmh", seed=0)
    for fr in sc.frames():           # fr.maps: (4, 351, 976) uint8, fr.truth: FrameTruth
        ...
    sc.crossings                     # when each tyre reaches a line, at what rate
    cam = sc.map_camera              # pixel <-> metre geometry at map resolution
"""

from pyroneld.camera import CameraModel
from pyroneld.synth.culane_writer import SIDECAR_NAME, read_truth_sidecar, write_culane_clip
from pyroneld.synth.nuisances import Nuisances, Occluder, night_response, unfamiliar_response
from pyroneld.synth.render import MapRenderer, ResponseModel
from pyroneld.synth.road import MarkingKind, MarkingStyle, Road, Segment
from pyroneld.synth.scenario import LaneChange, LineCrossing, Scenario
from pyroneld.synth.scenarios import (
    SCENARIOS,
    curve_drift,
    drift,
    lane_change,
    make_scenario,
    scenario_names,
    with_response,
)
from pyroneld.synth.simulator import Simulator, SynthFrame
from pyroneld.synth.truth import FrameTruth
from pyroneld.vehicle import TurnSignal, VehicleParams

__all__ = [
    "SCENARIOS",
    "SIDECAR_NAME",
    "CameraModel",
    "FrameTruth",
    "LaneChange",
    "LineCrossing",
    "MapRenderer",
    "MarkingKind",
    "MarkingStyle",
    "Nuisances",
    "Occluder",
    "ResponseModel",
    "Road",
    "Scenario",
    "Segment",
    "Simulator",
    "SynthFrame",
    "TurnSignal",
    "VehicleParams",
    "curve_drift",
    "drift",
    "lane_change",
    "make_scenario",
    "night_response",
    "read_truth_sidecar",
    "scenario_names",
    "unfamiliar_response",
    "with_response",
    "write_culane_clip",
]
