"""The ``pyroneld`` command: track a clip, evaluate methods on a dataset, benchmark the core.

``pyroneld track CLIP_DIR --out lanes.json [--preset P] [--video out.mp4] [--lines-out DIR]``
    Run a tracker over a clip in frame order; write lanes.json (every lane drawn, left to
    right, with its side, place and CULane slot, map pixels, the map and image sizes:
    :func:`pyroneld.lanes_out.write_lanes_json`), optionally an annotated MP4 (H.264) and CULane
    ``.lines.txt`` files in image pixels. ``--preset original`` writes the raw network output
    instead. With ``--lanes DIR`` (CULane ``.lines.txt`` predictions) or ``--tusimple FILE``,
    or when CLIP_DIR holds ``.lines.txt`` but no maps, the tracker runs on a lane detector's
    points instead (``Tracker.update_lanes``; lanes in frame pixels).
``pyroneld eval DATA_DIR [--methods original,roneld,roneldv2] [--ablate KNOB=V1,V2 ...]``
    The papers' tables (accuracy at IoU 0.3 / 0.4 / 0.5 and precision) over every clip
    under DATA_DIR, printed and saved as CSV, JSON and PNG plots in ``--out``;
    ``--metric active,culane-f1`` adds CULane's F1 over all lanes. ``--lanes DIR`` runs
    the trackers on a lane detector's ``.lines.txt`` predictions (a tree mirroring
    DATA_DIR) instead of the maps, with ``detector`` (its lanes untracked) as a method.
``pyroneld bench CLIP_DIR [--repeats R] [--json out.json]``
    Per-frame C core, Python call, PNG decoding and streaming-pass (floor) timings.

Exit codes: 0 success (bad files are reported on stderr and counted, they do not fail a
run), 1 nothing could be processed (or the clip folder cannot be read), 2 usage error (bad
arguments: a number that is not finite or outside its stated range, a missing directory),
141 stdout closed by its reader. Every output file is written atomically.
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
from collections.abc import Sequence
from pathlib import Path

from pyroneld import __version__, bench, evaluate, report
from pyroneld._core import MAX_FRAME_SIDE
from pyroneld.argtypes import float_in, int_in, stdout_closed
from pyroneld.baseline import original_lanes
from pyroneld.clip import ClipFrame, ClipReader
from pyroneld.config import PRESETS
from pyroneld.culane import ClipFormatError, ImageSize
from pyroneld.detections import (
    CULANE_LINES_SUFFIX,
    TUSIMPLE_IMAGE_SIZE,
    DetectedFrame,
    DetectionFormatError,
    read_culane_lines_dir,
    read_tusimple,
)
from pyroneld.errors import InvalidInputError
from pyroneld.image_lanes import map_to_image, raw_output_lanes_by_map
from pyroneld.lanes_in import detector_lanes
from pyroneld.lanes_out import (
    CULANE_POSITIONS,
    SlottedLane,
    TrackedFrame,
    slotted_lanes,
    write_culane_lines,
    write_lanes_json,
)
from pyroneld.methods import DETECTOR, ORIGINAL, all_methods
from pyroneld.tracker import Tracker
from pyroneld.video import DEFAULT_FPS, MAX_FPS, AnnotatedVideo

__all__ = ["EXIT_NOTHING_PROCESSED", "EXIT_OK", "EXIT_USAGE", "build_parser", "main"]

EXIT_OK = 0
EXIT_NOTHING_PROCESSED = 1
#: argparse's own exit status for usage errors.
EXIT_USAGE = 2

DEFAULT_METHODS = "original,roneld,roneldv2"
DEFAULT_METRICS = evaluate.METRIC_ACTIVE
DEFAULT_EVAL_OUT = "eval_out"
#: Frame size of CULane ``.lines.txt`` input (CULane's camera frames).
CULANE_FRAME_SIZE = (1640, 590)
PROG = "pyroneld"
#: Upper ends of the count options: far above any useful run, well below what would
#: overflow a C size or allocate without bound.
MAX_REPEATS = 1_000_000
MAX_FRAMES = 10_000_000
MAX_JOBS = 1024


class UsageError(Exception):
    """A command-line argument is wrong (exit status 2)."""


def _warn(message: str) -> None:
    print(f"{PROG}: {message}", file=sys.stderr)


def _report_issues(issues: Sequence[str]) -> None:
    for issue in issues:
        _warn(f"skipped frame: {issue}")


def _directory(value: str) -> Path:
    path = Path(value)
    if not path.is_dir():
        raise UsageError(f"{path}: no such directory")
    return path


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of every subcommand."""
    parser = argparse.ArgumentParser(
        prog=PROG,
        description="RONELDv2 lane tracking: track clips, reproduce the papers' tables, benchmark.",
        epilog="exit status: 0 ok, 1 nothing could be processed, 2 usage error",
    )
    parser.add_argument("--version", action="version", version=f"{PROG} {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    presets = sorted(PRESETS)
    track = _add_track_parser(sub, presets)
    ev = _add_eval_parser(sub)
    be = _add_bench_parser(sub, presets)
    for command in (track, ev, be):  # usage errors found after parsing print this usage
        command.set_defaults(subparser=command)
    return parser


def _add_track_parser(
    sub: argparse._SubParsersAction[argparse.ArgumentParser], presets: list[str]
) -> argparse.ArgumentParser:
    """``pyroneld track``: a clip, its lanes input, the files written."""
    track = sub.add_parser("track", help="track a clip, write lanes.json (and an MP4)")
    track.add_argument("clip_dir", metavar="CLIP_DIR", help="a CULane-layout clip folder")
    track.add_argument("--out", required=True, metavar="LANES_JSON", help="lanes output file")
    track.add_argument(
        "--preset",
        choices=[*presets, ORIGINAL],
        default="roneldv2",
        help="tracker preset, or original: the raw network output (maps only)",
    )
    source = track.add_mutually_exclusive_group()
    source.add_argument(
        "--lanes",
        metavar="DIR",
        help="a lane detector's CULane .lines.txt predictions (camera pixels) to track",
    )
    source.add_argument(
        "--tusimple", metavar="FILE", help="a lane detector's TuSimple-format JSON predictions"
    )
    track.add_argument(
        "--frame-size",
        metavar="WxH",
        default=None,
        help="frame size of --lanes / --tusimple input (default 1640x590 for CULane files, "
        "1280x720 for TuSimple)",
    )
    track.add_argument("--video", metavar="MP4", help="also write an annotated MP4")
    track.add_argument(
        "--lines-out",
        metavar="DIR",
        help="also write CULane FRAME.lines.txt files (image pixels) into DIR",
    )
    track.add_argument(
        "--fps",
        type=float_in(0.0, MAX_FPS, low_open=True),
        default=DEFAULT_FPS,
        help=f"MP4 frame rate, (0, {MAX_FPS:g}] (%(default)s)",
    )
    track.add_argument("--no-progress", action="store_true", help="no progress bar")
    return track


def _add_eval_parser(
    sub: argparse._SubParsersAction[argparse.ArgumentParser],
) -> argparse.ArgumentParser:
    """``pyroneld eval``: the dataset, the methods and metrics, the workers."""
    ev = sub.add_parser("eval", help="accuracy and precision tables over a dataset")
    ev.add_argument("data_dir", metavar="DATA_DIR", help="folder searched for clips")
    ev.add_argument(
        "--methods",
        default=DEFAULT_METHODS,
        help="comma-separated among original, roneld, roneldv2, robust (default: %(default)s)",
    )
    ev.add_argument(
        "--ablate",
        action="append",
        default=[],
        metavar="KNOB=V1,V2",
        help="RONELDv2 variants, one per value; KNOB is a TrackerConfig field or 'merge' "
        "(use_merge); booleans take on/off/true/false; repeatable",
    )
    ev.add_argument(
        "--metric",
        default=DEFAULT_METRICS,
        metavar="NAMES",
        help="comma-separated among "
        + ", ".join(evaluate.METRICS)
        + " (the papers' active-lane accuracy; CULane's F1 over all lanes) "
        "(default: %(default)s)",
    )
    ev.add_argument(
        "--lanes",
        metavar="DIR",
        help="run the trackers on a lane detector's .lines.txt predictions (a tree that "
        "mirrors DATA_DIR) instead of the maps; method 'detector' is those lanes untracked",
    )
    ev.add_argument(
        "--jobs",
        type=int_in(1, MAX_JOBS),
        default=None,
        help=f"worker processes, one clip each, 1..{MAX_JOBS} (default: all cores)",
    )
    ev.add_argument(
        "--out", default=DEFAULT_EVAL_OUT, metavar="DIR", help="output folder (%(default)s/)"
    )
    ev.add_argument("--no-progress", action="store_true", help="no progress bar")
    return ev


def _add_bench_parser(
    sub: argparse._SubParsersAction[argparse.ArgumentParser], presets: list[str]
) -> argparse.ArgumentParser:
    """``pyroneld bench``: the clip, the repeats and the inputs timed."""
    be = sub.add_parser("bench", help="time the core against one streaming pass")
    be.add_argument("clip_dir", metavar="CLIP_DIR", help="a CULane-layout clip folder")
    be.add_argument(
        "--repeats",
        type=int_in(1, MAX_REPEATS),
        default=bench.DEFAULT_REPEATS,
        help=f"warm-cache repeats per frame, 1..{MAX_REPEATS} (%(default)s)",
    )
    be.add_argument(
        "--decode-repeats",
        type=int_in(1, MAX_REPEATS),
        default=bench.DEFAULT_DECODE_REPEATS,
        help=f"PNG decoding repeats per frame, 1..{MAX_REPEATS} (%(default)s)",
    )
    be.add_argument(
        "--frames",
        type=int_in(1, MAX_FRAMES),
        default=None,
        help=f"time only N frames, 1..{MAX_FRAMES}",
    )
    be.add_argument(
        "--cold-rounds",
        type=int_in(0, MAX_REPEATS),
        default=bench.DEFAULT_COLD_ROUNDS,
        help=f"rounds of the two cold walks (the clip as a stream; every cache evicted before "
        f"each frame), each frame read once per round, 0..{MAX_REPEATS} "
        "(%(default)s; 0: no cold walk)",
    )
    be.add_argument("--preset", choices=presets, default="roneldv2", help="tracker preset")
    be.add_argument(
        "--dtypes",
        default=",".join(bench.DTYPES),
        help="inputs to time, comma-separated (default: %(default)s)",
    )
    be.add_argument("--json", metavar="FILE", help="also write the figures as JSON")
    be.add_argument("--no-progress", action="store_true", help="no progress bar")
    return be


def _frame_size(text: str | None, default: tuple[int, int]) -> tuple[int, int]:
    if text is None:
        return default
    try:
        w, h = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise UsageError(f"--frame-size {text!r}: expected WxH, e.g. 1640x590") from None
    if not (1 <= w <= MAX_FRAME_SIDE and 1 <= h <= MAX_FRAME_SIDE):
        raise UsageError(f"--frame-size {text!r}: both sides must be in 1..{MAX_FRAME_SIDE}")
    return w, h


def _detections(
    args: argparse.Namespace, clip: Path
) -> tuple[list[DetectedFrame], tuple[int, int]] | None:
    """The lane-detector input of ``track``: --lanes, --tusimple, or the clip's own
    ``.lines.txt`` when it has no maps; None to track the maps."""
    if args.tusimple:
        size = _frame_size(args.frame_size, TUSIMPLE_IMAGE_SIZE)
        return read_tusimple(args.tusimple), size
    size = _frame_size(args.frame_size, CULANE_FRAME_SIZE)
    if args.lanes:
        return list(read_culane_lines_dir(_directory(args.lanes)).values()), size
    if not ClipReader(clip).names and any(clip.glob("*" + CULANE_LINES_SUFFIX)):
        return list(read_culane_lines_dir(clip).values()), size
    return None


def _track_lanes(
    args: argparse.Namespace, frames: list[DetectedFrame], size: tuple[int, int]
) -> int:
    if args.preset == ORIGINAL:
        raise UsageError("--preset original needs probability maps, not lane input")
    if args.video:
        raise UsageError("--video needs probability maps and camera frames, not lane input")
    width, height = size
    frame_size = ImageSize(width=width, height=height)
    tracker = Tracker(preset=args.preset)
    lanes: dict[str, TrackedFrame] = {}
    issues = []
    for frame in frames:
        points, slots = detector_lanes(frame.lanes, frame.slots, width=width, height=height)
        hinted = slots if any(s is not None for s in slots) else None
        try:
            result = tracker.update_lanes(points, width=width, height=height, slots=hinted)
        except InvalidInputError as error:
            issues.append(f"{frame.source or frame.name}: the tracker rejected the lanes ({error})")
            continue
        # lanes in frame pixels: the "map" is the frame itself
        lanes[frame.name] = TrackedFrame(tuple(slotted_lanes(result)), frame_size, frame_size)
    _report_issues(issues)
    if not lanes:
        _warn("no frame could be processed")
        return EXIT_NOTHING_PROCESSED
    out = write_lanes_json(args.out, lanes, preset=args.preset)
    print(
        f"{out}: {len(lanes)} frames of detected lanes tracked ({args.preset}, "
        f"{width}x{height} px), {len(issues)} rejected"
    )
    if args.lines_out:
        files = write_culane_lines(args.lines_out, lanes)
        print(f"{args.lines_out}: {len(files)} CULane .lines.txt files (image pixels)")
    return EXIT_OK


def _raw_output(item: ClipFrame) -> list[SlottedLane]:
    """The raw network output of a frame as tracked lanes (``--preset original``): each
    map's lane in map pixels, placed by its map's CULane slot."""
    frame = item.frame
    found = raw_output_lanes_by_map(item.maps, frame.exist, frame.camera_size)
    in_map = map_to_image(
        [lane for _, lane in found], map_size=frame.camera_size, image_size=item.map_size
    )
    return [
        SlottedLane(CULANE_POSITIONS[k], lane)
        for (k, _), lane in zip(found, in_map, strict=True)
        if k < len(CULANE_POSITIONS)
    ]


def _track(args: argparse.Namespace) -> int:
    clip = _directory(args.clip_dir)
    try:
        detected = _detections(args, clip)
    except DetectionFormatError as error:
        _warn(f"error: {error}")
        return EXIT_NOTHING_PROCESSED
    if detected is not None:
        return _track_lanes(args, *detected)
    reader = ClipReader(clip)
    if not reader.names:
        _warn(f"{reader.clip_dir}: no probability maps (*_avg.png) in this folder")
        return EXIT_NOTHING_PROCESSED
    tracker = None if args.preset == ORIGINAL else Tracker(preset=args.preset)
    lanes: dict[str, TrackedFrame] = {}
    video = AnnotatedVideo(args.video, fps=args.fps) if args.video else None
    try:
        for item in reader:
            frame = item.frame
            if tracker is None:
                drawn = _raw_output(item)
            else:
                try:
                    result = tracker.update(item.maps)
                except InvalidInputError as error:
                    reader.reject(item, error)
                    continue
                drawn = slotted_lanes(result)
            tracked = TrackedFrame(tuple(drawn), item.map_size, frame.camera_size)
            lanes[frame.name] = tracked
            if video is not None:
                raw = original_lanes(item.maps, frame.exist, frame.camera_size)
                video.add(frame, item.map_size, [lane.points for lane in tracked.lanes], raw)
    except BaseException:
        if video is not None:
            video.discard()  # no half video; a previous file stays
        raise
    if video is not None:
        video.close()
    _report_issues(reader.issues)
    if not lanes:
        _warn(f"{reader.clip_dir}: no frame could be processed")
        return EXIT_NOTHING_PROCESSED
    out = write_lanes_json(args.out, lanes, preset=args.preset)
    print(
        f"{out}: {len(lanes)} frames tracked ({args.preset}), "
        f"{len(reader.issues)} skipped for a bad file"
    )
    if video is not None:
        print(f"{video.path}: {video.frames_written} annotated frames ({video.codec})")
    if args.lines_out:
        files = write_culane_lines(args.lines_out, lanes)
        print(f"{args.lines_out}: {len(files)} CULane .lines.txt files (image pixels)")
    return EXIT_OK


def _eval(args: argparse.Namespace, argv: Sequence[str]) -> int:
    root = _directory(args.data_dir)
    try:
        methods = all_methods(args.methods, args.ablate)
        metrics = evaluate.parse_metrics(args.metric)
    except ValueError as error:  # MethodError is one
        raise UsageError(str(error)) from None
    lanes_dir = None
    if args.lanes:
        lanes_dir = _directory(args.lanes)
        # on lane input the untracked baseline is the detector's own lanes
        methods = [
            dataclasses.replace(m, label=DETECTOR) if m.preset is None else m for m in methods
        ]
    result = evaluate.evaluate_dataset(
        root,
        methods,
        jobs=args.jobs,
        progress=not args.no_progress,
        metrics=metrics,
        lanes_dir=lanes_dir,
    )
    _report_issues(result.issues)
    if not result.clips:
        _warn(f"{root}: no clip (folder with *_1_avg.png maps) found")
        return EXIT_NOTHING_PROCESSED
    print(report.format_table(result))
    written = report.write_outputs(result, args.out, command=[PROG, *argv])
    print("wrote " + ", ".join(str(path) for path in written))
    if result.frames_processed == 0:
        _warn("no frame could be processed")
        return EXIT_NOTHING_PROCESSED
    return EXIT_OK


def _bench(args: argparse.Namespace) -> int:
    clip = _directory(args.clip_dir)
    dtypes = [d.strip() for d in args.dtypes.split(",") if d.strip()]
    if not dtypes or any(d not in bench.DTYPES for d in dtypes):
        raise UsageError(f"--dtypes {args.dtypes!r}: choose from {','.join(bench.DTYPES)}")
    try:
        result = bench.run_bench(
            clip,
            repeats=args.repeats,
            decode_repeats=args.decode_repeats,
            max_frames=args.frames,
            preset=args.preset,
            dtypes=dtypes,
            progress=not args.no_progress,
            cold_rounds=args.cold_rounds,
        )
    except ValueError as error:
        _warn(str(error))
        return EXIT_NOTHING_PROCESSED
    _report_issues(result.issues)
    print(bench.format_bench(result))
    if args.json:
        print(f"wrote {bench.write_bench_json(result, args.json)}")
    return EXIT_OK


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status (see the module docstring).

    Parameters
    ----------
    argv : sequence of str, optional
        The arguments after the program name (default: ``sys.argv[1:]``).
    """
    args_list = list(sys.argv[1:] if argv is None else argv)
    parser = build_parser()
    try:
        args = parser.parse_args(args_list)
    except SystemExit as stop:  # argparse exits on --help (0) and on usage errors (2)
        return int(stop.code) if isinstance(stop.code, int) else EXIT_USAGE
    try:
        if args.command == "track":
            status = _track(args)
        elif args.command == "eval":
            status = _eval(args, args_list)
        else:
            status = _bench(args)
        sys.stdout.flush()
        return status
    except BrokenPipeError:
        return stdout_closed()
    except UsageError as error:
        args.subparser.print_usage(sys.stderr)
        _warn(f"error: {error}")
        return EXIT_USAGE
    except ClipFormatError as error:  # the clip folder itself cannot be read
        _warn(f"error: {error}")
        return EXIT_NOTHING_PROCESSED
    except OSError as error:
        _warn(f"error: {error}")
        return EXIT_NOTHING_PROCESSED


if __name__ == "__main__":
    sys.exit(main())
