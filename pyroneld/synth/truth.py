"""Ground truth of one synthetic frame: lanes in the image and the vehicle's place in its lane.

Sign conventions: lateral quantities are positive to the left; distances to line (DLC) are
positive while the outer edge of the front tyre is inside the lane; rates of departure are
positive while the vehicle moves towards that side's marking (m/s, normal to the marking).

Identities (checked by tests/synth): ``dlc_left + dlc_right + track_width * cos(heading) ==
lane_width_inner`` and ``dlc_left - dlc_right == -2 * lateral_offset`` for equally wide
markings; ``departure_rate_left == -d(dlc_left)/dt`` up to the tyre's turn about the axle centre
(``track_width / 2 * sin(heading) * d(heading)/dt``, a few mm/s at most).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from pyroneld.synth.road import Road
from pyroneld.synth.scene import ProjectedMarking
from pyroneld.synth.vehicle import VehicleState
from pyroneld.vehicle import TurnSignal, VehicleParams

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class FrameTruth:
    """Everything known about one frame.

    Image quantities are in camera pixels (x, y), ordered bottom to top; ``lanes`` holds every
    road marking left to right, ``ego_left``/``ego_right`` the current lane's. ``map_markings``
    tells which road marking each of the four maps shows (None: no such marking).
    """

    index: int
    t: float
    lanes: tuple[FloatArray, ...]
    ego_left: FloatArray
    ego_right: FloatArray
    map_markings: tuple[int | None, int | None, int | None, int | None]
    lane_index: int
    n_lanes: int
    lateral_offset: float
    lane_width: float
    lane_width_inner: float
    dlc_left: float
    dlc_right: float
    departure_rate_left: float
    departure_rate_right: float
    lateral_velocity: float
    heading: float
    speed: float
    curvature: float
    turn_signal: TurnSignal
    track_width: float

    @property
    def ego_lanes(self) -> tuple[FloatArray, FloatArray]:
        """(ego-left, ego-right) polylines, camera pixels."""
        return self.ego_left, self.ego_right

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready values (lists of [x, y] pairs for the polylines)."""
        return {
            "index": self.index,
            "t": self.t,
            "lanes": [np.round(p, 3).tolist() for p in self.lanes],
            "ego_left": np.round(self.ego_left, 3).tolist(),
            "ego_right": np.round(self.ego_right, 3).tolist(),
            "map_markings": list(self.map_markings),
            "lane_index": self.lane_index,
            "n_lanes": self.n_lanes,
            "lateral_offset": self.lateral_offset,
            "lane_width": self.lane_width,
            "lane_width_inner": self.lane_width_inner,
            "dlc_left": self.dlc_left,
            "dlc_right": self.dlc_right,
            "departure_rate_left": self.departure_rate_left,
            "departure_rate_right": self.departure_rate_right,
            "lateral_velocity": self.lateral_velocity,
            "heading": self.heading,
            "speed": self.speed,
            "curvature": self.curvature,
            "turn_signal": self.turn_signal.value,
            "track_width": self.track_width,
        }

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> FrameTruth:
        """Inverse of :meth:`to_dict`."""

        def arr(v: Any) -> FloatArray:
            return np.asarray(v, dtype=np.float64).reshape(-1, 2)

        mm = tuple(data["map_markings"])
        return cls(
            index=int(data["index"]),
            t=float(data["t"]),
            lanes=tuple(arr(p) for p in data["lanes"]),
            ego_left=arr(data["ego_left"]),
            ego_right=arr(data["ego_right"]),
            map_markings=(mm[0], mm[1], mm[2], mm[3]),
            lane_index=int(data["lane_index"]),
            n_lanes=int(data["n_lanes"]),
            lateral_offset=float(data["lateral_offset"]),
            lane_width=float(data["lane_width"]),
            lane_width_inner=float(data["lane_width_inner"]),
            dlc_left=float(data["dlc_left"]),
            dlc_right=float(data["dlc_right"]),
            departure_rate_left=float(data["departure_rate_left"]),
            departure_rate_right=float(data["departure_rate_right"]),
            lateral_velocity=float(data["lateral_velocity"]),
            heading=float(data["heading"]),
            speed=float(data["speed"]),
            curvature=float(data["curvature"]),
            turn_signal=TurnSignal(data["turn_signal"]),
            track_width=float(data["track_width"]),
        )


@dataclass(frozen=True)
class LanePosition:
    """Where the vehicle is in its lane (m, m/s); see the module docstring for the signs."""

    lane_index: int
    lateral_offset: float
    lane_width: float
    lane_width_inner: float
    dlc_left: float
    dlc_right: float
    departure_rate_left: float
    departure_rate_right: float


def lane_position(road: Road, state: VehicleState, params: VehicleParams) -> LanePosition:
    """The vehicle's lane, offset and distances to the lane's markings.

    The outer edge of each front tyre lies ``track_width / 2`` from the axle centre along the
    axle, i.e. ``track_width / 2 * cos(heading)`` across the lane.
    """
    lane = road.lane_of(state.d)
    offsets = road.marking_offsets()
    left_style, right_style = road.styles[lane], road.styles[lane + 1]
    inner_left = offsets[lane] - left_style.width / 2.0
    inner_right = offsets[lane + 1] + right_style.width / 2.0
    half_track = params.track_width / 2.0 * np.cos(state.heading)
    return LanePosition(
        lane_index=lane,
        lateral_offset=float(state.d - road.lane_centre(lane)),
        lane_width=float(offsets[lane] - offsets[lane + 1]),
        lane_width_inner=float(inner_left - inner_right),
        dlc_left=float(inner_left - (state.d + half_track)),
        dlc_right=float((state.d - half_track) - inner_right),
        departure_rate_left=float(state.lateral_velocity),
        departure_rate_right=float(-state.lateral_velocity),
    )


def frame_truth(
    index: int,
    road: Road,
    state: VehicleState,
    params: VehicleParams,
    projected: Sequence[ProjectedMarking],
    annotate_to_m: float,
    image_height: int,
    map_markings: tuple[int | None, int | None, int | None, int | None],
) -> FrameTruth:
    """Assemble the truth of a frame from the vehicle state and the projected road markings.

    ``projected`` holds the road's markings, left to right, projected with the camera at its own
    resolution; lanes are annotated from the bottom edge up to ``annotate_to_m`` metres ahead.
    """
    if len(projected) != road.n_markings:
        raise ValueError(
            f"expected {road.n_markings} projected road markings, got {len(projected)}"
        )
    pos = lane_position(road, state, params)
    lanes = tuple(pm.polyline(annotate_to_m, bottom=float(image_height)) for pm in projected)
    # Curvature of the lane centre line: the offset curve of the road centre line.
    kappa = state.curvature / (1.0 - state.curvature * road.lane_centre(pos.lane_index))
    return FrameTruth(
        index=index,
        t=state.t,
        lanes=lanes,
        ego_left=lanes[pos.lane_index],
        ego_right=lanes[pos.lane_index + 1],
        map_markings=map_markings,
        n_lanes=road.n_lanes,
        # lane_index, lateral_offset, lane widths, DLCs and rates of departure: as computed.
        **asdict(pos),
        lateral_velocity=state.lateral_velocity,
        heading=state.heading,
        speed=state.speed,
        curvature=float(kappa),
        turn_signal=state.turn_signal,
        track_width=params.track_width,
    )
