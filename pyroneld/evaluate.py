"""Dataset runs: every method on every clip under a folder, scored with the papers' metric.

Each clip is one task: a worker reads and decodes the clip's frames in order (through
:class:`pyroneld.clip.ClipReader`), gives each frame to every method (fresh trackers
per clip) and scores the lanes with :class:`pyroneld.metrics.LaneMetric` (spec section 4).
Tasks run in a :class:`concurrent.futures.ProcessPoolExecutor` when ``jobs > 1``; the
clips' metrics are merged in clip order, so the figures do not depend on ``jobs``.
A frame with a bad file is skipped for every method and reported with the file's path;
the run goes on. With ``metrics`` holding :data:`METRIC_CULANE_F1`, every frame is also
scored with CULane's F1 over all lanes in image pixels (:mod:`pyroneld.culane_f1`, the
lanes from :mod:`pyroneld.image_lanes`).
A clip whose task fails as a whole (an exception, or its worker process
killed by a signal, which breaks the pool) is reported and its frames counted as skipped;
the other clips' results are kept: after a broken pool the clips without a result are run
again, each in a fresh worker of its own, so one crashing clip cannot take the others down.
"""

from __future__ import annotations

import multiprocessing
import os
from collections.abc import Callable, Sequence
from concurrent.futures import Future, ProcessPoolExecutor, as_completed
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass, field
from pathlib import Path

from pyroneld import culane
from pyroneld.clip import ClipFrame, ClipReader, frame_names
from pyroneld.culane_f1 import CulaneF1
from pyroneld.detections import (
    CULANE_LINES_SUFFIX,
    DetectedFrame,
    DetectionFormatError,
    read_culane_lines,
)
from pyroneld.errors import InvalidInputError
from pyroneld.methods import LanePoints, MethodRunner, MethodSpec
from pyroneld.metrics import LaneMetric
from pyroneld.optional import require

tqdm = require("tqdm", "tools").tqdm

__all__ = [
    "METRICS",
    "METRIC_ACTIVE",
    "METRIC_CULANE_F1",
    "ClipOutcome",
    "DatasetResult",
    "evaluate_clip",
    "evaluate_dataset",
    "parse_metrics",
]

#: The papers' active-lane accuracy and precision (:mod:`pyroneld.metrics`).
METRIC_ACTIVE = "active"
#: CULane's benchmark F1 over all lanes (:mod:`pyroneld.culane_f1`).
METRIC_CULANE_F1 = "culane-f1"
#: Metrics a run can report, in table order.
METRICS: tuple[str, ...] = (METRIC_ACTIVE, METRIC_CULANE_F1)

#: Worker processes are started with "spawn": a clean interpreter per worker, no state
#: inherited from the parent (OpenCV's and OpenMP's thread pools do not survive fork).
POOL_START_METHOD = "spawn"


@dataclass
class ClipOutcome:
    """What one clip task returns (picklable).

    Attributes
    ----------
    clip : pathlib.Path
        The clip folder.
    metrics : dict of str to LaneMetric
        One per method label.
    frames_total, frames_processed : int
        Frames found in the folder and frames given to the methods.
    issues : list of str
        One message per skipped frame, naming the bad file.
    f1 : dict of str to CulaneF1
        One per method label when CULane F1 was asked for, else empty.
    """

    clip: Path
    metrics: dict[str, LaneMetric]
    frames_total: int = 0
    frames_processed: int = 0
    issues: list[str] = field(default_factory=list)
    f1: dict[str, CulaneF1] = field(default_factory=dict)

    @property
    def frames_bad(self) -> int:
        """Frames skipped because of a bad file."""
        return self.frames_total - self.frames_processed


def evaluate_clip(
    clip: Path,
    methods: Sequence[MethodSpec],
    on_progress: Callable[[int], object] | None = None,
    metrics: Sequence[str] = (METRIC_ACTIVE,),
    lanes_dir: Path | None = None,
) -> ClipOutcome:
    """Run every method over one clip in frame order and score it.

    Parameters
    ----------
    clip : pathlib.Path
        The clip folder.
    methods : sequence of MethodSpec
        The rows; each gets a fresh tracker for this clip.
    on_progress : callable, optional
        Called with the number of frames handled (readable or not) since the last call.
    metrics : sequence of str, optional
        :data:`METRICS` to compute; the active-lane metric is always kept (it counts the
        frames), CULane F1 only when asked for.
    lanes_dir : pathlib.Path, optional
        A lane-output detector's predictions for this clip, ``NNNNN.lines.txt`` per frame
        (camera-image pixels): trackers run on them instead of the maps. A frame without
        a file is a frame in which the detector found nothing.

    Returns
    -------
    ClipOutcome
        Per-method metrics, frame counts and the bad-file messages.
    """
    reader = ClipReader(clip)
    runners = [spec.make_runner() for spec in methods]
    outcome = ClipOutcome(
        clip=clip,
        metrics={spec.label: LaneMetric() for spec in methods},
        frames_total=len(reader),
        issues=reader.issues,
    )
    if METRIC_CULANE_F1 in metrics:
        outcome.f1 = {spec.label: CulaneF1() for spec in methods}
    reported = 0
    for item in reader:
        lanes = []
        try:
            detected = _detected(lanes_dir, item.frame.name)
            for runner in runners:
                lanes.append(runner.lanes(item, detected))
        except InvalidInputError as error:
            reader.reject(item, error)
        except DetectionFormatError as error:
            reader.issues.append(f"{error} (frame skipped)")
        else:
            _score_frame(outcome, methods, runners, lanes, item)
        if on_progress is not None:
            on_progress(reader.handled - reported)
            reported = reader.handled
    if on_progress is not None and reader.handled > reported:
        on_progress(reader.handled - reported)
    return outcome


def _score_frame(
    outcome: ClipOutcome,
    methods: Sequence[MethodSpec],
    runners: Sequence[MethodRunner],
    lanes: Sequence[Sequence[LanePoints]],
    item: ClipFrame,
) -> None:
    """Add one processed frame's lanes, method by method, to the clip's metrics."""
    for spec, runner, predictions in zip(methods, runners, lanes, strict=True):
        outcome.metrics[spec.label].add_frame(
            item.frame.lanes,
            predictions,
            camera_size=item.frame.camera_size,
            map_size=item.map_size,
        )
        if outcome.f1:
            outcome.f1[spec.label].add_frame(runner.image_lanes, item.frame.lanes)
    outcome.frames_processed += 1


def _detected(lanes_dir: Path | None, name: str) -> DetectedFrame | None:
    """The detector's lanes of frame ``name`` (empty without a file), or None without
    ``lanes_dir``."""
    if lanes_dir is None:
        return None
    path = lanes_dir / (name + CULANE_LINES_SUFFIX)
    if not path.is_file():
        return DetectedFrame(name=name, lanes=(), slots=())
    return read_culane_lines(path)


def clip_lanes_dir(lanes_root: Path, data_dir: Path, clip: Path) -> Path:
    """Where a clip's predictions are: the clip's path relative to the dataset root, under
    ``lanes_root`` (CULane's prediction tree mirrors the dataset's)."""
    return lanes_root / clip.relative_to(data_dir)


@dataclass
class DatasetResult:
    """A dataset run: merged metrics and the frame counts of every clip.

    Attributes
    ----------
    data_dir : pathlib.Path
        The dataset root.
    methods : list of MethodSpec
        The rows, in order.
    clips : list of ClipOutcome
        One per clip, in sorted clip order.
    metrics : dict of str to LaneMetric
        Per method label, all clips merged (in clip order).
    f1 : dict of str to CulaneF1
        Per method label, CULane F1 of all clips (empty when not asked for).
    metric_names : tuple of str
        The :data:`METRICS` the run reports.
    """

    data_dir: Path
    methods: list[MethodSpec]
    clips: list[ClipOutcome]
    metrics: dict[str, LaneMetric]
    f1: dict[str, CulaneF1] = field(default_factory=dict)
    metric_names: tuple[str, ...] = (METRIC_ACTIVE,)

    @property
    def frames_total(self) -> int:
        """Frames found."""
        return sum(c.frames_total for c in self.clips)

    @property
    def frames_processed(self) -> int:
        """Frames given to the methods."""
        return sum(c.frames_processed for c in self.clips)

    @property
    def frames_bad(self) -> int:
        """Frames skipped for a bad file (missing, corrupt, mismatched size)."""
        return sum(c.frames_bad for c in self.clips)

    @property
    def frames_no_truth(self) -> int:
        """Processed frames without ground truth (not scored; counted by LaneMetric)."""
        first = next(iter(self.metrics.values()), None)
        return 0 if first is None else first.num_skipped

    @property
    def issues(self) -> list[str]:
        """Every bad-file message, clip by clip."""
        return [issue for c in self.clips for issue in c.issues]


def parse_metrics(text: str) -> tuple[str, ...]:
    """Parse ``--metric``: comma-separated among :data:`METRICS`, returned in table order.

    Raises
    ------
    ValueError
        An unknown or empty name.
    """
    names = {name.strip().lower() for name in text.split(",")}
    unknown = sorted(names - set(METRICS))
    if unknown:
        raise ValueError(f"unknown metric {unknown[0]!r} in {text!r}; choose from {list(METRICS)}")
    return tuple(name for name in METRICS if name in names)


def _failed_clip(clip: Path, methods: Sequence[MethodSpec], reason: str) -> ClipOutcome:
    """The outcome of a clip whose task failed: no frame processed, every frame counted."""
    try:
        total = len(frame_names(clip))
    except culane.ClipFormatError:
        total = 0
    return ClipOutcome(
        clip=clip,
        metrics={spec.label: LaneMetric() for spec in methods},
        f1={spec.label: CulaneF1() for spec in methods},
        frames_total=total,
        issues=[
            f"{clip}: the clip could not be evaluated ({reason}); its {total} frames "
            "are counted as skipped"
        ],
    )


def _reason(error: BaseException) -> str:
    return f"{type(error).__name__}: {error}"


def _run_isolated(
    clip: Path,
    methods: Sequence[MethodSpec],
    context: multiprocessing.context.BaseContext,
    metrics: Sequence[str],
    lanes_dir: Path | None,
) -> ClipOutcome:
    """One clip in a fresh single-worker pool (after a broken pool: find the crashing clip)."""
    with ProcessPoolExecutor(max_workers=1, mp_context=context) as pool:
        try:
            future = pool.submit(
                evaluate_clip, clip, list(methods), None, tuple(metrics), lanes_dir
            )
            return future.result()
        except BrokenProcessPool:
            return _failed_clip(clip, methods, "its worker process died (a crash or a signal)")
        except Exception as error:  # the task's own exception, reported per clip
            return _failed_clip(clip, methods, _reason(error))


def _pool_jobs(jobs: int | None, clips: int) -> int:
    """Worker count: ``jobs`` (default: every core), at most one per clip."""
    wanted = jobs if jobs is not None else (os.cpu_count() or 1)
    if wanted < 1:
        raise ValueError(f"jobs must be at least 1, got {wanted}")
    return max(1, min(wanted, clips))


def evaluate_dataset(
    data_dir: str | os.PathLike[str],
    methods: Sequence[MethodSpec],
    *,
    jobs: int | None = None,
    progress: bool = True,
    metrics: Sequence[str] = (METRIC_ACTIVE,),
    lanes_dir: str | os.PathLike[str] | None = None,
) -> DatasetResult:
    """Evaluate every method on every clip under ``data_dir``.

    Parameters
    ----------
    data_dir : path-like
        A dataset root; every folder under it holding ``*_1_avg.png`` maps is a clip
        (:func:`pyroneld.culane.find_clips`).
    methods : sequence of MethodSpec
        The rows of the tables.
    jobs : int, optional
        Worker processes (default: ``os.cpu_count()``); 1 runs in this process.
    progress : bool, optional
        Show a tqdm progress bar over frames on stderr.
    metrics : sequence of str, optional
        :data:`METRICS` to report (default: the active-lane metric only).
    lanes_dir : path-like, optional
        A lane-output detector's ``.lines.txt`` predictions, a tree that mirrors
        ``data_dir`` (see :func:`evaluate_clip`).

    Returns
    -------
    DatasetResult
        Merged metrics, frame counts and bad-file messages.

    Raises
    ------
    FileNotFoundError
        ``data_dir`` is not a directory.
    """
    root = Path(data_dir)
    wanted = _known_metrics(metrics)
    clips = culane.find_clips(root)
    clip_lanes = _clip_lanes_dirs(root, clips, lanes_dir)
    workers = _pool_jobs(jobs, len(clips))
    total = sum(len(frame_names(clip)) for clip in clips)
    with tqdm(total=total, desc="eval", unit="frame", disable=not progress) as bar:
        if workers == 1:
            outcomes = _evaluate_here(clips, methods, wanted, clip_lanes, bar.update)
        else:
            outcomes = _evaluate_in_pool(clips, methods, wanted, clip_lanes, workers, bar.update)
    return _dataset_result(root, methods, outcomes, wanted)


def _known_metrics(metrics: Sequence[str]) -> tuple[str, ...]:
    """``metrics`` in table order; ValueError for a name not in :data:`METRICS`."""
    wanted = tuple(name for name in METRICS if name in metrics)
    if len(wanted) != len(set(metrics)):
        raise ValueError(f"unknown metric in {list(metrics)}; choose from {list(METRICS)}")
    return wanted


def _clip_lanes_dirs(
    root: Path, clips: Sequence[Path], lanes_dir: str | os.PathLike[str] | None
) -> list[Path | None]:
    """Each clip's predictions folder under ``lanes_dir`` (all None without it)."""
    lanes_root = None if lanes_dir is None else Path(lanes_dir)
    if lanes_root is not None and not lanes_root.is_dir():
        raise FileNotFoundError(f"{lanes_root}: no such directory")
    return [
        None if lanes_root is None else clip_lanes_dir(lanes_root, root, clip) for clip in clips
    ]


def _evaluate_here(
    clips: Sequence[Path],
    methods: Sequence[MethodSpec],
    wanted: tuple[str, ...],
    clip_lanes: Sequence[Path | None],
    on_progress: Callable[[int], object],
) -> list[ClipOutcome | None]:
    """Every clip in this process, in order; a clip that raises is reported as failed."""
    outcomes: list[ClipOutcome | None] = [None] * len(clips)
    for i, clip in enumerate(clips):
        try:
            outcomes[i] = evaluate_clip(
                clip,
                methods,
                on_progress=on_progress,
                metrics=wanted,
                lanes_dir=clip_lanes[i],
            )
        except Exception as error:  # reported per clip; the other clips go on
            outcomes[i] = _failed_clip(clip, methods, _reason(error))
    return outcomes


def _evaluate_in_pool(
    clips: Sequence[Path],
    methods: Sequence[MethodSpec],
    wanted: tuple[str, ...],
    clip_lanes: Sequence[Path | None],
    workers: int,
    on_progress: Callable[[int], object],
) -> list[ClipOutcome | None]:
    """Every clip in a pool of ``workers`` processes, one task each; the clips a broken pool
    left without a result run again, each in a fresh worker (:func:`_run_isolated`)."""
    outcomes: list[ClipOutcome | None] = [None] * len(clips)
    context = multiprocessing.get_context(POOL_START_METHOD)
    orphans: list[int] = []
    with ProcessPoolExecutor(max_workers=workers, mp_context=context) as pool:
        futures: dict[Future[ClipOutcome], int] = {
            pool.submit(evaluate_clip, clip, list(methods), None, wanted, clip_lanes[i]): i
            for i, clip in enumerate(clips)
        }
        for future in as_completed(futures):
            i = futures[future]
            try:
                outcome = future.result()
            except BrokenProcessPool:  # some worker died: which clip is not known
                orphans.append(i)
                continue
            except Exception as error:
                outcome = _failed_clip(clips[i], methods, _reason(error))
            outcomes[i] = outcome
            on_progress(outcome.frames_total)
    for i in sorted(orphans):
        outcome = _run_isolated(clips[i], methods, context, wanted, clip_lanes[i])
        outcomes[i] = outcome
        on_progress(outcome.frames_total)
    return outcomes


def _dataset_result(
    root: Path,
    methods: Sequence[MethodSpec],
    outcomes: Sequence[ClipOutcome | None],
    wanted: tuple[str, ...],
) -> DatasetResult:
    """The clips' outcomes, their metrics merged in clip order."""
    done = [outcome for outcome in outcomes if outcome is not None]
    merged = {
        spec.label: LaneMetric.merged(outcome.metrics[spec.label] for outcome in done)
        for spec in methods
    }
    f1 = (
        {
            spec.label: CulaneF1.merged(outcome.f1[spec.label] for outcome in done)
            for spec in methods
        }
        if METRIC_CULANE_F1 in wanted
        else {}
    )
    return DatasetResult(
        data_dir=root,
        methods=list(methods),
        clips=done,
        metrics=merged,
        f1=f1,
        metric_names=wanted or (METRIC_ACTIVE,),
    )
