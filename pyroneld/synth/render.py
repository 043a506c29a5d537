"""Probability maps as a CULane-trained network (ENet-SAD, SCNN) would output them.

Each marking becomes a ridge whose cross-section is a Gaussian of the network's blur widened by
the marking's projected paint width, then the whole network output is smoothed with the 9 x 9
mean filter of the ENet-SAD test script, as the sample's ``*_avg.png`` maps were. Nothing is
drawn above the network's crop row (CULane networks see only camera rows 240 and below).
docs/SYNTH.md compares the result with the real maps of ../shared/data/culane-sample.

Drawing is vectorised per ridge: for every image row the marking covers, a window of columns
around the marking centre gets its Gaussian profile in one numpy expression, written through a
strided view of the row windows (one block copy per row, not one index per pixel). Buffers are
allocated once per renderer; only what the previous frame drew is cleared, and only the
rectangle of a map that can be non-zero (what was drawn, widened by the filters' reach) is
blurred, filtered and converted. A frame of four 976 x 351 maps costs 1.5-5 ms on this
machine (docs/SYNTH.md, "Speed"; tests/synth/test_render_shortcuts.py checks each shortcut
against the plain computation).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.lib.stride_tricks import as_strided
from numpy.typing import DTypeLike, NDArray

from pyroneld.camera import CameraModel
from pyroneld.optional import require
from pyroneld.synth.road import MarkingKind, MarkingStyle
from pyroneld.synth.scene import MarkingRows

cv2 = require("cv2", "tools")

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
    # Drawing buffer: the network region of each map, MAX_HALF_WINDOW * 2 columns of margin on
    # either side so that row windows never leave it.
    _buf: NDArray[np.float32] = field(init=False, repr=False)
    # The mean-filtered maps (8-bit output), the blurred maps (when a blur is asked for) and a
    # map plus its noise (8-bit output).
    _net: NDArray[np.float32] = field(init=False, repr=False)
    _blurred: NDArray[np.float32] = field(init=False, repr=False)
    _with_noise: NDArray[np.float32] = field(init=False, repr=False)
    _map_camera: CameraModel = field(init=False, repr=False)
    # Bounding box of what each map got since the last clear (rows [r0, r1) of the network
    # region, columns [c0, c1) of the map, unclipped), None if nothing.
    _bbox: list[tuple[int, int, int, int] | None] = field(init=False, repr=False)
    # Row windows of the buffer by (map, window width): (rows, columns, width) strided views.
    _windows: dict[tuple[int, int], NDArray[np.float32]] = field(init=False, repr=False)
    # crop_row, fixed with the buffers' size at construction.
    _crop: int = field(init=False, repr=False)
    # What was written since the last clear: (view, index) pairs to zero again.
    _written: list[tuple[NDArray[np.float32], Any]] = field(init=False, repr=False)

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
        self._net = np.empty((N_MAPS, self.net_rows, width), np.float32)
        self._blurred = np.empty((self.net_rows, width), np.float32)
        self._with_noise = np.empty((self.net_rows, width), np.float32)
        self._map_camera = self.camera.scaled_to(width, height)
        self._bbox = [None] * N_MAPS
        self._written = []
        self._windows = {}
        self._crop = self.crop_row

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
        for ridge in ridges:
            if not 0 <= ridge.map_index < N_MAPS:
                raise ValueError(f"ridge map_index must be 0..{N_MAPS - 1}, got {ridge.map_index}")
        noise, noise_top = self._noise_rows(effects)
        self._clear()
        horizon = self._map_camera.horizon_row()
        for ridge in ridges:
            self._draw_ridge(ridge, horizon)
        for blob in effects.blobs:
            self._draw_blob(blob)
        pad = 2 * MAX_HALF_WINDOW
        view = self._buf[:, :, pad : pad + self.width]
        for box in effects.boxes:
            self._apply_box(view, box)
        out = np.zeros((N_MAPS, self.height, self.width), dt)
        for k in range(N_MAPS):
            self._finish(k, view[k], out[k, self.crop_row :], noise, noise_top, effects.blur_sigma)
        return out

    def _clear(self) -> None:
        """Zero what the previous frame drew (the rest of the buffer is still zero)."""
        for view, index in self._written:
            view[index] = 0.0
        self._written = []
        self._bbox = [None] * N_MAPS

    def _mark(self, k: int, r0: int, r1: int, c0: int, c1: int) -> bool:
        """Record that rows [r0, r1) x columns [c0, c1) of map ``k`` are drawn; True if the
        map was still empty."""
        was = self._bbox[k]
        if was is None:
            self._bbox[k] = (r0, r1, c0, c1)
            return True
        self._bbox[k] = (min(was[0], r0), max(was[1], r1), min(was[2], c0), max(was[3], c1))
        return False

    def _finish(
        self,
        k: int,
        src: NDArray[np.float32],
        dst: NDArray[Any],
        noise: NDArray[np.float32] | None,
        noise_top: int,
        blur_sigma: float,
    ) -> None:
        """Blur (if asked), mean-filter, add noise and scale map ``k`` from the drawing buffer
        ``src`` into the network rows ``dst`` of the output.

        Only a rectangle that can be non-zero is processed: what was drawn, widened by the
        filters' reach and one more pixel. Outside it the maps are exactly zero, and inside it
        each filter gives what it gives on the whole map: the zero margin stands for the zeros
        beyond, which the blur's mirroring at the rectangle's edges only reflects back, and at
        the map's own edges the rectangle ends where the map does.
        """
        ksize = _gaussian_ksize(blur_sigma) if blur_sigma > 0.0 else 1
        rect = self._active_rect(k, ksize, blur_sigma)
        if rect is None and noise is None:
            return
        u8 = dst.dtype == np.uint8
        base: NDArray[Any] = src  # zero outside what was drawn
        if rect is not None:
            base = self._filtered(k, src, dst, rect, ksize, blur_sigma, u8)
        if u8:
            self._finish_u8(k, base, dst, rect, noise, noise_top)
        else:
            self._finish_f32(k, base, dst, rect, noise, noise_top)

    def _active_rect(self, k: int, ksize: int, blur_sigma: float) -> tuple[int, int, int] | None:
        """The rectangle of map ``k`` that can be non-zero (first row, first and last + 1
        column): what was drawn, widened by the filters' reach and one more pixel; None when
        nothing was drawn inside the map."""
        width = self.width
        margin = self.response.box // 2 + ksize // 2 + (1 if blur_sigma > 0.0 else 0)
        box = self._bbox[k]
        if box is None:
            return None
        r0, c0, c1 = box[0], max(box[2], 0), min(box[3], width)
        if not c1 > c0:
            return None
        return (max(r0 - margin, 0), max(c0 - margin, 0), min(c1 + margin, width))

    def _filtered(
        self,
        k: int,
        src: NDArray[np.float32],
        dst: NDArray[Any],
        rect: tuple[int, int, int],
        ksize: int,
        blur_sigma: float,
        u8: bool,
    ) -> NDArray[Any]:
        """Blur (if asked) and mean-filter the rectangle of map ``k``; returns the buffer that
        holds the result (``src`` when neither filter applies, ``dst`` when a float map is
        mean-filtered into it)."""
        y0, x0, x1 = rect
        b = self.response.box
        base: NDArray[Any] = src
        if blur_sigma > 0.0:
            cv2.GaussianBlur(
                src[y0:, x0:x1],
                (ksize, ksize),
                blur_sigma,
                dst=self._blurred[y0:, x0:x1],
            )
            base = self._blurred
        if b > 1:
            target = self._net[k] if u8 else dst
            cv2.blur(
                base[y0:, x0:x1],
                (b, b),
                dst=target[y0:, x0:x1],
                borderType=cv2.BORDER_CONSTANT,
            )
            base = target
        return base

    def _finish_u8(
        self,
        k: int,
        base: NDArray[Any],
        dst: NDArray[Any],
        rect: tuple[int, int, int] | None,
        noise: NDArray[np.float32] | None,
        noise_top: int,
    ) -> None:
        """Scale the filtered map ``k`` (``base``) into the uint8 rows ``dst``, with noise."""
        # Without noise the values are >= 0 up to float rounding, so convertScaleAbs's
        # absolute value is harmless and it rounds and saturates at 255 (the clip at 1).
        if rect is not None:
            y0, x0, x1 = rect
            y1 = self.net_rows if noise is None else noise_top
            if y0 < y1:
                cv2.convertScaleAbs(base[y0:y1, x0:x1], dst=dst[y0:y1, x0:x1], alpha=U8_SCALE)
        if noise is None:
            return
        # With noise: map + noise (the map is zero outside the rectangle); multiply with an
        # 8-bit result rounds and saturates to 0..255 (the clip to 0..1).
        total = self._with_noise[noise_top:]
        self._noise_plane(noise[k], total)
        if rect is not None:
            y0, x0, x1 = rect
            ys = max(y0, noise_top)
            part = total[ys - noise_top :, x0:x1]
            cv2.add(part, base[ys:, x0:x1], dst=part)
        cv2.multiply(total, U8_SCALE, dst=dst[noise_top:], dtype=cv2.CV_8U)

    def _finish_f32(
        self,
        k: int,
        base: NDArray[Any],
        dst: NDArray[Any],
        rect: tuple[int, int, int] | None,
        noise: NDArray[np.float32] | None,
        noise_top: int,
    ) -> None:
        """Copy the filtered map ``k`` (``base``) into the float32 rows ``dst``, add noise,
        clip to [0, 1]."""
        first = self.net_rows
        if rect is not None:
            y0, x0, x1 = rect
            if base is not dst:
                dst[y0:, x0:x1] = base[y0:, x0:x1]
            first = y0
        if noise is not None:
            total = self._with_noise[noise_top:]
            self._noise_plane(noise[k], total)
            dst[noise_top:] += total
            first = min(first, noise_top)
        np.clip(dst[first:], 0.0, 1.0, out=dst[first:])

    def _draw_ridge(self, ridge: Ridge, horizon: float) -> None:
        mr = ridge.rows
        if mr.empty:
            return
        resp = self.response
        crop = self._crop
        below = mr.rows.astype(np.float64) - horizon
        amp = np.full(mr.rows.shape, resp.peak)
        amp *= ridge.gain
        amp *= 1.0 - np.exp(-np.maximum(below, 0.0) / resp.far_fade_rows)
        if np.isfinite(resp.far_decay_m):
            amp *= np.exp(-np.maximum(mr.distance, 0.0) / resp.far_decay_m)
        if ridge.style is not None and ridge.style.kind is MarkingKind.DASHED:
            amp *= np.where(ridge.style.painted(mr.s), 1.0, resp.gap_fill)
        sigma_n = self.sigma_px * ridge.sigma_scale
        stretch2 = 1.0 + mr.slope**2
        paint2 = np.fmax(mr.paint, 0.0) ** 2 / 12.0  # no paint width (NaN edges): 0
        # Normal and horizontal variance of the ridge before the mean filter.
        var_n = sigma_n**2 + paint2 / stretch2
        var_h = sigma_n**2 * stretch2 + paint2
        # The mean filter lowers a Gaussian ridge's peak by about sigma / sqrt(sigma^2 + var_box);
        # pre-compensate so that the peak after filtering is `peak`.
        var_box = (resp.box**2 - 1) / 12.0
        amp *= np.sqrt(1.0 + var_box / var_n)
        sig_h = np.sqrt(var_h)
        rows, x = mr.rows, mr.x
        if rows[0] > crop:
            rows, x, amp, sig_h = _end_cap(rows, x, amp, sig_h, mr.slope[0], sigma_n)
        keep = (amp > 0.0) & (rows >= crop)
        if not keep.all():
            rows, x, amp, sig_h = rows[keep], x[keep], amp[keep], sig_h[keep]
        if rows.size == 0:
            return
        # The profile reaches zero PROFILE_EXTENT_SIGMA from the centre: one window width for
        # all rows, the widest row's.
        half = int(min(np.ceil(PROFILE_EXTENT_SIGMA * float(sig_h.max())), MAX_HALF_WINDOW))
        self._draw_rows(ridge.map_index, rows, x, amp, sig_h, half)

    def _draw_rows(
        self,
        k: int,
        rows: NDArray[np.int64],
        x: FloatArray,
        amp: FloatArray,
        sig_h: FloatArray,
        half: int,
    ) -> None:
        """Draw the Gaussian profiles of a ridge's rows into map ``k`` through windows of
        2 * ``half`` + 1 columns (the maximum of what is there, unless the map is empty)."""
        centre = np.rint(x)
        keep = (centre - half <= self.width - 1) & (centre + half >= 0)
        if not keep.all():
            if not keep.any():
                return
            rows, x, amp, sig_h, centre = rows[keep], x[keep], amp[keep], sig_h[keep], centre[keep]
        r = rows - self._crop
        c0 = centre.astype(np.int64)
        # Distance of every window column from the marking centre, in standard deviations.
        offs = np.arange(-half, half + 1, dtype=np.float32)
        z = ((c0 - x).astype(np.float32)[:, None] + offs) * (1.0 / sig_h).astype(np.float32)[
            :, None
        ]
        q = z * z
        np.minimum(q, PROFILE_EXTENT_SIGMA**2, out=q)
        vals = np.exp(np.float32(-0.5) * q)
        # Subtract the value at the cut so the profile reaches zero smoothly there.
        vals -= np.float32(np.exp(-0.5 * PROFILE_EXTENT_SIGMA**2))
        vals *= amp.astype(np.float32)[:, None] / np.float32(
            1.0 - np.exp(-0.5 * PROFILE_EXTENT_SIGMA**2)
        )
        windows = self._row_windows(k, 2 * half + 1)
        cols = c0 + (2 * MAX_HALF_WINDOW - half)
        # Rows are distinct and ascending (one centre per row), so the windows written never
        # overlap.
        self._written.append((windows, (r, cols)))
        if self._mark(k, int(r[0]), int(r[-1]) + 1, int(c0.min()) - half, int(c0.max()) + half + 1):
            windows[r, cols] = vals
        else:
            windows[r, cols] = np.maximum(windows[r, cols], vals)

    def _row_windows(self, k: int, n: int) -> NDArray[np.float32]:
        """Map ``k``'s buffer as (rows, columns, n) windows: [r, c] is row r, columns c..c+n-1."""
        windows = self._windows.get((k, n))
        if windows is None:
            plane = self._buf[k]
            step = plane.strides[1]
            windows = as_strided(
                plane,
                shape=(plane.shape[0], plane.shape[1] - n + 1, n),
                strides=(plane.strides[0], step, step),
                writeable=True,
            )
            self._windows[(k, n)] = windows
        return windows

    def _noise_rows(self, effects: MapEffects) -> tuple[NDArray[np.float32] | None, int]:
        """The noise grid and the first network row it covers; (None, net_rows) without
        noise."""
        grid = effects.noise
        if grid is None:
            return None, self.net_rows
        if grid.ndim != 3 or grid.shape[0] != N_MAPS:
            raise ValueError(f"noise grid must have shape ({N_MAPS}, rows, cols), got {grid.shape}")
        top = min(max(effects.noise_first_row - self.crop_row, 0), self.net_rows)
        if top == self.net_rows:
            return None, self.net_rows
        return np.asarray(grid, dtype=np.float32), top

    @staticmethod
    def _noise_plane(grid: NDArray[np.float32], dst: NDArray[np.float32]) -> None:
        """One map's noise grid stretched (nearest neighbour, as ``cv2.resize``) over ``dst``;
        copied if it has that size already."""
        if grid.shape == dst.shape:
            np.copyto(dst, grid)
            return
        (rows, cols), (grid_rows, grid_cols) = dst.shape, grid.shape
        fy, fx = rows // grid_rows, cols // grid_cols
        if fy * grid_rows == rows and fx * grid_cols == cols and _power_of_two(fx * fy):
            # Whole power-of-two cells (2 and 4 px in the scenarios): cv2.resize's nearest
            # source index floor(i / f) is exact for them, so the block copy is the same.
            wide = np.repeat(grid, fx, axis=1)
            dst.reshape(grid_rows, fy, cols)[:] = wide[:, None, :]
        else:
            cv2.resize(grid, (cols, rows), dst=dst, interpolation=cv2.INTER_NEAREST)

    def _draw_blob(self, blob: Blob) -> None:
        if not 0 <= blob.map_index < N_MAPS:
            raise ValueError(f"blob map_index must be 0..{N_MAPS - 1}, got {blob.map_index}")
        sx, sy, amplitude = blob.sx, blob.sy, blob.amplitude
        hx = int(np.ceil(PROFILE_EXTENT_SIGMA * sx))
        hy = int(np.ceil(PROFILE_EXTENT_SIGMA * sy))
        cx, cy = int(np.rint(blob.x)), int(np.rint(blob.y - self.crop_row))
        y0, y1 = max(cy - hy, 0), min(cy + hy + 1, self.net_rows)
        x0, x1 = (
            max(cx - hx, -2 * MAX_HALF_WINDOW),
            min(cx + hx + 1, self.width + 2 * MAX_HALF_WINDOW),
        )
        if y1 <= y0 or x1 <= x0:
            return
        yy = (np.arange(y0, y1) - (blob.y - self.crop_row))[:, None] / sy
        xx = (np.arange(x0, x1) - blob.x)[None, :] / sx
        # exp(-(x^2 + y^2) / 2) as the product of its two factors: two 1-D exponentials.
        patch = ((amplitude * np.exp(-0.5 * yy * yy)) * np.exp(-0.5 * xx * xx)).astype(np.float32)
        pad = 2 * MAX_HALF_WINDOW
        region = self._buf[blob.map_index, y0:y1, x0 + pad : x1 + pad]
        self._mark(blob.map_index, y0, y1, x0, x1)
        self._written.append((region, Ellipsis))
        np.maximum(region, patch, out=region)

    def _apply_box(self, view: NDArray[np.float32], box: Box) -> None:
        x0 = max(int(np.floor(box.x0)), 0)
        x1 = min(int(np.ceil(box.x1)), self.width)
        y0 = max(int(np.floor(box.y0)) - self.crop_row, 0)
        y1 = min(int(np.ceil(box.y1)) - self.crop_row, self.net_rows)
        if x1 > x0 and y1 > y0:
            view[:, y0:y1, x0:x1] *= np.float32(box.keep)


def _gaussian_ksize(sigma: float) -> int:
    """The kernel size ``cv2.GaussianBlur`` picks for float maps when given none: 8 sigma + 1,
    rounded, made odd."""
    return int(round(sigma * 8.0 + 1.0)) | 1


def _power_of_two(n: int) -> bool:
    return n > 0 and n & (n - 1) == 0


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
