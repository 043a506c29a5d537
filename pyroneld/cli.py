"""The ``pyroneld`` command: track a clip, evaluate methods on a dataset, benchmark the core.

``pyroneld track CLIP_DIR --out lanes.json [--preset P] [--video out.mp4] [--lines-out DIR]``
    Run a tracker over a clip in frame order; write lanes.json (every lane with its side and
    CULane slot, map pixels, the map and image sizes: :func:`pyroneld.tracking.write_lanes_json`),
    optionally an annotated MP4 (H.264) and CULane ``.lines.txt`` files in image pixels.
``pyroneld eval DATA_DIR [--methods original,roneld,roneldv2] [--ablate KNOB=V1,V2 ...]``
    The papers' tables (accuracy at IoU 0.3 / 0.4 / 0.5 and precision) over every clip
    under DATA_DIR, printed and saved as CSV, JSON and PNG plots in ``--out``;
    ``--metric active,culane-f1`` adds CULane's F1 over all lanes.
``pyroneld bench CLIP_DIR [--repeats R] [--json out.json]``
    Per-frame C core, Python call, PNG decoding and streaming-pass (floor) timings.

Exit codes: 0 success (bad files are reported on stderr and counted, they do not fail a
run), 1 nothing could be processed (or the clip folder cannot be read), 2 usage error (bad
arguments: a number that is not finite or outside its stated range, a missing directory),
141 stdout closed by its reader. Every output file is written atomically.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path

from pyroneld import __version__, bench, evaluate, report
from pyroneld.argtypes import float_in, int_in, stdout_closed
from pyroneld.baseline import original_lanes
from pyroneld.config import PRESETS
from pyroneld.culane import ClipFormatError
from pyroneld.errors import InvalidInputError
from pyroneld.methods import all_methods
from pyroneld.tracker import Tracker
from pyroneld.tracking import (
    ClipReader,
    TrackedFrame,
    slotted_lanes,
    write_culane_lines,
    write_lanes_json,
)
from pyroneld.video import DEFAULT_FPS, MAX_FPS, AnnotatedVideo

__all__ = ["EXIT_NOTHING_PROCESSED", "EXIT_OK", "EXIT_USAGE", "build_parser", "main"]

EXIT_OK = 0
EXIT_NOTHING_PROCESSED = 1
#: argparse's own exit status for usage errors.
EXIT_USAGE = 2

DEFAULT_METHODS = "original,roneld,roneldv2"
DEFAULT_METRICS = evaluate.METRIC_ACTIVE
DEFAULT_EVAL_OUT = "eval_out"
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

    track = sub.add_parser("track", help="track a clip, write lanes.json (and an MP4)")
    track.add_argument("clip_dir", metavar="CLIP_DIR", help="a CULane-layout clip folder")
    track.add_argument("--out", required=True, metavar="LANES_JSON", help="lanes output file")
    track.add_argument("--preset", choices=presets, default="roneldv2", help="tracker preset")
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

    ev = sub.add_parser("eval", help="accuracy and precision tables over a dataset")
    ev.add_argument("data_dir", metavar="DATA_DIR", help="folder searched for clips")
    ev.add_argument(
        "--methods",
        default=DEFAULT_METHODS,
        help="comma-separated among original, roneld, roneldv2 (default: %(default)s)",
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
        "--jobs",
        type=int_in(1, MAX_JOBS),
        default=None,
        help=f"worker processes, one clip each, 1..{MAX_JOBS} (default: all cores)",
    )
    ev.add_argument(
        "--out", default=DEFAULT_EVAL_OUT, metavar="DIR", help="output folder (%(default)s/)"
    )
    ev.add_argument("--no-progress", action="store_true", help="no progress bar")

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
    be.add_argument("--preset", choices=presets, default="roneldv2", help="tracker preset")
    be.add_argument(
        "--dtypes",
        default=",".join(bench.DTYPES),
        help="inputs to time, comma-separated (default: %(default)s)",
    )
    be.add_argument("--json", metavar="FILE", help="also write the figures as JSON")
    be.add_argument("--no-progress", action="store_true", help="no progress bar")
    for command in (track, ev, be):  # usage errors found after parsing print this usage
        command.set_defaults(subparser=command)
    return parser


def _track(args: argparse.Namespace) -> int:
    reader = ClipReader(_directory(args.clip_dir))
    if not reader.names:
        _warn(f"{reader.clip_dir}: no probability maps (*_avg.png) in this folder")
        return EXIT_NOTHING_PROCESSED
    tracker = Tracker(preset=args.preset)
    lanes: dict[str, TrackedFrame] = {}
    video = AnnotatedVideo(args.video, fps=args.fps) if args.video else None
    try:
        for item in reader:
            try:
                result = tracker.update(item.maps)
            except InvalidInputError as error:
                reader.reject(item, error)
                continue
            tracked = TrackedFrame(
                tuple(slotted_lanes(result)), item.map_size, item.frame.camera_size
            )
            lanes[item.frame.name] = tracked
            if video is not None:
                raw = original_lanes(item.maps, item.frame.exist, item.frame.camera_size)
                video.add(item.frame, item.map_size, [lane.points for lane in tracked.lanes], raw)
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
    result = evaluate.evaluate_dataset(
        root, methods, jobs=args.jobs, progress=not args.no_progress, metrics=metrics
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
