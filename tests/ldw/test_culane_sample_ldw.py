"""The LDW on the real CULane sample, judged against the truth from its own lane annotations.

Goals (docs/LDW.md): no warning refuted by the annotations; in every frame with no annotated
marking the LDW is unavailable - no warning, Quality 0 on both sides and the lane values sent
as the DBC's NotAvailable raw values; the lateral offset within 0.15 m (p95) in the annotated
frames it reports.
"""

from __future__ import annotations

from pathlib import Path

import can

from ldw_demo.annotation_eval import REFUTED
from ldw_demo.codec import LANE_MESSAGES, NOT_AVAILABLE, STATUS_MESSAGE, LdwCodec, signal_name
from ldw_demo.runner import CAN_LOG_NAME
from ldw_demo.sources import clip_segment

from .conftest import run_drive

OFFSET_P95_GOAL_M = 0.15
# The network's ridges converge about 11 rows above the annotated lines (docs/LDW.md).
HORIZON_ROWS = (8.0, 14.0)
# LDW_Status's estimates, every one NotAvailable when neither side is available.
NOT_AVAILABLE_SIGNALS = ("DLCLeft", "DLCRight", "TLCLeft", "TLCRight", "LateralOffset", "LaneWidth")
STATUS_SIGNALS = (
    "QualityLeft",
    "QualityRight",
    "WarningLeft",
    "WarningRight",
    *NOT_AVAILABLE_SIGNALS,
)


def test_the_sample_against_its_annotations(sample_dir: Path, tmp_path: Path) -> None:
    result = run_drive([clip_segment(sample_dir, speed_kmh=100.0)], tmp_path)
    (judged,) = result.summary["annotation_truth"]
    assert judged["frames_without_marking"]["count"] == 12
    assert not [w for w in judged["warnings"] if w["verdict"] == REFUTED]
    assert judged["errors_m"]["offset"]["frames"] >= 60
    assert judged["errors_m"]["offset"]["p95"] <= OFFSET_P95_GOAL_M
    lo, hi = HORIZON_ROWS
    assert lo <= judged["horizon_check"]["rows_lower"] <= hi

    dark = {f["frame"] for f in judged["frames_without_marking"]["frames"]}
    codec = LdwCodec()
    frames = [m for m in can.LogReader(str(tmp_path / CAN_LOG_NAME))]
    assert len(frames) == 3 * len(result.records)
    for k, rec in enumerate(result.records):
        if rec.index not in dark:
            continue
        assert rec.state != "ACTIVE" and not (rec.warning_left or rec.warning_right)
        status, left, right = (codec.decode(m) for m in frames[3 * k : 3 * k + 3])
        st = {short: str(status[signal_name(STATUS_MESSAGE, short)]) for short in STATUS_SIGNALS}
        assert st["QualityLeft"] == "Unavailable" and st["QualityRight"] == "Unavailable"
        assert st["WarningLeft"] == "NoWarning" and st["WarningRight"] == "NoWarning"
        for short in NOT_AVAILABLE_SIGNALS:
            assert st[short] == NOT_AVAILABLE, short
        for side, lane in zip(("left", "right"), (left, right), strict=True):
            message = LANE_MESSAGES[side]
            assert str(lane[signal_name(message, "Quality")]) == "Unavailable"
            for short in ("C0", "C1", "C2", "ViewRange"):
                assert str(lane[signal_name(message, short)]) == NOT_AVAILABLE, short
