# _stages.pyx - the pipeline stages of roneld_stages.h, one function each (re-exported by
# pyroneld.stages). The maps conversion, the configuration struct, the Lane class and the
# status check come from _core (cimported through _core.pxd); the words of the errors from
# pyroneld.messages.
# cython: language_level=3

from libc.stdint cimport uint8_t, uint32_t
from libc.float cimport FLT_MAX

from pyroneld._roneld cimport *
from pyroneld._core cimport _Maps, _make_maps, _check, _check_maps, _config_from, _lane_from

import numpy as np

from pyroneld import messages
from pyroneld._header import WEIGHT_EVENTS as _WEIGHT_EVENTS



def threshold(maps, str layout="chw"):
    """Spec 2.1: (threshold in [0, 1], threshold in the maps' own units)."""
    cdef _Maps mp = _make_maps(maps, layout)
    cdef float t = 0, raw = 0
    cdef roneld_status_t st
    with nogil:
        st = roneld_threshold(&mp.m, &t, &raw)
    _check_maps(st, mp)
    return t, raw


def extract_points(maps, uint32_t map, float threshold_raw, str layout="chw",
                   uint32_t capacity=RONELD_MAX_POINTS):
    """Spec 2.2: lane points of one map, an (N, 3) float32 array of x, y, confidence.

    ``capacity`` (at most MAX_POINTS) bounds the points returned; more raise
    OutputBufferError, as the C function reports RONELD_ERR_BUFFER.
    """
    cdef _Maps mp = _make_maps(maps, layout)
    cdef roneld_point_t pts[RONELD_MAX_POINTS]
    cdef uint32_t n = 0
    cdef roneld_status_t st
    if capacity > RONELD_MAX_POINTS:
        capacity = RONELD_MAX_POINTS
    with nogil:
        st = roneld_extract_points(&mp.m, map, threshold_raw, pts, capacity, &n)
    _check(st, "extract_points", (map, threshold_raw, capacity))
    out = np.empty((n, 3), dtype=np.float32)
    for i in range(n):
        out[i, 0] = pts[i].x
        out[i, 1] = pts[i].y
        out[i, 2] = pts[i].confidence
    return out


def fit_line(x, y, w):
    """Spec 2.4: weighted least squares x = a*y + b; returns (a, b)."""
    cdef const float[::1] xv = np.ascontiguousarray(x, dtype=np.float32)
    cdef const float[::1] yv = np.ascontiguousarray(y, dtype=np.float32)
    cdef const float[::1] wv = np.ascontiguousarray(w, dtype=np.float32)
    if not (xv.shape[0] == yv.shape[0] == wv.shape[0]):
        raise messages.error("fit_lengths")
    cdef float a = 0, b = 0
    cdef uint32_t n = xv.shape[0]
    if n == 0:
        _check(RONELD_ERR_ARG, "fit_empty")
    _check(roneld_fit_line_f32(&xv[0], &yv[0], &wv[0], n, &a, &b), "fit", (n,))
    return a, b


def r2(x, y):
    """Spec 2.3: coefficient of determination of points (population moments)."""
    cdef const float[::1] xv = np.ascontiguousarray(x, dtype=np.float32)
    cdef const float[::1] yv = np.ascontiguousarray(y, dtype=np.float32)
    if xv.shape[0] != yv.shape[0]:
        raise messages.error("r2_lengths")
    cdef float out = 0
    if xv.shape[0] == 0:
        _check(RONELD_ERR_ARG, "r2_empty")
    _check(roneld_r2_f32(&xv[0], &yv[0], xv.shape[0], &out), "r2")
    return out


def line_to_hesse(float a, float b):
    """(r, theta) of the line x = a*y + b."""
    cdef float r = 0, th = 0
    roneld_line_to_hesse_f32(a, b, &r, &th)
    return r, th


def hesse_to_line(float r, float theta):
    """(a, b) of the Hesse line x cos(theta) + y sin(theta) = r."""
    cdef float a = 0, b = 0
    roneld_hesse_to_line_f32(r, theta, &a, &b)
    return a, b


def point_sigma(maps, uint32_t map, float x, float y, float nx, float ny, float limit,
                bint move=True, bint subpixel=True, bint rows=False, str layout="chw"):
    """Spec 2.5: variance walk of one point; returns (x, y, confidence, sigma).

    ``rows``: walk along the point's row (TrackerConfig.use_row_walk, off by default:
    the paper walks along the normal) instead of along the normal (nx, ny).
    """
    cdef _Maps mp = _make_maps(maps, layout)
    cdef roneld_point_t p
    p.x = x
    p.y = y
    p.confidence = 0
    p.sigma = 0
    cdef roneld_status_t st
    cdef uint8_t flags = ((RONELD_WALK_MOVE if move else 0) | (RONELD_WALK_SUBPIXEL if subpixel else 0)
                          | (RONELD_WALK_ROWS if rows else 0))
    with nogil:
        st = roneld_point_sigma(&mp.m, map, nx, ny, limit, flags, &p)
    _check(st, "point_sigma", (x, y, nx, ny, limit))
    return p.x, p.y, p.confidence, p.sigma


def lane_build(maps, uint32_t map, float threshold_raw, config, str layout="chw"):
    """Spec 2.2-2.5: the lane of one map (a Lane, weight = frame weight w_f), or None."""
    cdef _Maps mp = _make_maps(maps, layout)
    cdef roneld_config_t c
    _config_from(config, &c)
    cdef roneld_lane_t l
    cdef roneld_work_t work
    cdef roneld_status_t st
    with nogil:
        st = roneld_lane_build(&mp.m, map, threshold_raw, &c, &work, &l)
    _check(st, "lane_build", (map, threshold_raw))
    return _lane_from(&l) if l.present else None


def lane_distance(float a1, float b1, float a2, float b2, float height):
    """Spec 2.6: RMS horizontal distance of two lines over rows [0, height]."""
    for name, v in (("a1", a1), ("b1", b1), ("a2", a2), ("b2", b2), ("height", height)):
        if not (-FLT_MAX <= v <= FLT_MAX):
            raise messages.error("distance_finite", (name, v))
    if not (height >= 0):
        raise messages.error("distance_height", (height,))
    return roneld_lane_distance_f32(a1, b1, a2, b2, height)


def weight_next(config, str event, float prev, float frame_weight):
    """Spec 2.7: next weight of a lane; event is "new", "matched" or "unseen"."""
    cdef roneld_config_t c
    _config_from(config, &c)
    if event not in _WEIGHT_EVENTS:
        raise messages.error("event", (sorted(_WEIGHT_EVENTS), event))
    cdef float out = 0
    _check(roneld_weight_next_f32(&c, <roneld_weight_event_t>_WEIGHT_EVENTS[event], prev,
                                  frame_weight, &out), "weight_next", (event, prev, frame_weight))
    return out


def merge_zeta(float frame_weight, float sigma, float prev_weight, float prev_sigma):
    """Spec 2.8: share of the detection in a merged line."""
    return roneld_merge_zeta_f32(frame_weight, sigma, prev_weight, prev_sigma)
