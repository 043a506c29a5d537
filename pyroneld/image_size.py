"""The (width, height) pair every image-sized argument uses; needs nothing but the stdlib."""

from __future__ import annotations

from typing import NamedTuple

__all__ = ["ImageSize"]


class ImageSize(NamedTuple):
    """Width and height of an image in pixels (OpenCV's order: width first)."""

    width: int
    height: int
