"""SPEC §17: objcollision / colnormal / colpoint / sscollision. The exact
swept-sphere test against faces, edges and corners is checked against brute
force sampling of the sweep and against pscollision for single planes.
Pure: no bpy."""

import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from script_addon.builtins import BUILTINS
from script_addon.builtins.collision import HUGE
from script_addon.errors import ScriptError
from script_addon.runtime import interp
from script_addon.scene import World
from script_addon.scene.collision import sphere_plane_contact
from script_addon.scene.meshcollision import (build_mesh, object_mesh,
                                              sphere_mesh_contact, sphere_sphere_contact)

SAMPLES = Path(__file__).parent.parent / "samples" / "data"


def _closest_on_triangle(p, a, b, c):
    """Closest point of triangle abc to p (Ericson, Real-Time Collision Detection)."""
    ab, ac, ap = b - a, c - a, p - a
    d1, d2 = ab @ ap, ac @ ap
    if d1 <= 0 and d2 <= 0:
        return a
    bp = p - b
    d3, d4 = ab @ bp, ac @ bp
    if d3 >= 0 and d4 <= d3:
        return b
    vc = d1 * d4 - d3 * d2
    if vc <= 0 and d1 >= 0 and d3 <= 0:
        return a + d1 / (d1 - d3) * ab
    cp = p - c
    d5, d6 = ab @ cp, ac @ cp
    if d6 >= 0 and d5 <= d6:
        return c
    vb = d5 * d2 - d1 * d6
    if vb <= 0 and d2 >= 0 and d6 <= 0:
        return a + d2 / (d2 - d6) * ac
    va = d3 * d6 - d5 * d4
    if va <= 0 and (d4 - d3) >= 0 and (d5 - d6) >= 0:
        return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b)
    denom = 1.0 / (va + vb + vc)
    return a + ab * (vb * denom) + ac * (vc * denom)


def distance(mesh, p):
    return min(np.linalg.norm(p - _closest_on_triangle(p, *t)) for t in mesh.tris)


def brute_first_contact(mesh, p0, p1, r, n=4000):
    p0, p1 = np.asarray(p0, float), np.asarray(p1, float)
    for i in range(n + 1):
        f = i / n
        if distance(mesh, p0 + f * (p1 - p0)) <= r:
            return f
    return None


def cube_world():
    w = World()
    w.ldobj(str(SAMPLES / "cube"))        # unit cube at the origin
    w.setobj("cube", "rxyz", 0.3, -0.5, 0.8)
    w.setobj("cube", "pxyz", 1.0, 2.0, -0.5)
    w.setobj("cube", "sxyz", 2.0, 1.0, 3.0)
    return w


SWEEPS = [
    ((-4, 2, -0.5), (5, 2, -0.5), 0.3),      # through the middle: a face
    ((-3, 4.2, 2.5), (4, -0.5, 1.0), 0.4),
    ((1, 2, 6), (1.3, 2.2, -6), 0.2),
    ((3, 5, 3), (-1, -2, -4), 0.5),
    ((4, 4, 4), (0.5, 0.3, 0.9), 0.25),      # towards a corner region
    ((-2, -2, 3), (3, 3, -3), 0.1),
    ((5, 5, 5), (6, 6, 5), 0.5),              # misses
]


@pytest.mark.parametrize("p0,p1,r", SWEEPS)
def test_objcollision_agrees_with_brute_force_sampling(p0, p1, r):
    mesh = object_mesh(cube_world(), "cube")
    hit = sphere_mesh_contact(mesh, p0, p1, r)
    want = brute_first_contact(mesh, p0, p1, r)
    if want is None:
        assert hit is None
        return
    assert hit is not None
    assert want - 1 / 4000 - 1e-12 <= hit.fraction <= want + 1e-12
    c = np.asarray(p0, float) + hit.fraction * (np.subtract(p1, p0))
    assert distance(mesh, c) == pytest.approx(r, abs=1e-9)
    n, q = np.asarray(hit.normal), np.asarray(hit.point)
    assert np.linalg.norm(n) == pytest.approx(1.0)
    assert np.allclose(c - r * n, q, atol=1e-9)          # point = centre - r n
    assert distance(mesh, q) == pytest.approx(0.0, abs=1e-9)


def test_edges_and_corners_are_hit_exactly():
    tri = np.array([[0.0, 0, 0], [1.0, 0, 0], [0.0, 1, 0]])
    mesh = build_mesh([(type("S", (), {"vertices": tri, "polygons": [(0, 1, 2)],
                                       "edges": np.array([[0, 1], [1, 2], [2, 0]])})(),
                        np.eye(4))])
    # passing beside the edge x in [0, 1], y = 0, at height 0: touches the edge
    hit = sphere_mesh_contact(mesh, (0.5, -2, 0), (0.5, 2, 0), 0.5)
    assert hit.fraction == pytest.approx(1.5 / 4)
    assert np.allclose(hit.normal, (0, -1, 0)) and np.allclose(hit.point, (0.5, 0, 0))
    # head on at the corner (1, 0, 0), in the triangle's plane
    hit = sphere_mesh_contact(mesh, (5, 0, 0), (1, 0, 0), 1.0)
    assert hit.fraction == pytest.approx(3 / 4) and np.allclose(hit.point, (1, 0, 0))
    assert np.allclose(hit.normal, (1, 0, 0))
    # past the corner, off the plane: the corner is the nearest feature
    hit = sphere_mesh_contact(mesh, (2, -1, 3), (2, -1, -3), 1.5)
    assert hit is None or np.linalg.norm(np.subtract(hit.point, (1, 0, 0))) < 1e-12
    hit = sphere_mesh_contact(mesh, (1.6, -0.8, 3), (1.6, -0.8, -3), 1.5)
    want = 3 - math.sqrt(1.5 ** 2 - 1.0)          # |(0.6, -0.8)| = 1 from the corner
    assert hit.fraction == pytest.approx(want / 6) and np.allclose(hit.point, (1, 0, 0))
    # a face from above, with the contact on the face
    hit = sphere_mesh_contact(mesh, (0.2, 0.2, 3), (0.2, 0.2, -3), 1.0)
    assert hit.fraction == pytest.approx(2 / 6)
    assert np.allclose(hit.normal, (0, 0, 1)) and np.allclose(hit.point, (0.2, 0.2, 0))


@pytest.mark.parametrize("p0,p1,r", [
    ((0, 0, 5), (0, 0, -5), 1.0), ((1, 2, 3), (2, 3, 0.5), 0.75),
    ((0, 0, 0.5), (0, 0, 3), 1.0),       # penetrating and separating
    ((0, 0, 0.5), (1, 0, 0.2), 1.0),     # penetrating and approaching: 0
    ((3, -2, -4), (2, 1, -0.5), 0.0),     # radius 0 from below
    ((0, 0, 5), (3, 0, 5), 1.0),          # parallel
])
def test_a_single_large_polygon_agrees_with_pscollision(p0, p1, r):
    verts = np.array([[-100.0, -100, 0], [100, -100, 0], [100, 100, 0], [-100, 100, 0]])
    shape = type("S", (), {"vertices": verts, "polygons": [(0, 1, 2, 3)],
                           "edges": np.array([[0, 1], [1, 2], [2, 3], [3, 0]])})()
    m = np.eye(4)
    m[:3, :3] = [[1, 0, 0], [0, 0.6, -0.8], [0, 0.8, 0.6]]     # a tilted plane
    m[:3, 3] = (0.5, 0, 1.0)
    mesh = build_mesh([(shape, m)])
    n = m[:3, :3] @ np.array([0, 0, 1.0])
    plane = (*n, -float(n @ m[:3, 3]))
    want = sphere_plane_contact(plane, p0, p1, r)
    hit = sphere_mesh_contact(mesh, p0, p1, r)
    if want is None:
        assert hit is None
    else:
        assert hit.fraction == pytest.approx(want, abs=1e-12)


def test_sscollision_matches_the_closed_form():
    # two spheres approaching head on: gap 8 - 3 = 5 closed at speed 10
    assert sphere_sphere_contact((0, 0, 0), (6, 0, 0), 1, (8, 0, 0), (4, 0, 0), 2) \
        == pytest.approx(0.5)
    assert sphere_sphere_contact((0, 0, 0), (1, 0, 0), 1, (0, 5, 0), (1, 5, 0), 1) is None
    assert sphere_sphere_contact((0, 0, 0), (-1, 0, 0), 1, (1, 0, 0), (2, 0, 0), 1) is None
    assert sphere_sphere_contact((0, 0, 0), (1, 0, 0), 1, (1, 0, 0), (1, 0, 0), 1) == 0.0
    rng = np.random.default_rng(3)
    for _ in range(50):
        p0, p1, q0, q1 = rng.uniform(-5, 5, (4, 3))
        r1, r2 = rng.uniform(0.1, 1.5, 2)
        f = sphere_sphere_contact(p0, p1, r1, q0, q1, r2)
        ts = np.linspace(0, 1, 2001)
        gaps = np.linalg.norm((p0 + ts[:, None] * (p1 - p0)) - (q0 + ts[:, None] * (q1 - q0)),
                              axis=1) - (r1 + r2)
        touching = np.nonzero(gaps <= 0)[0]
        if f is None:
            assert len(touching) == 0 or gaps[0] <= 0
        else:
            assert len(touching) and abs(ts[touching[0]] - f) <= 1 / 2000 + 1e-9 or f == 0.0


def run(text):
    out = []
    rt = interp.Runtime(out=out.append, options={})
    rt.current_dir = str(SAMPLES)
    rt.run_source(text, str(SAMPLES / "t.s"))
    return rt, "".join(out)


def test_objcollision_from_script_with_six_reals_and_the_room_walls():
    rt, out = run('ldobj("room");\n'
                  'print("%g %g\\n", objcollision("room", 0,0,0, 30,0,0, 1), '
                  'objcollision("room", 0,0,0, 1,0,0, 1) == HUGE);\n'
                  'setobj("room_wall_xp", "visible", 0);\n'  # hidden walls still stop
                  'print("%g\\n", objcollision("room", 0,0,0, 0,30,0, 1));\n')
    assert out == f"{19 / 30:g} 1\n{19 / 30:g}\n"
    # the contact of the last hit: the wall y = 20, normal towards the ball
    b = BUILTINS.get("colnormal")
    assert b.returns == "v"
    assert b.fn(rt) == (0.0, -1.0, 0.0)
    assert BUILTINS.get("colpoint").fn(rt) == pytest.approx((0.0, 20.0, 0.0))
    # the vector forms, called as the runtime calls them
    f = BUILTINS.get("objcollision").fn(rt, "room", (0.0, 0.0, 0.0), (0.0, 0.0, -30.0),
                                        1.0)
    assert f == pytest.approx(9 / 30) and BUILTINS.get("colnormal").fn(rt) == (0, 0, 1)
    # the contact is part of the world's snapshots
    snap = rt.world.snapshot()
    BUILTINS.get("objcollision").fn(rt, "room", (0.0, 0.0, 0.0), (30.0, 0, 0), 1.0)
    rt.world.restore(snap)
    assert BUILTINS.get("colnormal").fn(rt) == (0, 0, 1)
    assert BUILTINS.get("sscollision").fn((0.0, 0, 0), (6.0, 0, 0), 1.0,
                                          (8.0, 0, 0), (4.0, 0, 0), 2.0) == 0.5


def test_sscollision_from_script_and_errors():
    _, out = run('print("%g %g\\n", sscollision(0,0,0, 6,0,0, 1, 8,0,0, 4,0,0, 2), '
                 'sscollision(0,0,0, 1,0,0, 1, 0,5,0, 1,5,0, 1) == HUGE);\n')
    assert out == "0.5 1\n"
    with pytest.raises(ScriptError) as ei:
        run('ldobj("room");\nprint("%g", objcollision("room", 0,0,0, 1,0));\n')
    assert "takes 3 arguments (points as vectors) or 7" in ei.value.message
    assert ei.value.line == 2
    with pytest.raises(ScriptError) as ei:
        run('ldobj("room");\nprint("%g", objcollision("room", 0,0,0, 1,0,0, -1));\n')
    assert "radius -1" in ei.value.message and ei.value.line == 2
    with pytest.raises(ScriptError) as ei:
        run('print("%v", colnormal());\n')
    assert "no objcollision has hit" in ei.value.message and ei.value.line == 1
    # with the vector type (SPEC §14) a program holds the contact as vectors
    _, out = run('vector n, p;\nldobj("room");\n'
                 'f = objcollision("room", vec(0, 0, 0), vec(0, 0, -30), 1);\n'
                 'n = colnormal(); p = colpoint();\n'
                 'print("%g %v %v %g\\n", f * 30, n, p, dot(n, vec(0, 0, 1)));\n')
    assert out == "9 (0, 0, 1) (0, 0, -10) 1\n"
    rt = interp.Runtime(out=lambda s: None, options={})
    with pytest.raises(ScriptError, match="no objcollision has hit"):
        BUILTINS.get("colpoint").fn(rt)


@settings(max_examples=150, deadline=None)
@given(st.lists(st.floats(-6, 6), min_size=6, max_size=6), st.floats(0, 1.5))
def test_the_broad_phase_changes_no_contact(coords, r):
    """objcollision builds the mesh near the sweep's box only: the same contact
    as the whole mesh (with and without the in-test broad phase)."""
    from script_addon.scene.meshcollision import build_mesh, object_primitives, sweep_box
    w = cube_world()
    p0, p1 = tuple(coords[:3]), tuple(coords[3:])
    parts = [(n.shape, m) for n, m in object_primitives(w, "cube")]
    whole = sphere_mesh_contact(build_mesh(parts), p0, p1, r)
    near = sphere_mesh_contact(build_mesh(parts, sweep_box(p0, p1, r)), p0, p1, r, near=True)
    assert (whole is None) == (near is None)
    if whole is not None:
        assert near == whole
