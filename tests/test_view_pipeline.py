"""The viewing state: lookat, polarview, camera, perspective, window, viewport, and
the matrices and projection built from them."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from script_addon.errors import ScriptRuntimeError
from script_addon.view.pipeline import Viewing, view_of

finite = st.floats(-50, 50, allow_nan=False)
angle = st.floats(-math.pi, math.pi, allow_nan=False)


def orthonormal(v):
    r = np.array([v.right, v.up, -v.forward])
    return np.allclose(r @ r.T, np.eye(3), atol=1e-12) and np.isclose(
        np.linalg.det(r), 1.0)


def test_defaults_are_a_top_view():
    v = Viewing()
    assert np.allclose(v.eye, (0, 0, 10))
    assert np.allclose(v.forward, (0, 0, -1))
    assert np.allclose(v.up, (0, 1, 0))
    assert np.allclose(v.right, (1, 0, 0))
    assert v.fov == pytest.approx(math.pi / 4)
    assert v.window_aspect == pytest.approx(4 / 3)
    assert (v.near, v.far, v.backface) == (1.0, 1e5, False)
    assert v.effective_viewport() == pytest.approx((0, 640, 0, 480))
    # world +x goes right, +y goes up on the display
    p = v.project([[0, 0, 0], [1, 0, 0], [0, 1, 0]])
    assert p[0] == pytest.approx((320, 240))
    assert p[1, 0] > 320 and p[1, 1] == pytest.approx(240)
    assert p[2, 1] > 240 and p[2, 0] == pytest.approx(320)


def test_reset_restores_every_parameter():
    v = Viewing()
    ref = v.copy()
    v.lookat(1, 2, 3, 4, 5, 6, 0.3)
    v.perspective(1.0, 2.0, 0.5, 50)
    v.window(-1, 2, -1, 1)
    v.set_viewport(10, 100, 10, 100)
    v.set_backface(True)
    assert v != ref
    v.reset()
    assert v == ref


def test_copy_is_independent():
    v = Viewing()
    c = v.copy()
    v.lookat(5, 5, 5, 0, 0, 0, 0)
    assert c == Viewing() and c != v


def test_view_of_creates_lazily_and_keeps():
    class RT:
        view = None
    rt = RT()
    v = view_of(rt)
    assert isinstance(v, Viewing) and rt.view is v and view_of(rt) is v


@settings(max_examples=100, deadline=None)
@given(finite, finite, finite, finite, finite, finite, angle)
def test_lookat_frame_properties(vx, vy, vz, rx, ry, rz, roll):
    d = np.array([rx - vx, ry - vy, rz - vz])
    if np.linalg.norm(d) < 1e-3:
        return
    v = Viewing()
    v.lookat(vx, vy, vz, rx, ry, rz, roll)
    assert orthonormal(v)
    assert np.allclose(v.forward, d / np.linalg.norm(d))
    # the reference point projects to the centre of the (default) viewport
    assert v.project([[rx, ry, rz]])[0] == pytest.approx((320, 240), abs=1e-6)
    # the view matrix sends the eye to the origin and the reference point down -z
    m = v.view_matrix()
    assert np.allclose(m @ [vx, vy, vz, 1], [0, 0, 0, 1], atol=1e-9)
    e = m @ [rx, ry, rz, 1]
    assert np.allclose(e[:2], 0, atol=1e-9) and e[2] < 0
    # without roll, world +z is up on the picture (or on the axis when looking
    # straight up or down); roll turns up about the view normal
    v0 = Viewing()
    v0.lookat(vx, vy, vz, rx, ry, rz, 0.0)
    assert np.dot(v0.up, (0, 0, 1)) >= -1e-9     # 1e-11 seen looking almost straight down
    assert np.dot(v0.right, (0, 0, 1)) == pytest.approx(0, abs=1e-9)
    assert np.dot(v.up, v0.up) == pytest.approx(math.cos(roll), abs=1e-9)
    assert np.dot(v.up, -v0.right) == pytest.approx(math.sin(roll), abs=1e-9)


def test_lookat_roll_direction():
    v = Viewing()
    v.lookat(0, -10, 0, 0, 0, 0, 0)        # looking along +y, z up, x right
    assert np.allclose(v.right, (1, 0, 0)) and np.allclose(v.up, (0, 0, 1))
    v.lookat(0, -10, 0, 0, 0, 0, math.pi / 2)
    # camera top turned to the left (counter-clockwise as the viewer sees it):
    # world +z now points to the right of the picture
    assert np.allclose(v.up, (-1, 0, 0))
    p = v.project([[0, 0, 0], [0, 0, 1]])
    assert p[1, 0] > p[0, 0] and p[1, 1] == pytest.approx(p[0, 1])


@pytest.mark.parametrize("sign", [1, -1])
def test_lookat_straight_down_or_up_keeps_x_right(sign):
    v = Viewing()
    v.lookat(0, 0, 10 * sign, 0, 0, 0, 0)
    assert orthonormal(v)
    assert np.allclose(v.right, (1, 0, 0))
    assert np.allclose(v.up, (0, sign, 0))
    # and it is the limit of a camera just south of the axis
    w = Viewing()
    w.lookat(0, -1e-6, 10 * sign, 0, 0, 0, 0)
    assert np.allclose(w.up, v.up, atol=1e-6) and np.allclose(w.right, v.right)


@settings(max_examples=100, deadline=None)
@given(finite, finite, finite, angle, st.floats(-1.5, 1.5), angle)
def test_polarview_equals_lookat_along_its_direction(vx, vy, vz, az, pitch, roll):
    v = Viewing()
    v.polarview(vx, vy, vz, az, pitch, roll)
    d = np.array([math.cos(pitch) * math.cos(az), math.cos(pitch) * math.sin(az),
                  math.sin(pitch)])
    w = Viewing()
    w.lookat(vx, vy, vz, *(np.array([vx, vy, vz]) + 5 * d), roll)
    assert orthonormal(v)
    assert np.allclose(v.eye, (vx, vy, vz))
    assert np.allclose(v.forward, w.forward, atol=1e-9)
    assert np.allclose(v.up, w.up, atol=1e-7)


def test_polarview_straight_down_follows_azimuth():
    v = Viewing()
    v.polarview(0, 0, 10, math.pi / 2, -math.pi / 2, 0)
    assert np.allclose(v.forward, (0, 0, -1))
    assert np.allclose(v.up, (0, 1, 0), atol=1e-12)   # up points along azimuth
    v.polarview(0, 0, 10, 0.0, -math.pi / 2, 0)
    assert np.allclose(v.up, (1, 0, 0), atol=1e-12)
    assert orthonormal(v)


def test_polarview_azimuth_and_pitch_conventions():
    v = Viewing()
    v.polarview(0, 0, 0, 0, 0, 0)
    assert np.allclose(v.forward, (1, 0, 0)) and np.allclose(v.up, (0, 0, 1))
    v.polarview(0, 0, 0, math.pi / 2, 0, 0)
    assert np.allclose(v.forward, (0, 1, 0))
    v.polarview(0, 0, 0, 0, math.pi / 6, 0)
    assert v.forward[2] == pytest.approx(0.5)


@settings(max_examples=100, deadline=None)
@given(finite, finite, finite, finite, finite, finite, finite, finite, finite,
       st.floats(0.1, 100))
def test_camera_frame_properties(rx, ry, rz, nx, ny, nz, ux, uy, uz, deye):
    n = np.array([nx, ny, nz])
    u = np.array([ux, uy, uz])
    if np.linalg.norm(n) < 1e-3 or np.linalg.norm(np.cross(n, u)) < 1e-3 * (
            np.linalg.norm(n) * np.linalg.norm(u)) or np.linalg.norm(u) < 1e-3:
        return
    v = Viewing()
    v.camera(rx, ry, rz, nx, ny, nz, ux, uy, uz, deye)
    nh = n / np.linalg.norm(n)
    assert orthonormal(v)
    assert np.allclose(v.eye, np.array([rx, ry, rz]) + deye * nh)
    assert np.allclose(v.forward, -nh)
    # up lies in the plane of n and u, on u's side
    assert np.dot(np.cross(n, u), v.up) == pytest.approx(0, abs=1e-6 * np.linalg.norm(
        np.cross(n, u)))
    assert np.dot(v.up, u) > 0
    assert v.project([[rx, ry, rz]])[0] == pytest.approx((320, 240), abs=1e-6)


def test_camera_matches_lookat():
    v = Viewing()
    v.camera(1, 2, 3, 3, 0, 4, 0, 0, 1, 10)
    w = Viewing()
    w.lookat(1 + 6, 2, 3 + 8, 1, 2, 3, 0)
    assert np.allclose(v.eye, w.eye) and np.allclose(v.view_matrix(), w.view_matrix())


@pytest.mark.parametrize("call, message", [
    (lambda v: v.lookat(1, 1, 1, 1, 1, 1, 0), "same point"),
    (lambda v: v.camera(0, 0, 0, 0, 0, 0, 0, 0, 1, 5), "zero vector"),
    (lambda v: v.camera(0, 0, 0, 0, 0, 1, 0, 0, 2, 5), "parallel"),
    (lambda v: v.perspective(0, 1, 1, 10), "field of view"),
    (lambda v: v.perspective(math.pi, 1, 1, 10), "field of view"),
    (lambda v: v.perspective(1, 0, 1, 10), "aspect"),
    (lambda v: v.perspective(1, 1, 0, 10), "near"),
    (lambda v: v.perspective(1, 1, 5, 5), "far"),
    (lambda v: v.window(1, 1, 0, 1), "left < right"),
    (lambda v: v.set_viewport(0, 10, 5, 5), "bottom < top"),
    (lambda v: v.lookat(math.nan, 0, 0, 1, 1, 1, 0), "finite"),
])
def test_bad_arguments_are_script_errors(call, message):
    v = Viewing()
    before = v.copy()
    with pytest.raises(ScriptRuntimeError, match=message):
        call(v)
    assert v == before     # a refused call changes nothing


def test_perspective_fov_is_full_horizontal_angle():
    v = Viewing()
    v.lookat(0, -10, 0, 0, 0, 0, 0)
    v.perspective(math.pi / 2, 2.0, 1, 100)
    # at distance 10 a 90 degree full angle spans x in [-10, 10], z in [-5, 5]
    p = v.project([[10, 0, 0], [-10, 0, 0], [0, 0, 5], [0, 0, -5]])
    vl, vr, vb, vt = v.effective_viewport()
    assert (vl, vr) == pytest.approx((0, 640)) and (vb, vt) == pytest.approx((80, 400))
    assert p[:, 0] == pytest.approx([640, 0, 320, 320])
    assert p[:, 1] == pytest.approx([240, 240, 400, 80])


def test_default_viewport_keeps_window_aspect():
    v = Viewing()
    v.perspective(1.0, 1.0, 1, 10)
    assert v.effective_viewport() == pytest.approx((80, 560, 0, 480))
    v.perspective(1.0, 4.0, 1, 10)
    assert v.effective_viewport() == pytest.approx((0, 640, 160, 320))


def test_explicit_viewport_maps_window_corners():
    v = Viewing()
    v.set_viewport(100, 300, 50, 150)
    hw = math.tan(math.pi / 8) * 10
    hh = hw * 3 / 4
    # default view from (0,0,10): the window at the origin plane is +-hw x +-hh
    p = v.project([[-hw, -hh, 0], [hw, hh, 0], [0, 0, 0]])
    assert p == pytest.approx(np.array([[100, 50], [300, 150], [200, 100]]))


def test_window_on_near_plane_is_off_centre_pyramid():
    v = Viewing()
    v.perspective(1.0, 1.0, 2.0, 100)
    v.window(0, 2, -0.5, 0.5)         # on the near plane at distance 2
    assert v.window_tangents == pytest.approx((0, 1, -0.25, 0.25))
    # viewport keeps the 2:1 window aspect
    assert v.effective_viewport() == pytest.approx((0, 640, 80, 400))
    # from (0,0,10) looking down: a point at x = 10 * tangent lands on the border
    p = v.project([[0, 0, 0], [10, 2.5, 0], [5, 0, 0]])
    assert p == pytest.approx(np.array([[0, 240], [640, 400], [320, 240]]))


def test_near_and_far_map_to_clip_depth():
    v = Viewing()
    v.perspective(1.0, 1.0, 2.0, 20.0)
    c = v.to_clip([[0, 0, 8], [0, 0, -10]])     # distance 2 and 20 from the eye
    assert c[:, 2] / c[:, 3] == pytest.approx([-1, 1])
    assert c[:, 3] == pytest.approx([2, 20])


def test_points_behind_the_eye_project_to_nan():
    v = Viewing()
    p = v.project([[0, 0, 20], [0, 0, 10], [0, 0, 0]])
    assert np.isnan(p[:2]).all() and not np.isnan(p[2]).any()


def test_project_matches_a_per_point_reference():
    rng = np.random.default_rng(1)
    v = Viewing()
    v.lookat(7, -3, 4, 0.5, 0.2, 0, 0.4)
    v.perspective(0.9, 1.5, 0.5, 300)
    v.set_viewport(40, 600, 20, 400)
    pts = rng.uniform(-3, 3, (50, 3))
    got = v.project(pts)
    hw = math.tan(0.45)
    hh = hw / 1.5
    for p, g in zip(pts, got):
        d = p - v.eye
        x, y, z = np.dot(d, v.right), np.dot(d, v.up), np.dot(d, v.forward)
        u, w = x / z / hw, y / z / hh
        assert g == pytest.approx((40 + (u + 1) / 2 * 560, 20 + (w + 1) / 2 * 380))


def test_camera_frame_exports_plain_numbers():
    v = Viewing()
    v.lookat(50, 30, 10, 0, 0, 0, 0)
    v.perspective(0.785398, 1.33333333, 1, 1e5)
    f = v.camera_frame()
    assert f["eye"] == (50.0, 30.0, 10.0)
    assert f["fov"] == pytest.approx(0.785398) and f["aspect"] == pytest.approx(4 / 3)
    assert (f["near"], f["far"]) == (1.0, 1e5)
    assert np.dot(f["forward"], f["up"]) == pytest.approx(0, abs=1e-12)
    assert all(isinstance(x, float) for x in f["eye"] + f["forward"] + f["up"])


def test_blender_params_reproduce_the_projection():
    """Re-derive each display position from the Blender camera numbers the way
    Blender builds its view plane (sensor fit horizontal, shift in units of the
    frame width, pixel aspect), and compare with our projection."""
    rng = np.random.default_rng(7)
    for setup in range(4):
        v = Viewing()
        v.lookat(8, -5, 3, 0.3, 0.1, 0.2, 0.25 * setup)
        if setup >= 1:
            v.perspective(1.1, 1.2, 0.5, 500)
        if setup >= 2:
            v.window(-0.2, 0.5, -0.1, 0.4)
        if setup >= 3:
            v.set_viewport(100, 500, 60, 300)      # distorting viewport
        b = v.blender_camera_params()
        rot = np.array(b["rotation_matrix"])
        w, x, y, z = b["rotation_quaternion"]
        q = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                      [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                      [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])
        assert np.allclose(q, rot)
        assert min(b["pixel_aspect_x"], b["pixel_aspect_y"]) == pytest.approx(1.0)
        pts = rng.uniform(-2, 2, (20, 3))
        local = (pts - b["location"]) @ rot          # camera local coordinates
        tx, ty = local[:, 0] / -local[:, 2], local[:, 1] / -local[:, 2]
        width = 2 * math.tan(b["angle"] / 2)
        rx, ry = b["resolution_x"], b["resolution_y"]
        ycor = b["pixel_aspect_y"] / b["pixel_aspect_x"]
        height = width * ycor * ry / rx
        u = (tx - b["shift_x"] * width) / width + 0.5
        vv = (ty - b["shift_y"] * width) / height + 0.5
        assert np.column_stack([u * 640, vv * 480]) == pytest.approx(v.project(pts))
