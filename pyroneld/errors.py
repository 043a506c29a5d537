"""Exceptions of pyroneld, one class per family of libroneld status codes.

Every error that bad input can cause is a :class:`ValueError` (through
:class:`InvalidInputError`), so ``except ValueError`` catches them all; the
subclasses say which part of the input was wrong. The C status code is kept
in :attr:`RoneldError.status` (a :class:`pyroneld.Status`, the enum of libroneld's header).

This module holds no status values of its own: the extension passes the status to
:func:`error_for`, which picks the class by the status's name.
"""

from __future__ import annotations

from enum import IntEnum


class RoneldError(Exception):
    """Base class of every pyroneld error; ``status`` is the C status code (or None)."""

    def __init__(self, message: str, status: int | None = None) -> None:
        super().__init__(message)
        self.status = status


class InvalidInputError(RoneldError, ValueError):
    """An argument the caller passed is wrong; nothing was changed."""


class MapShapeError(InvalidInputError):
    """The maps have the wrong number of dimensions, maps, rows or columns."""


class MapDtypeError(InvalidInputError):
    """The maps are neither uint8 nor float32."""


class MapValueError(InvalidInputError):
    """A float map holds NaN, infinity or a value outside [0, 1]."""


class StrideError(InvalidInputError):
    """Strides reach outside the buffer (only possible through ``Tracker.update_raw``)."""


class GeometryError(InvalidInputError):
    """The map size changed within a clip; call ``Tracker.reset()`` first."""


class ConfigError(InvalidInputError):
    """A tracker setting is outside its documented range."""


class ArgumentError(InvalidInputError):
    """Another argument is out of range."""


class StateError(RoneldError, RuntimeError):
    """The tracker was never initialised (or its memory was overwritten)."""


class ConcurrentUseError(StateError):
    """A Tracker was called from a second thread while a call was still running in another.

    A tracker is one clip's state; two threads updating it at once would
    interleave two clips' frames. Give each thread its own Tracker.
    """


class NullPointerError(RoneldError):
    """A NULL pointer reached the C library (a bug in the wrapper, never user input)."""


class OutputBufferError(RoneldError):
    """An output buffer was too small (a bug in the wrapper, never user input)."""


#: The exception class of each error status, by its name in :class:`pyroneld.Status`.
STATUS_EXCEPTIONS: dict[str, type[RoneldError]] = {
    "ERR_NULL": NullPointerError,
    "ERR_CONFIG": ConfigError,
    "ERR_MAP_COUNT": MapShapeError,
    "ERR_MAP_SIZE": MapShapeError,
    "ERR_STRIDE": StrideError,
    "ERR_DTYPE": MapDtypeError,
    "ERR_MAP_VALUE": MapValueError,
    "ERR_GEOMETRY": GeometryError,
    "ERR_STATE": StateError,
    "ERR_BUFFER": OutputBufferError,
    "ERR_ARG": ArgumentError,
}


def error_for(status: IntEnum, message: str) -> RoneldError:
    """The exception for a status (a member of :class:`pyroneld.Status`), carrying ``message``."""
    cls = STATUS_EXCEPTIONS.get(status.name, RoneldError)
    return cls(message, status)
