"""ldw_demo.mp4: the road with the tracked ego lanes, an offset gauge, DLC per side and warnings.

Each frame is the camera image scaled to the maps' resolution (the tracked lanes are in map
pixels) with the two ego lanes drawn in the colour of their side's status, and a panel below:
the lane as a bar with the vehicle's tyres at the estimated offset (and the true offset as a
tick on synthetic drives), with a legend; a marking beyond the gauge's range is an arrowhead at
its end, so nothing is drawn over the lamps. DLC and TLC per side, warning lamps, the system
state, speed and turn signal. Written by :class:`pyroneld.video.Mp4Writer` (H.264 with PyAV,
else MPEG-4 Part 2). It goes to a temporary
file that :meth:`VideoWriter.close` renames into place, so a failed run leaves no half video.
"""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np
from numpy.typing import NDArray

from ldw_demo.pipeline import Cycle
from ldw_demo.rules import SideStatus, SystemState
from pyroneld.video import Mp4Writer, drawable_text

Image = NDArray[np.uint8]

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


class VideoWriter(Mp4Writer):
    """Writes the overlay frames to ``path`` at ``fps`` (opened with the first frame).

    The frames go to a temporary file beside ``path``; :meth:`close` renames it to ``path``,
    :meth:`discard` (and leaving a ``with`` block by an exception) removes it.
    """

    def __init__(self, path: str | Path, fps: float, track_width: float) -> None:
        super().__init__(path, fps)
        self.track_width = track_width

    def write(self, cycle: Cycle, image: Image | None, title: str) -> None:
        self.write_image(render_frame(cycle, image, title, self.track_width))


def render_frame(cycle: Cycle, image: Image | None, title: str, track_width: float) -> Image:
    """One overlay frame (BGR)."""
    w, h = cycle.frame.size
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


# Panel layout (px): text lines, the warning lamps at both ends, the offset gauge between them.
MARGIN = 8
TEXT_ROWS = (18, 38)
TEXT_SCALE, SMALL_TEXT_SCALE = 0.5, 0.4
LAMP_SIZE = (100, 62)  # wide enough for "unavailable"
LAMP_TOP = 50
LAMP_TEXT_ROWS = (25, 42, 56)  # label, DLC, TLC below the lamp's top
GAUGE_INSET = 120  # from each side of the panel
GAUGE_ROW = 85
MARK_HALF_HEIGHT, VEHICLE_HALF_HEIGHT, TRUTH_HALF_HEIGHT = 22, 10, 14
GAUGE_TEXT_OFFSET = (-110, 34)
ARROW_HALF_HEIGHT, ARROW_LENGTH = 8, 12  # a marking beyond the gauge's range
# The legend, right-aligned on the first text row: a swatch then the name, per item.
LEGEND_SWATCH = (14, 10)  # width, height (px)
LEGEND_GAP = 14


def _text(panel: Image, text: str, org: tuple[int, int], scale: float = TEXT_SCALE) -> None:
    # drawable_text: a clip folder's name may not be valid UTF-8 (surrogates crash putText)
    cv2.putText(panel, drawable_text(text), org, FONT, scale, WHITE, 1, cv2.LINE_AA)


def _draw_panel(panel: Image, cycle: Cycle, title: str, track_width: float) -> None:
    w = panel.shape[1]
    out, lane, fr = cycle.rules, cycle.lane, cycle.frame
    _text(panel, f"{title}  t={fr.t:5.2f} s", (MARGIN, TEXT_ROWS[0]))
    state = out.state.name + (f"  ({cycle.fault})" if cycle.fault else "")
    _text(
        panel,
        f"{state}  "
        + ("no speed" if fr.speed is None else f"{fr.speed * KMH:.0f} km/h")
        + f"  signal {fr.turn_signal}",
        (MARGIN, TEXT_ROWS[1]),
    )
    # Warning lamps at both ends: filled while warning, outlined in the side's status colour.
    lamp_w, lamp_h = LAMP_SIZE
    for k, side in enumerate(("left", "right")):
        x0 = MARGIN if k == 0 else w - MARGIN - lamp_w
        colour = STATUS_COLOURS[out.status[side]]
        thickness = cv2.FILLED if out.warning[side] else 2
        cv2.rectangle(panel, (x0, LAMP_TOP), (x0 + lamp_w, LAMP_TOP + lamp_h), colour, thickness)
        label = "LDW!" if out.warning[side] else out.status[side].value
        st = None if lane is None else (lane.left if k == 0 else lane.right)
        rows = [LAMP_TOP + r for r in LAMP_TEXT_ROWS]
        _text(panel, label, (x0 + MARGIN // 2, rows[0]))
        _text(
            panel,
            "DLC " + _fmt(None if st is None else st.dlc, "m"),
            (x0 + MARGIN // 2, rows[1]),
            SMALL_TEXT_SCALE,
        )
        _text(
            panel,
            "TLC " + _fmt(None if st is None else st.tlc, "s", ".1f"),
            (x0 + MARGIN // 2, rows[2]),
            SMALL_TEXT_SCALE,
        )
    # Offset gauge, centred on the vehicle: the screen's left is the vehicle's left.
    g0, g1, gy = GAUGE_INSET, w - GAUGE_INSET, GAUGE_ROW
    scale = (g1 - g0) / (2.0 * GAUGE_HALF_RANGE_M)
    mid = (g0 + g1) / 2.0

    def px(y_left_m: float) -> int:
        return round(mid - y_left_m * scale)

    cv2.line(panel, (g0, gy), (g1, gy), GREY, 1, cv2.LINE_AA)
    _draw_legend(panel, cycle.frame.truth is not None)
    if lane is None:
        return
    half = lane.lane_width / 2.0
    for mark in (half - lane.offset, -half - lane.offset):
        if abs(mark) > GAUGE_HALF_RANGE_M:
            _draw_beyond(panel, g0 if mark > 0 else g1, -1 if mark > 0 else 1, gy)
            continue
        top, bottom = (px(mark), gy - MARK_HALF_HEIGHT), (px(mark), gy + MARK_HALF_HEIGHT)
        cv2.line(panel, top, bottom, WHITE, 3, cv2.LINE_AA)
    half_track = track_width / 2.0
    cv2.rectangle(
        panel,
        (px(half_track), gy - VEHICLE_HALF_HEIGHT),
        (px(-half_track), gy + VEHICLE_HALF_HEIGHT),
        BLUE,
        cv2.FILLED,
    )
    dx, dy = GAUGE_TEXT_OFFSET
    text = f"offset {lane.offset * 100:+.0f} cm  lane {lane.lane_width:.2f} m"
    _text(panel, text, (round(mid) + dx, gy + dy), SMALL_TEXT_SCALE)
    truth = cycle.frame.truth
    if truth is not None:
        # The true vehicle centre against the estimated markings.
        x = px(truth.lateral_offset - lane.offset)
        cv2.line(
            panel, (x, gy - TRUTH_HALF_HEIGHT), (x, gy + TRUTH_HALF_HEIGHT), ORANGE, 2, cv2.LINE_AA
        )


def _draw_beyond(panel: Image, x: int, direction: int, gy: int) -> None:
    """A marking beyond the gauge: an arrowhead at gauge end ``x`` pointing outwards."""
    tip = (x + direction * ARROW_LENGTH, gy)
    base = [(x, gy - ARROW_HALF_HEIGHT), (x, gy + ARROW_HALF_HEIGHT)]
    cv2.fillPoly(panel, [np.array([tip, *base], np.int32)], WHITE, cv2.LINE_AA)


def _draw_legend(panel: Image, with_truth: bool) -> None:
    """What the gauge's marks mean, right-aligned on the first text row."""
    items = [("marking", WHITE), ("vehicle", BLUE)] + (
        [("true centre", ORANGE)] if with_truth else []
    )
    sw, sh = LEGEND_SWATCH
    widths = [
        sw + MARGIN // 2 + cv2.getTextSize(name, FONT, SMALL_TEXT_SCALE, 1)[0][0]
        for name, _ in items
    ]
    x = panel.shape[1] - MARGIN - sum(widths) - LEGEND_GAP * (len(items) - 1)
    y = TEXT_ROWS[0]
    for (name, colour), width in zip(items, widths, strict=True):
        cv2.rectangle(panel, (x, y - sh), (x + sw, y), colour, cv2.FILLED)
        _text(panel, name, (x + sw + MARGIN // 2, y), SMALL_TEXT_SCALE)
        x += width + LEGEND_GAP
