"""Benchmark of objcollision: run ``python benchmarks/collision.py`` from the
repo root.

A swept sphere against a 1,000-polygon object (a sphere shape of 25 x 40
quads, turned and placed in the world): the vectorised numpy test of
``script_addon/scene/meshcollision.py`` against the same exact test written
as a per-polygon Python loop (faces, edges and corners of each polygon in
turn), both measured here in the same run. Target: at least 20x. The two
must also give the same fraction.
"""

import math
import os
import sys

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)

from timing import best  # noqa: E402  (benchmarks/timing.py)
from script_addon.formats.shp import parse_shp  # noqa: E402
from script_addon.scene import local_matrix  # noqa: E402
from script_addon.scene.meshcollision import build_mesh, sphere_mesh_contact, sweep_box  # noqa: E402,E501

RINGS, SEGMENTS = 25, 40          # 1,000 quads


def sphere_shp():
    verts, polys = [], []
    for i in range(RINGS + 1):
        th = math.pi * i / RINGS
        for j in range(SEGMENTS):
            ph = 2 * math.pi * j / SEGMENTS
            verts.append((math.sin(th) * math.cos(ph), math.sin(th) * math.sin(ph),
                          math.cos(th)))
    for i in range(RINGS):
        for j in range(SEGMENTS):
            a, b = i * SEGMENTS + j, i * SEGMENTS + (j + 1) % SEGMENTS
            polys.append((a, b, b + SEGMENTS, a + SEGMENTS))
    # the poles' rings collapse to points: keep every polygon (degenerate
    # triangles are dropped by both sides alike)
    text = ["shp", f"{len(verts)} {len(polys)}"]
    text += [f"{x!r} {y!r} {z!r}" for x, y, z in verts]
    text += ["4 " + " ".join(map(str, p)) for p in polys]
    return parse_shp("\n".join(text) + "\n")


def _root(a, b, c):
    if c <= 0:
        return 0.0 if b < 0 else math.inf
    disc = b * b - 4 * a * c
    if a <= 1e-12 or disc < 0 or b >= 0:
        return math.inf
    t = (-b - math.sqrt(disc)) / (2 * a)
    return t if 0 <= t <= 1 else math.inf


def loop_contact(verts, polygons, p0, p1, r):
    """The same exact test, one polygon at a time in plain Python."""
    dot = lambda u, v: u[0] * v[0] + u[1] * v[1] + u[2] * v[2]  # noqa: E731
    sub = lambda u, v: (u[0] - v[0], u[1] - v[1], u[2] - v[2])  # noqa: E731
    cross = lambda u, v: (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],  # noqa: E731
                          u[0] * v[1] - u[1] * v[0])
    d = sub(p1, p0)
    best_t = math.inf
    for poly in polygons:
        pts = [verts[i] for i in poly]
        for k in range(1, len(pts) - 1):               # faces (a fan)
            a, b, c = pts[0], pts[k], pts[k + 1]
            n = cross(sub(b, a), sub(c, a))
            ln = math.sqrt(dot(n, n))
            if ln <= 1e-12:
                continue
            n = (n[0] / ln, n[1] / ln, n[2] / ln)
            s0, sd = dot(sub(p0, a), n), dot(d, n)
            side = 1.0 if s0 > 0 else -1.0 if s0 < 0 else (-1.0 if sd > 0 else 1.0)
            g0, app = side * s0 - r, side * sd
            if g0 <= 0:
                t = math.inf if (s0 != 0 and app > 0) else 0.0
            elif app < 0 and g0 / -app <= 1:
                t = g0 / -app
            else:
                continue
            cpt = (p0[0] + t * d[0], p0[1] + t * d[1], p0[2] + t * d[2])
            s = dot(sub(cpt, a), n)
            q = (cpt[0] - s * n[0], cpt[1] - s * n[1], cpt[2] - s * n[2])
            if all(dot(cross(sub(e1, e0), sub(q, e0)), n) >= -1e-12
                   for e0, e1 in ((a, b), (b, c), (c, a))):
                best_t = min(best_t, t)
        for e0, e1 in zip(pts, pts[1:] + pts[:1]):      # edges
            e, m = sub(e1, e0), sub(p0, e0)
            ee = dot(e, e)
            if ee <= 0:
                continue
            mp = sub(m, tuple(x * dot(m, e) / ee for x in e))
            dp = sub(d, tuple(x * dot(d, e) / ee for x in e))
            t = _root(dot(dp, dp), 2 * dot(mp, dp), dot(mp, mp) - r * r)
            if t < best_t:
                cpt = (p0[0] + t * d[0], p0[1] + t * d[1], p0[2] + t * d[2])
                if 0 <= dot(sub(cpt, e0), e) / ee <= 1:
                    best_t = t
        for v in pts:                                   # corners
            m = sub(p0, v)
            best_t = min(best_t, _root(dot(d, d), 2 * dot(m, d), dot(m, m) - r * r))
    return None if best_t == math.inf else best_t


def main():
    shape = sphere_shp()
    m = local_matrix((1.0, 2.0, -1.0), (0.3, 0.2, 0.1), (4.0, 3.0, 2.0))
    p0, p1, r = (-10.0, 1.5, -0.5), (10.0, 2.5, -1.5), 0.4
    repeat = 5
    # as objcollision does it: the mesh near the sweep's box, then the exact test
    mesh_time = best(lambda: sphere_mesh_contact(build_mesh([(shape, m)], sweep_box(p0, p1, r)),
                                                 p0, p1, r, near=True), repeat)
    verts = [tuple(float(x) for x in v) for v in (np.asarray(shape.vertices) @ m[:3, :3].T + m[:3, 3])]
    loop_time = best(lambda: loop_contact(verts, shape.polygons, p0, p1, r), repeat)
    f_np = sphere_mesh_contact(build_mesh([(shape, m)]), p0, p1, r).fraction
    f_loop = loop_contact(verts, shape.polygons, p0, p1, r)
    print(f"objcollision, {len(shape.polygons)} polygons: numpy {mesh_time * 1e3:.2f} ms "
          f"(mesh built from the world transform included), per-polygon Python loop "
          f"{loop_time * 1e3:.2f} ms: {loop_time / mesh_time:.1f}x (target >= 20x); "
          f"fractions {f_np:.12f} / {f_loop:.12f}")  # noqa: E501
    return 0 if abs(f_np - f_loop) < 1e-9 else 1


if __name__ == "__main__":
    sys.exit(main())
