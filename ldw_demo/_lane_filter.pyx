# _lane_filter.pyx - ldw_demo.motion.LaneFilter's per-frame update in C: the same Kalman filter
# of [offset, rate, lane width], start and restart rules, gates, lane index and learnt heading
# noise, written out with typed doubles that do the same IEEE operations in the same order as
# the Python (Python's min/max picks, its round-half-even, its ** as the C library's pow, the
# C library's sin/cos/asin/sqrt that Python's math module calls), so every float of every
# LaneState is the Python's to the bit. The constants and the result types come from
# ldw_demo.motion (one source); LaneFilter stays the reference (tests/ldw/test_lane_filter.py).
# cython: language_level=3

from libc.math cimport asin, cos, fabs, isfinite, isinf, isnan, pow, rint, sin, sqrt

cdef enum:
    LEFT = 0
    RIGHT = 1
    NO_SIDE = -1
    EGO_LEFT = 0
    EGO_RIGHT = -1
    # at most the two ego lanes are observed in a frame
    MAX_OBS = 2
    # start candidates kept: n_confirm frames (0.15 s: at most 5 at 30 frames/s)
    MAX_CANDIDATES = 32
    # rounded values beyond it are returned as it (every caller clamps to a few units)
    ROUND_LIMIT = 1 << 30


cdef inline double py_max(double a, double b) noexcept:
    """Python's max(a, b) of two floats: the first unless the second is larger."""
    return b if b > a else a


cdef inline double py_min(double a, double b) noexcept:
    """Python's min(a, b) of two floats: the first unless the second is smaller."""
    return b if b < a else a


cdef inline double py_pow(double x, double y) except? -1.0:
    """Python's float ``x ** y`` for the small integral exponents used here: the C library's
    pow, and OverflowError where Python raises it."""
    cdef double r = pow(x, y)
    if isinf(r) and isfinite(x):
        raise OverflowError("(34, 'Numerical result out of range')")
    return r


cdef inline long py_round(double x) except? -1:
    """Python's round(x) of a float: half to even; the errors it raises."""
    if isnan(x):
        raise ValueError("cannot convert float NaN to integer")
    if isinf(x):
        raise OverflowError("cannot convert float infinity to integer")
    # beyond ROUND_LIMIT only the sign matters to the callers, which clamp the result
    if fabs(x) > ROUND_LIMIT:
        return ROUND_LIMIT if x > 0.0 else -ROUND_LIMIT
    return <long>rint(x)


cdef inline double py_sqrt(double x) except? -1.0:
    if x < 0.0:
        raise ValueError("math domain error")
    return sqrt(x)


cdef inline double py_asin(double x) except? -1.0:
    if x < -1.0 or x > 1.0:
        raise ValueError("math domain error")
    return asin(x)


cdef struct Obs:
    int side  # LEFT or RIGHT: the tracker's side
    int grid  # grid marking j
    double distance
    double heading


cdef inline void last_per_side(const Obs *obs, int n, int *i_left, int *i_right) noexcept:
    """Index of the last observation of each side among obs[0..n-1], -1 where none."""
    i_left[0] = -1
    i_right[0] = -1
    cdef int k
    for k in range(n):
        if obs[k].side == LEFT:
            i_left[0] = k
        else:
            i_right[0] = k


cdef inline void last_ego_pair(const Obs *obs, int n, int *i_left, int *i_right) noexcept:
    """Index of the last observation on each ego grid marking among obs[0..n-1], -1 where
    none (the markings the tracker's sides were matched to, which a lane change moves)."""
    i_left[0] = -1
    i_right[0] = -1
    cdef int k
    for k in range(n):
        if obs[k].grid == EGO_LEFT:
            i_left[0] = k
        elif obs[k].grid == EGO_RIGHT:
            i_right[0] = k


cdef class LaneFilterCore:
    """:class:`ldw_demo.motion.LaneFilter` (see there): ``update`` and ``reset`` of the same
    filter. ``constants``: ldw_demo.motion's constants by name; ``types``: its
    ``(SideState, LaneState)``; ``lane_position``: ldw_demo.geometry's, called for the error
    it raises on an impossible lane."""

    # state (LaneFilter's fields)
    cdef double x[3]
    cdef double p[3][3]
    cdef public bint started
    cdef public long lane_shift
    cdef public double heading
    cdef bint has_t_last
    cdef double t_last
    cdef long rejected[2]
    cdef long nothing_run, waiting
    cdef double cand_left[MAX_CANDIDATES]
    cdef double cand_right[MAX_CANDIDATES]
    cdef int n_cand
    cdef double width_memory
    cdef long width_frames
    cdef double clock_interval
    cdef bint clock_has_t
    cdef double clock_t
    cdef bint has_t_accepted
    cdef double t_accepted
    cdef double heading_var
    cdef bint has_single
    cdef int single_side
    cdef double single_distance
    cdef long single_run
    # the frame's observations
    cdef Obs obs[MAX_OBS]
    cdef int n_obs
    cdef Obs kept[MAX_OBS]
    cdef int n_kept
    # settings
    cdef readonly double track_width, marking_width
    cdef double lateral_accel_var, lane_width_walk_var, marking_sigma, min_heading_speed
    cdef double init_offset_var, init_rate_var, init_width_var, one_sided_width_var
    cdef double default_lane_width, width_lo, width_hi, outlier_gate, max_lateral_accel
    cdef double rate_gate, rate_step_margin, heading_agreement, heading_gate
    cdef double heading_noise_memory, reindex_hysteresis
    cdef double reinit_after_s, start_confirm_s, start_consistency, start_parallel
    cdef double max_start_rate, one_sided_start_s, coast_limit, width_memory_min_s
    cdef double width_memory_s, restart_width_tol, min_tlc_rate, heading_sigma_floor
    cdef double heading_var_initial, interval_nominal, interval_lo, interval_hi
    cdef long min_confirm_frames, one_sided_min_frames, outer_markings, width_memory_min_frames
    cdef object side_state, lane_state, lane_position

    def __init__(self, double track_width, double marking_width, dict constants, tuple types,
                 lane_position):
        c = constants
        self.track_width = track_width
        self.marking_width = marking_width
        self.lateral_accel_var = c["LATERAL_ACCEL_SIGMA"] ** 2
        self.lane_width_walk_var = c["LANE_WIDTH_WALK"] ** 2
        self.marking_sigma = c["MARKING_SIGMA_M"]
        self.min_heading_speed = c["MIN_HEADING_SPEED_MPS"]
        self.init_offset_var = c["INIT_OFFSET_SIGMA"] ** 2
        self.init_rate_var = c["INIT_RATE_SIGMA"] ** 2
        self.init_width_var = c["INIT_WIDTH_SIGMA"] ** 2
        self.one_sided_width_var = c["ONE_SIDED_WIDTH_SIGMA"] ** 2
        self.default_lane_width = c["DEFAULT_LANE_WIDTH_M"]
        self.width_lo, self.width_hi = c["LANE_WIDTH_RANGE_M"]
        self.outlier_gate = c["OUTLIER_GATE_M"]
        self.max_lateral_accel = c["MAX_LATERAL_ACCEL_MPS2"]
        self.rate_gate = c["RATE_GATE_MPS"]
        self.rate_step_margin = c["RATE_STEP_MARGIN"]
        self.heading_agreement = c["HEADING_AGREEMENT_RAD"]
        self.heading_gate = c["HEADING_GATE_RAD"]
        self.heading_noise_memory = c["HEADING_NOISE_MEMORY_S"]
        self.outer_markings = c["OUTER_MARKINGS"]
        self.reindex_hysteresis = c["REINDEX_HYSTERESIS_M"]
        self.min_confirm_frames = c["MIN_CONFIRM_FRAMES"]
        self.reinit_after_s = c["REINIT_AFTER_REJECTED_S"]
        self.start_confirm_s = c["START_CONFIRM_S"]
        self.start_consistency = c["START_CONSISTENCY_M"]
        self.start_parallel = c["START_PARALLEL_RAD"]
        self.max_start_rate = c["MAX_START_RATE_MPS"]
        self.one_sided_start_s = c["ONE_SIDED_START_S"]
        self.one_sided_min_frames = c["ONE_SIDED_MIN_FRAMES"]
        self.coast_limit = c["COAST_LIMIT_S"]
        self.width_memory_min_s = c["WIDTH_MEMORY_MIN_S"]
        self.width_memory_min_frames = c["WIDTH_MEMORY_MIN_FRAMES"]
        self.width_memory_s = c["WIDTH_MEMORY_S"]
        self.restart_width_tol = c["RESTART_WIDTH_TOL_M"]
        self.min_tlc_rate = c["MIN_TLC_RATE_MPS"]
        self.heading_sigma_floor = c["HEADING_SIGMA_RAD"]
        self.heading_var_initial = c["HEADING_SIGMA_RAD"] ** 2
        self.interval_nominal = c["NOMINAL_FRAME_INTERVAL_S"]
        self.interval_lo, self.interval_hi = c["FRAME_INTERVAL_RANGE_S"]
        self.side_state, self.lane_state = types
        self.lane_position = lane_position
        # LaneFilter's defaults: x 0, P the identity
        cdef int i, j
        for i in range(3):
            self.x[i] = 0.0
            for j in range(3):
                self.p[i][j] = 1.0 if i == j else 0.0
        self.width_memory = self.default_lane_width
        self.lane_shift = 0
        self.reset()

    def reset(self):
        """Forget the lane (a new clip); x and P stay until the next start sets them."""
        self.started = False
        self.lane_shift = 0
        self.heading = 0.0
        self.has_t_last = False
        self.rejected[LEFT] = 0
        self.rejected[RIGHT] = 0
        self.nothing_run = 0
        self.waiting = 0
        self.n_cand = 0
        self.width_memory = self.default_lane_width
        self.width_frames = 0
        self.clock_interval = self.interval_nominal
        self.clock_has_t = False
        self.has_t_accepted = False
        self.heading_var = self.heading_var_initial
        self.has_single = False
        self.single_run = 0

    @property
    def x_state(self):
        """[offset, rate, width] (as LaneFilter.x)."""
        return [self.x[0], self.x[1], self.x[2]]

    @property
    def p_state(self):
        """The covariance, row by row (as LaneFilter.p)."""
        return [[self.p[i][j] for j in range(3)] for i in range(3)]

    # ------------------------------------------------------------------ helpers
    cdef long _frames(self, double seconds, long minimum) except? -1:
        """timing.frames_for(seconds, interval, minimum)."""
        cdef long n = py_round(seconds / self.clock_interval)
        return n if n > minimum else minimum

    cdef void _tick(self, double t):
        """timing.FrameClock.tick."""
        cdef double dt = 0.0
        if self.clock_has_t:
            dt = py_max(t - self.clock_t, 0.0)
        self.clock_t = t
        self.clock_has_t = True
        if dt > 0.0:
            self.clock_interval = py_min(py_max(dt, self.interval_lo), self.interval_hi)

    cdef void _started_now(self):
        self.started = True
        self.n_cand = 0
        self.rejected[LEFT] = 0
        self.rejected[RIGHT] = 0
        self.nothing_run = 0
        self.waiting = 0

    cdef void _set_state(self, double x0, double x1, double x2, double v0, double v1, double v2):
        self.x[0], self.x[1], self.x[2] = x0, x1, x2
        cdef int i, j
        for i in range(3):
            for j in range(3):
                self.p[i][j] = 0.0
        self.p[0][0], self.p[1][1], self.p[2][2] = v0, v1, v2

    # ------------------------------------------------------------------ one frame
    def update(self, double t, left, right, speed):
        """LaneFilter.update: the LaneState after this frame, or None."""
        cdef bint has_speed = speed is not None
        cdef double spd = speed if has_speed else 0.0
        cdef int k
        cdef Obs o
        self.n_obs = 0
        for k, fit in enumerate((left, right)):
            if fit is not None and fit.seen:
                o.side = k
                o.grid = EGO_LEFT if k == LEFT else EGO_RIGHT
                o.distance = fit.distance
                o.heading = fit.heading
                self.obs[self.n_obs] = o
                self.n_obs += 1
        cdef int i_left, i_right
        last_per_side(self.obs, self.n_obs, &i_left, &i_right)
        cdef bint det_left = i_left >= 0, det_right = i_right >= 0
        self._tick(t)
        if not self.started:
            self.t_last = t
            self.has_t_last = True
            one_sided_after = self._frames(self.one_sided_start_s, self.one_sided_min_frames)
            if not self._try_start(self.waiting >= one_sided_after, has_speed, spd):
                self.waiting += 1
                return None
            self.t_accepted = t
            self.has_t_accepted = True
            self._take_heading(self.obs, self.n_obs, has_speed, spd, 0.0, True)
            return self._state(det_left, det_right, self.obs, self.n_obs, 0)
        cdef double dt = 0.0
        if self.has_t_last:
            dt = py_max(t - self.t_last, 0.0)
        self.t_last = t
        self.has_t_last = True
        self._predict(dt)
        cdef double rate_predicted = self.x[1]
        self._associate(has_speed, spd, dt)
        last_per_side(self.kept, self.n_kept, &i_left, &i_right)
        cdef bint kept_left = i_left >= 0, kept_right = i_right >= 0
        if det_left:
            self.rejected[LEFT] = 0 if kept_left else self.rejected[LEFT] + 1
        if det_right:
            self.rejected[RIGHT] = 0 if kept_right else self.rejected[RIGHT] + 1
        self.nothing_run = self.nothing_run + 1 if self.n_obs > 0 and self.n_kept == 0 else 0
        cdef long reinit_after = self._frames(self.reinit_after_s, self.min_confirm_frames)
        cdef long most_rejected = self.rejected[LEFT]
        if self.rejected[RIGHT] > most_rejected:
            most_rejected = self.rejected[RIGHT]
        if most_rejected >= reinit_after:
            one_sided = self.nothing_run >= reinit_after
            if self._try_start(one_sided, has_speed, spd):
                self.t_accepted = t
                self.has_t_accepted = True
                self._take_heading(self.obs, self.n_obs, has_speed, spd, 0.0, True)
                return self._state(det_left, det_right, self.obs, self.n_obs, 0)
        else:
            self.n_cand = 0
        if self.n_kept > 0:
            self.t_accepted = t
            self.has_t_accepted = True
        elif self.has_t_accepted and t - self.t_accepted > self.coast_limit:
            # coasted too long: _lost(), and this frame's pair counts towards the restart
            self.started = False
            self.n_cand = 0
            self.waiting = 0
            self.has_t_accepted = False
            self._try_start(False, has_speed, spd)
            self.waiting += 1
            return None
        for k in range(self.n_kept):
            self._measure(self.kept[k])
        self._remember_width(dt)
        self._learn_heading_noise(has_speed, spd, dt)
        self._take_heading(self.kept, self.n_kept, has_speed, spd, dt, False)
        cdef double step = self.rate_step_margin * self.max_lateral_accel * dt
        self.x[1] = py_min(py_max(self.x[1], rate_predicted - step), rate_predicted + step)
        cdef int changed = self._reindex()
        if changed:
            for k in range(self.n_kept):
                self.kept[k].grid = self.kept[k].grid - changed
        return self._state(det_left, det_right, self.kept, self.n_kept, changed)

    # ------------------------------------------------------------------ pieces
    cdef bint _try_start(self, bint one_sided, bint has_speed, double spd) except -1:
        cdef double lo = self.width_lo, hi = self.width_hi
        cdef long n_confirm = self._frames(self.start_confirm_s, self.min_confirm_frames)
        cdef int i_left, i_right, k
        last_per_side(self.obs, self.n_obs, &i_left, &i_right)
        cdef double d_left, d_right, width, h_left, h_right, rate
        cdef bint parallel, known
        if i_left >= 0 and i_right >= 0:
            d_left, d_right = self.obs[i_left].distance, self.obs[i_right].distance
            width = d_left - d_right
            h_left, h_right = self.obs[i_left].heading, self.obs[i_right].heading
            parallel = fabs(h_left - h_right) <= self.start_parallel
            if has_speed:
                rate = spd * fabs(sin((h_left + h_right) / 2.0))
                parallel = parallel and rate <= self.max_start_rate
            known = self.width_frames >= self._frames(
                self.width_memory_min_s, self.width_memory_min_frames
            )
            if (
                parallel
                and lo <= width <= hi
                and (not known or fabs(width - self.width_memory) <= self.restart_width_tol)
            ):
                if n_confirm > MAX_CANDIDATES:
                    raise ValueError(f"{n_confirm} start frames: at most {MAX_CANDIDATES}")
                if self.n_cand == MAX_CANDIDATES:
                    self._drop_candidates(1)
                self.cand_left[self.n_cand] = d_left
                self.cand_right[self.n_cand] = d_right
                self.n_cand += 1
                if self.n_cand > n_confirm:
                    self._drop_candidates(self.n_cand - n_confirm)
            else:
                self.n_cand = 0
        else:
            self.n_cand = 0
        cdef double w_lo, w_hi, o_lo, o_hi, w, off
        if self.n_cand >= n_confirm:
            for k in range(self.n_cand):
                w = self.cand_left[k] - self.cand_right[k]
                off = -(self.cand_left[k] + self.cand_right[k]) / 2.0
                if k == 0:
                    w_lo = w_hi = w
                    o_lo = o_hi = off
                else:
                    w_hi = py_max(w_hi, w)
                    w_lo = py_min(w_lo, w)
                    o_hi = py_max(o_hi, off)
                    o_lo = py_min(o_lo, off)
            if w_hi - w_lo <= self.start_consistency and o_hi - o_lo <= self.start_consistency:
                self._set_state(off, 0.0, w, self.init_offset_var, self.init_rate_var,
                                self.init_width_var)
                self._started_now()
                return True
        if self.n_obs == 0:
            self.single_run = 0
            return False
        width = self.x[2] if self.started else self.width_memory
        cdef int one = 0
        if self.n_obs == 2 and (
            fabs(fabs(self.obs[1].distance) - width / 2.0)
            < fabs(fabs(self.obs[0].distance) - width / 2.0)
        ):
            one = 1
        cdef Obs pick = self.obs[one]
        cdef bint steady = (
            self.has_single
            and self.single_side == pick.side
            and fabs(self.single_distance - pick.distance) <= self.start_consistency
        )
        cdef bint along = not has_speed or spd * fabs(sin(pick.heading)) <= self.max_start_rate
        self.single_run = self.single_run + 1 if steady and along else <long>along
        self.has_single = True
        self.single_side = pick.side
        self.single_distance = pick.distance
        if not one_sided or self.single_run < n_confirm:
            return False
        cdef double sign = 1.0 if pick.side == LEFT else -1.0
        self._set_state(sign * width / 2.0 - pick.distance, 0.0, width,
                        self.one_sided_width_var, self.init_rate_var, self.one_sided_width_var)
        self._started_now()
        return True

    cdef void _drop_candidates(self, int n):
        """Drop the oldest ``n`` start candidates."""
        cdef int k
        for k in range(self.n_cand - n):
            self.cand_left[k] = self.cand_left[k + n]
            self.cand_right[k] = self.cand_right[k + n]
        self.n_cand -= n

    cdef int _remember_width(self, double dt) except -1:
        cdef int i_left, i_right
        last_ego_pair(self.kept, self.n_kept, &i_left, &i_right)
        cdef double width, gain
        if i_left >= 0 and i_right >= 0:
            width = self.kept[i_left].distance - self.kept[i_right].distance
            if self.width_frames == 0:
                self.width_memory = width
            else:
                gain = py_min(dt / self.width_memory_s, 1.0)
                self.width_memory += gain * (width - self.width_memory)
            self.width_frames += 1
        return 0

    cdef int _learn_heading_noise(self, bint has_speed, double spd, double dt) except -1:
        if self.n_kept == 0:
            return 0
        cdef int i_left, i_right
        last_ego_pair(self.kept, self.n_kept, &i_left, &i_right)
        cdef double var = 0.0, predicted, err, total, gain
        if i_left >= 0 and i_right >= 0:
            var = py_pow(-self.kept[i_left].heading - -self.kept[i_right].heading, 2.0) / 2.0
        if has_speed and spd >= self.min_heading_speed:
            predicted = py_asin(py_min(py_max(self.x[1] / spd, -1.0), 1.0))
            # sum() of the headings by grid marking (kept holds distinct ones), then the mean
            total = 0.0
            for k in range(self.n_kept):
                total = total + -self.kept[k].heading
            err = total / self.n_kept - predicted
            var = py_max(var, err * err - self.p[1][1] / py_pow(spd, 2.0))
        gain = py_min(dt / self.heading_noise_memory, 1.0)
        self.heading_var += gain * (var - self.heading_var)
        return 0

    cdef int _predict(self, double dt) except -1:
        cdef double qa = self.lateral_accel_var
        cdef double q01 = qa * py_pow(dt, 3.0) / 2.0
        self.x[0] = self.x[0] + dt * self.x[1]
        cdef double p00 = self.p[0][0], p01 = self.p[0][1], p02 = self.p[0][2]
        cdef double p10 = self.p[1][0], p11 = self.p[1][1], p12 = self.p[1][2]
        cdef double p20 = self.p[2][0], p21 = self.p[2][1], p22 = self.p[2][2]
        cdef double f0 = p00 + dt * p10, f1 = p01 + dt * p11, f2 = p02 + dt * p12
        self.p[0][0] = f0 + dt * f1 + qa * py_pow(dt, 4.0) / 4.0
        self.p[0][1] = f1 + q01
        self.p[0][2] = f2
        self.p[1][0] = p10 + dt * p11 + q01
        self.p[1][1] = p11 + qa * py_pow(dt, 2.0)
        self.p[1][2] = p12
        self.p[2][0] = p20 + dt * p21
        self.p[2][1] = p21
        self.p[2][2] = p22 + self.lane_width_walk_var * dt
        return 0

    cdef inline double _innovation(self, Obs *o):
        return o.distance - (-self.x[0] + (o.grid + 0.5) * self.x[2])

    cdef int _measure(self, Obs o) except -1:
        cdef double g = o.grid + 0.5
        cdef double variance = py_pow(self.marking_sigma * (1.0 + fabs(g) - 0.5), 2.0)
        cdef double k
        if o.grid == EGO_LEFT or o.grid == EGO_RIGHT:
            self._correct(o.distance, -1.0, 0.0, g, variance)
            return 0
        k = g
        self._correct(o.distance - k * self.x[2], -1.0, 0.0, 0.0,
                      variance + k * k * self.p[2][2])
        return 0

    cdef int _associate(self, bint has_speed, double spd, double dt) except -1:
        cdef double offset = self.x[0], width = self.x[2]
        cdef bint heading_check = False
        cdef double expected_heading = 0.0, heading_gate = 0.0
        if has_speed and spd >= self.min_heading_speed:
            expected_heading = py_asin(py_min(py_max(self.x[1] / spd, -1.0), 1.0))
            heading_gate = self.heading_gate + self.max_lateral_accel * dt / spd
            heading_check = True
        cdef double gate = self.outlier_gate + 0.5 * self.max_lateral_accel * dt * dt
        cdef int k, j, found
        cdef long index
        cdef double nu
        cdef Obs cand
        self.n_kept = 0
        for k in range(self.n_obs):
            cand = self.obs[k]
            if heading_check and fabs(-cand.heading - expected_heading) > heading_gate:
                continue
            index = py_round((cand.distance + offset) / width - 0.5)
            if index < EGO_RIGHT - self.outer_markings:
                index = EGO_RIGHT - self.outer_markings
            if index > EGO_LEFT + self.outer_markings:
                index = EGO_LEFT + self.outer_markings
            cand.grid = index
            nu = fabs(self._innovation(&cand))
            if nu > gate:
                continue
            found = -1
            for j in range(self.n_kept):
                if self.kept[j].grid == index:
                    found = j
            if found < 0:
                self.kept[self.n_kept] = cand
                self.n_kept += 1
            elif nu < fabs(self._innovation(&self.kept[found])):
                self.kept[found] = cand
        # sorted by -grid (the grids are distinct)
        cdef Obs swap
        if self.n_kept == 2 and self.kept[1].grid > self.kept[0].grid:
            swap = self.kept[0]
            self.kept[0] = self.kept[1]
            self.kept[1] = swap
        cdef double implied
        if self.n_kept == 2:
            implied = (self.kept[0].distance - self.kept[1].distance) / (
                self.kept[0].grid - self.kept[1].grid
            )
            if not self.width_lo <= implied <= self.width_hi:
                # the one with the smaller innovation stays (the first of equal ones)
                if fabs(self._innovation(&self.kept[1])) < fabs(self._innovation(&self.kept[0])):
                    self.kept[0] = self.kept[1]
                self.n_kept = 1
        return 0

    cdef int _take_heading(self, Obs *marks, int n, bint has_speed, double spd, double dt,
                           bint start) except -1:
        if n == 0:
            return 0
        cdef double h0 = -marks[0].heading, h1 = 0.0, rate, heading
        cdef int count = n
        if n == 2:
            h1 = -marks[1].heading
        if has_speed and n == 2:
            if fabs(h0 - h1) > self.heading_agreement:
                rate = self.x[1]
                # min(headings, key=...): the first of equal ones
                if fabs(spd * sin(h1) - rate) < fabs(spd * sin(h0) - rate):
                    h0 = h1
                count = 1
        if count == 2:
            heading = (0.0 + h0 + h1) / 2
        else:
            heading = (0.0 + h0) / 1
        self.heading = heading
        if not has_speed:
            return 0
        cdef double v_meas = spd * sin(heading)
        cdef double sigma = py_max(self.heading_sigma_floor, py_sqrt(self.heading_var))
        cdef double r = py_pow(py_max(spd, self.min_heading_speed) * sigma, 2.0) / count
        if start or fabs(v_meas - self.x[1]) <= self.rate_gate + self.max_lateral_accel * dt:
            self._correct(v_meas, 0.0, 1.0, 0.0, r)
        return 0

    cdef int _correct(self, double z, double h0, double h1, double h2, double r) except -1:
        cdef double p00 = self.p[0][0], p01 = self.p[0][1], p02 = self.p[0][2]
        cdef double p10 = self.p[1][0], p11 = self.p[1][1], p12 = self.p[1][2]
        cdef double p20 = self.p[2][0], p21 = self.p[2][1], p22 = self.p[2][2]
        cdef double a0 = h0 * p00 + h1 * p10 + h2 * p20
        cdef double a1 = h0 * p01 + h1 * p11 + h2 * p21
        cdef double a2 = h0 * p02 + h1 * p12 + h2 * p22
        cdef double s = a0 * h0 + a1 * h1 + a2 * h2 + r
        cdef double k0 = (p00 * h0 + p01 * h1 + p02 * h2) / s
        cdef double k1 = (p10 * h0 + p11 * h1 + p12 * h2) / s
        cdef double k2 = (p20 * h0 + p21 * h1 + p22 * h2) / s
        cdef double nu = z - (h0 * self.x[0] + h1 * self.x[1] + h2 * self.x[2])
        self.x[0] = self.x[0] + k0 * nu
        self.x[1] = self.x[1] + k1 * nu
        self.x[2] = py_min(py_max(self.x[2] + k2 * nu, self.width_lo), self.width_hi)
        self.p[0][0] = p00 - k0 * a0
        self.p[0][1] = p01 - k0 * a1
        self.p[0][2] = p02 - k0 * a2
        self.p[1][0] = p10 - k1 * a0
        self.p[1][1] = p11 - k1 * a1
        self.p[1][2] = p12 - k1 * a2
        self.p[2][0] = p20 - k2 * a0
        self.p[2][1] = p21 - k2 * a1
        self.p[2][2] = p22 - k2 * a2
        return 0

    cdef int _reindex(self):
        cdef double half = self.x[2] / 2.0 + self.reindex_hysteresis
        cdef int direction
        if self.x[0] > half:
            direction = 1
        elif self.x[0] < -half:
            direction = -1
        else:
            return 0
        self.x[0] -= direction * self.x[2]
        self.lane_shift += direction
        return direction

    cdef object _side(self, double dlc, double rate, bint detected, bint accepted):
        tlc = None if rate < self.min_tlc_rate else py_max(dlc, 0.0) / rate
        return self.side_state(dlc, rate, tlc, detected, accepted)

    cdef object _state(self, bint det_left, bint det_right, Obs *marks, int n, int changed):
        cdef double offset = self.x[0], rate = self.x[1], width = self.x[2]
        cdef double left_distance = width / 2.0 - offset, right_distance = -width / 2.0 - offset
        if not left_distance > right_distance:
            self.lane_position(left_distance, right_distance, self.heading, self.track_width,
                               self.marking_width)  # raises its ValueError
        # geometry.lane_position
        cdef double lane_width = left_distance - right_distance
        cdef double lane_offset = -(left_distance + right_distance) / 2.0
        cdef double cos_heading = cos(self.heading)
        cdef double dlc_left = (
            lane_width / 2.0 - lane_offset - self.marking_width / 2.0
            - self.track_width / 2.0 * cos_heading
        )
        cdef double dlc_right = (
            lane_width / 2.0 + lane_offset - self.marking_width / 2.0
            - self.track_width / 2.0 * cos_heading
        )
        cdef bint acc_left = False, acc_right = False
        cdef int k
        for k in range(n):
            if marks[k].grid == EGO_LEFT:
                acc_left = True
            elif marks[k].grid == EGO_RIGHT:
                acc_right = True
        return self.lane_state(
            offset,
            rate,
            width,
            self.heading,
            self._side(dlc_left, rate, det_left, acc_left),
            self._side(dlc_right, -rate, det_right, acc_right),
            self.lane_shift,
            changed,
        )
