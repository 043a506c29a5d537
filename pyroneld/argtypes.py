"""Command-line helpers shared by ``pyroneld`` and ``ldw-demo``.

- Numeric option types for argparse's ``type=``: a value must parse, be finite and lie in
  the option's stated range, or argparse reports a usage error (exit status 2) naming the
  option and the range. ``inf``, ``nan``, ``1e20`` repeats or a zero frame rate never
  reach the code that would hang, overflow or divide by them.
- :func:`stdout_closed`: a command whose output is cut short by its reader
  (``ldw-demo --list-scenarios | head``) ends without a traceback: its ``main`` catches
  ``BrokenPipeError`` and returns ``stdout_closed()``.
"""

from __future__ import annotations

import argparse
import math
import os
import sys
from collections.abc import Callable

__all__ = ["EXIT_BROKEN_PIPE", "float_in", "int_in", "stdout_closed"]

#: Exit status when stdout's reader went away: 128 + SIGPIPE, what a shell reports for a
#: C program killed by the signal.
EXIT_BROKEN_PIPE = 141


def _range_text(low: float, high: float, low_open: bool) -> str:
    return f"{'(' if low_open else '['}{low:g}, {high:g}]"


def float_in(low: float, high: float, *, low_open: bool = False) -> Callable[[str], float]:
    """An argparse type: a finite float in ``[low, high]`` (``(low, high]`` if ``low_open``).

    Examples
    --------
    >>> fps = float_in(0.0, 1000.0, low_open=True)
    >>> fps("25")
    25.0
    """
    text = _range_text(low, high, low_open)

    def parse(value: str) -> float:
        try:
            number = float(value)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{value!r} is not a number") from None
        if not math.isfinite(number):
            raise argparse.ArgumentTypeError(f"{value!r} is not finite; expected {text}")
        if number <= low if low_open else number < low:
            bound = f"more than {low:g}" if low_open else f"at least {low:g}"
            if low_open and low == 0:
                bound = "positive"
            raise argparse.ArgumentTypeError(f"must be {bound}, got {value} (range {text})")
        if number > high:
            raise argparse.ArgumentTypeError(
                f"must be at most {high:g}, got {value} (range {text})"
            )
        return number

    parse.__name__ = "number"  # argparse names the type in its messages
    return parse


def int_in(low: int, high: int) -> Callable[[str], int]:
    """An argparse type: an integer in ``[low, high]`` (decimal digits only: ``1e20`` is not).

    Examples
    --------
    >>> int_in(1, 10)("3")
    3
    """
    text = _range_text(low, high, False)

    def parse(value: str) -> int:
        try:
            number = int(value, 10)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{value!r} is not an integer") from None
        if number < low:
            raise argparse.ArgumentTypeError(f"must be at least {low}, got {value} (range {text})")
        if number > high:
            raise argparse.ArgumentTypeError(f"must be at most {high}, got {value} (range {text})")
        return number

    parse.__name__ = "integer"
    return parse


def stdout_closed() -> int:
    """After a ``BrokenPipeError`` on stdout: silence stdout, return :data:`EXIT_BROKEN_PIPE`.

    Python flushes stdout again at exit; stdout is pointed at ``/dev/null`` first so that
    this second flush does not fail as well (the recipe of Python's ``signal`` docs).
    """
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        os.close(devnull)
    except (OSError, ValueError):  # no file descriptor behind sys.stdout (a test's capture)
        pass
    return EXIT_BROKEN_PIPE
