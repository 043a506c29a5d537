"""ldw_demo.mp4: the road with the tracked ego lanes, an offset gauge, DLC per side and warnings.

Each frame is the camera image scaled to the maps' resolution (the tracked lanes are in map
pixels) with the two ego lanes drawn in the colour of their side's status, and a panel below:
the lane as a bar with the vehicle's tyres at the estimated offset (and the true offset as a
tick on synthetic drives), DLC and TLC per side, warning lamps, the system state, speed and turn
signal. Written with OpenCV's VideoWriter (MPEG-4 Part 2, plays everywhere).
"""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np
from numpy.typing import NDArray

from ldw_demo.pipeline import Cycle
from ldw_demo.rules import SideStatus, SystemState

Image = NDArray[np.uint8]

FOURCC = "mp4v"
PANEL_HEIGHT = 121
# Colours (BGR).
GREEN = (80, 200, 60)
RED = (40, 40, 230)
ORANGE = (0, 160, 255)
GREY = (150, 150, 150)
WHITE = (255, 255, 255)
DARK = (35, 35, 35)
BLUE = (230, 160, 40)
STATUS_COLOURS = {
    SideStatus.ARMED: GREEN,
    SideStatus.WARNING: RED,
    SideStatus.LATCHED: ORANGE,
    SideStatus.SUPPRESSED: BLUE,
    SideStatus.UNAVAILABLE: GREY,
    SideStatus.INACTIVE: GREY,
}
LANE_THICKNESS = 3
FONT = cv2.FONT_HERSHEY_SIMPLEX
# The gauge spans this lateral range (m) across the panel's middle part.
GAUGE_HALF_RANGE_M = 2.5
KMH = 3.6  # km/h per m/s


def _fmt(value: float | None, unit: str, fmt: str = "+.2f") -> str:
    return "--" if value is None else f"{value:{fmt}} {unit}"


class VideoWriter:
    """Writes the overlay frames to ``path`` at ``fps`` (opened with the first frame)."""

    def __init__(self, path: str | Path, fps: float, track_width: float) -> None:
        self.path = Path(path)
        self.fps = fps
        self.track_width = track_width
        self._writer: cv2.VideoWriter | None = None
        self.frames = 0

    def __enter__(self) -> VideoWriter:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        if self._writer is not None:
            self._writer.release()
            self._writer = None

    def write(self, cycle: Cycle, image: Image | None, title: str) -> None:
        frame = render_frame(cycle, image, title, self.track_width)
        if self._writer is None:
            h, w = frame.shape[:2]
            self.path.parent.mkdir(parents=True, exist_ok=True)
            writer = cv2.VideoWriter(
                str(self.path), cv2.VideoWriter.fourcc(*FOURCC), self.fps, (w, h)
            )
            if not writer.isOpened():
                raise OSError(f"cannot open {self.path} for writing ({FOURCC} video)")
            self._writer = writer
        self._writer.write(frame)
        self.frames += 1


def render_frame(cycle: Cycle, image: Image | None, title: str, track_width: float) -> Image:
    """One overlay frame (BGR)."""
    h, w = np.shape(cycle.frame.maps)[-2:]
    if image is None:
        road = np.zeros((h, w, 3), np.uint8)
    else:
        road = np.asarray(cv2.resize(image, (w, h), interpolation=cv2.INTER_AREA), np.uint8)
    for k, side in enumerate(("left", "right")):
        lane = cycle.lanes[k]
        if lane is None:
            continue
        pts = np.round(lane.polyline()).astype(np.int32).reshape(-1, 1, 2)
        colour = STATUS_COLOURS[cycle.rules.status[side]]
        if cycle.rules.state is SystemState.ACTIVE and not lane.seen:
            colour = GREY
        cv2.polylines(road, [pts], False, colour, LANE_THICKNESS, cv2.LINE_AA)
    panel = np.full((PANEL_HEIGHT, w, 3), DARK, np.uint8)
    _draw_panel(panel, cycle, title, track_width)
    return np.vstack([road, panel])


def _draw_panel(panel: Image, cycle: Cycle, title: str, track_width: float) -> None:
    w = panel.shape[1]
    out, lane, fr = cycle.rules, cycle.lane, cycle.frame
    cv2.putText(panel, f"{title}  t={fr.t:5.2f} s", (8, 18), FONT, 0.5, WHITE, 1, cv2.LINE_AA)
    state = out.state.name + (f"  ({cycle.fault})" if cycle.fault else "")
    info = f"{state}  {fr.speed * KMH:.0f} km/h  signal {fr.turn_signal}"
    cv2.putText(panel, info, (8, 38), FONT, 0.5, WHITE, 1, cv2.LINE_AA)
    # Warning lamps at both ends.
    for k, side in enumerate(("left", "right")):
        x0 = 8 if k == 0 else w - 88
        colour = STATUS_COLOURS[out.status[side]]
        filled = -1 if out.warning[side] else 2
        cv2.rectangle(panel, (x0, 50), (x0 + 80, 112), colour, filled)
        label = "LDW!" if out.warning[side] else out.status[side].value[:7]
        cv2.putText(panel, label, (x0 + 6, 75), FONT, 0.5, WHITE, 1, cv2.LINE_AA)
        st = None if lane is None else (lane.left if k == 0 else lane.right)
        cv2.putText(
            panel,
            "DLC " + _fmt(None if st is None else st.dlc, "m"),
            (x0 + 4, 92),
            FONT,
            0.4,
            WHITE,
            1,
            cv2.LINE_AA,
        )
        cv2.putText(
            panel,
            "TLC " + _fmt(None if st is None else st.tlc, "s", ".1f"),
            (x0 + 4, 106),
            FONT,
            0.4,
            WHITE,
            1,
            cv2.LINE_AA,
        )
    # Offset gauge: the screen's left is the vehicle's left.
    g0, g1, gy = 110, w - 110, 85
    scale = (g1 - g0) / (2.0 * GAUGE_HALF_RANGE_M)
    mid = (g0 + g1) / 2.0

    def px(y_left_m: float) -> int:
        return round(mid - y_left_m * scale)

    cv2.line(panel, (g0, gy), (g1, gy), GREY, 1, cv2.LINE_AA)
    if lane is not None:
        half = lane.lane_width / 2.0
        for mark in (half - lane.offset, -half - lane.offset):
            cv2.line(panel, (px(mark), gy - 22), (px(mark), gy + 22), WHITE, 3, cv2.LINE_AA)
        half_track = track_width / 2.0
        cv2.rectangle(panel, (px(half_track), gy - 10), (px(-half_track), gy + 10), BLUE, -1)
        text = f"offset {lane.offset * 100:+.0f} cm  lane {lane.lane_width:.2f} m"
        cv2.putText(panel, text, (round(mid) - 110, gy + 34), FONT, 0.45, WHITE, 1, cv2.LINE_AA)
    truth = cycle.frame.truth
    if truth is not None and lane is not None:
        # The true vehicle centre relative to the estimated lane centre.
        x = px(truth.lateral_offset - lane.offset)
        cv2.line(panel, (x, gy - 14), (x, gy + 14), ORANGE, 2, cv2.LINE_AA)
