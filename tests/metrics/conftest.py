"""Shared fixtures for the metric, reader and baseline tests.

``sample_dir`` finds the CULane sample (``$RONELD_SAMPLE_DIR`` or
``<repo>/../shared/data/culane-sample``) and skips the test when it is absent;
``write_frame`` writes one frame of a tiny clip in the layout of spec section 5.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import cv2
import numpy as np
import numpy.typing as npt
import pytest

FrameWriter = Callable[..., Path]


@pytest.fixture
def write_frame(tmp_path: Path) -> FrameWriter:
    """Return ``write(name, maps, *, folder, exist, lines, camera_size) -> clip folder``.

    ``maps`` is a (K, H, W) uint8 array written as ``name_1_avg.png`` .. ; ``exist`` and
    ``lines`` are file contents (None: no file); ``camera_size`` is the (width, height)
    of a grey ``name.jpg`` (None: no jpg). The folder defaults to ``tmp_path``.
    """

    def write(
        name: str,
        maps: npt.NDArray[np.uint8],
        *,
        folder: Path | None = None,
        exist: str | None = "0 1 1 0\n",
        lines: str | None = None,
        camera_size: tuple[int, int] | None = (32, 16),
    ) -> Path:
        clip = tmp_path if folder is None else folder
        clip.mkdir(parents=True, exist_ok=True)
        for k, image in enumerate(maps, start=1):
            assert cv2.imwrite(str(clip / f"{name}_{k}_avg.png"), image)
        if exist is not None:
            (clip / f"{name}.exist.txt").write_text(exist)
        if lines is not None:
            (clip / f"{name}.lines.txt").write_text(lines)
        if camera_size is not None:
            width, height = camera_size
            frame = np.full((height, width, 3), 128, dtype=np.uint8)
            assert cv2.imwrite(str(clip / f"{name}.jpg"), frame)
        return clip

    return write
