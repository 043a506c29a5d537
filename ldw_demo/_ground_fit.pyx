# _ground_fit.pyx - one lane's marking fit of each cycle in C: its map points back-projected to
# the road (ldw_demo.geometry._ground_samples), its weighted least squares in closed form
# (_closed_form_polyfit), the check that no coefficient lies near a CAN rounding boundary
# (_near_rounding) and the fit's residual and range (_marking), with the same IEEE double
# operations in the same order as that Python, so every float is the same to the bit. What the
# closed form must not decide (ill-conditioned normal equations, a coefficient near a rounding
# boundary, anything not finite, points of another dtype or shape) is handed back to the
# Python reference (REFERENCE), which fits it with numpy's polyfit as before or raises the
# error it always raised.
# cython: language_level=3

from cpython.mem cimport PyMem_Free, PyMem_Realloc
from libc.math cimport fabs, floor, isfinite, sqrt
from libc.float cimport DBL_MAX

# What fit() returns instead of a fit: no fit from these points (too few, or all at one
# distance), or: let the Python reference fit them.
NO_FIT = 0
REFERENCE = 1


cdef class GroundFit:
    """One camera's back-projection (:class:`pyroneld.camera.CameraModel` at map resolution,
    as plain doubles) and the fit's settings (ldw_demo.geometry's constants).

    ``rot``: the camera's rotation, row by row (9 values). ``limits``: ``(min_range_m,
    min_sigma_px, min_points, curve_min_points, curve_min_span_m, min_normal_det,
    guard_steps)``, see ldw_demo.geometry.
    """

    cdef double cx, cy, fx, fy
    cdef double r00, r01, r02, r10, r11, r12, r20, r21, r22
    cdef double height, forward, lateral
    cdef double min_range, min_sigma, curve_min_span, min_det, guard
    cdef Py_ssize_t min_points, curve_min_points
    cdef double *buf  # x, y, w of the kept points, three per point
    cdef Py_ssize_t capacity

    def __cinit__(self):
        self.buf = NULL
        self.capacity = 0

    def __dealloc__(self):
        PyMem_Free(self.buf)

    def __init__(
        self,
        double cx,
        double cy,
        double fx,
        double fy,
        rot,
        double height,
        double forward,
        double lateral,
        limits,
    ):
        self.cx, self.cy, self.fx, self.fy = cx, cy, fx, fy
        (self.r00, self.r01, self.r02, self.r10, self.r11, self.r12,
         self.r20, self.r21, self.r22) = rot
        self.height, self.forward, self.lateral = height, forward, lateral
        (self.min_range, self.min_sigma, self.min_points, self.curve_min_points,
         self.curve_min_span, self.min_det, self.guard) = limits

    cdef int _reserve(self, Py_ssize_t n) except -1:
        if n <= self.capacity:
            return 0
        cdef double *grown = <double *>PyMem_Realloc(self.buf, 3 * n * sizeof(double))
        if grown == NULL:
            raise MemoryError()
        self.buf = grown
        self.capacity = n
        return 0

    cdef Py_ssize_t _samples(
        self, const float[:, :] pts, const float[:] sig, bint has_sigma, double max_range
    ) except -1:
        """_ground_samples into self.buf; the number of points kept."""
        cdef Py_ssize_t i, n = 0, count = pts.shape[0]
        cdef double u, v, s, a, b, dz, t, gx, gy, depth
        cdef double x_hi = DBL_MAX if DBL_MAX < max_range else max_range  # min(max_range, big)
        self._reserve(count)
        for i in range(count):
            u = pts[i, 0]
            v = pts[i, 1]
            s = sig[i] if has_sigma else 1.0
            a = (u - self.cx) / self.fx
            b = (v - self.cy) / self.fy
            dz = self.r02 * a + self.r12 * b + self.r22
            if not dz < 0.0:
                continue
            t = -self.height / dz
            gx = self.forward + t * (self.r00 * a + self.r10 * b + self.r20)
            gy = self.lateral + t * (self.r01 * a + self.r11 * b + self.r21)
            if not (self.min_range <= gx <= x_hi and isfinite(gy)):
                continue
            if not s >= self.min_sigma:
                s = self.min_sigma
            elif s > DBL_MAX:
                s = DBL_MAX
            depth = gx - self.forward
            if depth < self.height:
                depth = self.height
            self.buf[3 * n] = gx
            self.buf[3 * n + 1] = gy
            self.buf[3 * n + 2] = 1.0 / (s * depth / self.fx)
            n += 1
        return n

    def samples(self, points, sigma, double max_range):
        """The kept points as lists (x, y, w): _ground_samples of float32 points."""
        cdef const float[:, :] pts = points
        cdef const float[:] sig = pts[:, 0] if sigma is None else sigma
        if sig.shape[0] != pts.shape[0] or pts.shape[1] != 2:
            raise ValueError("points (n, 2) and sigma (n,) needed")
        cdef Py_ssize_t i, n = self._samples(pts, sig, sigma is not None, max_range)
        return (
            [self.buf[3 * i] for i in range(n)],
            [self.buf[3 * i + 1] for i in range(n)],
            [self.buf[3 * i + 2] for i in range(n)],
        )

    def fit(self, points, sigma, double max_range, tuple steps):
        """The marking of ``points`` (float32 (n, 2) map pixels, ``sigma`` their float32 ridge
        sigmas or None) with its coefficients rounded to ``steps`` (m, rad, 1/m):
        ``(c0, c1, c2, x_min, x_max, n_points, rms)``, or NO_FIT, or REFERENCE."""
        cdef const float[:, :] pts
        cdef const float[:] sig
        try:
            pts = points
            sig = pts[:, 0] if sigma is None else sigma
        except (TypeError, ValueError):  # another dtype or dimension: the reference's
            return REFERENCE
        if pts.shape[1] != 2 or sig.shape[0] != pts.shape[0]:
            return REFERENCE
        cdef Py_ssize_t i, n = self._samples(pts, sig, sigma is not None, max_range)
        cdef double *p = self.buf
        # _Samples.degree
        if n < self.min_points:
            return NO_FIT
        cdef double lo = p[0], hi = p[0], xi
        for i in range(1, n):
            xi = p[3 * i]
            if xi < lo:
                lo = xi
            if xi > hi:
                hi = xi
        cdef double span = hi - lo
        cdef int degree
        if n >= self.curve_min_points and span >= self.curve_min_span:
            degree = 2
        elif span > 0.0:
            degree = 1
        else:
            return NO_FIT
        # _closed_form_polyfit
        cdef double mid = 0.5 * (lo + hi), half = 0.5 * (hi - lo)
        cdef double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0, s4 = 0.0
        cdef double t0 = 0.0, t1 = 0.0, t2 = 0.0
        cdef double yi, wi, v0, v1, v2, t
        for i in range(n):
            xi = p[3 * i]
            yi = p[3 * i + 1]
            wi = p[3 * i + 2]
            v0 = wi * wi
            t = (xi - mid) / half
            v1 = v0 * t
            v2 = v1 * t
            s0 += v0
            s1 += v1
            s2 += v2
            s3 += v2 * t
            s4 += v2 * t * t
            t0 += v0 * yi
            t1 += v1 * yi
            t2 += v2 * yi
        cdef double r = mid / half
        cdef double det, b0, b1, b2, c0, c1, c2
        cdef double m00, m01, m02, m11, m12, m22
        if degree == 1:
            det = s0 * s2 - s1 * s1
            if not fabs(det) > self.min_det * s0 * s2:
                return REFERENCE
            b0 = (t0 * s2 - s1 * t1) / det
            b1 = (s0 * t1 - s1 * t0) / det
            c0 = b0 - b1 * r
            c1 = b1 / half
            c2 = 0.0
        else:
            m00 = s2 * s4 - s3 * s3
            m01 = s2 * s3 - s1 * s4
            m02 = s1 * s3 - s2 * s2
            m11 = s0 * s4 - s2 * s2
            m12 = s1 * s2 - s0 * s3
            m22 = s0 * s2 - s1 * s1
            det = s0 * m00 + s1 * m01 + s2 * m02
            if not fabs(det) > self.min_det * s0 * s2 * s4:
                return REFERENCE
            b0 = (m00 * t0 + m01 * t1 + m02 * t2) / det
            b1 = (m01 * t0 + m11 * t1 + m12 * t2) / det
            b2 = (m02 * t0 + m12 * t1 + m22 * t2) / det
            c0 = b0 - b1 * r + b2 * r * r
            c1 = (b1 - 2.0 * b2 * r) / half
            c2 = b2 / (half * half)
        # _near_rounding (of c0, c1 and 2 c2); a value that is not finite is the reference's
        cdef double q, step
        cdef double values[3]
        values[0] = c0
        values[1] = c1
        values[2] = 2.0 * c2
        for i in range(3):
            step = steps[i]
            q = values[i] / step
            if not isfinite(q):
                return REFERENCE
            if fabs(q - floor(q) - 0.5) < self.guard:
                return REFERENCE
        # _marking: the residual of y(x) = c0 + c1 x + c2 x^2 / 2
        c2 = values[2]
        cdef double half_c2 = 0.5 * c2, sq = 0.0, res
        for i in range(n):
            xi = p[3 * i]
            res = p[3 * i + 1] - (c0 + c1 * xi + half_c2 * xi * xi)
            sq += res * res
        return (c0, c1, c2, lo, hi, n, sqrt(sq / n))
