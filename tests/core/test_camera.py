"""The camera model: hand-computed projections, round trips, horizon, scaling, bad input."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from pyroneld.camera import CameraModel

CAMERAS = [
    CameraModel(),
    CameraModel(pitch=0.03, yaw=-0.02, mount_lateral=0.3, mount_forward=-1.2),
    CameraModel(
        width=1280,
        height=720,
        fx=1000.0,
        fy=990.0,
        cx=640.0,
        cy=360.0,
        mount_height=1.4,
        pitch=-0.01,
        yaw=0.05,
    ),
    CameraModel().scaled_to(976, 351),
]


@pytest.mark.parametrize("cam", CAMERAS)
def test_round_trip_within_1mm_from_5_to_40_m(cam: CameraModel) -> None:
    x, y = np.meshgrid(np.linspace(5.0, 40.0, 36), np.linspace(-6.0, 6.0, 25))
    x = x + cam.mount_forward  # distances measured from the camera
    u, v = cam.ground_to_image(x, y)
    assert np.all(np.isfinite(u)) and np.all(np.isfinite(v))
    gx, gy = cam.image_to_ground(u, v)
    err = np.hypot(gx - x, gy - y)
    assert err.max() < 1e-3


def test_projection_matches_hand_computed_pinhole() -> None:
    # Level camera looking straight ahead: u = cx - f * y / x, v = cy + f * h / x.
    cam = CameraModel(
        width=1000, height=500, fx=800.0, fy=800.0, cx=499.5, cy=250.0, mount_height=1.5
    )
    u, v = cam.ground_to_image(np.array([10.0, 20.0]), np.array([1.8, -2.0]))
    assert u == pytest.approx([499.5 - 800.0 * 1.8 / 10.0, 499.5 + 800.0 * 2.0 / 20.0])
    assert v == pytest.approx([250.0 + 800.0 * 1.5 / 10.0, 250.0 + 800.0 * 1.5 / 20.0])


def test_pitch_and_yaw_rotate_the_optical_axis() -> None:
    # A camera pitched down by p sees the ground point on its optical axis at the principal
    # point: distance h / tan(p). Yawed left by a, the axis points along (cos a, sin a).
    p, a, h = 0.1, 0.2, 1.3
    cam = CameraModel(pitch=p, yaw=a, mount_height=h)
    d = h / np.tan(p)
    u, v = cam.ground_to_image(d * np.cos(a), d * np.sin(a))
    assert float(u) == pytest.approx(cam.cx, abs=1e-9)
    assert float(v) == pytest.approx(cam.cy, abs=1e-9)
    assert cam.horizon_row() == pytest.approx(cam.cy - cam.fy * np.tan(p))


def test_far_points_approach_the_horizon_and_sky_does_not_back_project() -> None:
    cam = CameraModel(pitch=0.02)
    _, v = cam.ground_to_image(1e6, 0.0)
    assert float(v) == pytest.approx(cam.horizon_row(), abs=1e-3)
    gx, gy = cam.image_to_ground([cam.cx, cam.cx], [cam.horizon_row() - 1.0, cam.horizon_row()])
    assert np.all(np.isnan(gx)) and np.all(np.isnan(gy))


def test_points_behind_the_camera_do_not_project() -> None:
    cam = CameraModel(mount_forward=0.5)
    u, v = cam.ground_to_image([0.0, -5.0], [0.0, 1.0])
    assert np.all(np.isnan(u)) and np.all(np.isnan(v))


def test_scaled_camera_projects_to_scaled_pixels() -> None:
    cam = CameraModel(pitch=0.01, yaw=0.01)
    small = cam.scaled_to(976, 351)
    x, y = np.linspace(3.0, 60.0, 20), np.linspace(-4.0, 4.0, 20)
    u, v = cam.ground_to_image(x, y)
    us, vs = small.ground_to_image(x, y)
    assert us == pytest.approx(u * 976 / 1640, abs=1e-9)
    assert vs == pytest.approx(v * 351 / 590, abs=1e-9)
    assert (small.width, small.height) == (976, 351)


def test_dict_round_trip_and_unknown_fields() -> None:
    cam = CameraModel(pitch=0.02, mount_lateral=-0.4)
    assert CameraModel.from_dict(cam.to_dict()) == cam
    with pytest.raises(ValueError, match="unknown camera fields \\['focal'\\]"):
        CameraModel.from_dict({**cam.to_dict(), "focal": 1.0})


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"mount_height": 0.0}, "mount_height must be above the road"),
        ({"fx": -1.0}, "focal lengths must be positive"),
        ({"pitch": 2.0}, "pitch must be within"),
        ({"width": 0}, "image size must be positive"),
        ({"yaw": float("nan")}, "yaw must be finite"),
    ],
)
def test_bad_camera_parameters_are_named(kwargs: dict[str, Any], message: str) -> None:
    with pytest.raises(ValueError, match=message):
        CameraModel(**kwargs)
