"""Dataset runs: every method on every clip under a folder, scored with the papers' metric.

Each clip is one task: a worker reads and decodes the clip's frames in order (through
:class:`pyroneld.tracking.ClipReader`), gives each frame to every method (fresh trackers
per clip) and scores the lanes with :class:`pyroneld.metrics.LaneMetric` (spec section 4).
Tasks run in a :class:`concurrent.futures.ProcessPoolExecutor` when ``jobs > 1``; the
clips' metrics are merged in clip order, so the figures do not depend on ``jobs``.
A frame with a bad file is skipped for every method and reported with the file's path;
the run goes on. A clip whose task fails as a whole (an exception, or its worker process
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

from tqdm import tqdm

from pyroneld import culane
from pyroneld.errors import InvalidInputError
from pyroneld.methods import MethodSpec
from pyroneld.metrics import LaneMetric
from pyroneld.tracking import ClipReader, frame_names

__all__ = ["ClipOutcome", "DatasetResult", "evaluate_clip", "evaluate_dataset"]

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
    """

    clip: Path
    metrics: dict[str, LaneMetric]
    frames_total: int = 0
    frames_processed: int = 0
    issues: list[str] = field(default_factory=list)

    @property
    def frames_bad(self) -> int:
        """Frames skipped because of a bad file."""
        return self.frames_total - self.frames_processed


def evaluate_clip(
    clip: Path, methods: Sequence[MethodSpec], on_progress: Callable[[int], object] | None = None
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
    reported = 0
    for item in reader:
        lanes = []
        try:
            for runner in runners:
                lanes.append(runner.lanes(item))
        except InvalidInputError as error:
            reader.reject(item, error)
        else:
            for spec, predictions in zip(methods, lanes, strict=True):
                outcome.metrics[spec.label].add_frame(
                    item.frame.lanes,
                    predictions,
                    camera_size=item.frame.camera_size,
                    map_size=item.map_size,
                )
            outcome.frames_processed += 1
        if on_progress is not None:
            on_progress(reader.handled - reported)
            reported = reader.handled
    if on_progress is not None and reader.handled > reported:
        on_progress(reader.handled - reported)
    return outcome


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
    """

    data_dir: Path
    methods: list[MethodSpec]
    clips: list[ClipOutcome]
    metrics: dict[str, LaneMetric]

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


def _failed_clip(clip: Path, methods: Sequence[MethodSpec], reason: str) -> ClipOutcome:
    """The outcome of a clip whose task failed: no frame processed, every frame counted."""
    try:
        total = len(frame_names(clip))
    except culane.ClipFormatError:
        total = 0
    return ClipOutcome(
        clip=clip,
        metrics={spec.label: LaneMetric() for spec in methods},
        frames_total=total,
        issues=[
            f"{clip}: the clip could not be evaluated ({reason}); its {total} frames "
            "are counted as skipped"
        ],
    )


def _reason(error: BaseException) -> str:
    return f"{type(error).__name__}: {error}"


def _run_isolated(
    clip: Path, methods: Sequence[MethodSpec], context: multiprocessing.context.BaseContext
) -> ClipOutcome:
    """One clip in a fresh single-worker pool (after a broken pool: find the crashing clip)."""
    with ProcessPoolExecutor(max_workers=1, mp_context=context) as pool:
        try:
            return pool.submit(evaluate_clip, clip, list(methods)).result()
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
    clips = culane.find_clips(root)
    workers = _pool_jobs(jobs, len(clips))
    total = sum(len(frame_names(clip)) for clip in clips)
    outcomes: list[ClipOutcome | None] = [None] * len(clips)
    with tqdm(total=total, desc="eval", unit="frame", disable=not progress) as bar:
        if workers == 1:
            for i, clip in enumerate(clips):
                try:
                    outcomes[i] = evaluate_clip(clip, methods, on_progress=bar.update)
                except Exception as error:  # reported per clip; the other clips go on
                    outcomes[i] = _failed_clip(clip, methods, _reason(error))
        else:
            context = multiprocessing.get_context(POOL_START_METHOD)
            orphans: list[int] = []
            with ProcessPoolExecutor(max_workers=workers, mp_context=context) as pool:
                futures: dict[Future[ClipOutcome], int] = {
                    pool.submit(evaluate_clip, clip, list(methods)): i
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
                    bar.update(outcome.frames_total)
            for i in sorted(orphans):
                outcome = _run_isolated(clips[i], methods, context)
                outcomes[i] = outcome
                bar.update(outcome.frames_total)
    done = [outcome for outcome in outcomes if outcome is not None]
    merged = {
        spec.label: LaneMetric.merged(outcome.metrics[spec.label] for outcome in done)
        for spec in methods
    }
    return DatasetResult(data_dir=root, methods=list(methods), clips=done, metrics=merged)
