"""The ``ldw-demo`` command: run the LDW on a drive and write out/ (``main(argv) -> int``).

Exit status: 0 when the run completed (send failures and skipped clip frames are counted in
summary.json, not an error), 1 when the input, the calibration or an output could not be used
(one message says what), 2 for a bad command line (an unknown scenario, a number that is not
finite or outside its stated range), 141 when stdout's reader went away.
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
from ldw_demo.drive import (
    DEFAULT_DRIVE,
    DRIVE_FPS,
    DRIVE_FPS_RANGE,
    SMOKE,
    drive_names,
    segments_for,
)
from ldw_demo.rules import (
    DEFAULT_SPEED_GATE_KMH,
    DEFAULT_TLC_THRESHOLD_S,
    DEFAULT_TURN_SIGNAL_COOLDOWN_S,
    RuleConfig,
)
from ldw_demo.runner import RunOptions, run
from ldw_demo.sources import CULANE_VIDEO_FPS, DEFAULT_CLIP_SPEED_KMH, InputSegment, clip_segment
from ldw_demo.summary import summary_table
from pyroneld.argtypes import float_in, int_in, stdout_closed
from pyroneld.culane import ClipFormatError
from pyroneld.synth.lane_detector import LANE_DETECTOR_LEVELS

# Stated ranges of the numeric options (a value outside is a usage error, exit status 2).
MAX_LANE_WIDTH_M = 10.0  # far wider than any road lane (3.5-3.75 m on motorways)
MAX_SPEED_KMH = 400.0  # above any road vehicle's top speed
MAX_CLIP_FPS = 1000.0  # above any automotive camera's frame rate
MAX_TLC_S = 10.0  # ISO 17361 warning thresholds are about a second
MAX_COOLDOWN_S = 60.0
MAX_SEED = 2**32 - 1
# Inputs of the synthetic drive (--detector).
DETECTOR_MAPS, DETECTOR_LANES = "maps", "lanes"
DETECTORS = (DETECTOR_MAPS, DETECTOR_LANES)
DEFAULT_DETECTOR_LEVEL = "noisy"


def build_parser() -> argparse.ArgumentParser:
    """The ``ldw-demo`` argument parser (its options in the order ``--help`` lists them)."""
    p = argparse.ArgumentParser(
        prog="ldw-demo",
        description="Lane departure warning from RONELDv2-tracked ego lanes, sent as CAN frames "
        "(ldw_demo/ldw.dbc) with python-can. Default input: a ~1 minute synthetic drive through "
        "the named scenarios of pyroneld.synth.",
    )
    _add_input_options(p)
    _add_clip_options(p)
    _add_output_options(p)
    _add_ldw_options(p)
    _add_drive_options(p)
    p.add_argument("--version", action="version", version=f"ldw-demo {__version__}")
    return p


def _add_input_options(p: argparse.ArgumentParser) -> None:
    """What the LDW runs on: a scenario or a clip, maps or a detector's lanes."""
    src = p.add_mutually_exclusive_group()
    src.add_argument(
        "--scenario",
        metavar="NAME",
        help=f"run one named scenario in full, or {SMOKE!r} (a few seconds with one departure); "
        "--list-scenarios shows them",
    )
    src.add_argument("--clip", metavar="DIR", type=Path, help="a CULane-layout clip folder")
    p.add_argument(
        "--detector",
        choices=DETECTORS,
        default=DETECTOR_MAPS,
        help="what sees the synthetic drive: the lane network's probability maps, or the "
        "simulated lane-output detector of pyroneld.synth (point lanes, tracked with the "
        "lanes-in entry Tracker.update_lanes) (default %(default)s)",
    )
    p.add_argument(
        "--detector-level",
        choices=sorted(LANE_DETECTOR_LEVELS),
        default=None,
        help=f"how good the simulated lane-output detector is (--detector {DETECTOR_LANES}; "
        f"default {DEFAULT_DETECTOR_LEVEL})",
    )
    p.add_argument(
        "--lanes",
        metavar="DIR",
        type=Path,
        help="with --clip: a lane-output detector's CULane .lines.txt predictions for the "
        "clip's frames (NAME.lines.txt, image pixels; as pyroneld track --lanes reads them), "
        "tracked instead of the maps",
    )


def _add_clip_options(p: argparse.ArgumentParser) -> None:
    """A clip's calibration, speed and frame rate."""
    p.add_argument(
        "--camera",
        metavar="FILE",
        type=Path,
        help="calibration file (.toml or .json, see docs/LDW.md); without it a clip is "
        "auto-calibrated",
    )
    p.add_argument(
        "--lane-width",
        type=float_in(0.0, MAX_LANE_WIDTH_M, low_open=True),
        default=DEFAULT_ASSUMED_LANE_WIDTH_M,
        metavar="M",
        help=f"lane width the auto-calibration assumes, (0, {MAX_LANE_WIDTH_M:g}] "
        "(default %(default)s m)",
    )
    p.add_argument(
        "--speed",
        type=float_in(0.0, MAX_SPEED_KMH),
        default=DEFAULT_CLIP_SPEED_KMH,
        metavar="KMH",
        help=f"vehicle speed for a clip without a speed signal, [0, {MAX_SPEED_KMH:g}] km/h; "
        "without it such a clip runs in standby (no warnings)",
    )
    p.add_argument(
        "--clip-fps",
        type=float_in(0.0, MAX_CLIP_FPS, low_open=True),
        default=CULANE_VIDEO_FPS,
        metavar="FPS",
        help=f"frame rate the clip's frame numbers count in, (0, {MAX_CLIP_FPS:g}] "
        "(default %(default)s)",
    )


def _add_output_options(p: argparse.ArgumentParser) -> None:
    """The CAN bus and the files written."""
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


def _add_ldw_options(p: argparse.ArgumentParser) -> None:
    """The warning rules and the tracker preset."""
    p.add_argument(
        "--speed-gate",
        type=float_in(0.0, MAX_SPEED_KMH),
        default=DEFAULT_SPEED_GATE_KMH,
        metavar="KMH",
        help=f"warnings only at or above this speed, [0, {MAX_SPEED_KMH:g}] "
        "(default %(default)s km/h)",
    )
    p.add_argument(
        "--tlc",
        type=float_in(0.0, MAX_TLC_S, low_open=True),
        default=DEFAULT_TLC_THRESHOLD_S,
        metavar="S",
        help=f"time-to-line-crossing threshold inside the ISO 17361 zone, (0, {MAX_TLC_S:g}] "
        "(default %(default)s s)",
    )
    p.add_argument(
        "--cooldown",
        type=float_in(0.0, MAX_COOLDOWN_S),
        default=DEFAULT_TURN_SIGNAL_COOLDOWN_S,
        metavar="S",
        help=f"suppression after the turn signal goes off, [0, {MAX_COOLDOWN_S:g}] "
        "(default %(default)s s)",
    )
    p.add_argument(
        "--preset",
        choices=("roneldv2", "roneld", "robust"),
        default="roneldv2",
        help="tracker preset (default %(default)s)",
    )


def _add_drive_options(p: argparse.ArgumentParser) -> None:
    """The synthetic drive's seed and frame rate, and its scenario list."""
    p.add_argument(
        "--seed",
        type=int_in(0, MAX_SEED),
        default=0,
        help=f"synthetic drive seed, 0..{MAX_SEED} (default 0)",
    )
    p.add_argument(
        "--fps",
        type=float_in(*DRIVE_FPS_RANGE),
        default=None,
        metavar="HZ",
        help=f"render the synthetic drive at this frame rate, [{DRIVE_FPS_RANGE[0]:g}, "
        f"{DRIVE_FPS_RANGE[1]:g}] (default the scenarios' {DRIVE_FPS:g})",
    )
    p.add_argument("--list-scenarios", action="store_true", help="list --scenario names")


def _segments(args: argparse.Namespace) -> tuple[list[InputSegment], dict[str, Any]]:
    if args.clip is not None:
        seg = clip_segment(
            args.clip,
            camera_file=args.camera,
            lane_width=args.lane_width,
            speed_kmh=args.speed,
            fps=args.clip_fps,
            preset=args.preset,
            lanes_dir=args.lanes,
        )
        # the list fills while the run reads the clip; summary.json shows it whole
        clip_info = {"kind": "clip", "clip": str(args.clip), "frames_skipped": seg.skipped}
        if args.lanes is not None:
            clip_info["lanes"] = str(args.lanes)
        return [seg], clip_info
    level = None
    if args.detector == DETECTOR_LANES:
        level = args.detector_level or DEFAULT_DETECTOR_LEVEL
    segments = segments_for(args.scenario, args.seed, args.fps, detector=level)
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
    if level is not None:
        info["detector"] = {"kind": "simulated lane-output detector", "level": level}
    if args.fps is not None:
        info["fps"] = args.fps
    return segments, info


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status (see the module docstring)."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
        if args.scenario is not None and args.scenario not in drive_names():
            parser.error(
                f"unknown scenario {args.scenario!r}; choose one of: {', '.join(drive_names())}"
            )
        if args.lanes is not None and args.clip is None:
            parser.error("--lanes DIR goes with --clip DIR (a synthetic drive: --detector lanes)")
        if args.clip is not None and args.detector != DETECTOR_MAPS:
            parser.error("--detector is for the synthetic drive; a clip's lanes: --lanes DIR")
        if args.detector_level is not None and args.detector != DETECTOR_LANES:
            parser.error(f"--detector-level needs --detector {DETECTOR_LANES}")
    except SystemExit as stop:  # argparse exits on --help/--version (0) and usage errors (2)
        return int(stop.code) if isinstance(stop.code, int) else 2
    try:
        return _main(args)
    except BrokenPipeError:
        return stdout_closed()


def _lanes_in(args: argparse.Namespace) -> bool:
    """Whether the tracker runs on a lane-output detector's lanes."""
    return args.lanes is not None or args.detector == DETECTOR_LANES


def _main(args: argparse.Namespace) -> int:
    if args.list_scenarios:
        print("\n".join(drive_names()))
        sys.stdout.flush()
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
            f"latency {'lanes' if _lanes_in(args) else 'maps'} -> CAN out: "
            f"median {lat['median']:.2f} ms, p95 {lat['p95']:.2f} ms, "
            f"max {lat['max']:.2f} ms"
        )
    print("outputs: " + ", ".join(str(v) for v in s["outputs"].values() if v))
    for seg in segments:
        for issue in seg.skipped:
            print(f"ldw-demo: skipped frame: {issue}", file=sys.stderr)
    sys.stdout.flush()
    return 0
