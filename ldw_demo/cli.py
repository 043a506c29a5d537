"""The ``ldw-demo`` command: run the LDW on a drive and write out/ (``main(argv) -> int``).

Exit status: 0 when the run completed (send failures are counted in summary.json, not an
error), 1 when the input, the calibration or an output could not be used (one message says
what), 2 for a bad command line.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from ldw_demo import __version__
from ldw_demo.annotation_eval import annotation_table
from ldw_demo.calibration import DEFAULT_ASSUMED_LANE_WIDTH_M, CalibrationError, load_calibration
from ldw_demo.can_output import DEFAULT_CHANNEL, DEFAULT_INTERFACE
from ldw_demo.drive import DEFAULT_DRIVE, SMOKE, drive_names, segments_for
from ldw_demo.rules import (
    DEFAULT_SPEED_GATE_KMH,
    DEFAULT_TLC_THRESHOLD_S,
    DEFAULT_TURN_SIGNAL_COOLDOWN_S,
    RuleConfig,
)
from ldw_demo.runner import RunOptions, run
from ldw_demo.sources import CULANE_VIDEO_FPS, DEFAULT_CLIP_SPEED_KMH, Segment, clip_segment
from ldw_demo.summary import summary_table
from pyroneld.culane import ClipFormatError


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="ldw-demo",
        description="Lane departure warning from RONELDv2-tracked ego lanes, sent as CAN frames "
        "(ldw_demo/ldw.dbc) with python-can. Default input: a ~1 minute synthetic drive through "
        "the named scenarios of pyroneld.synth.",
    )
    src = p.add_mutually_exclusive_group()
    src.add_argument(
        "--scenario",
        metavar="NAME",
        help=f"run one named scenario in full, or {SMOKE!r} (a few seconds with one departure); "
        "--list-scenarios shows them",
    )
    src.add_argument("--clip", metavar="DIR", type=Path, help="a CULane-layout clip folder")
    p.add_argument(
        "--camera",
        metavar="FILE",
        type=Path,
        help="calibration file (.toml or .json, see docs/LDW.md); without it a clip is "
        "auto-calibrated",
    )
    p.add_argument(
        "--lane-width",
        type=float,
        default=DEFAULT_ASSUMED_LANE_WIDTH_M,
        metavar="M",
        help="lane width the auto-calibration assumes (default %(default)s m)",
    )
    p.add_argument(
        "--speed",
        type=float,
        default=DEFAULT_CLIP_SPEED_KMH,
        metavar="KMH",
        help="vehicle speed for a clip without a speed signal (km/h); without it such a clip "
        "runs in standby (no warnings)",
    )
    p.add_argument(
        "--clip-fps",
        type=float,
        default=CULANE_VIDEO_FPS,
        metavar="FPS",
        help="frame rate the clip's frame numbers count in (default %(default)s)",
    )
    p.add_argument(
        "--interface",
        default=DEFAULT_INTERFACE,
        help="python-can interface (default %(default)s; e.g. virtual, pcan, kvaser)",
    )
    p.add_argument(
        "--channel", default=DEFAULT_CHANNEL, help="python-can channel (default %(default)s)"
    )
    p.add_argument(
        "--out",
        type=Path,
        default=Path("out"),
        metavar="DIR",
        help="output folder (default %(default)s)",
    )
    p.add_argument("--no-video", action="store_true", help="do not render ldw_demo.mp4")
    p.add_argument("--no-plot", action="store_true", help="do not draw ldw_report.png")
    p.add_argument(
        "--realtime", action="store_true", help="pace the cycles to the DBC's cycle time"
    )
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument(
        "--speed-gate",
        type=float,
        default=DEFAULT_SPEED_GATE_KMH,
        metavar="KMH",
        help="warnings only at or above this speed (default %(default)s km/h)",
    )
    p.add_argument(
        "--tlc",
        type=float,
        default=DEFAULT_TLC_THRESHOLD_S,
        metavar="S",
        help="time-to-line-crossing threshold inside the ISO 17361 zone (default %(default)s s)",
    )
    p.add_argument(
        "--cooldown",
        type=float,
        default=DEFAULT_TURN_SIGNAL_COOLDOWN_S,
        metavar="S",
        help="suppression after the turn signal goes off (default %(default)s s)",
    )
    p.add_argument(
        "--preset",
        choices=("roneldv2", "roneld"),
        default="roneldv2",
        help="tracker preset (default %(default)s)",
    )
    p.add_argument("--seed", type=int, default=0, help="synthetic drive seed (default 0)")
    p.add_argument(
        "--fps",
        type=float,
        default=None,
        metavar="HZ",
        help="render the synthetic drive at this frame rate (1-30; default the scenarios' 20)",
    )
    p.add_argument("--list-scenarios", action="store_true", help="list --scenario names")
    p.add_argument("--version", action="version", version=f"ldw-demo {__version__}")
    return p


def _segments(args: argparse.Namespace) -> tuple[list[Segment], dict[str, Any]]:
    if args.clip is not None:
        seg = clip_segment(
            args.clip,
            camera_file=args.camera,
            lane_width=args.lane_width,
            speed_kmh=args.speed,
            fps=args.clip_fps,
            preset=args.preset,
        )
        return [seg], {"kind": "clip", "clip": str(args.clip)}
    segments = segments_for(args.scenario, args.seed, args.fps)
    if args.camera is not None:
        calibration = load_calibration(args.camera)
        for seg in segments:
            seg.calibration = calibration
    drive = (
        [{"scenario": e.scenario, "seconds": e.seconds} for e in DEFAULT_DRIVE]
        if args.scenario is None
        else args.scenario
    )
    info = {"kind": "synthetic", "drive": drive, "seed": args.seed}
    if args.fps is not None:
        info["fps"] = args.fps
    return segments, info


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    if args.list_scenarios:
        print("\n".join(drive_names()))
        return 0
    try:
        rules = RuleConfig(
            speed_gate_kmh=args.speed_gate,
            tlc_threshold_s=args.tlc,
            turn_signal_cooldown_s=args.cooldown,
        )
        segments, info = _segments(args)
    except (ValueError, CalibrationError, ClipFormatError, OSError) as error:
        print(f"ldw-demo: {error}", file=sys.stderr)
        return 1
    for seg in segments[:1] if args.clip is None else segments:
        print(seg.calibration.describe())
    options = RunOptions(
        out_dir=args.out,
        interface=args.interface,
        channel=args.channel,
        video=not args.no_video,
        plot=not args.no_plot,
        realtime=args.realtime,
        progress=not args.no_progress,
        rules=rules,
        preset=args.preset,
    )
    try:
        result = run(segments, options, input_info=info)
    except OSError as error:
        print(f"ldw-demo: {error}", file=sys.stderr)
        return 1
    s = result.summary
    print(summary_table(result.segments))
    for judged in s.get("annotation_truth", []):
        print(annotation_table(judged))
    c = s["can"]
    print(
        f"CAN: {c['frames_sent']} frames sent on {c['interface']} {c['channel']}, "
        f"{c['frames_failed']} failed"
        + (f" (first: {c['first_failure']})" if c["frames_failed"] else "")
    )
    lat = s["latency_ms"]
    if lat["median"] is not None:
        print(
            f"latency maps -> CAN out: median {lat['median']:.2f} ms, p95 {lat['p95']:.2f} ms, "
            f"max {lat['max']:.2f} ms"
        )
    print("outputs: " + ", ".join(str(v) for v in s["outputs"].values() if v))
    return 0
