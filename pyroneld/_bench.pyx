# _bench.pyx - benchmark timers: roneld_process and one streaming pass over the maps
# (_floor.c), each timed in C without Python in the timed region (used by pyroneld.bench).
# The maps conversion, the tracker core and the status check come from _core (cimported
# through _core.pxd).
# cython: language_level=3

from cpython.mem cimport PyMem_Free, PyMem_Malloc
from posix.time cimport clock_gettime, timespec, CLOCK_MONOTONIC

from pyroneld._roneld cimport *
from pyroneld._core cimport _Maps, _TrackerCore, _check, _make_maps, _map_to_image

import numpy as np

cdef extern from "_floor.h" nogil:
    float pyroneld_floor_pass(const roneld_maps_t *maps)


def stream_max(maps, str layout="chw"):
    """One streaming pass over every map element (the benchmark floor): the maximum."""
    cdef _Maps mp = _make_maps(maps, layout)
    cdef float out
    with nogil:
        out = pyroneld_floor_pass(&mp.m)
    return out


cdef inline double _now() noexcept nogil:
    cdef timespec ts
    clock_gettime(CLOCK_MONOTONIC, &ts)
    return ts.tv_sec + 1e-9 * ts.tv_nsec


cdef object _core_times(_TrackerCore tracker, const roneld_maps_t *descs, Py_ssize_t n,
                        Py_ssize_t step, str what):
    """The wall time of n roneld_process calls on descs[0], descs[step], ..., (step 0: the
    same frame each time), in C with nothing between two calls, under the tracker's guard
    (ConcurrentUseError while another call runs on it); stops at the first refused frame and
    raises its status."""
    cdef double[::1] out = np.empty(max(n, 0), dtype=np.float64)
    cdef roneld_result_t res
    cdef roneld_status_t st = RONELD_OK
    cdef Py_ssize_t i
    cdef double t0
    tracker._enter(what)
    try:
        with nogil:
            for i in range(n):
                t0 = _now()
                st = roneld_process(&tracker._t, &descs[i * step], &res)
                out[i] = _now() - t0
                if st != RONELD_OK:
                    break
    finally:
        tracker._busy = False
    _check(st, what)
    return np.asarray(out)


cdef object _stream_times(const roneld_maps_t *descs, Py_ssize_t n, Py_ssize_t step):
    """The wall time of n streaming passes over descs[0], descs[step], ..., in C."""
    cdef double[::1] out = np.empty(max(n, 0), dtype=np.float64)
    cdef Py_ssize_t i
    cdef double t0
    cdef volatile float sink = 0
    with nogil:
        for i in range(n):
            t0 = _now()
            sink = pyroneld_floor_pass(&descs[i * step])
            out[i] = _now() - t0
    return out


cdef roneld_maps_t *_descriptors(list keep) except NULL:
    """The descriptors of the _Maps in `keep` as one C array (PyMem_Free it)."""
    cdef Py_ssize_t n = len(keep)
    cdef roneld_maps_t *descs = <roneld_maps_t *>PyMem_Malloc(max(n, 1) * sizeof(roneld_maps_t))
    if descs == NULL:
        raise MemoryError()
    cdef Py_ssize_t i
    cdef _Maps mp
    for i in range(n):
        mp = keep[i]
        descs[i] = mp.m
    return descs


def time_core(_TrackerCore tracker, maps, str layout="chw", int repeats=1, *, scale=None,
              offset=None):
    """Benchmark helper: seconds per roneld_process call on `maps`, timed in C.

    Calls the C core `repeats` times on the same frame (the tracker keeps
    tracking it) and returns a float64 array of the wall time of each call,
    without any Python in the timed region. ``scale`` and ``offset`` as for
    Tracker.update (the lanes moved to image pixels inside the timed call).
    Takes the tracker's guard as Tracker.update does: ConcurrentUseError while
    another call runs on it.
    """
    cdef _Maps mp = _make_maps(maps, layout)
    if scale is not None or offset is not None:
        _map_to_image(&mp.m, scale, offset)
    return _core_times(tracker, &mp.m, repeats, 0, "time_core")


def time_stream(maps, str layout="chw", int repeats=1):
    """Benchmark helper: seconds per streaming pass (stream_max) over `maps`, timed in C.

    One pass that reads every element once through the same strides: the
    least any method that looks at every pixel can cost.
    """
    cdef _Maps mp = _make_maps(maps, layout)
    return np.asarray(_stream_times(&mp.m, repeats, 0))


def time_core_walk(_TrackerCore tracker, frames, str layout="chw"):
    """Benchmark helper: seconds per roneld_process call, one call per frame of `frames` in
    order (the tracker tracks them as a clip), timed in C.

    The whole walk runs in C: no Python runs between two frames, as in a camera loop, so
    nothing but the walk itself evicts the tracker's code and state. Returns a float64
    array, one time per frame. The tracker's guard as for time_core.
    """
    cdef list keep = [_make_maps(f, layout) for f in frames]
    cdef roneld_maps_t *descs = _descriptors(keep)
    try:
        return _core_times(tracker, descs, len(keep), 1, "time_core_walk")
    finally:
        PyMem_Free(descs)


def time_stream_walk(frames, str layout="chw"):
    """Benchmark helper: seconds per streaming pass (stream_max), one pass per frame of
    `frames` in order, the whole walk in C as in time_core_walk."""
    cdef list keep = [_make_maps(f, layout) for f in frames]
    cdef roneld_maps_t *descs = _descriptors(keep)
    try:
        return np.asarray(_stream_times(descs, len(keep), 1))
    finally:
        PyMem_Free(descs)
