"""A reference RONELD / RONELDv2 in NumPy float64, written from the method's description.

This is the test suite's independent oracle. It follows the behavioural specification
(``../shared/spec/roneld-algorithm.md``), the RONELDv2 paper and the decisions written down
in docs/ALGORITHM.md, section by section (the comments cite the section numbers), and it
never calls libroneld or any of its stage functions: the only thing shared with the library
is the meaning of the settings (:class:`pyroneld.TrackerConfig` is read as plain data).

It is written for clarity, not speed: plain loops, float64 everywhere, no quantisation of
the lane cache (the library stores cache points in 1/16 px, docs/ALGORITHM.md 2.9, which the
agreement tests allow for in their tolerances). Only 8-bit maps (K, H, W) are accepted.

The second entry, :meth:`Reference.update_lanes`, takes a lane-output detector's lanes
(docs/ALGORITHM.md 5, "Lanes in"), and every frame's :attr:`Output.lanes` lists the lanes
reported with their slots (6, "Every tracked lane out"), for either entry.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
import numpy.typing as npt

E_HALF = math.exp(-0.5)
MIN_STRAIGHT = 3  # a lane needs more than this many points (2.3)
MIN_CURVE = 9  # a curve needs at least this many points (2.3)
SIGMA_FLOOR = 0.5  # px, the floor of the v2 refit's s_i (2.5)
CURVE_ON, CURVE_OFF, CURVE_FRAMES = 15, 10, 10  # 2.11
# The k-sigma edge is inclusive (<=). With k = 0 only a lane identical to the track matches,
# and a float64 round trip through the merge and the Hesse form leaves ~1e-13 px of noise
# where the exact distance is 0, so the inclusive edge is taken this far beyond k sigma.
EDGE_EPS_PX = 1e-9


# ----------------------------------------------------------------------------- 2.1
def threshold(maps: npt.NDArray[np.uint8]) -> int:
    """T = max / 3, integer division, at least 1 (8-bit maps)."""
    return max(1, int(maps.max()) // 3)


# ----------------------------------------------------------------------------- 2.2
def extract(m: npt.NDArray[np.uint8], t: int) -> list[tuple[float, float, float]]:
    """Lane points (x, y, confidence in [0, 1]) of one map, top to bottom."""
    h, w = m.shape
    stride = max(1, h // 20)
    # hits[row, c] = number of values >= T in columns [0, c) of the row: a window test in O(1)
    hits = np.zeros((h, w + 1), dtype=np.int32)
    np.cumsum(m >= t, axis=1, out=hits[:, 1:])
    row, left, right = 0, 0, w
    points = []
    while row < h:
        if hits[row, right] - hits[row, left] == 0:
            row += 1
            continue
        block = m[row : min(row + stride, h), left:right]
        k = int(np.argmax(block))  # the first maximum in row-major order
        y, x = row + k // block.shape[1], left + k % block.shape[1]
        points.append((float(x), float(y), float(m[y, x]) / 255.0))
        left = max(0, math.trunc(x - w / 4))
        right = min(w, math.trunc(x + w / 4))
        row = row + stride + 1
    return points


# ----------------------------------------------------------------------------- 2.3, 2.4
def r2(x: npt.NDArray[np.float64], y: npt.NDArray[np.float64]) -> float:
    """Coefficient of determination with population moments; 1 when a variance is 0."""
    vx, vy = np.var(x), np.var(y)
    if vx == 0.0 or vy == 0.0:
        return 1.0
    cov = np.mean((x - x.mean()) * (y - y.mean()))
    return float(cov * cov / (vx * vy))


def fit(x: npt.NDArray[np.float64], y: npt.NDArray[np.float64], w: npt.NDArray[np.float64]):
    """Weighted least squares of x = a y + b; a vertical line when all rows are equal."""
    sw = w.sum()
    my, mx = (w * y).sum() / sw, (w * x).sum() / sw
    syy = (w * (y - my) ** 2).sum()
    if syy == 0.0:
        return 0.0, float(mx)
    a = (w * (y - my) * (x - mx)).sum() / syy
    return float(a), float(mx - a * my)


def to_hesse(a: float, b: float) -> tuple[float, float]:
    """x cos(theta) + y sin(theta) = r for x = a y + b, theta in (-pi/2, pi/2)."""
    n = math.hypot(1.0, a)
    return b / n, math.atan2(-a, 1.0)


def from_hesse(r: float, theta: float) -> tuple[float, float]:
    return -math.tan(theta), r / math.cos(theta)


# ----------------------------------------------------------------------------- 2.5
def bilinear(m: npt.NDArray[np.uint8], x: float, y: float) -> float:
    """The map at (x, y) (pixel centres at integer coordinates), as a confidence in [0, 1]."""
    h, w = m.shape
    x0, y0 = min(int(math.floor(x)), w - 1), min(int(math.floor(y)), h - 1)
    x1, y1 = min(x0 + 1, w - 1), min(y0 + 1, h - 1)
    fx, fy = x - x0, y - y0
    top = float(m[y0, x0]) * (1.0 - fx) + float(m[y0, x1]) * fx
    bottom = float(m[y1, x0]) * (1.0 - fx) + float(m[y1, x1]) * fx
    return float(top * (1.0 - fy) + bottom * fy) / 255.0


@dataclass
class PointSigma:
    x: float
    y: float
    confidence: float
    sigma: float


def point_sigma(
    m: npt.NDArray[np.uint8],
    x: float,
    y: float,
    nx: float,
    ny: float,
    limit: float,
    move: bool,
    subpixel: bool,
) -> PointSigma:
    """Hill-climb along the normal, then the e^-1/2 half-widths on both sides (2.5).

    ``m`` is the 8-bit map (sampled as confidences in [0, 1]). Samples lie at integer
    offsets s along the unit normal (nx, ny) from the extracted point; a sample outside the
    pixel centres ends a walk; the climb moves at most ``limit`` from the extracted point
    and the two crossing walks go up to ``limit`` from the moved point.
    """
    h, w = m.shape

    def inside(s: float) -> bool:
        px, py = x + s * nx, y + s * ny
        return 0.0 <= px <= w - 1 and 0.0 <= py <= h - 1

    def f(s: float) -> float:
        return bilinear(m, x + s * nx, y + s * ny)

    centre, cd = 0, f(0)
    if move:
        climbing = True
        while climbing:
            climbing = False
            for direction in (1, -1):
                s = centre + direction
                while abs(s) <= limit and inside(s):
                    v = f(s)
                    if v > cd:
                        centre, cd, climbing = s, v, True
                        break
                    if v <= E_HALF * cd:
                        break
                    s += direction
                if climbing:
                    break
    level = E_HALF * cd
    distances = []
    for direction in (1, -1):
        prev, d, found = cd, 1, None
        while d <= limit and inside(centre + direction * d):
            v = f(centre + direction * d)
            if v <= level:
                found = (d - 1) + (prev - level) / (prev - v)
                break
            prev, d = v, d + 1
        distances.append(found if found is not None else float(d - 1))
    sigma = 0.5 * (distances[0] + distances[1])
    offset = float(centre)
    if move and subpixel and inside(centre - 1) and inside(centre + 1):
        lo, mid, hi = f(centre - 1), cd, f(centre + 1)
        if lo > 0.0 and mid > 0.0 and hi > 0.0:
            l0, l1, l2 = math.log(lo), math.log(mid), math.log(hi)
            curvature = l0 - 2.0 * l1 + l2
            if curvature < 0.0:
                offset += min(0.5, max(-0.5, 0.5 * (l0 - l2) / curvature))
    return PointSigma(x + offset * nx, y + offset * ny, cd, sigma)


def median(v: list[float]) -> float:
    s = sorted(v)
    n = len(s)
    return s[n // 2] if n % 2 else 0.5 * (s[n // 2 - 1] + s[n // 2])


# ----------------------------------------------------------------------------- lanes
@dataclass
class Lane:
    map_index: int
    a: float
    b: float
    r: float
    theta: float
    points: npt.NDArray[np.float64]  # (N, 2) x, y, top to bottom
    point_confidence: npt.NDArray[np.float64]
    point_sigma: npt.NDArray[np.float64]
    confidence: float
    sigma: float
    is_curve: bool
    weight: float = 0.0  # this frame's w_f for a detection, W for a track
    track_id: int = 0
    frames_tracked: int = 0
    seen: bool = False
    unseen: int = 0  # frames since the latest detection (ALGORITHM.md 7.3), saturating at 255
    # lanes in: how far this lane's two float decisions were from going the other way, the
    # gap (px) between the last kept and the first dropped outlier distance and |r^2 all -
    # r^2 without the top three| of the curve test (inf when not taken)
    cut_margin: float = math.inf
    curve_margin: float = math.inf

    @property
    def n_points(self) -> int:
        return len(self.points)

    def x_at(self, y: float) -> float:
        return self.a * y + self.b


def build_lane(m8: npt.NDArray[np.uint8], t: int, index: int, cfg: Any) -> Lane | None:
    """2.2 - 2.5 for one map: points, curve test, fits, outliers, variance."""
    pts = extract(m8, t)
    n = len(pts)
    if n <= MIN_STRAIGHT:
        return None
    x = np.array([p[0] for p in pts])
    y = np.array([p[1] for p in pts])
    c = np.array([p[2] for p in pts])
    curve = n >= MIN_CURVE and r2(x, y) < r2(x[3:], y[3:])
    a, b = fit(x, y, c)
    if not curve:
        dist = np.abs(x - (a * y + b))
        drop = min(math.trunc(0.2 * n) + 1, n - 3)
        order = sorted(range(n), key=lambda i: dist[i])  # stable: ties keep index order
        keep = sorted(order[: n - drop])
        x, y, c = x[keep], y[keep], c[keep]
        a, b = fit(x, y, c)
    m = m8
    h, w = m.shape
    limit = cfg.search_limit_ratio * w
    # Normals from the points as extracted (before any moves).
    normals = []
    k = len(x)
    for i in range(k):
        if curve:
            j0, j1 = max(0, i - 1), min(k - 1, i + 1)
            dx, dy = x[j1] - x[j0], y[j1] - y[j0]
        else:
            dx, dy = a, 1.0
        length = math.hypot(dx, dy)
        normals.append((dy / length, -dx / length))
    measured = [
        point_sigma(m, x[i], y[i], *normals[i], limit, cfg.use_variance, cfg.use_subpixel)
        for i in range(k)
    ]
    sig = np.array([p.sigma for p in measured])
    if cfg.use_variance:
        order = sorted(range(k), key=lambda i: measured[i].y)
        measured = [measured[i] for i in order]
        sig = sig[order]
        x = np.array([p.x for p in measured])
        y = np.array([p.y for p in measured])
        c = np.array([p.confidence for p in measured])
        s = np.maximum(np.maximum(sig, median(list(sig))), SIGMA_FLOOR)
        a, b = fit(x, y, c / (s * s))
    r, theta = to_hesse(a, b)
    return Lane(
        map_index=index,
        a=a,
        b=b,
        r=r,
        theta=theta,
        points=np.stack([x, y], axis=1),
        point_confidence=c,
        point_sigma=sig,
        confidence=float(np.sqrt(np.mean(c * c))),
        sigma=float(np.sqrt(np.mean(sig * sig))),
        is_curve=bool(curve),
    )


def lane_distance(a1: float, b1: float, a2: float, b2: float, h: float) -> float:
    """RMS horizontal distance of two lines over rows 0..H (2.6)."""
    da, db = a1 - a2, b1 - b2
    return math.sqrt(max(0.0, da * da * h * h / 3.0 + da * db * h + db * db))


# ----------------------------------------------------------------------------- 5 lanes in
SLOT_EGO_LEFT, SLOT_EGO_RIGHT = 1, 2  # CULane's slots: 0 far-left, 1, 2, 3 far-right
MAX_LANE_POINTS = 20  # RONELD_MAX_POINTS: a lane keeps at most this many points
LANES_SIGMA_FLOOR_RATIO = 1.0 / 200.0  # the scatter sigma is at least W/200
LANES_SIGMA_SCATTER_GAIN = 2.0  # ... and twice the scatter of the kept points


def subsample(n: int, keep: int = MAX_LANE_POINTS) -> list[int]:
    """At most ``keep`` indices of 0..n-1, evenly spaced by index, both ends kept."""
    if n <= keep:
        return list(range(n))
    return [int(math.floor(j * (n - 1) / (keep - 1) + 0.5)) for j in range(keep)]


def build_lane_from_points(
    xy: npt.NDArray[np.float64],
    conf: npt.NDArray[np.float64] | None,
    sig: npt.NDArray[np.float64] | None,
    index: int,
    w: int,
    cfg: Any,
) -> Lane | None:
    """2.3 - 2.4 for a detector's lane (rows increasing); the sigma of 5 instead of 2.5."""
    keep = subsample(len(xy))
    x, y = xy[keep, 0].astype(np.float64), xy[keep, 1].astype(np.float64)
    c = np.ones(len(keep)) if conf is None else np.asarray(conf, np.float64)[keep]
    s_in = None if sig is None else np.asarray(sig, np.float64)[keep]
    n = len(x)
    if n <= MIN_STRAIGHT:
        return None
    curve_margin, cut_margin = math.inf, math.inf
    if n >= MIN_CURVE:
        r2_all, r2_low = r2(x, y), r2(x[3:], y[3:])
        curve, curve_margin = r2_all < r2_low, abs(r2_all - r2_low)
    else:
        curve = False
    a, b = fit(x, y, c)
    if not curve:
        dist = np.abs(x - (a * y + b))
        drop = min(math.trunc(0.2 * n) + 1, n - 3)
        order = sorted(range(n), key=lambda i: dist[i])
        if drop > 0:
            cut_margin = float(dist[order[n - drop]] - dist[order[n - drop - 1]])
        kept = sorted(order[: n - drop])
        x, y, c = x[kept], y[kept], c[kept]
        if s_in is not None:
            s_in = s_in[kept]
        a, b = fit(x, y, c)
    if s_in is None:
        normal = np.abs(x - (a * y + b)) / math.hypot(1.0, a)
        scatter = float(np.sqrt(np.mean(normal * normal)))
        sigma_i = max(LANES_SIGMA_SCATTER_GAIN * scatter, LANES_SIGMA_FLOOR_RATIO * w)
        point_sig = np.full(len(x), sigma_i)
    else:
        point_sig = s_in
    if cfg.use_variance:
        s = np.maximum(np.maximum(point_sig, median(list(point_sig))), SIGMA_FLOOR)
        a, b = fit(x, y, c / (s * s))
    r, theta = to_hesse(a, b)
    return Lane(
        map_index=index,
        a=a,
        b=b,
        r=r,
        theta=theta,
        points=np.stack([x, y], axis=1),
        point_confidence=c,
        point_sigma=point_sig,
        confidence=float(np.sqrt(np.mean(c * c))),
        sigma=float(np.sqrt(np.mean(point_sig * point_sig))),
        is_curve=bool(curve),
        cut_margin=cut_margin,
        curve_margin=curve_margin,
    )


# ----------------------------------------------------------------------------- 6 all lanes out
REPORT_WEIGHT_SHARE = 0.02
REPORT_DUP_RATIO = 1.0 / 20.0
MAX_OUTPUT_LANES = 6
SIDE_POINTS_UNKNOWN = 255  # 7.6: a side whose ego map is not in the frame


@dataclass
class Reported:
    lane: Lane
    slot: int
    top_y: float | None  # the drawn top row of a straight lane (None when drawn as a curve)
    drawn_as_curve: bool


def report(
    cache: list[Lane],
    left: Lane | None,
    right: Lane | None,
    curve_mode: bool,
    h: int,
    w: int,
    cfg: Any,
    ego_tops: tuple[float | None, float | None],
    drawn: tuple[bool, bool] = (True, True),
) -> list[Reported]:
    """The lanes reported this frame (ALGORITHM.md 6), left to right, with their slots;
    ``drawn`` says which selected ego lanes are drawn (7.6: one that is not still bounds
    the others and sets the reference weight)."""
    centre = cfg.center_ratio * w
    egos = [lane for lane in (left, right) if lane is not None]
    if egos:
        ref_weight = max(lane.weight for lane in egos)
    else:
        ref_weight = max((tr.weight for tr in cache), default=0.0)
    ranked = sorted(range(len(cache)), key=lambda q: -cache[q].weight)  # ties: the older
    chosen: list[Lane] = [
        lane for lane, shown in zip((left, right), drawn, strict=True) if lane is not None and shown
    ]
    for q in ranked:
        tr = cache[q]
        if any(tr is e for e in egos):
            continue
        if len(chosen) >= MAX_OUTPUT_LANES:
            break
        if not tr.seen or tr.weight < REPORT_WEIGHT_SHARE * ref_weight:
            continue
        # between the ego lanes, ends included (an ego lane missing: the centre line)
        bx = tr.x_at(h - 1)
        lim_left = left.x_at(h - 1) if left is not None else centre
        lim_right = right.x_at(h - 1) if right is not None else centre
        if lim_left <= bx <= lim_right:
            continue
        # a duplicate of any lane already reported: the ego lanes, then heavier ones
        if any(lane_distance(tr.a, tr.b, o.a, o.b, h) < REPORT_DUP_RATIO * w for o in chosen):
            continue
        chosen.append(tr)
    order = sorted(chosen, key=lambda lane: lane.x_at(h - 1))
    lefts = [lane for lane in order if lane.x_at(h - 1) < centre]
    rights = [lane for lane in order if lane.x_at(h - 1) >= centre]
    out = []
    for k, lane in enumerate(lefts):
        out.append((lane, -(len(lefts) - k)))
    for k, lane in enumerate(rights):
        out.append((lane, k + 1))
    reported = []
    for lane, slot in out:
        curve = bool(curve_mode and lane.n_points > MIN_CURVE)
        if lane is left or lane is right:
            top = ego_tops[0] if lane is left else ego_tops[1]
        else:  # up to its own top point, or the horizon row if that is higher
            top = min(float(lane.points[0, 1]), h * (1 - cfg.lane_ratio))
        reported.append(Reported(lane, slot, None if curve else top, curve))
    return reported


# ----------------------------------------------------------------------------- tracker
@dataclass
class Output:
    left: Lane | None
    right: Lane | None
    curve_mode: bool
    top_y: tuple[float | None, float | None]  # the drawn top row of each ego lane (2.12, 7.1)
    drawn_as_curve: tuple[bool, bool]
    threshold: int
    detections: list[Lane]
    tracks: list[Lane]
    lanes: list[Reported] = field(default_factory=list)  # ALGORITHM.md 6, left to right


@dataclass
class Reference:
    """The tracker of 2.6 - 2.12 over a clip; ``cfg`` is a TrackerConfig (read only)."""

    cfg: Any
    tracks: list[Lane] = field(default_factory=list)
    history: list[int] = field(default_factory=list)
    curve_mode: bool = False
    next_id: int = 1

    def reset(self) -> None:
        self.tracks, self.history, self.curve_mode, self.next_id = [], [], False, 1

    def _psi(self, index: int) -> float:
        ego = [i for i in self.cfg.ego_maps if i is not None]
        return self.cfg.ego_psi if index in ego else 1.0

    def update(self, maps: npt.NDArray[np.uint8]) -> Output:
        cfg = self.cfg
        k_maps, h, w = maps.shape
        t = threshold(maps)
        dets = [d for i in range(k_maps) if (d := build_lane(maps[i], t, i, cfg)) is not None]
        for d in dets:  # 2.7: w_f = psi c N
            d.weight = self._psi(d.map_index) * d.confidence * d.n_points
        # 7.6: what each side's ego map shows, points extracted before outlier removal (a
        # side whose ego map is not in the frame: unknown, the decision does not apply)
        shown = tuple(
            len(extract(maps[i], t)) if i is not None and i < k_maps else SIDE_POINTS_UNKNOWN
            for i in cfg.ego_maps
        )
        return self._track(dets, h, w, t, (shown[0], shown[1]))

    def update_lanes(
        self,
        lanes: list[npt.NDArray[np.float64]],
        width: int,
        height: int,
        slots: list[int | None] | None = None,
        confidences: list[npt.NDArray[np.float64] | None] | None = None,
        sigmas: list[npt.NDArray[np.float64] | None] | None = None,
    ) -> Output:
        """One frame of a lane-output detector (ALGORITHM.md 5): each lane (N, 2) x, y with
        rows strictly increasing, optional slot hints 0..3 (CULane order) or None."""
        cfg = self.cfg
        n = len(lanes)
        slots = list(slots) if slots is not None else [None] * n
        confidences = list(confidences) if confidences is not None else [None] * n
        sigmas = list(sigmas) if sigmas is not None else [None] * n
        dets: list[Lane] = []
        det_slots: list[int | None] = []
        for i in range(n):
            d = build_lane_from_points(
                np.asarray(lanes[i], np.float64), confidences[i], sigmas[i], i, width, cfg
            )
            if d is not None:
                dets.append(d)
                det_slots.append(slots[i])
        # 2.7 in 5: psi to a lane hinted ego-left (slot 1) or ego-right (slot 2), whatever
        # ego_maps says (they are map indices, these are CULane slots); a side without a
        # hinted ego lane among the built lanes gives it to the unhinted lane nearest the
        # centre line at the bottom row on that side (ties: the earlier lane); a lane exactly
        # on the centre line is on neither side.
        centre = cfg.center_ratio * width
        psi = [s in (SLOT_EGO_LEFT, SLOT_EGO_RIGHT) for s in det_slots]
        for ego_slot, sign in ((SLOT_EGO_LEFT, -1.0), (SLOT_EGO_RIGHT, 1.0)):
            if ego_slot in det_slots:
                continue
            best, best_dist = None, math.inf
            for q, (d, s) in enumerate(zip(dets, det_slots, strict=True)):
                off = sign * (d.x_at(height - 1) - centre)
                if s is None and off > 0.0 and off < best_dist:
                    best, best_dist = q, off
            if best is not None:
                psi[best] = True
        for q, d in enumerate(dets):
            d.weight = (cfg.ego_psi if psi[q] else 1.0) * d.confidence * d.n_points
        # 7.6: a side shows the input points of its ego lane (the built lane that took psi
        # on that side), 0 without one
        shown = [0, 0]
        for q, d in enumerate(dets):
            if psi[q]:
                hinted = det_slots[q]
                side = (
                    (hinted == SLOT_EGO_RIGHT)
                    if hinted is not None
                    else d.x_at(height - 1) > centre
                )
                shown[int(side)] = min(255, len(lanes[d.map_index]))
        return self._track(dets, height, width, 0, (shown[0], shown[1]))

    def _track(self, dets: list[Lane], h: int, w: int, t: int, shown: tuple[int, int]) -> Output:
        cfg = self.cfg
        # 2.6: each detection picks its closest track (ties: the older); a track keeps
        # only its closest detection (ties: the earlier detection).
        choice: list[int | None] = []
        for d in dets:
            best, best_dist = None, math.inf
            for j, tr in enumerate(self.tracks):
                dist = lane_distance(d.a, d.b, tr.a, tr.b, h)
                ok = (
                    dist <= cfg.match_sigma * d.sigma + EDGE_EPS_PX
                    if cfg.use_sigma_match
                    else dist < cfg.match_width_ratio * w
                )
                if ok and dist < best_dist:
                    best, best_dist = j, dist
            choice.append(best)
        owner: dict[int, tuple[float, int]] = {}
        for i, (d, j) in enumerate(zip(dets, choice, strict=True)):
            if j is None:
                continue
            dist = lane_distance(d.a, d.b, self.tracks[j].a, self.tracks[j].b, h)
            if j not in owner or dist < owner[j][0]:
                owner[j] = (dist, i)
        matched_det = {i: j for j, (_, i) in owner.items()}
        # 2.7, 2.8: update matched tracks, decay the others.
        linear = cfg.weighting == "linear"
        alpha = cfg.alpha
        updated: list[Lane] = []
        for j, tr in enumerate(self.tracks):
            if j in owner:
                d = dets[owner[j][1]]
                prev = tr.weight
                new_w = prev + d.weight if linear else alpha * d.weight + (1 - alpha) * prev
                r, theta, sigma = d.r, d.theta, d.sigma
                # 7.5: with a merge gate g > 0, a match farther than g sigmas of the
                # detection keeps the detection's line
                gated = cfg.merge_gate > 0 and not owner[j][0] <= cfg.merge_gate * d.sigma
                if cfg.use_merge and not gated:
                    den = d.weight * tr.sigma + prev * d.sigma
                    zeta = 1.0 if den == 0.0 else d.weight * tr.sigma / den
                    r = zeta * d.r + (1 - zeta) * tr.r
                    theta = zeta * d.theta + (1 - zeta) * tr.theta
                    sigma = zeta * d.sigma + (1 - zeta) * tr.sigma
                a, b = from_hesse(r, theta)
                new = replace(
                    d,
                    a=a,
                    b=b,
                    r=r,
                    theta=theta,
                    sigma=sigma,
                    weight=new_w,
                    track_id=tr.track_id,
                    frames_tracked=min(65535, tr.frames_tracked + 1),
                    seen=True,
                )
                updated.append(new)
            else:
                decayed = tr.weight / math.e if linear else (1 - alpha) * tr.weight
                updated.append(
                    replace(tr, weight=decayed, seen=False, unseen=min(255, tr.unseen + 1))
                )
        # 2.9: drop below the floor, then insert the new lanes in map order.
        cache = [tr for tr in updated if tr.weight >= cfg.weight_floor]
        n_old = len(cache)
        old_ids = {tr.track_id for tr in cache}
        for i, d in enumerate(dets):
            if i in matched_det:
                continue
            new = replace(
                d,
                weight=d.weight if linear else alpha * d.weight,
                track_id=self.next_id,
                frames_tracked=1,
                seen=True,
            )
            self.next_id += 1
            if len(cache) >= cfg.cache_capacity:
                pool = [q for q, tr in enumerate(cache) if tr.track_id in old_ids]
                if not pool:
                    pool = list(range(len(cache)))
                victim = min(pool, key=lambda q: (cache[q].weight, q))
                old_ids.discard(cache[victim].track_id)
                del cache[victim]
            cache.append(new)
        del n_old
        self.tracks = cache

        # 2.10: ego lanes by weight (ties: the older track), with last frame's curve mode;
        # 7.2: EWMA weights divided by 1 - (1 - alpha)^n, n the frames a track was seen;
        # 7.3: a track unseen for coast_limit frames or more is not a candidate.
        def select_weight(tr: Lane) -> float:
            if not cfg.use_bias_correction or linear:
                return tr.weight
            return tr.weight / (1.0 - (1.0 - alpha) ** tr.frames_tracked)

        ranked = sorted(range(len(cache)), key=lambda q: -select_weight(cache[q]))
        centre = cfg.center_ratio * w
        left = right = None
        for q in ranked:
            tr = cache[q]
            if cfg.coast_limit and tr.unseen >= cfg.coast_limit:
                continue
            bottom_x = tr.x_at(h - 1)
            top_px, bottom_px = tr.points[0, 0], tr.points[-1, 0]
            if left is None and bottom_x < centre and (self.curve_mode or top_px >= bottom_px):
                left = tr
            elif right is None and bottom_x >= centre and (self.curve_mode or top_px <= bottom_px):
                right = tr
        # 2.11: curve mode from the last 10 frames.
        count = sum(1 for lane in (left, right) if lane is not None and lane.is_curve)
        self.history = (self.history + [count])[-CURVE_FRAMES:]
        total = sum(self.history)
        if total >= CURVE_ON:
            self.curve_mode = True
        elif total <= CURVE_OFF:
            self.curve_mode = False
        # 7.6: a selected ego lane not seen this frame is not drawn when its side shows
        # fewer than absent_points points; it stays selected for the other lanes' bounds.
        shown_ego = tuple(
            lane is not None and not (cfg.absent_points and not lane.seen and n < cfg.absent_points)
            for lane, n in zip((left, right), shown, strict=True)
        )
        sel_left, sel_right = left, right
        left = left if shown_ego[0] else None
        right = right if shown_ego[1] else None
        # 2.12: the common top row of straight lanes (7.1: or each lane's own).
        horizon = h * (1 - cfg.lane_ratio)
        tops = [lane.points[0, 1] for lane in (left, right) if lane is not None]
        shared = min([horizon] + tops)
        top_y = tuple(
            None
            if lane is None
            else (min(horizon, lane.points[0, 1]) if cfg.use_own_top else shared)
            for lane in (left, right)
        )
        drawn = tuple(
            bool(self.curve_mode and lane is not None and lane.n_points > MIN_CURVE)
            for lane in (left, right)
        )
        reported = report(
            cache,
            sel_left,
            sel_right,
            self.curve_mode,
            h,
            w,
            cfg,
            top_y,
            (shown_ego[0], shown_ego[1]),
        )
        return Output(left, right, self.curve_mode, top_y, drawn, t, dets, list(cache), reported)
