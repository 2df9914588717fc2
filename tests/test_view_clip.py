"""Clipping line segments: homogeneous clip space (view volume) and the 2-D box."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from script_addon.view.clip import clip_box, clip_homogeneous
from script_addon.view.pipeline import Viewing
from script_addon.view.wireframe import segments_of


def h(*p):
    return np.array([p], dtype=float)


def test_fully_inside_is_unchanged():
    a, b = h(-0.5, -0.5, 0, 1), h(0.5, 0.2, 0.3, 1)
    keep, a2, b2 = clip_homogeneous(a, b)
    assert keep.tolist() == [True]
    assert np.allclose(a2, a) and np.allclose(b2, b)


@pytest.mark.parametrize("a, b", [
    ((2, 0, 0, 1), (3, 0.5, 0, 1)),      # right of x = w
    ((-2, 0, 0, 1), (-3, 0.5, 0, 1)),
    ((0, 2, 0, 1), (0.5, 1.5, 0, 1)),
    ((0, -2, 0, 1), (0.5, -1.5, 0, 1)),
    ((0, 0, 2, 1), (0, 0, 1.5, 1)),      # beyond far
    ((0, 0, -2, 1), (0, 0, -1.5, 1)),    # in front of near
    ((2.5, 0, 0, 1), (0, 2.5, 0, 1)),    # passes outside the x = y = w edge
])
def test_fully_outside_is_dropped(a, b):
    keep, a2, b2 = clip_homogeneous(h(*a), h(*b))
    assert keep.tolist() == [False] and len(a2) == 0 and len(b2) == 0


@pytest.mark.parametrize("axis", [0, 1, 2])
@pytest.mark.parametrize("sign", [1, -1])
def test_crossing_each_plane_is_cut_at_it(axis, sign):
    a = np.array([[0.0, 0.0, 0.0, 1.0]])
    b = a.copy()
    b[0, axis] = 3.0 * sign              # crosses the plane at parameter 1/3
    keep, a2, b2 = clip_homogeneous(a, b)
    assert keep.tolist() == [True]
    assert np.allclose(a2, a)
    want = a.copy()
    want[0, axis] = sign
    assert np.allclose(b2, want)
    # reversed direction gives the same piece, reversed
    keep, a3, b3 = clip_homogeneous(b, a)
    assert np.allclose(a3, want) and np.allclose(b3, a)


def test_crossing_two_planes_keeps_the_middle():
    keep, a2, b2 = clip_homogeneous(h(-3, 0.5, 0, 1), h(3, 0.5, 0, 1))
    assert np.allclose(a2, h(-1, 0.5, 0, 1)) and np.allclose(b2, h(1, 0.5, 0, 1))


def test_segment_from_behind_the_eye_is_cut_at_the_near_plane():
    """A world segment from behind the eye to in front of it: the visible part is
    the part beyond the near plane, on the correct side (no wrap through infinity)."""
    v = Viewing()                                  # eye (0,0,10) looking down -z
    v.perspective(1.0, 1.0, 1.0, 100.0)
    verts = np.array([[0.3, 0.0, 15.0], [0.1, 0.0, 0.0]])   # behind -> in front
    seg = segments_of(v, verts, np.array([[0, 1]]))
    assert len(seg) == 1
    # the cut point is on the near plane (distance 1, world z = 9)
    t = (15.0 - 9.0) / 15.0
    near_pt = verts[0] + t * (verts[1] - verts[0])
    assert seg[0, :2] == pytest.approx(v.project([near_pt])[0])
    assert seg[0, 2:] == pytest.approx(v.project([verts[1]])[0])
    # both ends are to the right of the centre, as the world segment is at x > 0
    assert seg[0, 0] > 320 and seg[0, 2] > 320


def test_segment_entirely_behind_the_eye_is_dropped():
    v = Viewing()
    seg = segments_of(v, np.array([[0.0, 0, 11], [5.0, 3, 20]]), np.array([[0, 1]]))
    assert len(seg) == 0


def test_vectorised_over_many_segments_with_mixed_outcomes():
    a = np.array([[0, 0, 0, 1], [2, 0, 0, 1], [0, 0, 0, 1], [-3, 0.5, 0, 1.0]])
    b = np.array([[0.5, 0.5, 0, 1], [3, 0, 0, 1], [3, 0, 0, 1], [3, 0.5, 0, 1.0]])
    keep, a2, b2 = clip_homogeneous(a, b)
    assert keep.tolist() == [True, False, True, True]
    assert np.allclose(b2[1], [1, 0, 0, 1]) and np.allclose(a2[2], [-1, 0.5, 0, 1])


def test_box_clip_2d():
    a = np.array([[-10.0, 240], [100, 100], [700, 0], [320, 240]])
    b = np.array([[650.0, 240], [200, 200], [800, 100], [320, 600]])
    keep, a2, b2 = clip_box(a, b, (0, 0), (640, 480))
    assert keep.tolist() == [True, True, False, True]
    assert np.allclose(a2[0], [0, 240]) and np.allclose(b2[0], [640, 240])
    assert np.allclose(b2[2], [320, 480])


coord = st.floats(-4, 4, allow_nan=False)


@settings(max_examples=150, deadline=None)
@given(st.lists(st.tuples(*[coord] * 3, st.floats(0.05, 3), *[coord] * 3,
                          st.floats(0.05, 3)), min_size=1, max_size=8))
def test_clip_keeps_exactly_the_inside_points(rows):
    """Every sample point of a segment that is inside the volume lies in the kept
    piece, and the kept piece lies inside the volume and on the segment."""
    r = np.array(rows)
    a, b = r[:, :4], r[:, 4:]
    keep, a2, b2 = clip_homogeneous(a, b)
    ts = np.linspace(0, 1, 41)
    j = 0
    for i in range(len(a)):
        if np.linalg.norm(b[i] - a[i]) < 1e-6:
            j += int(keep[i])
            continue
        pts = a[i] + ts[:, None] * (b[i] - a[i])
        w = pts[:, 3:4]
        inside = np.all(np.abs(pts[:, :3]) <= w - 1e-9, axis=1)
        if not keep[i]:
            assert not inside.any()
            continue
        p, q = a2[j], b2[j]
        j += 1
        for e in (p, q):
            assert np.all(np.abs(e[:3]) <= e[3] + 1e-9)
        # p and q lie on the segment: a + t (b - a) for t in [0, 1]
        d = b[i] - a[i]
        for e in (p, q):
            t = np.dot(e - a[i], d) / max(np.dot(d, d), 1e-300)
            assert -1e-9 <= t <= 1 + 1e-9 and np.allclose(a[i] + t * d, e, atol=1e-7)
        tp = np.dot(p - a[i], d) / max(np.dot(d, d), 1e-300)
        tq = np.dot(q - a[i], d) / max(np.dot(d, d), 1e-300)
        assert np.all((ts[inside] >= tp - 1e-9) & (ts[inside] <= tq + 1e-9))
