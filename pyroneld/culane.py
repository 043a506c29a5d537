"""Reader for the CULane / ENet-SAD clip layout (spec section 5).

One folder per clip; per frame ``NNNNN``:

- ``NNNNN.jpg``: the camera frame (1640x590 on CULane),
- ``NNNNN_1_avg.png`` .. ``NNNNN_4_avg.png``: the model's probability maps, read as
  8-bit grayscale (map 1 far-left .. map 4 far-right),
- ``NNNNN.exist.txt``: the model's lane-existence flags, one 0/1 per map,
- ``NNNNN.lines.txt``: ground truth, one lane per line, ``x y x y ...`` in camera pixels
  (may be empty: no lanes; may be absent: the frame has no ground truth).

The reader only parses the small text files and the camera frame's size; the maps are
loaded on demand with :func:`load_maps`, which checks them. Every file is read by Python
and decoded from memory (:func:`read_image`), so no path reaches OpenCV: a file name
that is not valid UTF-8 is read like any other. A file that cannot be read (permissions,
an I/O error) is a :class:`ClipFormatError` naming it, like a malformed one.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import numpy.typing as npt

from pyroneld.image_size import ImageSize
from pyroneld.optional import require

cv2 = require("cv2", "io")
Image = require("PIL.Image", "io")

__all__ = [
    "CULANE_CAMERA_SIZE",
    "CULANE_NUM_MAPS",
    "ClipFormatError",
    "Frame",
    "ImageSize",
    "SAMPLE_DIR_ENV",
    "default_sample_dir",
    "find_clips",
    "frame_stems",
    "load_maps",
    "map_size",
    "read_clip",
    "read_frame",
    "read_image",
]


#: CULane's camera frame size (Pan et al., "Spatial As Deep", AAAI 2018, CULane dataset:
#: 1640x590 frames; spec section 5). Used when a frame's ``.jpg`` is absent.
CULANE_CAMERA_SIZE = ImageSize(width=1640, height=590)

#: Probability maps per frame in CULane-trained SCNN / ENet-SAD outputs (spec section 1).
CULANE_NUM_MAPS = 4

#: Environment variable that points the tools and tests at the CULane sample.
SAMPLE_DIR_ENV = "RONELD_SAMPLE_DIR"

_MAP_SUFFIX = "_avg.png"
_EXIST_SUFFIX = ".exist.txt"
_LINES_SUFFIX = ".lines.txt"
_JPG_SUFFIX = ".jpg"
_FIRST_MAP_GLOB = "*_1" + _MAP_SUFFIX


class ClipFormatError(ValueError):
    """A clip's file is missing, unreadable or malformed; the message names the file."""


@dataclass(frozen=True, eq=False)
class Frame:
    """One frame of a CULane / ENet-SAD clip (compared by identity: it holds arrays).

    Attributes
    ----------
    name : str
        The frame's file stem, e.g. ``"00030"``.
    image_path : pathlib.Path
        The camera frame (``NNNNN.jpg``); it may not exist.
    map_paths : tuple of pathlib.Path
        The probability maps ``NNNNN_1_avg.png`` .. ``NNNNN_K_avg.png``, far-left first;
        they are checked by :func:`load_maps`, not here.
    exist_path, lines_path : pathlib.Path
        The existence flags and the ground truth; either may not exist.
    exist : tuple of bool or None
        The model's lane-existence flags, one per map, or None without ``.exist.txt``.
    lanes : list of numpy.ndarray or None
        Ground-truth lanes, each an (N, 2) float64 array of (x, y) camera pixels; an empty
        list for an empty ``.lines.txt``, None when there is no ``.lines.txt``.
    camera_size : ImageSize
        The camera frame's size, from the ``.jpg`` or :data:`CULANE_CAMERA_SIZE`.
    """

    name: str
    image_path: Path
    map_paths: tuple[Path, ...]
    exist_path: Path
    lines_path: Path
    exist: tuple[bool, ...] | None
    lanes: list[npt.NDArray[np.float64]] | None
    camera_size: ImageSize

    @property
    def has_ground_truth(self) -> bool:
        """True when the frame has a ``.lines.txt`` (possibly empty)."""
        return self.lanes is not None


def _read_text(path: Path) -> str:
    """A small text file's content; an unreadable file is a :class:`ClipFormatError`."""
    try:
        return path.read_text(encoding="ascii", errors="replace")
    except OSError as error:
        raise ClipFormatError(f"{path}: cannot read the file ({error.strerror or error})") from None


def read_image(path: Path, flags: int, what: str, kind: str = "an image") -> npt.NDArray[np.uint8]:
    """Read an image file into memory and decode it with OpenCV (no path reaches OpenCV).

    Parameters
    ----------
    path : pathlib.Path
        The file.
    flags : int
        ``cv2.IMREAD_GRAYSCALE`` or ``cv2.IMREAD_COLOR``.
    what, kind : str
        What the file is and what it should be, for the error message ("probability map",
        "a PNG").

    Returns
    -------
    numpy.ndarray
        (H, W) or (H, W, 3) uint8.

    Raises
    ------
    ClipFormatError
        The file cannot be read or decoded; the message names it.
    """
    try:
        data = path.read_bytes()
    except OSError as error:
        raise ClipFormatError(
            f"{path}: cannot read the {what} ({error.strerror or error})"
        ) from None
    decoded = cv2.imdecode(np.frombuffer(data, dtype=np.uint8), flags) if data else None
    if decoded is None:
        raise ClipFormatError(f"{path}: cannot decode the {what} (corrupt or not {kind})")
    return np.asarray(decoded, dtype=np.uint8)


def _parse_exist(path: Path, num_maps: int) -> tuple[bool, ...] | None:
    """Read a ``.exist.txt``: exactly ``num_maps`` flags, each ``0`` or ``1``."""
    if not path.is_file():
        return None
    tokens = _read_text(path).split()
    if len(tokens) != num_maps or any(token not in ("0", "1") for token in tokens):
        raise ClipFormatError(
            f"{path}: expected {num_maps} existence flags (0 or 1), got {tokens!r}"
        )
    return tuple(token == "1" for token in tokens)


def _parse_lines(path: Path) -> list[npt.NDArray[np.float64]] | None:
    """Read a ``.lines.txt``: one lane per non-blank line, ``x y x y ...``."""
    if not path.is_file():
        return None
    lanes: list[npt.NDArray[np.float64]] = []
    text = _read_text(path)
    for number, line in enumerate(text.splitlines(), start=1):
        tokens = line.split()
        if not tokens:
            continue
        try:
            values = np.array([float(token) for token in tokens], dtype=np.float64)
        except ValueError as error:
            raise ClipFormatError(f"{path}, line {number}: not a number ({error})") from None
        if values.size % 2 != 0:
            raise ClipFormatError(
                f"{path}, line {number}: odd number of coordinates ({values.size}); "
                "expected x y pairs"
            )
        if not np.all(np.isfinite(values)):
            raise ClipFormatError(f"{path}, line {number}: non-finite coordinate")
        lanes.append(values.reshape(-1, 2))
    return lanes


def _camera_size(path: Path) -> ImageSize:
    """Size of the camera frame at ``path``, or CULane's size when there is no file.

    Only the image header is read (Pillow opens images lazily), not the pixels.
    """
    if not path.is_file():
        return CULANE_CAMERA_SIZE
    try:
        with Image.open(path) as image:
            width, height = image.size
    except OSError as error:  # PIL.UnidentifiedImageError is an OSError
        raise ClipFormatError(
            f"{path}: cannot decode the camera frame (corrupt or not an image: {error})"
        ) from None
    return ImageSize(width=int(width), height=int(height))


def read_frame(
    clip_dir: str | os.PathLike[str], name: str, num_maps: int = CULANE_NUM_MAPS
) -> Frame:
    """Read one frame's text files and camera size.

    Parameters
    ----------
    clip_dir : path-like
        The clip folder.
    name : str
        The frame's stem, e.g. ``"00030"``.
    num_maps : int, optional
        Probability maps per frame (CULane: 4).

    Returns
    -------
    Frame
        The frame; its maps are not read (see :func:`load_maps`).

    Raises
    ------
    ClipFormatError
        A malformed ``.exist.txt`` or ``.lines.txt`` or an undecodable ``.jpg``.
    """
    folder = Path(clip_dir)
    exist_path = folder / (name + _EXIST_SUFFIX)
    lines_path = folder / (name + _LINES_SUFFIX)
    image_path = folder / (name + _JPG_SUFFIX)
    map_paths = tuple(folder / f"{name}_{k}{_MAP_SUFFIX}" for k in range(1, num_maps + 1))
    return Frame(
        name=name,
        image_path=image_path,
        map_paths=map_paths,
        exist_path=exist_path,
        lines_path=lines_path,
        exist=_parse_exist(exist_path, num_maps),
        lanes=_parse_lines(lines_path),
        camera_size=_camera_size(image_path),
    )


def frame_stems(clip_dir: str | os.PathLike[str], num_maps: int = CULANE_NUM_MAPS) -> list[str]:
    """Stems of every frame that has at least one of its ``_k_avg.png`` maps, sorted.

    Hidden files (a name starting with ``.``) are not frames.

    Raises
    ------
    ClipFormatError
        The folder cannot be listed (missing, not a folder, no permission).
    """
    folder = Path(clip_dir)
    try:
        entries = os.listdir(folder)
    except OSError as error:
        raise ClipFormatError(
            f"{folder}: cannot list the folder ({error.strerror or error})"
        ) from None
    tails = [f"_{k}{_MAP_SUFFIX}" for k in range(1, num_maps + 1)]
    names = {
        entry[: -len(tail)]
        for entry in entries
        if not entry.startswith(".")
        for tail in tails
        if entry.endswith(tail)
    }
    return sorted(names)


def read_clip(clip_dir: str | os.PathLike[str], num_maps: int = CULANE_NUM_MAPS) -> list[Frame]:
    """Read every frame of a clip, in name order.

    Parameters
    ----------
    clip_dir : path-like
        A folder holding ``NNNNN_k_avg.png`` maps and the frames' other files.
    num_maps : int, optional
        Probability maps per frame (CULane: 4).

    Returns
    -------
    list of Frame
        One per frame stem that has any of its maps, sorted by name.

    Raises
    ------
    ClipFormatError
        The folder holds no maps, or a frame's text file or ``.jpg`` is malformed.
    """
    folder = Path(clip_dir)
    if not folder.is_dir():
        raise ClipFormatError(f"{folder}: not a directory")
    names = frame_stems(folder, num_maps)
    if not names:
        raise ClipFormatError(f"{folder}: no probability maps (*{_MAP_SUFFIX}) in this folder")
    return [read_frame(folder, name, num_maps) for name in names]


def find_clips(data_dir: str | os.PathLike[str]) -> list[Path]:
    """Find every clip folder under a data directory.

    Parameters
    ----------
    data_dir : path-like
        A dataset root; searched recursively. It counts as a clip itself when it holds
        ``*_1_avg.png`` maps.

    Returns
    -------
    list of pathlib.Path
        The folders that hold ``*_1_avg.png``, sorted.

    Raises
    ------
    FileNotFoundError
        ``data_dir`` is not a directory.
    PermissionError
        ``data_dir`` cannot be listed.
    """
    root = Path(data_dir)
    if not root.is_dir():
        raise FileNotFoundError(f"data directory {root} does not exist or is not a directory")
    os.listdir(root)  # an unreadable root is an OSError, not an empty dataset
    return sorted({path.parent for path in root.rglob(_FIRST_MAP_GLOB) if path.is_file()})


def load_maps(frame: Frame) -> npt.NDArray[np.uint8]:
    """Load a frame's probability maps as 8-bit grayscale.

    Parameters
    ----------
    frame : Frame
        The frame whose ``map_paths`` to read.

    Returns
    -------
    numpy.ndarray
        (K, H, W) uint8, map 1 (far-left) first.

    Raises
    ------
    ClipFormatError
        A map is missing or cannot be decoded, or the maps differ in size; the message
        names the file.
    """
    maps: list[npt.NDArray[np.uint8]] = []
    for path in frame.map_paths:
        if not path.is_file():
            raise ClipFormatError(f"{path}: probability map is missing")
        image = read_image(path, cv2.IMREAD_GRAYSCALE, "probability map", "a PNG")
        if maps and image.shape != maps[0].shape:
            raise ClipFormatError(
                f"{path}: map is {image.shape[1]}x{image.shape[0]} but "
                f"{frame.map_paths[0].name} is {maps[0].shape[1]}x{maps[0].shape[0]}"
            )
        maps.append(image)
    return np.stack(maps)


def map_size(maps: npt.NDArray[np.generic]) -> ImageSize:
    """The size of probability maps, from a (K, H, W) stack or a single (H, W) map.

    Parameters
    ----------
    maps : numpy.ndarray
        (K, H, W) or (H, W) maps.

    Returns
    -------
    ImageSize
        ``(W, H)``.
    """
    if maps.ndim not in (2, 3):
        raise ValueError(f"maps must be (K, H, W) or (H, W), got shape {maps.shape}")
    return ImageSize(width=int(maps.shape[-1]), height=int(maps.shape[-2]))


def default_sample_dir() -> Path | None:
    """Locate the CULane sample.

    Returns
    -------
    pathlib.Path or None
        ``$RONELD_SAMPLE_DIR`` when set (None if that folder does not exist); else the
        first existing ``../shared/data/culane-sample`` beside the source tree this
        module was loaded from (a checkout or an editable install) or beside the current
        directory (a regular install run from the repository); else None.
    """
    configured = os.environ.get(SAMPLE_DIR_ENV)
    if configured:
        candidate = Path(configured)
        return candidate if candidate.is_dir() else None
    relative = Path("..") / "shared" / "data" / "culane-sample"
    for base in (Path(__file__).resolve().parent.parent, Path.cwd()):
        candidate = (base / relative).resolve()
        if candidate.is_dir():
            return candidate
    return None
