"""The words of the errors pyroneld's extension modules raise, except those about the maps
(:mod:`pyroneld.maps_input` words those).

The extension decides that a call failed (libroneld returned an error status, or a
condition only the C side sees: a buffer's capacity, a tracker in use, an unknown enum
name); it passes a key of the tables below and the numbers it has, and this module builds
the message and the exception. Nothing is formatted on a call that succeeds.

The extension imports this module, so it imports nothing of pyroneld's but :mod:`errors`
and ``_header`` (the header's values), never the extension itself.
"""

from __future__ import annotations

from pyroneld import errors
from pyroneld._header import Status, status_str

__all__ = ["CONTEXTS", "RAISED", "error", "status_error"]

#: What follows libroneld's own text of a status ("<status text>: <context>"), by the call
#: that got the status; ``{0}``, ``{1}``, ... are the numbers the extension passes.
CONTEXTS: dict[str, str] = {
    "preset": "preset {0}",
    "config": "tracker configuration",
    "init": "init",
    "reset": "reset",
    "tracks": "tracks",
    "polyline": "polyline with row_step={0}",
    "update_raw": (
        "buffer of {0} {1!r} elements, K={2} H={3} W={4}, strides ({5}, {6}, {7}); dtype must"
        " be 'uint8' or 'float32'"
    ),
    "lanes_count": "{0} lanes, at most {1}",
    "lanes_frame": "{0} lanes of a {1}x{2} frame",
    "extract_points": "map {0}, threshold {1}, capacity {2}",
    "fit_empty": "fit of 0 points",
    "fit": "fit of {0} points",
    "r2_empty": "r2 of 0 points",
    "r2": "r2",
    "point_sigma": "point ({0}, {1}), normal ({2}, {3}), limit {4}",
    "lane_build": "map {0}, threshold {1}",
    "weight_next": "weight_next({0}, {1}, {2})",
    "time_core": "time_core",
    "time_core_walk": "time_core_walk",
}

#: Errors the extension raises itself, with no C call's status behind them: the exception
#: class, the status it carries (None for a TypeError) and the message.
RAISED: dict[str, tuple[type[Exception], Status | None, str]] = {
    "lane_by_hand": (TypeError, None, "Lane objects come from Tracker.update() and friends"),
    "result_by_hand": (TypeError, None, "Result objects come from Tracker.update()"),
    "ego_maps": (
        errors.ConfigError,
        Status.ERR_CONFIG,
        "ego_maps must be a pair (left, right); got {0!r}",
    ),
    "config_count": (errors.ConfigError, Status.ERR_CONFIG, "{0} must be 0..255 {1}; got {2}"),
    "busy": (
        errors.ConcurrentUseError,
        Status.ERR_STATE,
        "Tracker.{0}() called while another thread's call on the same tracker is running; a"
        " Tracker is one clip's state: give each thread its own",
    ),
    "row_step": (
        errors.ArgumentError,
        Status.ERR_ARG,
        "row_step out of range: must be a positive, finite number of rows; got {0}",
    ),
    "row_step_points": (
        errors.ArgumentError,
        Status.ERR_ARG,
        "row_step={0} out of range: over rows {1:g}..{2:g} needs {3:.3g} points; at most {4}"
        " (use a larger row_step)",
    ),
    "lanes_entries": (
        errors.ArgumentError,
        Status.ERR_ARG,
        "one confidence, sigma and slot entry per lane",
    ),
    "fit_lengths": (errors.ArgumentError, Status.ERR_ARG, "x, y and w must have the same length"),
    "r2_lengths": (errors.ArgumentError, Status.ERR_ARG, "x and y must have the same length"),
    "distance_finite": (
        errors.ArgumentError,
        Status.ERR_ARG,
        "lane_distance: {0} must be a finite number; got {1}",
    ),
    "distance_height": (
        errors.ArgumentError,
        Status.ERR_ARG,
        "lane_distance: height must be >= 0 rows; got {0}",
    ),
    "event": (errors.ArgumentError, Status.ERR_ARG, "event must be one of {0}; got {1!r}"),
}


def status_error(status: int, what: str, numbers: tuple[object, ...] = ()) -> errors.RoneldError:
    """The exception for libroneld's error ``status`` from the call ``what`` (a key of
    :data:`CONTEXTS`), its message libroneld's text of the status and the call's context."""
    text = status_str(status)
    context = CONTEXTS[what].format(*numbers)
    return errors.error_for(Status(status), f"{text}: {context}" if context else text)


def error(what: str, numbers: tuple[object, ...] = ()) -> Exception:
    """The exception ``what`` (a key of :data:`RAISED`) with ``numbers`` in its message."""
    cls, status, template = RAISED[what]
    message = template.format(*numbers)
    if status is None:
        return cls(message)
    return cls(message, status)  # type: ignore[call-arg]
