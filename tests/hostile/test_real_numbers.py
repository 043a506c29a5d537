"""pyroneld.real_numbers: points, confidences and sigmas from a caller are converted to float
only when they are real numbers; numbers numpy would change on the way (complex ones lose
their imaginary part, text is parsed, booleans become 0 and 1) are a ValueError naming the
argument."""

from __future__ import annotations

from fractions import Fraction

import numpy as np
import pytest

from pyroneld.real_numbers import real_array

POINTS = [[12.0, 250.0], [14.5, 260.0]]


@pytest.mark.parametrize(
    "value",
    [
        POINTS,
        np.array(POINTS, dtype=np.float32),
        np.array([[12, 250], [14, 260]], dtype=np.uint16),
        np.array([[12, 250], [14, 260]], dtype=np.int64),
        np.array(POINTS, dtype=object),
        [[Fraction(25, 2), 250], [Fraction(29, 2), 260]],
        [[np.float32(12.0), np.int8(100)], [np.uint8(14), 260]],
        np.zeros((0, 2)),
    ],
    ids=["list", "float32", "uint16", "int64", "object", "fractions", "numpy scalars", "empty"],
)
def test_real_numbers_convert_to_the_same_values(value: object) -> None:
    out = real_array(value, "lane 0")
    assert out.dtype == np.float64
    np.testing.assert_array_equal(out, np.asarray(value, dtype=np.float64))


@pytest.mark.parametrize(
    ("value", "message"),
    [
        (np.array(POINTS) + 1j, "got complex128 values"),
        ([[12.0 + 0j, 250.0]], "got complex128 values"),
        (np.array(POINTS, dtype=object) + 1j, r"got \(12\+1j\)"),
        ([["12", "250"]], "got <U3 values"),
        ([[b"12", b"250"]], "got |S3 values"),
        (np.array([[True, False]]), "got bool values"),
        (np.array([[True, 250]], dtype=object), "got True"),
        ([[12.0, None]], "got None"),
        (np.array(["2026-12-24"], dtype="datetime64[D]"), "got datetime64"),
        ([[12.0, [250.0, 260.0]]], "not an array of numbers"),
    ],
    ids=["complex", "complex zero imaginary", "complex objects", "text", "bytes", "booleans",
         "a boolean object", "None", "dates", "ragged"],
)  # fmt: skip
def test_anything_else_is_a_value_error_naming_the_argument(value: object, message: str) -> None:
    with pytest.raises(ValueError, match=message) as info:
        real_array(value, "lane 3")
    assert str(info.value).startswith("lane 3: ")


def test_a_float64_array_is_returned_as_it_is_and_others_are_copied() -> None:
    as_is = np.array(POINTS)
    assert real_array(as_is, "lane 0") is as_is  # no copy, as np.asarray
    value = np.array(POINTS, dtype=np.float32)
    out = real_array(value, "lane 0")
    out[0, 0] = -1.0
    assert value[0, 0] == 12.0
