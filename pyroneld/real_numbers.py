"""Arrays of real numbers from a caller's points: the one check that coordinates,
confidences and sigmas are numbers before they become floats.

``np.asarray(value, dtype=np.float64)`` alone would accept complex numbers and drop their
imaginary parts (numpy only warns). It would also parse text and bytes (``"12"`` becomes
12.0) and turn booleans into 0 and 1. :func:`real_array` refuses all of these with a
``ValueError`` that names the argument, so a wrong input gets a clear error instead of a
silently changed number. Used by ``Tracker.update_lanes`` (:mod:`pyroneld.lanes_in`) and
:func:`pyroneld.culane_f1`.
"""

from __future__ import annotations

import numbers

import numpy as np
import numpy.typing as npt

__all__ = ["real_array"]

#: numpy dtype kinds that convert to float64 without losing or inventing anything: signed
#: and unsigned integers, floats. Object arrays are converted element by element instead.
_REAL_KINDS = frozenset("iuf")


def real_array(value: object, what: str) -> npt.NDArray[np.float64]:
    """``value`` as a float64 array, when every element of it is a real number.

    Integers and floats convert, and so do Python objects that hold them (an object
    array, a list of ``Fraction`` s). A float64 ndarray is returned as it is, without a
    copy, as ``np.asarray`` returns it.

    Raises
    ------
    ValueError
        ``value`` is ragged, or holds complex numbers, text, bytes, booleans, dates,
        records or other objects that are not real numbers (``numbers.Real``). The
        message starts with ``what``.

    Examples
    --------
    >>> real_array([[1, 2], [3, 4.5]], "lane 0").dtype
    dtype('float64')
    >>> real_array([[1 + 2j, 3]], "lane 0")
    Traceback (most recent call last):
    ...
    ValueError: lane 0: expected real numbers, got complex128 values
    """
    try:
        arr = np.asarray(value)
    except ValueError as error:  # ragged nesting
        raise ValueError(f"{what}: not an array of numbers ({error})") from None
    if arr.dtype.kind == "O":
        for v in arr.flat:
            if not isinstance(v, numbers.Real) or isinstance(v, (bool, np.bool_)):
                raise ValueError(f"{what}: expected real numbers, got {v!r}")
        return arr.astype(np.float64)
    if arr.dtype.kind not in _REAL_KINDS:
        raise ValueError(f"{what}: expected real numbers, got {arr.dtype} values")
    return arr.astype(np.float64, copy=False)
