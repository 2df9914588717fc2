"""``Viewing.from_camera_params`` inverts ``blender_camera_params`` (pure, no bpy)."""

import math

import numpy as np
import pytest

from script_addon.errors import ScriptRuntimeError
from script_addon.view.pipeline import Viewing


def views():
    v = Viewing()
    yield v
    v = Viewing()
    v.lookat(50, 30, 10, 0, 0, 0, 0.7)
    v.perspective(1.1, 1.2, 0.5, 500)
    yield v
    v = Viewing()
    v.polarview(3, -20, 8, 1.7, -0.3, 0.4)
    v.window(-0.2, 0.5, -0.1, 0.4)
    yield v
    v = Viewing()
    v.camera(1, 2, 3, 0.3, -1, 0.5, 0, 0, 1, 12)
    v.perspective(0.6, 2.0, 1, 100)
    v.set_viewport(100, 500, 60, 300)            # shape differs: Core distortion
    yield v


def points(seed, view, n=40):
    """Points in front of the eye (so the projection is finite)."""
    rng = np.random.default_rng(seed)
    d = rng.uniform(2, 40, n)[:, None]
    off = rng.uniform(-0.6, 0.6, (n, 2))
    return (view.eye + d * (view.forward + off[:, :1] * view.right
                            + off[:, 1:] * view.up))


@pytest.mark.parametrize("res", [(640, 480), (1280, 960), (1000, 750)])
@pytest.mark.parametrize("k", range(4))
def test_round_trip_projects_every_point_the_same(k, res):
    v = list(views())[k]
    w = Viewing.from_camera_params(v.blender_camera_params(res))
    pts = points(k, v)
    assert np.allclose(w.project(pts), v.project(pts), atol=1e-9)
    assert (w.near, w.far) == (v.near, v.far)
    assert w.effective_viewport() == (0.0, 640.0, 0.0, 480.0)


def test_lens_or_angle_give_the_same_view():
    v = list(views())[1]
    p = v.blender_camera_params()
    by_angle = {k: x for k, x in p.items() if k != "lens"}
    pts = points(5, v)
    assert np.allclose(Viewing.from_camera_params(by_angle).project(pts),
                       v.project(pts), atol=1e-9)


def test_wide_image_is_letterboxed_on_the_display():
    """A 16:9 image keeps its shape: the largest 16:9 rectangle, centred."""
    p = {"matrix_world": np.eye(4).tolist(), "lens": 50.0, "sensor_width": 36.0,
         "sensor_fit": "AUTO", "resolution_x": 1920, "resolution_y": 1080,
         "clip_start": 0.1, "clip_end": 100.0}
    w = Viewing.from_camera_params(p)
    assert w.effective_viewport() == pytest.approx((0.0, 640.0, 60.0, 420.0))
    # Blender's horizontal half-angle: sensor 36 mm at 50 mm
    half = 18.0 / 50.0
    corner = np.array([[half * 10, half * 9 / 16 * 10, -10.0]])
    assert w.project(corner)[0] == pytest.approx((640.0, 420.0))


def test_vertical_fit_uses_the_sensor_height():
    p = {"matrix_world": np.eye(4).tolist(), "lens": 30.0, "sensor_width": 36.0,
         "sensor_height": 20.0, "sensor_fit": "VERTICAL", "resolution_x": 640,
         "resolution_y": 480, "clip_start": 0.1, "clip_end": 100.0}
    w = Viewing.from_camera_params(p)
    top = np.array([[0.0, 10.0 / 30.0 * 5, -5.0]])      # half the sensor height
    assert w.project(top)[0] == pytest.approx((320.0, 480.0))


def test_scaled_camera_matrix_is_made_orthonormal():
    v = list(views())[2]
    p = v.blender_camera_params()
    m = np.array(p["matrix_world"])
    m[:3, :3] *= 3.0
    p["matrix_world"] = m.tolist()
    pts = points(9, v)
    assert np.allclose(Viewing.from_camera_params(p).project(pts), v.project(pts),
                       atol=1e-9)


def test_backface_flag_is_carried():
    p = Viewing().blender_camera_params()
    assert Viewing.from_camera_params(p, backface=True).backface is True
    assert Viewing.from_camera_params(p).backface is False


@pytest.mark.parametrize("change, message", [
    ({"type": "ORTHO"}, "perspective camera"),
    ({"clip_start": 0.0}, "near distance"),
    ({"clip_end": 0.05, "clip_start": 0.1}, "far distance"),
    ({"lens": 0.0}, "field of view"),
    ({"resolution_x": 0}, "render size"),
])
def test_cameras_that_cannot_be_drawn_are_clear_errors(change, message):
    p = Viewing().blender_camera_params()
    p.update(change)
    with pytest.raises(ScriptRuntimeError, match=message):
        Viewing.from_camera_params(p)


def test_default_view_matches_the_documented_camera():
    w = Viewing.from_camera_params(Viewing().blender_camera_params())
    assert w.fov == pytest.approx(math.pi / 4)
    assert w.window_aspect == pytest.approx(4 / 3)
    assert np.allclose(w.eye, (0, 0, 10))
