# _core.pyx - the Cython kernel of pyroneld: a Tracker core that owns libroneld's C tracker
# struct by value, result and lane objects that own copies of the C result structs, the
# tracker configuration as a roneld_config_t, and numpy maps as a strided roneld_maps_t
# read in place. It calls the C functions and nothing else: what a maps argument must be
# is pyroneld.maps_input's, the words of every error pyroneld.messages', the exception
# classes pyroneld.errors'. The pipeline stages (_stages), the benchmark timers (_bench)
# and the test hook (_testhooks) are extension modules of their own that cimport this
# one's classes and helpers (_core.pxd).
# cython: language_level=3

from libc.stdint cimport uint8_t, uint32_t
from libc.string cimport memset

from pyroneld._roneld cimport *

import numpy as np

from pyroneld import maps_input, messages
# libroneld's header as Python values, re-exported: pyroneld and its tests name them here.
from pyroneld._header import (
    MAP_OFFSET_MAX,
    MAP_SCALE_MAX,
    MAP_SCALE_MIN,
    MAX_FRAME_SIDE,
    MAX_HEIGHT,
    MAX_INPUT_LANES,
    MAX_INPUT_POINTS,
    MAX_MAPS,
    MAX_OUTPUT_LANES,
    MAX_POINT_SIGMA,
    MAX_POINTS,
    MAX_TRACKS,
    MAX_WIDTH,
    POLYLINE_MAX_POINTS,
    POLYLINE_ROW_STEP,
    PRESET_RONELD,
    PRESET_RONELDV2,
    PRESET_ROBUST,
    REPORT_WEIGHT_SHARE,
    STATUS_CODES,
    TRACKER_SIZE,
    WEIGHT_EVENTS,
    Status,
    status_str,
)


cdef int _check(roneld_status_t st, str what, tuple numbers=()) except -1:
    """Raise the exception of a non-OK status, with context for the user."""
    if st == RONELD_OK:
        return 0
    raise messages.status_error(<int>st, what, numbers)


# ---------------------------------------------------------------- configuration

cdef dict _config_to_dict(const roneld_config_t *c):
    return {
        "alpha": c.alpha,
        "match_sigma": c.match_sigma,
        "match_width_ratio": c.match_width_ratio,
        "center_ratio": c.center_ratio,
        "lane_ratio": c.lane_ratio,
        "weight_floor": c.weight_floor,
        "ego_psi": c.ego_psi,
        "search_limit_ratio": c.search_limit_ratio,
        "merge_gate": c.merge_gate,
        "weighting": "linear" if c.weighting == RONELD_WEIGHTING_LINEAR else "ewma",
        "use_variance": bool(c.use_variance),
        "use_subpixel": bool(c.use_subpixel),
        "use_sigma_match": bool(c.use_sigma_match),
        "use_merge": bool(c.use_merge),
        "use_row_walk": bool(c.use_row_walk),
        "use_own_top": bool(c.use_own_top),
        "use_bias_correction": bool(c.use_bias_correction),
        "coast_limit": int(c.coast_limit),
        "absent_points": int(c.absent_points),
        "ego_maps": (None if c.ego_left_map == RONELD_NO_MAP else int(c.ego_left_map),
                     None if c.ego_right_map == RONELD_NO_MAP else int(c.ego_right_map)),
        "cache_capacity": int(c.cache_capacity),
    }


cdef int _u8_field(object v) except -1:
    """Integer field value (bools count as 0/1); out-of-range values become 255
    so that the C range check rejects them."""
    if v is None:
        return RONELD_NO_MAP
    iv = int(v)
    return iv if 0 <= iv <= 254 else 255


cdef int _config_from_dict(dict d, roneld_config_t *c) except -1:
    memset(c, 0, sizeof(roneld_config_t))
    c.alpha = float(d["alpha"])
    c.match_sigma = float(d["match_sigma"])
    c.match_width_ratio = float(d["match_width_ratio"])
    c.center_ratio = float(d["center_ratio"])
    c.lane_ratio = float(d["lane_ratio"])
    c.weight_floor = float(d["weight_floor"])
    c.ego_psi = float(d["ego_psi"])
    c.search_limit_ratio = float(d["search_limit_ratio"])
    c.merge_gate = float(d["merge_gate"])
    w = d["weighting"]
    c.weighting = RONELD_WEIGHTING_EWMA if w == "ewma" else (
        RONELD_WEIGHTING_LINEAR if w == "linear" else 255)
    c.use_variance = _u8_field(d["use_variance"])
    c.use_subpixel = _u8_field(d["use_subpixel"])
    c.use_sigma_match = _u8_field(d["use_sigma_match"])
    c.use_merge = _u8_field(d["use_merge"])
    c.use_row_walk = _u8_field(d["use_row_walk"])
    c.use_own_top = _u8_field(d["use_own_top"])
    c.use_bias_correction = _u8_field(d["use_bias_correction"])
    ego = tuple(d["ego_maps"])
    if len(ego) != 2:
        raise messages.error("ego_maps", (ego,))
    c.ego_left_map = _u8_field(ego[0])
    c.ego_right_map = _u8_field(ego[1])
    cap = int(d["cache_capacity"])
    c.cache_capacity = cap if 0 <= cap <= 255 else 0
    c.coast_limit = _u8_count(d, "coast_limit", "frames")
    c.absent_points = _u8_count(d, "absent_points", "points")
    return 0


cdef int _u8_count(dict d, str name, str unit) except -1:
    """A count field of 0..255 (its unit named in the error)."""
    v = int(d[name])
    if not 0 <= v <= 255:
        raise messages.error("config_count", (name, unit, v))
    return v


def default_config(int preset):
    """The C library's defaults of a preset, as a dict of TrackerConfig fields."""
    cdef roneld_config_t c
    _check(roneld_config_default(&c, <roneld_preset_t>preset), "preset", (preset,))
    return _config_to_dict(&c)


def config_field_errors(dict settings):
    """Names of the settings that the C range check rejects, each tested alone
    on top of valid defaults (so the message can name the culprit)."""
    cdef roneld_config_t base, trial
    roneld_config_default(&base, RONELD_PRESET_RONELDV2)
    defaults = _config_to_dict(&base)
    bad = []
    for name, value in settings.items():
        single = dict(defaults)
        single[name] = value
        try:
            _config_from_dict(single, &trial)
        except (TypeError, ValueError):
            bad.append(name)
            continue
        if roneld_config_check(&trial) != RONELD_OK:
            bad.append(name)
    if not bad:
        _config_from_dict(settings, &trial)
        if roneld_config_check(&trial) != RONELD_OK:
            bad = list(settings)
    return bad


cdef int _config_from(object config, roneld_config_t *c) except -1:
    _config_from_dict(config.as_dict(), c)
    _check(roneld_config_check(c), "config")
    return 0


# ---------------------------------------------------------------- maps

cdef class _Maps:
    """A roneld_maps_t over a numpy array, holding a reference to the array."""


cdef int _fill_maps(roneld_maps_t *m, object arr, str layout) except -1:
    """The descriptor over an array of maps_input.as_maps_array (3-D, uint8 or float32,
    strides non-negative multiples of the element size)."""
    cdef const uint8_t[:, :, :] v8
    cdef const float[:, :, :] vf
    cdef Py_ssize_t item = arr.dtype.itemsize  # 1: uint8, 4: float32
    shape = arr.shape
    strides = arr.strides
    cdef Py_ssize_t s0 = strides[0] // item, s1 = strides[1] // item, s2 = strides[2] // item
    cdef Py_ssize_t d0 = shape[0], d1 = shape[1], d2 = shape[2]
    memset(m, 0, sizeof(roneld_maps_t))
    if layout == "chw":
        m.count, m.height, m.width = _dim(d0), _dim(d1), _dim(d2)
        m.map_stride, m.row_stride, m.col_stride = s0, s1, s2
    else:
        m.height, m.width, m.count = _dim(d0), _dim(d1), _dim(d2)
        m.row_stride, m.col_stride, m.map_stride = s0, s1, s2
    m.dtype = RONELD_DTYPE_U8 if item == 1 else RONELD_DTYPE_F32
    if d0 == 0 or d1 == 0 or d2 == 0:
        m.data = NULL
        m.length = 0
    else:
        m.length = 1 + (d0 - 1) * s0 + (d1 - 1) * s1 + (d2 - 1) * s2
        if item == 1:
            v8 = arr
            m.data = <const void *>&v8[0, 0, 0]
        else:
            vf = arr
            m.data = <const void *>&vf[0, 0, 0]
    return 0


cdef inline uint32_t _dim(Py_ssize_t d):
    # dimensions beyond uint32 cannot be valid; map them to a value the C check rejects
    return <uint32_t>d if d <= 0xFFFFFFF else 0xFFFFFFF


cdef int _check_maps(roneld_status_t st, _Maps mp) except -1:
    if st == RONELD_OK:
        return 0
    raise maps_input.rejected_maps_error(<int>st, mp.array, mp.layout, mp.m.count,
                                         mp.m.height, mp.m.width)


cdef int _map_to_image(roneld_maps_t *m, object scale, object offset) except -1:
    if scale is not None:
        sx, sy = maps_input.scale_pair(scale)
        m.scale_x, m.scale_y = <float>sx, <float>sy
    if offset is not None:
        ox, oy = maps_input.offset_pair(offset)
        m.offset_x, m.offset_y = <float>ox, <float>oy
    return 0


cdef _Maps _make_maps(object maps, str layout):
    cdef _Maps mp = _Maps.__new__(_Maps)
    mp.array = maps_input.as_maps_array(maps, layout)
    mp.layout = layout
    _fill_maps(&mp.m, mp.array, layout)
    _check_maps(roneld_maps_check(&mp.m), mp)
    return mp


# ---------------------------------------------------------------- lanes and results

cdef class Lane:
    """One lane: its line, drawn extent, points and tracking state (a copy of roneld_lane_t).

    Coordinates are map pixels: x = column, y = row (0 at the top); image pixels for
    the lanes of ``Tracker.update(maps, scale=..., offset=...)``.
    """
    def __init__(self):
        raise messages.error("lane_by_hand")

    @property
    def r(self):
        """Hesse normal form x cos(theta) + y sin(theta) = r: r (px, signed)."""
        return self._l.r

    @property
    def theta(self):
        """Hesse normal form angle (rad, in (-pi/2, pi/2])."""
        return self._l.theta

    @property
    def a(self):
        """Slope of the line x = a*y + b (px per row)."""
        return self._l.a

    @property
    def b(self):
        """Offset of the line x = a*y + b (px)."""
        return self._l.b

    @property
    def top_y(self):
        """Top row of the drawn extent (px)."""
        return self._l.top_y

    @property
    def bottom_y(self):
        """Bottom row of the drawn extent (px)."""
        return self._l.bottom_y

    @property
    def sigma(self):
        """Lane standard deviation: RMS of the point sigmas (px)."""
        return self._l.sigma

    @property
    def confidence(self):
        """RMS of the point confidences, [0, 1]."""
        return self._l.confidence

    @property
    def weight(self):
        """Tracking weight."""
        return self._l.weight

    @property
    def track_id(self):
        """Id that stays the same while the same lane is tracked (>= 1)."""
        return self._l.track_id

    @property
    def frames_tracked(self):
        """Frames in which this track was detected."""
        return self._l.frames_tracked

    @property
    def is_curve(self):
        """Curve flag of the lane (spec 2.3)."""
        return bool(self._l.is_curve)

    @property
    def drawn_as_curve(self):
        """True when polyline() is the interpolating curve (curve mode)."""
        return bool(self._l.drawn_as_curve)

    @property
    def seen(self):
        """True if detected in this frame, False if carried from earlier frames."""
        return bool(self._l.seen)

    @property
    def map_index(self):
        """Map (0..K-1) that the latest detection came from."""
        return self._l.map_index

    @property
    def n_points(self):
        """Number of lane points."""
        return self._l.n_points

    @property
    def slot(self):
        """Place relative to the ego lanes: -1 ego-left, -2 the lane left of it, ...; +1
        ego-right, +2, ...; 0 for a lane read from the cache (Tracker.tracks)."""
        return self._l.slot

    cdef object _point_table(self):
        # Filled through a typed view: one C loop, not four numpy item assignments per point.
        cdef float[:, ::1] v
        cdef Py_ssize_t i
        if self._points is None:
            t = np.empty((self._l.n_points, 4), dtype=np.float32)
            v = t
            for i in range(self._l.n_points):
                v[i, 0] = self._l.points[i].x
                v[i, 1] = self._l.points[i].y
                v[i, 2] = self._l.points[i].confidence
                v[i, 3] = self._l.points[i].sigma
            t.setflags(write=False)
            self._points = t
        return self._points

    @property
    def points(self):
        """(N, 2) float32 array of the lane points (x, y), top to bottom."""
        return self._point_table()[:, 0:2]

    @property
    def point_confidence(self):
        """(N,) float32 array: map confidence of each point, [0, 1]."""
        return self._point_table()[:, 2]

    @property
    def point_sigma(self):
        """(N,) float32 array: ridge standard deviation of each point (px)."""
        return self._point_table()[:, 3]

    def x_at(self, y):
        """x of the lane's line at row(s) y (px)."""
        return self._l.a * np.asarray(y, dtype=np.float64) + self._l.b

    def polyline(self, float row_step=RONELD_POLYLINE_ROW_STEP):
        """The drawn lane as an (N, 2) float32 array of (x, y) pixels (the lane's), bottom to top.

        A straight lane is its line over [top_y, bottom_y]; in curve mode a lane
        with more than 9 points is the monotone cubic (PCHIP) curve through its
        points. Rows are sampled every ``row_step`` rows, both ends included.
        """
        if not (0 < row_step < float("inf")):
            raise messages.error("row_step", (row_step,))
        cdef double span = <double>self._l.bottom_y - <double>self._l.top_y
        cdef double need = span / <double>row_step + 3.0
        if not (need <= POLYLINE_MAX_POINTS):
            raise messages.error("row_step_points", (row_step, self._l.top_y, self._l.bottom_y,
                                                     need, POLYLINE_MAX_POINTS))
        cdef float[:, ::1] buf
        cdef size_t count = 0
        cdef size_t cap = <size_t>need
        out = np.empty((cap, 2), dtype=np.float32)
        buf = out
        cdef roneld_status_t st
        with nogil:
            st = roneld_lane_polyline(&self._l, row_step, &buf[0, 0], cap, &count)
        _check(st, "polyline", (row_step,))
        return out[:count]

    def as_dict(self):
        """Plain-Python summary (JSON-friendly)."""
        return {
            "r": self.r, "theta": self.theta, "a": self.a, "b": self.b,
            "top_y": self.top_y, "bottom_y": self.bottom_y, "sigma": self.sigma,
            "confidence": self.confidence, "weight": self.weight, "track_id": self.track_id,
            "frames_tracked": self.frames_tracked, "is_curve": self.is_curve,
            "drawn_as_curve": self.drawn_as_curve, "seen": self.seen,
            "map_index": self.map_index, "slot": self.slot, "points": self.points.tolist(),
        }

    def __repr__(self):
        return (f"Lane(track_id={self._l.track_id}, x = {self._l.a:.4f}*y + {self._l.b:.2f}, "
                f"rows {self._l.top_y:.1f}..{self._l.bottom_y:.1f}, n_points={self._l.n_points}, "
                f"weight={self._l.weight:.3g}, seen={bool(self._l.seen)}, "
                f"curve={bool(self._l.is_curve)})")


cdef Lane _lane_from(const roneld_lane_t *l):
    cdef Lane lane = Lane.__new__(Lane)
    lane._l = l[0]
    return lane


cdef class Result:
    """Output of one frame: every lane drawn, the ego-left and ego-right lanes, the curve mode."""
    def __init__(self):
        raise messages.error("result_by_hand")

    @property
    def left(self):
        """The ego-left Lane, or None."""
        if self._left is None and self._r.lanes[0].present:
            self._left = _lane_from(&self._r.lanes[0])
        return self._left

    @property
    def right(self):
        """The ego-right Lane, or None."""
        if self._right is None and self._r.lanes[1].present:
            self._right = _lane_from(&self._r.lanes[1])
        return self._right

    @property
    def ego_lanes(self):
        """(left, right), each a Lane or None."""
        return (self.left, self.right)

    @property
    def lanes(self):
        """Every lane drawn this frame, a tuple of Lane ordered left to right at the bottom
        row; the ego lanes are among them (slot -1 and +1)."""
        if self._all is None:
            self._all = tuple(_lane_from(&self._r.all_lanes[i]) for i in range(self._r.n_lanes))
        return self._all

    @property
    def curve_mode(self):
        """Tracker curve mode after this frame."""
        return bool(self._r.curve_mode)

    @property
    def frame(self):
        """Frame number since init/reset (the first frame is 1)."""
        return self._r.frame

    @property
    def threshold(self):
        """Confidence threshold of this frame, [0, 1]."""
        return self._r.threshold

    @property
    def n_detected(self):
        """Lanes built from this frame's maps."""
        return self._r.n_detected

    @property
    def n_tracked(self):
        """Lanes in the cache after this frame."""
        return self._r.n_tracked

    @property
    def n_points(self):
        """Points extracted per map (before outlier removal)."""
        return tuple(self._r.n_points[i] for i in range(RONELD_MAX_MAPS))

    def __repr__(self):
        return (f"Result(frame={self._r.frame}, left={self.left!r}, right={self.right!r}, "
                f"curve_mode={bool(self._r.curve_mode)})")


# ---------------------------------------------------------------- the tracker

cdef class _TrackerCore:
    """Owns a roneld_tracker_t by value (no allocation); see pyroneld.Tracker."""

    def __cinit__(self):
        memset(&self._t, 0, sizeof(roneld_tracker_t))
        self._busy = False

    cdef int _enter(self, str what) except -1:
        if self._busy:
            raise messages.error("busy", (what,))
        self._busy = True
        return 0

    def _init(self, config):
        cdef roneld_config_t c
        _config_from(config, &c)
        self._enter("__init__")
        try:
            _check(roneld_init(&self._t, &c), "init")
        finally:
            self._busy = False
        self.config = config

    def update(self, maps, str layout="chw", *, scale=None, offset=None):
        """Process one frame of K probability maps; return its Result.

        Parameters
        ----------
        maps : numpy.ndarray
            (K, H, W) for ``layout="chw"`` or (H, W, K) for ``layout="hwc"``;
            uint8 (0..255) or float32 ([0, 1]); any strides (read in place;
            copied only for negative, misaligned or odd strides).
        layout : {"chw", "hwc"}
        scale, offset : float or (float, float), optional
            Where the maps lie in the camera image, for maps smaller than it:
            x_img = scale_x * x + offset_x, y_img = scale_y * y + offset_y (pixel
            centres). The lanes of the Result are then in image pixels (sigmas
            times scale_x); the tracking runs in map pixels, and the clip's map
            size is still what must not change. Maps downsampled f times by area
            averaging: ``scale=f, offset=(f - 1) / 2``. Defaults 1 and 0 (image
            = map); scale in [MAP_SCALE_MIN, MAP_SCALE_MAX], |offset| at most
            MAP_OFFSET_MAX.
        """
        cdef _Maps mp = _make_maps(maps, layout)
        if scale is not None or offset is not None:
            _map_to_image(&mp.m, scale, offset)
        cdef Result res = Result.__new__(Result)
        cdef roneld_status_t st
        self._enter("update")
        try:
            with nogil:
                st = roneld_process(&self._t, &mp.m, &res._r)
        finally:
            self._busy = False
        if st != RONELD_OK:
            raise maps_input.rejected_maps_error(<int>st, mp.array, layout, mp.m.count,
                                                 mp.m.height, mp.m.width,
                                                 (self._t.height, self._t.width))
        return res

    def update_raw(self, buffer, str dtype, uint32_t count, uint32_t height, uint32_t width,
                   size_t map_stride, size_t row_stride, size_t col_stride, *, scale=None,
                   offset=None):
        """Process one frame read in place from any buffer through explicit strides.

        Element (k, row, col) is buffer[k*map_stride + row*row_stride + col*col_stride]
        (strides in elements). ``dtype`` is "uint8" or "float32". The whole
        addressed range must lie inside the buffer (else StrideError). ``scale`` and
        ``offset`` as for :meth:`update`.
        """
        cdef const uint8_t[::1] raw = memoryview(buffer).cast("B")
        cdef roneld_maps_t m
        memset(&m, 0, sizeof(m))
        cdef size_t item = 1
        if dtype == "uint8":
            m.dtype = RONELD_DTYPE_U8
        elif dtype == "float32":
            m.dtype = RONELD_DTYPE_F32
            item = 4
        else:
            m.dtype = <roneld_dtype_t>255  # the C check rejects it (RONELD_ERR_DTYPE)
        m.data = <const void *>&raw[0] if raw.shape[0] > 0 else NULL
        m.length = raw.shape[0] // item
        m.count, m.height, m.width = count, height, width
        m.map_stride, m.row_stride, m.col_stride = map_stride, row_stride, col_stride
        if scale is not None or offset is not None:
            _map_to_image(&m, scale, offset)
        cdef Result res = Result.__new__(Result)
        cdef roneld_status_t st
        self._enter("update_raw")
        try:
            with nogil:
                st = roneld_process(&self._t, &m, &res._r)
        finally:
            self._busy = False
        _check(st, "update_raw", (m.length, dtype, count, height, width, map_stride, row_stride,
                                  col_stride))
        return res

    def _update_lanes(self, list xys, list confidences, list sigmas, list slots,
                      uint32_t width, uint32_t height):
        """Process one frame of detected lanes (validated by Tracker.update_lanes).

        ``xys``: C-contiguous float32 (N, 2) arrays, rows increasing; ``confidences`` and
        ``sigmas``: per lane a C-contiguous float32 (N,) array or None; ``slots``: ints.
        """
        cdef roneld_lane_in_t lanes[RONELD_MAX_INPUT_LANES]
        cdef uint32_t count = len(xys)
        cdef const float[:, ::1] xy
        cdef const float[::1] v
        if count > RONELD_MAX_INPUT_LANES:
            _check(RONELD_ERR_ARG, "lanes_count", (count, RONELD_MAX_INPUT_LANES))
        if not (len(confidences) == len(sigmas) == len(slots) == count):
            raise messages.error("lanes_entries")
        memset(lanes, 0, sizeof(lanes))
        for i in range(count):
            xy = xys[i]
            lanes[i].xy = &xy[0, 0] if xy.shape[0] > 0 else NULL
            lanes[i].n_points = <uint32_t>xy.shape[0]
            lanes[i].slot = slots[i]
            if confidences[i] is not None:
                v = confidences[i]
                lanes[i].confidence = &v[0] if v.shape[0] > 0 else NULL
            if sigmas[i] is not None:
                v = sigmas[i]
                lanes[i].sigma = &v[0] if v.shape[0] > 0 else NULL
        cdef Result res = Result.__new__(Result)
        cdef roneld_status_t st
        self._enter("update_lanes")
        try:
            with nogil:
                st = roneld_process_lanes(&self._t, lanes, count, width, height, &res._r)
        finally:
            self._busy = False
        _check(st, "lanes_frame", (count, width, height))
        return res

    def reset(self):
        """Forget every tracked lane and the curve mode (start of a new clip)."""
        self._enter("reset")
        try:
            _check(roneld_reset(&self._t), "reset")
        finally:
            self._busy = False

    @property
    def frame(self):
        """Frames processed since init/reset."""
        return self._t.frame

    @property
    def tracks(self):
        """The lane cache, oldest first, as a list of Lane (extent = own points)."""
        cdef roneld_lane_t l
        cdef roneld_status_t st
        self._enter("tracks")
        try:
            n = roneld_tracker_track_count(&self._t)
            if n == 0:
                # the count is 0 for a bad tracker too; the copy checks the state before
                # the index, so a tracker that was never initialised says so
                st = roneld_tracker_track(&self._t, 0, &l)
                if st != RONELD_ERR_ARG:
                    _check(st, "tracks")
            out = []
            for i in range(n):
                _check(roneld_tracker_track(&self._t, i, &l), "tracks")
                out.append(_lane_from(&l))
        finally:
            self._busy = False
        return out
