"""Write a synthetic drive as a CULane clip folder, so every pyroneld tool runs on it unchanged.

Per frame, as in the CULane / ENet-SAD layout (spec section 5) and the sample in
../shared/data/culane-sample: ``NNNNN.jpg`` (the camera-like image), ``NNNNN_1_avg.png`` ..
``NNNNN_4_avg.png`` (8-bit maps), ``NNNNN.exist.txt`` (four existence flags, ``"0 1 1 1 "``) and
``NNNNN.lines.txt`` (the ego lanes, left first, one per line, ``x y x y ...`` in camera pixels
every 10 rows from the bottom edge). Ground truth beyond what CULane holds (offsets, distances
to line, rates of departure, all lanes, the scenario's events and camera) goes into one JSON
sidecar, ``synth_truth.json``.
"""

from __future__ import annotations

import json
from collections.abc import Iterable
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from pyroneld.optional import require
from pyroneld.synth.scenario import Scenario
from pyroneld.synth.truth import FrameTruth

cv2 = require("cv2", "tools")
tqdm = require("tqdm", "tools").tqdm

SIDECAR_NAME = "synth_truth.json"
SIDECAR_FORMAT = "pyroneld.synth/1"
# The existence flag stands in for the model's existence branch: 1 when the map holds a ridge
# at least this high (probability). The ENet-SAD test script thresholds its branch at 0.5; the
# maps' own peaks are lower than the branch's output, hence a lower bar here.
EXIST_MIN_PEAK = 0.25
DEFAULT_JPEG_QUALITY = 95
NAME_DIGITS = 5


def frame_name(index: int, name_step: int = 1) -> str:
    """File stem of frame ``index`` (CULane numbers frames with five digits)."""
    return f"{index * name_step:0{NAME_DIGITS}d}"


def format_lane(points: NDArray[np.float64], width: int) -> str:
    """One lane as CULane writes it: ``x y x y ...``, points inside the image columns only."""
    inside = (points[:, 0] >= 0.0) & (points[:, 0] <= width - 1)
    return " ".join(f"{round(float(x), 3)!r} {round(float(y), 3)!r}" for x, y in points[inside])


def exist_flags(maps: NDArray[np.generic]) -> list[int]:
    """Existence flag per map (uint8 or float maps): 1 when its peak reaches EXIST_MIN_PEAK."""
    full_scale = 255.0 if maps.dtype == np.uint8 else 1.0
    peaks = maps.reshape(maps.shape[0], -1).max(axis=1).astype(np.float64)
    return [int(p >= EXIST_MIN_PEAK * full_scale) for p in peaks]


def write_culane_clip(
    scenario: Scenario,
    out_dir: str | Path,
    *,
    frames: Iterable[int] | None = None,
    name_step: int = 1,
    jpeg_quality: int = DEFAULT_JPEG_QUALITY,
    progress: bool = False,
) -> Path:
    """Write ``scenario`` (all frames, or those in ``frames``) into ``out_dir``.

    ``name_step`` spaces the file numbers (the sample uses every 30th frame of a video: 30).
    Returns the folder. Existing files of the same names are overwritten.
    """
    if name_step < 1:
        raise ValueError(f"name_step must be >= 1, got {name_step}")
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    indices = list(range(scenario.n_frames)) if frames is None else list(frames)
    width = scenario.camera.width
    records: list[dict[str, Any]] = []
    for i in tqdm(indices, desc=f"write {scenario.name}", disable=not progress, unit="frame"):
        fr = scenario.frame(i, dtype=np.uint8, rgb=True)
        name = frame_name(i, name_step)
        assert fr.rgb is not None
        if not cv2.imwrite(
            str(out / f"{name}.jpg"), fr.rgb, [cv2.IMWRITE_JPEG_QUALITY, jpeg_quality]
        ):
            raise OSError(f"could not write {out / f'{name}.jpg'}")
        for k in range(fr.maps.shape[0]):
            path = out / f"{name}_{k + 1}_avg.png"
            if not cv2.imwrite(str(path), fr.maps[k]):
                raise OSError(f"could not write {path}")
        flags = exist_flags(fr.maps)
        (out / f"{name}.exist.txt").write_text("".join(f"{f} " for f in flags))
        lanes = [format_lane(p, width) for p in fr.truth.ego_lanes]
        (out / f"{name}.lines.txt").write_text("\n".join(lane for lane in lanes if lane))
        records.append({"name": name, **fr.truth.to_dict()})
    sidecar = {"format": SIDECAR_FORMAT, "scenario": scenario.to_dict(), "frames": records}
    (out / SIDECAR_NAME).write_text(json.dumps(sidecar, indent=1))
    return out


def read_truth_sidecar(clip_dir: str | Path) -> tuple[dict[str, Any], dict[str, FrameTruth]]:
    """The scenario metadata and the per-frame ground truth (by file stem) of a written clip."""
    path = Path(clip_dir) / SIDECAR_NAME
    if not path.is_file():
        raise FileNotFoundError(
            f"no {SIDECAR_NAME} in {clip_dir}: not a clip written by pyroneld.synth"
        )
    data = json.loads(path.read_text())
    if data.get("format") != SIDECAR_FORMAT:
        raise ValueError(f"{path}: format {data.get('format')!r}, expected {SIDECAR_FORMAT!r}")
    truths = {}
    for rec in data["frames"]:
        rec = dict(rec)
        name = rec.pop("name")
        truths[name] = FrameTruth.from_dict(rec)
    return data["scenario"], truths
