"""Writing an output file so that it is either the new complete file or the old one.

Every output (lanes.json, the bench and eval results, plots, videos, the LDW demo's
summary and calibration) is written to a temporary file in the same folder and renamed
over the destination only once it is complete (:func:`os.replace` is atomic within one
file system). A write that fails half-way (full disk, ``ulimit -f``, an exception while
producing the content) leaves the previous file untouched and no temporary file behind.

:func:`atomic_path` gives the temporary path to anything that writes by name
(matplotlib's ``savefig``, a CSV writer); :class:`PendingFile` does the same for a writer
that stays open across calls (OpenCV's video writer); :func:`write_text` covers text files.
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

__all__ = ["PendingFile", "atomic_path", "write_text"]

#: Permissions of a new output file before the umask: what ``open(path, "w")`` gives.
_NEW_FILE_MODE = 0o666


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


class PendingFile:
    """A temporary file beside ``path`` that becomes ``path`` on :meth:`commit`.

    For writers that stay open across calls (the video writers); elsewhere use
    :func:`atomic_path`.

    Parameters
    ----------
    path : path-like
        The destination; its folder is created.

    Attributes
    ----------
    path : pathlib.Path
        The destination.
    temp : pathlib.Path
        An empty file in the destination's folder, ``.NAME.XXXX.partSUFFIX`` (it keeps
        the destination's suffix, so writers that choose the format by it still do).
    """

    def __init__(self, path: str | os.PathLike[str]) -> None:
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        handle, name = tempfile.mkstemp(
            dir=self.path.parent, prefix=f".{self.path.stem}.", suffix=f".part{self.path.suffix}"
        )
        os.close(handle)
        self.temp = Path(name)
        self._done = False

    def commit(self) -> Path:
        """Rename the temporary file to the destination (with ``open(path, "w")``'s mode)."""
        if not self._done:
            os.chmod(self.temp, _NEW_FILE_MODE & ~_umask())
            os.replace(self.temp, self.path)
            self._done = True
        return self.path

    def discard(self) -> None:
        """Remove the temporary file; the destination stays as it was (idempotent)."""
        if not self._done:
            self.temp.unlink(missing_ok=True)
            self._done = True


@contextmanager
def atomic_path(path: str | os.PathLike[str]) -> Iterator[Path]:
    """Yield a temporary path beside ``path``; rename it to ``path`` when the block succeeds.

    Parameters
    ----------
    path : path-like
        The destination; its folder is created.

    Yields
    ------
    pathlib.Path
        The temporary file (see :class:`PendingFile`).

    Notes
    -----
    When the block raises, or the rename fails, the temporary file is removed and the
    destination is left as it was.
    """
    pending = PendingFile(path)
    try:
        yield pending.temp
        pending.commit()
    finally:
        pending.discard()


def write_text(path: str | os.PathLike[str], text: str, encoding: str = "utf-8") -> Path:
    """Write ``text`` to ``path`` atomically (see :func:`atomic_path`) and flush it to disk.

    Returns
    -------
    pathlib.Path
        ``path``.
    """
    with atomic_path(path) as temp:
        with open(temp, "w", encoding=encoding) as handle:
            handle.write(text)
            handle.flush()
            os.fsync(handle.fileno())
    return Path(path)
