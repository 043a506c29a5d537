"""A whole run: segments through the pipeline, frames onto the bus, and every output file.

:func:`run` drives each segment's frames through one :class:`~ldw_demo.pipeline.LdwPipeline`
(reset between segments), sends each cycle's frames through a
:class:`~ldw_demo.can_output.CanOutput` (which logs them to ldw_can.log), optionally paces the
cycles in real time, and writes the video, the report plot and summary.json into the output
folder. The latency of a cycle is measured from the maps going into the tracker to the last of
its frames leaving ``bus.send``; producing the maps (the synthetic renderer or reading PNGs),
drawing the video and writing the candump log (once the cycle's frames are all out, so it never
delays one) are outside it.
"""

from __future__ import annotations

import contextlib
import json
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import can
import numpy as np
from tqdm import tqdm

from ldw_demo import __version__
from ldw_demo.annotation_eval import evaluate_annotations
from ldw_demo.calibration import write_calibration
from ldw_demo.can_output import DEFAULT_CHANNEL, DEFAULT_INTERFACE, CanOutput, SimulatedClock
from ldw_demo.codec import LdwCodec
from ldw_demo.pipeline import LdwPipeline
from ldw_demo.records import FrameRecord, WarningRecord, record_cycle, warning_records
from ldw_demo.rules import RuleConfig
from ldw_demo.sources import InputSegment
from ldw_demo.summary import SegmentSummary, evaluate_segment
from pyroneld import atomic
from pyroneld.config import Preset

if TYPE_CHECKING:
    from ldw_demo.video import VideoWriter

VIDEO_NAME = "ldw_demo.mp4"
REPORT_NAME = "ldw_report.png"
CAN_LOG_NAME = "ldw_can.log"
SUMMARY_NAME = "summary.json"
CAMERA_NAME = "camera.json"
# Latency percentiles reported (summary.json "latency_ms").
LATENCY_PERCENTILES = (50, 95, 99)


@dataclass(frozen=True)
class RunOptions:
    """How to run (see ``ldw-demo --help``)."""

    out_dir: Path = Path("out")
    interface: str = DEFAULT_INTERFACE
    channel: str = DEFAULT_CHANNEL
    video: bool = True
    plot: bool = True
    realtime: bool = False
    progress: bool = True
    rules: RuleConfig = field(default_factory=RuleConfig)
    preset: Preset = "roneldv2"


@dataclass
class RunResult:
    """What a run produced (the summary dict is what summary.json holds)."""

    records: list[FrameRecord]
    warnings: list[WarningRecord]
    segments: list[SegmentSummary]
    summary: dict[str, Any]
    out_dir: Path


def _latency(values: Sequence[float]) -> dict[str, float | None]:
    if not values:
        return {"median": None, "p95": None, "p99": None, "max": None}
    arr = np.asarray(values, dtype=np.float64)
    p50, p95, p99 = (float(np.percentile(arr, q)) for q in LATENCY_PERCENTILES)
    return {"median": p50, "p95": p95, "p99": p99, "max": float(arr.max())}


@dataclass
class _Outputs:
    """What the frame loop writes to while it runs: the bus and, optionally, the video."""

    can_out: CanOutput
    video: VideoWriter | None
    clock: SimulatedClock | None  # stamps the frames when not paced in real time


@dataclass
class _Collected:
    """What the frame loop gathers for the summary."""

    records: list[FrameRecord] = field(default_factory=list)
    warnings: list[WarningRecord] = field(default_factory=list)
    latencies: list[float] = field(default_factory=list)


def run(
    segments: Sequence[InputSegment],
    options: RunOptions,
    *,
    bus: can.BusABC | None = None,
    input_info: dict[str, Any] | None = None,
) -> RunResult:
    """Run ``segments`` and write the outputs into ``options.out_dir``.

    ``bus``: an open python-can bus to send on instead of opening ``options.interface`` /
    ``options.channel`` (it is not shut down).
    """
    if not segments:
        raise ValueError("nothing to run: no segments")
    out = Path(options.out_dir)
    out.mkdir(parents=True, exist_ok=True)
    codec = LdwCodec()
    pipeline = LdwPipeline(
        segments[0].calibration, options.rules, preset=options.preset, codec=codec
    )
    cycle_s = codec.cycle_time_s
    collected = _Collected()
    # Paced in real time, frames carry the wall clock; otherwise the simulated cycle's time.
    clock = None if options.realtime else SimulatedClock(cycle_s)
    # The bus, the video and the progress bar are closed however the loop ends.
    with contextlib.ExitStack() as stack:
        can_out = stack.enter_context(
            CanOutput(
                options.interface,
                options.channel,
                out / CAN_LOG_NAME,
                bus=bus,
                clock=time.time if clock is None else clock,
            )
        )
        video = None
        if options.video:
            from ldw_demo.video import VideoWriter

            video = stack.enter_context(
                VideoWriter(out / VIDEO_NAME, 1.0 / cycle_s, segments[0].calibration.track_width)
            )
        bar = stack.enter_context(
            tqdm(
                total=sum(s.n_frames for s in segments),
                unit="frame",
                disable=not options.progress,
                desc="ldw-demo",
            )
        )
        _drive(
            segments, pipeline, _Outputs(can_out, video, clock), options, cycle_s, bar, collected
        )
    # after the bus is shut down, so a failing shutdown is reported, never a lost run
    can_info = _can_info(can_out, options, out, cycle_s)
    summaries = [
        evaluate_segment(
            seg,
            [r for r in collected.records if r.segment == k],
            [w for w in collected.warnings if w.segment == k],
            options.rules,
        )
        for k, seg in enumerate(segments)
    ]
    annotation_truth: list[dict[str, Any]] = []
    for k, seg in enumerate(segments):
        judged = evaluate_annotations(
            [r for r in collected.records if r.segment == k],
            [w for w in collected.warnings if w.segment == k],
        )
        if judged is not None:
            horizon = seg.info.get("horizon_check")
            annotation_truth.append({"segment": seg.name, "horizon_check": horizon, **judged})
    if options.plot:
        from ldw_demo.report import plot_report

        plot_report(collected.records, [s.name for s in segments], out / REPORT_NAME)
    write_calibration(segments[-1].calibration, out / CAMERA_NAME)
    summary = _summary(segments, options, input_info, can_info, collected, summaries, out)
    if annotation_truth:
        summary["annotation_truth"] = annotation_truth
    atomic.write_text(out / SUMMARY_NAME, json.dumps(summary, indent=1) + "\n")
    return RunResult(collected.records, collected.warnings, summaries, summary, out)


def _drive(
    segments: Sequence[InputSegment],
    pipeline: LdwPipeline,
    outputs: _Outputs,
    options: RunOptions,
    cycle_s: float,
    bar: tqdm,
    collected: _Collected,
) -> None:
    """The frame loop: every segment's frames through the pipeline, onto the bus and the video,
    paced in real time if asked."""
    t_offset = 0.0
    t_wall0 = time.monotonic()
    n_cycle = 0
    for k, seg in enumerate(segments):
        pipeline.reset(seg.calibration)
        if outputs.video is not None:
            outputs.video.track_width = seg.calibration.track_width
        bar.set_postfix_str(seg.name)
        for fr in seg.frames(options.video):
            if options.realtime:
                delay = t_wall0 + n_cycle * cycle_s - time.monotonic()
                if delay > 0.0:
                    time.sleep(delay)
            t0 = time.perf_counter()
            cycle = pipeline.step(fr)
            sent_frames = [m for m in cycle.messages if outputs.can_out.send(m, log=False)]
            latency_ms = (time.perf_counter() - t0) * 1000.0
            # logged once the cycle's last frame is out: the log never delays the bus
            for msg in sent_frames:
                outputs.can_out.log(msg)
            sent = len(sent_frames)
            failed = len(cycle.messages) - sent
            collected.latencies.append(latency_ms)
            collected.records.append(
                record_cycle(cycle, k, t_offset + fr.t, sent, failed, latency_ms)
            )
            collected.warnings.extend(warning_records(cycle, k))
            if outputs.video is not None:
                outputs.video.write(cycle, fr.image(), seg.name)
            if outputs.clock is not None:
                outputs.clock.advance()
            n_cycle += 1
            bar.update(1)
        t_offset += seg.n_frames / seg.fps


def _can_info(can_out: CanOutput, options: RunOptions, out: Path, cycle_s: float) -> dict[str, Any]:
    """summary.json "can": which bus was used and what went over it."""
    counts = can_out.counts
    return {
        "interface_requested": options.interface,
        "channel_requested": options.channel,
        "interface": can_out.interface_used,
        "channel": can_out.channel_used,
        "fell_back_to_virtual": can_out.fell_back,
        "fallback_reason": can_out.fallback_reason,
        "frames_sent": counts.sent,
        "frames_failed": counts.failed,
        "first_failure": counts.first_error,
        "last_failure": counts.last_error,
        "shutdown_error": can_out.shutdown_error,
        "log": str(out / CAN_LOG_NAME),
        "dbc": "ldw_demo/ldw.dbc",
        "cycle_time_ms": cycle_s * 1000.0,
        "timestamps": "wall clock" if options.realtime else "simulated: t0 + cycle x cycle time",
    }


def _summary(
    segments: Sequence[InputSegment],
    options: RunOptions,
    input_info: dict[str, Any] | None,
    can_info: dict[str, Any],
    collected: _Collected,
    summaries: Sequence[SegmentSummary],
    out: Path,
) -> dict[str, Any]:
    """What summary.json holds."""
    return {
        "ldw_demo": __version__,
        "input": input_info or {},
        "calibration": [{"segment": s.name, **s.calibration.to_dict()} for s in segments],
        "rules": options.rules.to_dict(),
        "tracker_preset": options.preset,
        "can": can_info,
        "latency_ms": {
            "what": "maps into the tracker to the cycle's last frame out of bus.send, "
            "excluding map rendering and video",
            **_latency(collected.latencies),
        },
        "totals": {
            "frames": len(collected.records),
            "departures_expected": sum(s.departures_expected for s in summaries),
            "departures_warned": sum(s.departures_warned for s in summaries),
            "missed_departures": sum(s.missed_departures for s in summaries),
            "warnings_issued": sum(s.warnings_issued for s in summaries),
            "false_warnings": sum(s.false_warnings for s in summaries),
            "frames_sent": can_info["frames_sent"],
            "frames_failed": can_info["frames_failed"],
        },
        "scenarios": [s.to_dict() for s in summaries],
        "outputs": {
            "video": str(out / VIDEO_NAME) if options.video else None,
            "report": str(out / REPORT_NAME) if options.plot else None,
            "can_log": str(out / CAN_LOG_NAME),
            "camera": str(out / CAMERA_NAME),
            "summary": str(out / SUMMARY_NAME),
        },
    }
