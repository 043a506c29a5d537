"""pyroneld.video.Mp4Writer: H.264 with PyAV, and MPEG-4 Part 2 (mp4v) with one line on stderr
when PyAV is not installed. Either file decodes with every frame, at the images' size (rounded
up to even for 4:2:0)."""

from __future__ import annotations

import sys
from pathlib import Path

import cv2
import numpy as np
import pytest

from pyroneld.video import FALLBACK_FOURCC, H264_CODEC, Mp4Writer

N_FRAMES = 7
# odd on purpose: 4:2:0 needs even sizes, the writer pads with black
WIDTH, HEIGHT = 161, 91
FPS = 20.0
#: Mean absolute difference (0..255) a lossy codec leaves on these flat-coloured test images.
MEAN_ERROR_LIMIT = 12.0
#: Mean level (0..255) under which the padding row and column count as black; the image is 40+.
PAD_LEVEL = 20.0


def _images() -> list[np.ndarray]:
    images = []
    for k in range(N_FRAMES):
        image = np.full((HEIGHT, WIDTH, 3), 40, np.uint8)
        image[:, 10 * k : 10 * k + 30] = (0, 159, 230)  # a bar that moves right
        images.append(image)
    return images


def _write(path: Path) -> Mp4Writer:
    with Mp4Writer(path, fps=FPS) as writer:
        for image in _images():
            writer.write_image(image)
    return writer


def _decode_cv2(path: Path) -> list[np.ndarray]:
    capture = cv2.VideoCapture(str(path))
    assert capture.isOpened()
    frames = []
    while True:
        ok, image = capture.read()
        if not ok:
            break
        frames.append(image)
    capture.release()
    return frames


def _check_content(frames: list[np.ndarray]) -> None:
    assert len(frames) == N_FRAMES
    for frame, image in zip(frames, _images(), strict=True):
        assert frame.shape == (HEIGHT + 1, WIDTH + 1, 3)
        # the padding is black (near it: the codec blurs colour across the edge)
        assert frame[HEIGHT].mean() < PAD_LEVEL and frame[:, WIDTH].mean() < PAD_LEVEL
        error = np.abs(frame[:HEIGHT, :WIDTH].astype(int) - image.astype(int)).mean()
        assert error < MEAN_ERROR_LIMIT


def test_h264_with_pyav(tmp_path: Path) -> None:
    av = pytest.importorskip("av", reason="PyAV (the 'video' extra) is not installed")
    path = tmp_path / "sub" / "out.mp4"
    writer = _write(path)
    assert writer.codec == H264_CODEC and writer.frames_written == N_FRAMES
    with av.open(str(path)) as container:
        stream = container.streams.video[0]
        assert stream.codec_context.name == "h264"
        assert (stream.codec_context.width, stream.codec_context.height) == (WIDTH + 1, HEIGHT + 1)
        assert float(stream.average_rate) == FPS
        frames = [frame.to_ndarray(format="bgr24") for frame in container.decode(stream)]
    _check_content(frames)
    _check_content(_decode_cv2(path))  # OpenCV (its own FFmpeg) plays it too


def test_without_pyav_falls_back_to_mp4v_with_one_line(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.setitem(sys.modules, "av", None)  # `import av` now fails as if not installed
    path = tmp_path / "out.mp4"
    writer = _write(path)
    assert writer.codec == FALLBACK_FOURCC
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 1 and "pyroneld[video]" in err[0] and "mp4v" in err[0]
    _check_content(_decode_cv2(path))
    monkeypatch.undo()
    try:
        import av
    except ImportError:  # OpenCV names the decoder: FFmpeg's MPEG-4 Part 2 ("FMP4")
        capture = cv2.VideoCapture(str(path))
        fourcc = int(capture.get(cv2.CAP_PROP_FOURCC)).to_bytes(4, "little").decode().lower()
        capture.release()
        assert fourcc in {"fmp4", FALLBACK_FOURCC}
    else:
        with av.open(str(path)) as container:
            assert container.streams.video[0].codec_context.name == "mpeg4"


def test_bad_rate_is_refused(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="fps must be in"):
        Mp4Writer(tmp_path / "x.mp4", fps=0.0)
