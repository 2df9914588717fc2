"""Wireframes: shared edges once, backface culling, clipping, viewport mapping."""

import numpy as np
import pytest

from script_addon.errors import ScriptRuntimeError
from script_addon.view.pipeline import Viewing
from script_addon.view.wireframe import facing, unique_edges, wireframe_segments
from test_view_support import CUBE_POLYS, CUBE_VERTS, cube


def edge_set(segs, ndigits=6):
    out = set()
    for s in np.round(segs, ndigits):
        a, b = tuple(s[:2]), tuple(s[2:])
        out.add((min(a, b), max(a, b)))
    return out


def test_unique_edges_of_a_cube():
    e = unique_edges(CUBE_POLYS)
    assert len(e) == 12
    keys = {tuple(sorted(x)) for x in e.tolist()}
    assert len(keys) == 12
    # every cube edge joins vertices that differ in exactly one coordinate
    for a, b in keys:
        assert np.count_nonzero(CUBE_VERTS[a] != CUBE_VERTS[b]) == 1


def test_unique_edges_keep_first_use_order_and_direction():
    e = unique_edges([(0, 1, 2), (2, 1, 3)])
    assert e.tolist() == [[0, 1], [1, 2], [2, 0], [1, 3], [3, 2]]


def test_two_vertex_polygons_and_degenerate_edges():
    e = unique_edges([(4, 5), (6,), (7, 7, 8)])
    assert sorted(tuple(sorted(x)) for x in e.tolist()) == [(4, 5), (7, 8)]


@pytest.mark.parametrize("eye, front", [
    ((0, 0, 10), {1}),                 # above: only the top face (z = 1)
    ((0, 0, -10), {0}),
    ((10, 0, 0), {5}),                 # x = 1 face
    ((-10, 0, 0), {4}),
    ((0, 10, 0), {3}),
    ((0, -10, 0), {2}),
    ((6, 4, 3), {1, 3, 5}),            # corner view: three faces
])
def test_facing_cube_faces(eye, front):
    mask = facing(CUBE_VERTS, CUBE_POLYS, eye)
    assert set(np.flatnonzero(mask).tolist()) == front


def test_facing_flips_with_winding():
    tri = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0]])
    assert facing(tri, [(0, 1, 2)], (0.2, 0.2, 5)).tolist() == [True]
    assert facing(tri, [(0, 2, 1)], (0.2, 0.2, 5)).tolist() == [False]
    assert facing(tri, [(0, 1, 2)], (0.2, 0.2, -5)).tolist() == [False]
    # lines and points are never culled
    assert facing(tri, [(0, 1), (2,)], (0, 0, -5)).tolist() == [True, True]


def test_projected_winding_of_front_faces_is_counter_clockwise():
    v = Viewing()
    v.lookat(6, 4, 3, 0, 0, 0, 0.4)
    p = v.project(CUBE_VERTS)
    mask = facing(CUBE_VERTS, CUBE_POLYS, v.eye)
    for poly, m in zip(CUBE_POLYS, mask):
        q = p[list(poly)]
        area = 0.5 * np.sum(q[:, 0] * np.roll(q[:, 1], -1) - np.roll(q[:, 0], -1) * q[:, 1])
        assert (area > 0) == bool(m)


def test_cube_wireframe_with_and_without_backface():
    v = Viewing()
    v.lookat(6, 4, 3, 0, 0, 0, 0)
    all_edges = wireframe_segments(v, [cube()])
    assert len(all_edges) == 12
    v.set_backface(True)
    front = wireframe_segments(v, [cube()])
    assert len(front) == 9
    assert edge_set(front) < edge_set(all_edges)
    # the three edges at the far corner (-1,-1,-1) are the hidden ones
    far = v.project([[-1, -1, -1]])[0]
    hidden = edge_set(all_edges) - edge_set(front)
    assert len(hidden) == 3
    assert all(np.allclose(a, far) or np.allclose(b, far) for a, b in hidden)


def test_segments_are_mapped_through_the_viewport():
    v = Viewing()
    full = wireframe_segments(v, [cube()])
    v.set_viewport(100, 260, 50, 170)
    small = wireframe_segments(v, [cube()])
    sx, sy = 160 / 640, 120 / 480
    want = np.column_stack([100 + full[:, 0] * sx, 50 + full[:, 1] * sy,
                            100 + full[:, 2] * sx, 50 + full[:, 3] * sy])
    assert small == pytest.approx(want)
    assert small[:, [0, 2]].min() >= 100 and small[:, [0, 2]].max() <= 260


def test_partly_visible_object_is_cut_at_the_window():
    v = Viewing()
    v.lookat(0, 0, 10, 0, 0, 0, 0)
    big = cube(size=3.0)               # its top face (near the eye) overflows
    segs = wireframe_segments(v, [big])
    # the 4 bottom edges whole, the 4 vertical edges cut, the top edges dropped
    assert len(segs) == 8
    on_border = (np.isclose(segs[:, [0, 2]], 0) | np.isclose(segs[:, [0, 2]], 640)
                 | np.isclose(segs[:, [1, 3]], 0) | np.isclose(segs[:, [1, 3]], 480))
    assert on_border.sum() == 4        # the cut ends, on the window border
    assert segs[:, [0, 2]].min() >= -1e-9 and segs[:, [0, 2]].max() <= 640 + 1e-9
    assert segs[:, [1, 3]].min() >= -1e-9 and segs[:, [1, 3]].max() <= 480 + 1e-9


def test_object_behind_the_camera_draws_nothing():
    v = Viewing()
    assert len(wireframe_segments(v, [cube((0, 0, 30))])) == 0


def test_several_primitives_are_drawn_together():
    v = Viewing()
    v.lookat(6, 4, 3, 0, 0, 0, 0)
    segs = wireframe_segments(v, [cube(), cube((0, 1.5, 1.0), 0.3), (np.zeros((0, 3)), [],
                                                                 (1, 1, 1))])
    assert len(segs) == 24


def test_bad_vertex_index_is_a_script_error():
    with pytest.raises(ScriptRuntimeError, match="vertex index"):
        wireframe_segments(Viewing(), [(CUBE_VERTS, [(0, 1, 9)], (1, 1, 1))])
