"""Property-based fuzz (hypothesis) of Tracker.update and of the clip reader.

Tracker.update gets random shapes, dtypes, strides (slices, transposes, negative steps,
misaligned views), values (NaN, inf, out of range) and layouts. The promise: every call
returns a Result or raises a documented ValueError subclass of pyroneld (InvalidInputError),
and a call that raised leaves the tracker as it was (the next good frame gives the same
result as on a twin tracker that never saw the bad input).

The clip reader gets folders of random bytes named as map PNGs, .exist.txt and .lines.txt
files: every frame is yielded or skipped with a message, nothing else escapes.

Example counts are bounded so that the file runs in well under a minute.
"""

from __future__ import annotations

import string
import tempfile
from pathlib import Path
from types import ModuleType

import numpy as np
import pytest

hypothesis = pytest.importorskip("hypothesis")
from hypothesis import HealthCheck, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402
from hypothesis.extra import numpy as hnp  # noqa: E402

from pyroneld import InvalidInputError, Tracker  # noqa: E402
from pyroneld.clip import ClipReader  # noqa: E402

FUZZ = settings(
    max_examples=150,
    deadline=None,
    derandomize=True,
    suppress_health_check=[
        HealthCheck.too_slow,
        HealthCheck.data_too_large,
        HealthCheck.function_scoped_fixture,
    ],
)  # fixtures are stateless

DTYPES = st.sampled_from(
    [
        np.uint8,
        np.float32,
        np.float64,
        np.int8,
        np.uint16,
        np.bool_,
        np.int32,
        np.float16,
        np.complex64,
    ]
)
FLOATS = st.floats(allow_nan=True, allow_infinity=True, width=32)


@st.composite
def maps_arrays(draw: st.DrawFn) -> np.ndarray:
    ndim = draw(st.integers(0, 4))
    shape = tuple(draw(st.lists(st.integers(0, 40), min_size=ndim, max_size=ndim)))
    dtype = draw(DTYPES)
    if np.dtype(dtype) in (np.dtype(np.float32), np.dtype(np.float64), np.dtype(np.float16)):
        elements = st.one_of(st.floats(0, 1, width=32), FLOATS)
        arr = draw(hnp.arrays(np.float32, shape, elements=elements, fill=st.floats(0, 1, width=32)))
        with np.errstate(over="ignore"):
            arr = arr.astype(dtype)
    else:
        arr = draw(hnp.arrays(dtype, shape))
    view = draw(st.sampled_from(["plain", "transpose", "reverse", "step", "misaligned", "list"]))
    if view == "transpose" and arr.ndim >= 2:
        arr = arr.swapaxes(0, -1)
    elif view == "reverse" and arr.ndim >= 1:
        arr = arr[::-1]
    elif view == "step" and arr.ndim >= 1:
        arr = arr[..., ::2]
    elif view == "misaligned" and arr.dtype.itemsize > 1:
        raw = np.zeros(arr.nbytes + 1, dtype=np.uint8)
        mis = raw[1:].view(arr.dtype).reshape(arr.shape)
        mis[...] = arr
        arr = mis
    elif view == "list" and arr.size < 200:
        return arr.tolist()  # type: ignore[no-any-return]
    return arr


def _lanes(result):  # type: ignore[no-untyped-def]
    return [
        None if lane is None else (lane.a, lane.b, lane.weight, lane.track_id)
        for lane in result.lanes
    ]


@pytest.fixture(scope="module")
def good_maps() -> np.ndarray:
    h, w = 60, 160
    yy, xx = np.mgrid[0:h, 0:w].astype(np.float64)
    maps = np.zeros((4, h, w), dtype=np.float32)
    maps[1] = 0.95 * np.exp(-0.5 * ((xx - (30 + 0.5 * (h - yy))) / 2.0) ** 2)
    maps[2] = 0.95 * np.exp(-0.5 * ((xx - (130 - 0.5 * (h - yy))) / 2.0) ** 2)
    return maps


@FUZZ
@given(bad=maps_arrays(), layout=st.sampled_from(["chw", "hwc", "xyz", ""]))
def test_update_returns_a_result_or_raises_a_documented_error(
    good_maps: np.ndarray,
    bad,  # type: ignore[no-untyped-def]
    layout: str,
) -> None:
    t, twin = Tracker(), Tracker()
    t.update(good_maps)
    twin.update(good_maps)
    try:
        result = t.update(bad, layout=layout)
    except InvalidInputError:
        # state unchanged: the next good frame gives the twin's result
        assert t.frame == twin.frame == 1
        assert _lanes(t.update(good_maps)) == _lanes(twin.update(good_maps))
        return
    assert result.frame == 2
    for lane in result.lanes:
        if lane is not None:
            assert np.isfinite([lane.a, lane.b, lane.weight]).all()
            assert np.isfinite(lane.polyline()).all()


@FUZZ
@given(
    count=st.integers(0, 10),
    height=st.integers(0, 5000),
    width=st.integers(0, 5000),
    strides=st.tuples(*[st.integers(0, 2**64 - 1)] * 3),
    dtype=st.sampled_from(["uint8", "float32", "float64", ""]),
    size=st.integers(0, 4096),
)
def test_update_raw_never_reads_outside_the_buffer(
    count: int,
    height: int,
    width: int,  # type: ignore[no-untyped-def]
    strides,
    dtype: str,
    size: int,
) -> None:
    buf = np.full(size, 0.5, dtype=np.float32)
    t = Tracker()
    try:
        t.update_raw(buf, dtype, count, height, width, *strides)
    except InvalidInputError:
        assert t.frame == 0


NAME_CHARS = st.sampled_from(["00000", "00030", "00060"])
KINDS = st.sampled_from(
    ["_1_avg.png", "_2_avg.png", "_3_avg.png", "_4_avg.png", ".exist.txt", ".lines.txt", ".jpg"]
)


@st.composite
def png_like(draw: st.DrawFn) -> bytes:
    """Random bytes, sometimes behind a real PNG signature and IHDR-like header."""
    body = draw(st.binary(max_size=300))
    prefix = draw(
        st.sampled_from(
            [
                b"",
                b"\x89PNG\r\n\x1a\n",
                b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR\xff\xff\xff\xff"
                b"\x00\x00\x00\x01\x08\x00\x00\x00\x00",
            ]
        )
    )
    return prefix + body


TEXTS = st.one_of(
    st.binary(max_size=200),
    st.text(alphabet=string.printable + "\xff\u2028", max_size=200).map(str.encode),
    st.sampled_from(
        [b"1 1 1 1\n", b"0 1 nan inf\n", b"1e999 -5 3\n", b"1 2 3 4 5 6\n", b"\x00\x00"]
    ),
)


@FUZZ
@given(
    files=st.lists(
        st.tuples(NAME_CHARS, KINDS, st.one_of(png_like(), TEXTS)), min_size=1, max_size=10
    ),
    good=st.sets(NAME_CHARS, max_size=2),
)
def test_clip_reader_skips_and_reports_bad_files(kit: ModuleType, files, good) -> None:  # type: ignore[no-untyped-def]
    small = kit.ridge_maps(160, 60)
    with tempfile.TemporaryDirectory() as tmp:
        clip = Path(tmp) / "clip"
        for name in sorted(good):
            kit.write_frame(clip, name, small)
        clip.mkdir(exist_ok=True)
        for name, kind, data in files:
            (clip / f"{name}{kind}").write_bytes(data)
        reader = ClipReader(clip)
        frames = list(reader)
        assert len(frames) + len(reader.issues) <= len(reader.names)
        assert reader.handled == len(reader.names)
        t = Tracker()
        for item in frames:
            try:
                t.update(item.maps)
            except InvalidInputError as error:
                reader.reject(item, error)
        assert all(isinstance(m, str) and m for m in reader.issues)
