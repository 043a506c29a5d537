"""One Tracker shared by threads: a second concurrent call raises ConcurrentUseError.

``update`` runs the C library without the GIL; two threads inside it at once would corrupt
the tracker (before: SIGSEGV, "double free or corruption", unknown statuses). The calls
are now guarded: a call made while another is running raises, and the state stays that of
the calls that ran (one frame each). The threads run in a subprocess so that a crash is a
test failure, not a dead test run.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path
from types import ModuleType

import numpy as np
import pytest

from pyroneld import ConcurrentUseError, GeometryError, StateError, Tracker, _bench


def run_python(
    script: str, maps: np.ndarray, tmp: Path, *args: str
) -> subprocess.CompletedProcess[str]:
    """Run ``script`` in a fresh interpreter (a crash is a failed test), maps in ``maps.npy``."""
    np.save(tmp / "maps.npy", maps)
    return subprocess.run(
        [sys.executable, "-c", script, *args],
        cwd=tmp,
        capture_output=True,
        text=True,
        timeout=300,
        env={**os.environ, "PYTHONFAULTHANDLER": "1"},
    )


HAMMER = """
import sys, threading
import numpy as np
from pyroneld import ConcurrentUseError, Tracker, _bench
maps = np.load("maps.npy")
fmaps = maps.astype(np.float32) / 255.0
t = Tracker()
ok = [0] * 4
refused = [0] * 4
other = []
def work(k):
    for i in range(150):
        try:
            if i % 25 == 24:
                t.reset()
                continue
            if i % 7 == 3:
                t.tracks
                continue
            if i % 11 == 5:  # the benchmark's timer runs the core under the same guard
                _bench.time_core(t, maps, repeats=3)
                continue
            t.update(fmaps if (i + k) % 2 else maps)
            ok[k] += 1
        except ConcurrentUseError:
            refused[k] += 1
        except BaseException as e:
            other.append(repr(e))
threads = [threading.Thread(target=work, args=(k,)) for k in range(int(sys.argv[1]))]
for th in threads: th.start()
for th in threads: th.join()
assert not other, other
r = t.update(maps)
assert r.left is not None and r.right is not None
assert all(np.isfinite(l.weight) for l in t.tracks)
print(sum(ok), sum(refused))
"""


def test_threads_hammering_one_tracker_never_crash(kit: ModuleType, tmp_path: Path) -> None:
    for n_threads in (2, 4):
        proc = run_python(HAMMER, kit.ridge_maps(), tmp_path, str(n_threads))
        assert proc.returncode == 0, proc.stderr
        n_ok, _n_refused = (int(v) for v in proc.stdout.split())
        assert n_ok > 0


def test_concurrent_use_error_is_a_state_error() -> None:
    assert issubclass(ConcurrentUseError, StateError)
    assert issubclass(ConcurrentUseError, RuntimeError)


def test_results_of_a_shared_tracker_are_those_of_serial_calls(kit: ModuleType) -> None:
    """Every call that was not refused counts as one frame, as if the calls were serial."""
    import threading

    maps = kit.ridge_maps()
    t = Tracker()
    done = []
    lock = threading.Lock()

    def work() -> None:
        for _ in range(40):
            try:
                t.update(maps)
            except ConcurrentUseError:
                continue
            with lock:
                done.append(1)

    threads = [threading.Thread(target=work) for _ in range(3)]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    assert t.frame == len(done)
    serial = Tracker()
    for _ in range(len(done)):
        ref = serial.update(maps)
    got = t.update(maps)
    ref = serial.update(maps)
    assert (got.left.a, got.left.b, got.right.a, got.right.b) == (
        ref.left.a,
        ref.left.b,
        ref.right.a,
        ref.right.b,
    )


MUTATE = """
import threading
import numpy as np
from pyroneld import Tracker, MapValueError
fmaps = np.load("maps.npy").astype(np.float32) / 255.0
t = Tracker()
stop = threading.Event()
def flip():
    # NaN in and out of the ridges while the tracker reads the same array without the GIL
    flat = fmaps.reshape(-1)
    idx = np.flatnonzero(flat > 0.5)[::7]
    while not stop.is_set():
        flat[idx] = np.nan
        flat[idx] = 0.9
th = threading.Thread(target=flip)
th.start()
n_ok = n_bad = 0
for _ in range(300):
    try:
        r = t.update(fmaps)
    except MapValueError:
        n_bad += 1
        continue
    n_ok += 1
    for lane in r.lanes:
        if lane is not None:
            vals = [lane.a, lane.b, lane.weight, lane.confidence, lane.sigma,
                    lane.top_y, lane.bottom_y]
            assert all(np.isfinite(v) for v in vals), lane
            assert np.isfinite(lane.points).all(), lane
    for tr in t.tracks:
        assert np.isfinite(tr.weight) and np.isfinite(tr.confidence), tr
stop.set()
th.join()
print(n_ok, n_bad)
"""


def test_maps_changed_by_another_thread_during_update_let_no_nan_in(
    kit: ModuleType, tmp_path: Path
) -> None:
    proc = run_python(MUTATE, kit.ridge_maps(), tmp_path)
    assert proc.returncode == 0, proc.stderr
    n_ok, n_bad = (int(v) for v in proc.stdout.split())
    assert n_ok + n_bad == 300


def test_the_benchmark_timer_releases_the_tracker(kit: ModuleType) -> None:
    """``_bench.time_core`` takes the tracker's guard and gives it back, also when the core
    refuses the frame, so the tracker stays usable."""
    tracker, maps = Tracker(), kit.ridge_maps()
    assert len(_bench.time_core(tracker, maps, repeats=2)) == 2
    assert tracker.update(maps).frame == 3  # not refused: the guard was given back
    other = np.ascontiguousarray(maps[:, : maps.shape[1] // 2])  # not the clip's geometry
    with pytest.raises(GeometryError):
        _bench.time_core(tracker, other, repeats=1)
    assert tracker.update(maps).frame == 4


def test_the_walk_timers_track_the_frames_and_release_the_tracker(kit: ModuleType) -> None:
    """``_bench.time_core_walk`` tracks the frames as a clip, one time per frame, and gives
    the guard back also when a frame is refused (the frames after it are not tracked);
    ``time_stream_walk`` times one pass per frame."""
    tracker, maps = Tracker(), kit.ridge_maps()
    times = _bench.time_core_walk(tracker, [maps, maps, maps])
    assert times.shape == (3,) and bool(np.all(times > 0))
    assert tracker.update(maps).frame == 4  # the three were tracked, the guard given back
    other = np.ascontiguousarray(maps[:, : maps.shape[1] // 2])  # not the clip's geometry
    with pytest.raises(GeometryError):
        _bench.time_core_walk(tracker, [maps, other, maps])
    assert tracker.update(maps).frame == 6  # the frame before the refused one was tracked
    assert _bench.time_core_walk(tracker, []).shape == (0,)
    assert _bench.time_stream_walk([maps, other]).shape == (2,)
