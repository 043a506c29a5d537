"""Probability maps as a CULane-trained network (ENet-SAD, SCNN) would output them.

Each marking becomes a ridge whose cross-section is a Gaussian of the network's blur widened by
the marking's projected paint width, then the whole network output is smoothed with the 9 x 9
mean filter of the ENet-SAD test script, as the sample's ``*_avg.png`` maps were. Nothing is
drawn above the network's crop row (CULane networks see only camera rows 240 and below).
docs/SYNTH.md compares the result with the real maps of ../shared/data/culane-sample.

Drawing is vectorised per ridge: for every image row the marking covers, a window of columns
around the marking centre gets its Gaussian profile in one numpy expression, so a frame of four
976 x 351 maps costs a few milliseconds.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import cv2
import numpy as np
from numpy.typing import DTypeLike, NDArray

from pyroneld.synth.camera import CameraModel
from pyroneld.synth.road import MarkingKind, MarkingStyle
from pyroneld.synth.scene import MarkingRows

FloatArray = NDArray[np.float64]

# Default map size: the ENet-SAD maps of the CULane sample (spec section 5).
DEFAULT_MAP_WIDTH = 976
DEFAULT_MAP_HEIGHT = 351
N_MAPS = 4
# CULane networks are fed camera rows 240..589 (the top 240 rows are cut; the sample's maps are
# zero in map rows 0..142 = 240 * 351 / 590, and 351 - 143 = 208 rows is ENet-SAD's output).
CULANE_CROP_ROWS = 240.0
# Measured on the sample (docs/SYNTH.md): the ego maps peak at a median of 248 of 255; 250
# before the mean filter's rounding of the ridge's top gives that median.
DEFAULT_PEAK = 250.0 / 255.0
# Gaussian blur of the network across a ridge, before the mean filter (px at 976 px map width);
# fitted to the sample's ridge widths: full width at half maximum 11.5 px normal to the ridge
# near the horizon and 13.5 px near the bottom, where the paint itself is ~10 px wide.
DEFAULT_SIGMA_PX = 4.0
REFERENCE_MAP_WIDTH = 976.0
# The ENet-SAD test script smooths each map with a 9 x 9 mean filter with zero padding.
DEFAULT_BOX = 9
# The response fades over the last rows before the horizon: in the sample the peak is 230 nine
# rows below the vanishing point and the ridge (at a third of its peak) ends 0.7 rows above it;
# 2.5 rows reproduces both (231 and 0.4 rows, docs/SYNTH.md).
DEFAULT_FAR_FADE_ROWS = 2.5
# CULane-trained networks draw dashed lines as continuous ridges (the labels join the dashes);
# along the sample's dashed ego-right line the peak varies by under 2 %, so gaps get 98 %.
DEFAULT_GAP_FILL = 0.98
# A ridge's profile is drawn out to this many standard deviations (beyond: 1 % of the peak).
PROFILE_EXTENT_SIGMA = 3.0
# Widest half window drawn for one row (px); wider profiles are cut there.
MAX_HALF_WINDOW = 96
# Normalisation: 8-bit maps store probability * 255.
U8_SCALE = 255.0


@dataclass(frozen=True)
class ResponseModel:
    """How the simulated network responds to a marking.

    ``peak``: ridge maximum on paint (probability, 0..1); ``sigma_px``: the network's blur
    across a ridge (px at 976 px map width, scaled with the map width); ``far_fade_rows``: the
    response falls as ``1 - exp(-rows_below_horizon / far_fade_rows)``; ``far_decay_m``: an
    extra ``exp(-distance / far_decay_m)`` (weak far field; infinite = off); ``gap_fill``:
    relative response over the gaps of dashed lines; ``box``: side of the final mean filter
    (px, odd, 1 = off).
    """

    peak: float = DEFAULT_PEAK
    sigma_px: float = DEFAULT_SIGMA_PX
    far_fade_rows: float = DEFAULT_FAR_FADE_ROWS
    far_decay_m: float = float("inf")
    gap_fill: float = DEFAULT_GAP_FILL
    box: int = DEFAULT_BOX

    def __post_init__(self) -> None:
        if not 0.0 < self.peak <= 1.0:
            raise ValueError(f"response peak must be in (0, 1], got {self.peak}")
        if not self.sigma_px > 0.0:
            raise ValueError(f"response sigma_px must be positive, got {self.sigma_px}")
        if not self.far_fade_rows > 0.0 or not self.far_decay_m > 0.0:
            raise ValueError("far_fade_rows and far_decay_m must be positive")
        if not 0.0 <= self.gap_fill <= 1.0:
            raise ValueError(f"gap_fill must be in [0, 1], got {self.gap_fill}")
        if self.box < 1 or self.box % 2 == 0:
            raise ValueError(f"box filter size must be odd and >= 1, got {self.box}")


@dataclass(frozen=True)
class Ridge:
    """One line to draw: its rows, the map it goes to and a gain per row (0..1+).

    ``style`` decides the dash modulation (None: continuous response, e.g. a false line);
    ``sigma_scale`` widens the profile.
    """

    map_index: int
    rows: MarkingRows
    gain: FloatArray | float = 1.0
    style: MarkingStyle | None = None
    sigma_scale: float = 1.0


@dataclass(frozen=True)
class Blob:
    """A compact false response (arrow, text, spurious activation): an elliptical Gaussian
    centred at map pixel (x, y) with standard deviations (sx, sy) px and peak ``amplitude``."""

    map_index: int
    x: float
    y: float
    sx: float
    sy: float
    amplitude: float


@dataclass(frozen=True)
class Box:
    """An axis-aligned region of the map (px, inclusive-exclusive) whose response is multiplied
    by ``keep`` (0 = fully hidden), e.g. the rear of a vehicle ahead."""

    x0: float
    y0: float
    x1: float
    y1: float
    keep: float = 0.0


@dataclass(frozen=True)
class MapEffects:
    """Whole-map effects of one frame: occluding boxes, false blobs, a Gaussian blur (px, 0 =
    off) and additive noise: a (K, rows, cols) grid stretched (nearest neighbour) over the
    network region below row ``noise_first_row`` (map row), or None."""

    boxes: tuple[Box, ...] = ()
    blobs: tuple[Blob, ...] = ()
    blur_sigma: float = 0.0
    noise: NDArray[np.float32] | None = None
    noise_first_row: int = 0


@dataclass
class MapRenderer:
    """Renders K = 4 probability maps for a camera at ``map_size``.

    Parameters
    ----------
    camera
        The camera at its own resolution (e.g. 1640 x 590).
    map_size
        (width, height) of the maps (default 976 x 351).
    response
        The network's response model.
    crop_rows
        Camera rows cut from the top before the network (CULane: 240).
    """

    camera: CameraModel
    map_size: tuple[int, int] = (DEFAULT_MAP_WIDTH, DEFAULT_MAP_HEIGHT)
    response: ResponseModel = field(default_factory=ResponseModel)
    crop_rows: float = CULANE_CROP_ROWS
    _buf: NDArray[np.float32] = field(init=False, repr=False)
    _map_camera: CameraModel = field(init=False, repr=False)
    _fresh: list[bool] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        width, height = self.map_size
        if width < 16 or height < 16:
            raise ValueError(f"map size must be at least 16 x 16 px, got {width}x{height}")
        if not 0.0 <= self.crop_rows < self.camera.height:
            raise ValueError(
                f"crop_rows must be within 0..{self.camera.height - 1} camera rows, "
                f"got {self.crop_rows}"
            )
        self._buf = np.zeros((N_MAPS, self.net_rows, width + 4 * MAX_HALF_WINDOW), np.float32)
        self._map_camera = self.camera.scaled_to(width, height)
        self._fresh = [True] * N_MAPS

    # ------------------------------------------------------------------ geometry
    @property
    def width(self) -> int:
        return int(self.map_size[0])

    @property
    def height(self) -> int:
        return int(self.map_size[1])

    @property
    def scale(self) -> tuple[float, float]:
        """Map pixels per camera pixel, (x, y)."""
        return self.width / self.camera.width, self.height / self.camera.height

    @property
    def crop_row(self) -> int:
        """First map row the network sees (143 for CULane at 351 rows)."""
        return int(np.ceil(self.crop_rows * self.scale[1] - 1e-9))

    @property
    def net_rows(self) -> int:
        return self.height - self.crop_row

    @property
    def map_camera(self) -> CameraModel:
        """The camera model at map resolution."""
        return self._map_camera

    @property
    def sigma_px(self) -> float:
        """The network blur at this map width (px)."""
        return self.response.sigma_px * self.width / REFERENCE_MAP_WIDTH

    # ------------------------------------------------------------------ drawing
    def render(
        self,
        ridges: Sequence[Ridge],
        effects: MapEffects | None = None,
        dtype: DTypeLike = np.uint8,
    ) -> NDArray[np.generic]:
        """Draw ``ridges`` and ``effects`` into (K, H, W) maps of ``dtype`` (uint8 or float32)."""
        dt = np.dtype(dtype)
        if dt not in (np.dtype(np.uint8), np.dtype(np.float32)):
            raise ValueError(f"maps can be uint8 or float32, not {dt}")
        effects = effects or MapEffects()
        buf = self._buf
        buf.fill(0.0)
        self._fresh = [True] * N_MAPS
        horizon = self._map_camera.horizon_row()
        for ridge in ridges:
            if not 0 <= ridge.map_index < N_MAPS:
                raise ValueError(f"ridge map_index must be 0..{N_MAPS - 1}, got {ridge.map_index}")
            self._draw_ridge(ridge, horizon)
        for blob in effects.blobs:
            self._draw_blob(blob)
        pad = 2 * MAX_HALF_WINDOW
        view = buf[:, :, pad : pad + self.width]
        for box in effects.boxes:
            self._apply_box(view, box)
        net = np.empty((N_MAPS, self.net_rows, self.width), np.float32)
        for k in range(N_MAPS):
            src = view[k]
            if effects.blur_sigma > 0.0:
                src = cv2.GaussianBlur(np.ascontiguousarray(src), (0, 0), effects.blur_sigma)
            if self.response.box > 1:
                b = self.response.box
                cv2.blur(src, (b, b), dst=net[k], borderType=cv2.BORDER_CONSTANT)
            else:
                net[k] = src
        if effects.noise is not None:
            self._add_noise(net, effects.noise, effects.noise_first_row)
        np.clip(net, 0.0, 1.0, out=net)
        out = np.zeros((N_MAPS, self.height, self.width), dt)
        if dt == np.dtype(np.uint8):
            for k in range(N_MAPS):
                cv2.convertScaleAbs(net[k], dst=out[k, self.crop_row :], alpha=U8_SCALE)
        else:
            out[:, self.crop_row :] = net
        return out

    def _draw_ridge(self, ridge: Ridge, horizon: float) -> None:
        mr = ridge.rows
        if mr.empty:
            return
        resp = self.response
        below = mr.rows.astype(np.float64) - horizon
        amp = resp.peak * np.asarray(ridge.gain, dtype=np.float64) * np.ones(mr.rows.shape)
        amp *= 1.0 - np.exp(-np.maximum(below, 0.0) / resp.far_fade_rows)
        if np.isfinite(resp.far_decay_m):
            amp *= np.exp(-np.maximum(mr.distance, 0.0) / resp.far_decay_m)
        if ridge.style is not None and ridge.style.kind is MarkingKind.DASHED:
            amp *= np.where(ridge.style.painted(mr.s), 1.0, resp.gap_fill)
        sigma_n = self.sigma_px * ridge.sigma_scale
        stretch2 = 1.0 + mr.slope**2
        paint2 = np.nan_to_num(mr.paint, nan=0.0) ** 2 / 12.0
        # Normal and horizontal variance of the ridge before the mean filter.
        var_n = sigma_n**2 + paint2 / stretch2
        var_h = sigma_n**2 * stretch2 + paint2
        # The mean filter lowers a Gaussian ridge's peak by about sigma / sqrt(sigma^2 + var_box);
        # pre-compensate so that the peak after filtering is `peak`.
        var_box = (resp.box**2 - 1) / 12.0
        amp *= np.sqrt(1.0 + var_box / var_n)
        sig_h = np.sqrt(var_h)
        rows, x = mr.rows, mr.x
        if rows[0] > self.crop_row:
            rows, x, amp, sig_h = _end_cap(rows, x, amp, sig_h, mr.slope[0], sigma_n)
        half = int(min(np.ceil(PROFILE_EXTENT_SIGMA * float(sig_h.max())), MAX_HALF_WINDOW))
        centre = np.rint(x)
        keep = (
            (amp > 0.0)
            & (centre - half <= self.width - 1)
            & (centre + half >= 0)
            & (rows >= self.crop_row)
        )
        if not np.any(keep):
            return
        r = rows[keep] - self.crop_row
        c0 = centre[keep].astype(np.int64)
        # Distance of every window column from the marking centre, in standard deviations.
        offs = np.arange(-half, half + 1, dtype=np.float32)
        z = ((c0 - x[keep]).astype(np.float32)[:, None] + offs) * (1.0 / sig_h[keep]).astype(
            np.float32
        )[:, None]
        q = z * z
        np.minimum(q, PROFILE_EXTENT_SIGMA**2, out=q)
        vals = np.exp(np.float32(-0.5) * q)
        # Subtract the value at the cut so the profile reaches zero smoothly there.
        vals -= np.float32(np.exp(-0.5 * PROFILE_EXTENT_SIGMA**2))
        vals *= amp[keep].astype(np.float32)[:, None] / np.float32(
            1.0 - np.exp(-0.5 * PROFILE_EXTENT_SIGMA**2)
        )
        pad = 2 * MAX_HALF_WINDOW
        plane = self._buf[ridge.map_index]
        stride = plane.shape[1]
        flat = (r * stride + c0 + (pad - half))[:, None] + np.arange(2 * half + 1)
        pv = plane.reshape(-1)
        if self._fresh[ridge.map_index]:
            pv[flat] = vals
            self._fresh[ridge.map_index] = False
        else:
            pv[flat] = np.maximum(pv[flat], vals)

    def _add_noise(
        self, net: NDArray[np.float32], grid: NDArray[np.float32], first_row: int
    ) -> None:
        if grid.ndim != 3 or grid.shape[0] != N_MAPS:
            raise ValueError(f"noise grid must have shape ({N_MAPS}, rows, cols), got {grid.shape}")
        top = min(max(first_row - self.crop_row, 0), self.net_rows)
        rows = self.net_rows - top
        if rows == 0:
            return
        for k in range(N_MAPS):
            up = cv2.resize(grid[k], (self.width, rows), interpolation=cv2.INTER_NEAREST)
            net[k, top:] += up

    def _draw_blob(self, blob: Blob) -> None:
        if not 0 <= blob.map_index < N_MAPS:
            raise ValueError(f"blob map_index must be 0..{N_MAPS - 1}, got {blob.map_index}")
        hx = int(np.ceil(PROFILE_EXTENT_SIGMA * blob.sx))
        hy = int(np.ceil(PROFILE_EXTENT_SIGMA * blob.sy))
        cx, cy = int(np.rint(blob.x)), int(np.rint(blob.y - self.crop_row))
        y0, y1 = max(cy - hy, 0), min(cy + hy + 1, self.net_rows)
        x0, x1 = (
            max(cx - hx, -2 * MAX_HALF_WINDOW),
            min(cx + hx + 1, self.width + 2 * MAX_HALF_WINDOW),
        )
        if y1 <= y0 or x1 <= x0:
            return
        yy = (np.arange(y0, y1) - (blob.y - self.crop_row))[:, None] / blob.sy
        xx = (np.arange(x0, x1) - blob.x)[None, :] / blob.sx
        patch = (blob.amplitude * np.exp(-0.5 * (xx * xx + yy * yy))).astype(np.float32)
        pad = 2 * MAX_HALF_WINDOW
        region = self._buf[blob.map_index, y0:y1, x0 + pad : x1 + pad]
        np.maximum(region, patch, out=region)
        self._fresh[blob.map_index] = False

    def _apply_box(self, view: NDArray[np.float32], box: Box) -> None:
        x0 = max(int(np.floor(box.x0)), 0)
        x1 = min(int(np.ceil(box.x1)), self.width)
        y0 = max(int(np.floor(box.y0)) - self.crop_row, 0)
        y1 = min(int(np.ceil(box.y1)) - self.crop_row, self.net_rows)
        if x1 > x0 and y1 > y0:
            view[:, y0:y1, x0:x1] *= np.float32(box.keep)


def _end_cap(
    rows: NDArray[np.int64],
    x: FloatArray,
    amp: FloatArray,
    sig_h: FloatArray,
    slope: float,
    sigma_n: float,
) -> tuple[NDArray[np.int64], FloatArray, FloatArray, FloatArray]:
    """Continue a ridge past its far end the way a network's blur rounds it off.

    The network blurs along a line as well as across it, so its response runs on past the last
    painted row and fades as a Gaussian of the same sigma, measured along the line.
    """
    step = float(np.sqrt(1.0 + slope * slope))  # px along the line per row
    n = int(np.ceil(PROFILE_EXTENT_SIGMA * sigma_n / step))
    if n < 1:
        return rows, x, amp, sig_h
    k = np.arange(n, 0, -1, dtype=np.float64)
    fade = np.exp(-0.5 * (k * step / sigma_n) ** 2)
    cap_rows = rows[0] - k.astype(np.int64)
    cap_x = x[0] - slope * k
    return (
        np.concatenate([cap_rows, rows]),
        np.concatenate([cap_x, x]),
        np.concatenate([amp[0] * fade, amp]),
        np.concatenate([np.full(n, sig_h[0]), sig_h]),
    )
