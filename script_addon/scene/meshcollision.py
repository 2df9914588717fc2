"""Swept-sphere collision against objects and between spheres (SPEC §17),
behind the ``objcollision``, ``colnormal``, ``colpoint`` and ``sscollision``
built-ins.

A sphere of radius ``r`` moves in a straight line from centre ``p0``
(fraction 0) to ``p1`` (fraction 1). Against an object it is tested exactly,
with numpy over all polygons at once, against the three kinds of feature of
every polygon of every primitive (visible or not) at its current world
transform:

- *faces*: the polygon's plane, where the touching point lies inside the
  polygon (polygons are split into a fan of triangles from their first
  vertex, exact for the convex polygons of ``.shp`` files);
- *edges*: the polygon's sides (a moving point against a cylinder of radius
  ``r`` around the segment);
- *corners*: the polygon's vertices (against a sphere of radius ``r``).

Only the features whose bounding boxes meet the box of the sweep are tested
(an exact broad phase: nothing else can be touched).

Polygons are two-sided. The contact is the smallest fraction over all
features; at the same fraction a face wins over an edge and an edge over a
corner. Its ``normal`` is the unit vector from the surface towards the
sphere's centre, its ``point`` the point of the surface touched. A sphere
that already touches or penetrates a feature at the start collides at 0,
unless it moves away from it (a separating contact, e.g. right after a
bounce), as ``pscollision`` does for planes; with a single face far from its
edges the two agree. Radius 0 tests the centre's path against the faces.

Pure (numpy); imports no bpy and knows nothing of the runtime.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from .transforms import transform_points

_EPS = 1e-12
_INF = math.inf


class Mesh(NamedTuple):
    """The world-space features of an object: ``tris`` (T, 3, 3), the face
    ``normals`` (T, 3) (unit), ``edges`` (E, 2, 3) and ``verts`` (V, 3)."""

    tris: np.ndarray
    normals: np.ndarray
    edges: np.ndarray
    verts: np.ndarray


class Contact(NamedTuple):
    fraction: float
    normal: tuple
    point: tuple


_TOPOLOGY: dict = {}   # id(shape) -> (shape, fan triangles (T, 3), edges (E, 2))


def _topology(shape):
    hit = _TOPOLOGY.get(id(shape))
    if hit is not None and hit[0] is shape:
        return hit[1], hit[2]
    tris = [(poly[0], poly[k], poly[k + 1]) for poly in shape.polygons
            for k in range(1, len(poly) - 1)]
    tri = np.asarray(tris, dtype=np.intp).reshape(-1, 3)
    edges = np.asarray(shape.edges, dtype=np.intp).reshape(-1, 2)
    if len(_TOPOLOGY) > 256:
        _TOPOLOGY.clear()
    _TOPOLOGY[id(shape)] = (shape, tri, edges)
    return tri, edges


def object_primitives(world, name):
    """(node, world matrix) of every primitive under ``name``, hidden or not."""
    top = world.lookup(name)
    base = world.world_matrix(top.parent) if top.parent is not None else np.eye(4)
    stack = [(top, base)]
    while stack:
        node, parent_m = stack.pop()
        m = parent_m @ node.local_matrix()
        if node.kind == "prim":
            if node.shape is not None:
                yield node, m
        else:
            stack.extend((c, m) for c in reversed(node.children))


def sweep_box(p0, p1, r):
    """``(lo, hi)``: the box of a sphere of radius ``r`` moving from ``p0`` to ``p1``."""
    p0, p1 = np.asarray(p0, dtype=float), np.asarray(p1, dtype=float)
    return np.minimum(p0, p1) - r, np.maximum(p0, p1) + r


_LOW_BITS = np.array([1, 2, 4], dtype=np.uint8)
_HIGH_BITS = np.array([8, 16, 32], dtype=np.uint8)


def _outcodes(v, lo, hi):
    """Per vertex, one bit per side of the box it lies beyond (0: inside)."""
    return ((v < lo) * _LOW_BITS).sum(axis=1, dtype=np.uint8) | \
        ((v > hi) * _HIGH_BITS).sum(axis=1, dtype=np.uint8)


def build_mesh(parts, box=None) -> Mesh:
    """A :class:`Mesh` from ``(shape, world_matrix)`` pairs. With ``box``
    (:func:`sweep_box`), only the features whose bounding boxes meet it (all
    of its vertices beyond no one side of it: their outcodes share no bit)."""
    tris, edges, verts = [], [], []
    for shape, m in parts:
        tri, edge = _topology(shape)
        v = transform_points(m, np.asarray(shape.vertices, dtype=float))
        if box is not None:
            c = _outcodes(v, *box)
            tri = tri[(c[tri[:, 0]] & c[tri[:, 1]] & c[tri[:, 2]]) == 0]
            edge = edge[(c[edge[:, 0]] & c[edge[:, 1]]) == 0]
            v_near = v[c == 0]
        tris.append(v[tri])
        edges.append(v[edge])
        verts.append(v if box is None else v_near)
    if not verts:
        empty = np.zeros((0, 3))
        return Mesh(np.zeros((0, 3, 3)), empty, np.zeros((0, 2, 3)), empty)
    tris = np.concatenate(tris)
    e1, e2 = tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0]
    n = np.empty_like(e1)                  # the cross product, column by column
    n[:, 0] = e1[:, 1] * e2[:, 2] - e1[:, 2] * e2[:, 1]
    n[:, 1] = e1[:, 2] * e2[:, 0] - e1[:, 0] * e2[:, 2]
    n[:, 2] = e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0]
    length = np.sqrt(np.einsum("ij,ij->i", n, n))
    a = np.abs(tris)
    scale = np.maximum(np.maximum(a[:, 0], a[:, 1]), a[:, 2])
    scale = np.maximum(np.maximum(scale[:, 0], scale[:, 1]), scale[:, 2])
    keep = length > _EPS * (1.0 + scale ** 2)
    tris, n = tris[keep], n[keep] / length[keep, None]
    return Mesh(tris, n, np.concatenate(edges), np.concatenate(verts))


def object_mesh(world, name, box=None) -> Mesh:
    """The world-space :class:`Mesh` of every primitive of object ``name``
    (near ``box`` only, when given: see :func:`build_mesh`)."""
    return build_mesh(((node.shape, m) for node, m in object_primitives(world, name)), box)


def _first_root(a, b, c):
    """Per row, the first t in [0, 1] where ``a t^2 + b t + c`` reaches 0
    from above (c > 0: outside at the start); at 0 when it starts inside and
    approaches (c <= 0, b < 0); inf otherwise. ``a`` >= 0."""
    t = np.full(a.shape, _INF)
    inside = c <= 0.0
    t[inside & (b < 0.0)] = 0.0
    disc = b * b - 4.0 * a * c
    ok = (~inside) & (a > _EPS) & (disc >= 0.0) & (b < 0.0)
    if ok.any():
        root = (-b[ok] - np.sqrt(disc[ok])) / (2.0 * a[ok])
        root = np.where((root >= 0.0) & (root <= 1.0), root, _INF)
        t[ok] = root
    return t


def _faces(mesh, p0, d, r):
    """First contact fraction with each face, and the side (+1/-1)."""
    n, a = mesh.normals, mesh.tris[:, 0]
    s0 = np.einsum("ij,ij->i", p0 - a, n)
    sd = n @ d
    side = np.where(s0 > 0.0, 1.0, np.where(s0 < 0.0, -1.0, np.where(sd > 0.0, -1.0, 1.0)))
    g0 = side * s0 - r
    app = side * sd                        # < 0: approaching the plane
    t = np.full(s0.shape, _INF)
    start = g0 <= 0.0
    t[start & ~((s0 != 0.0) & (app > 0.0))] = 0.0
    move = (~start) & (app < 0.0)
    tt = np.where(move, g0 / np.where(move, -app, 1.0), _INF)
    t = np.where(move & (tt <= 1.0), tt, t)
    hit = np.isfinite(t)
    if hit.any():
        # the touching point: the centre at t moved onto the plane
        c = p0 + t[hit, None] * d
        q = c - (np.einsum("ij,ij->i", c - a[hit], n[hit]))[:, None] * n[hit]
        inside = _inside(mesh.tris[hit], n[hit], q)
        idx = np.nonzero(hit)[0]
        t[idx[~inside]] = _INF
    return t, side


def _inside(tris, n, q):
    """Whether each point q lies in its (closed) triangle."""
    ok = np.ones(len(q), dtype=bool)
    scale = np.abs(tris).max(axis=(1, 2)) + 1.0
    for i in range(3):
        e = tris[:, (i + 1) % 3] - tris[:, i]
        w = q - tris[:, i]
        ok &= np.einsum("ij,ij->i", np.cross(e, w), n) >= -1e-12 * scale * scale
    return ok


def _edges(mesh, p0, d, r):
    a, b = mesh.edges[:, 0], mesh.edges[:, 1]
    e = b - a
    ee = np.einsum("ij,ij->i", e, e)
    ee_safe = np.where(ee > 0.0, ee, 1.0)
    m = p0 - a
    m_perp = m - (np.einsum("ij,ij->i", m, e) / ee_safe)[:, None] * e
    d_perp = d - ((e @ d) / ee_safe)[:, None] * e
    qa = np.einsum("ij,ij->i", d_perp, d_perp)
    qb = 2.0 * np.einsum("ij,ij->i", m_perp, d_perp)
    qc = np.einsum("ij,ij->i", m_perp, m_perp) - r * r
    t = _first_root(qa, qb, qc)
    t[ee <= 0.0] = _INF
    hit = np.isfinite(t)
    if hit.any():
        c = p0 + t[hit, None] * d
        s = np.einsum("ij,ij->i", c - a[hit], e[hit]) / ee_safe[hit]
        idx = np.nonzero(hit)[0]
        t[idx[(s < 0.0) | (s > 1.0)]] = _INF
    return t


def _corners(mesh, p0, d, r):
    m = p0 - mesh.verts
    qa = np.full(len(m), float(d @ d))
    qb = 2.0 * (m @ d)
    qc = np.einsum("ij,ij->i", m, m) - r * r
    return _first_root(qa, qb, qc)


def _near(mesh: Mesh, p0, p1, r) -> Mesh:
    """The features whose bounding boxes meet the sweep's box (the box of both
    spheres): the broad phase. It is exact, not an estimate: every point the
    sphere touches lies within ``r`` of a centre on the segment, so inside that
    box, and so does the box of any feature it touches."""
    lo = np.minimum(p0, p1) - r
    hi = np.maximum(p0, p1) + r

    def meets(pts):                       # (N, k, 3) -> (N,) bool
        mx = mn = pts[:, 0]
        for j in range(1, pts.shape[1]):  # elementwise: far faster than max(axis=1)
            mx = np.maximum(mx, pts[:, j])
            mn = np.minimum(mn, pts[:, j])
        ok = (mx >= lo) & (mn <= hi)
        return ok[:, 0] & ok[:, 1] & ok[:, 2]

    keep_t = meets(mesh.tris)
    keep_e = meets(mesh.edges)
    keep_v = meets(mesh.verts[:, None, :])
    return Mesh(mesh.tris[keep_t], mesh.normals[keep_t], mesh.edges[keep_e],
                mesh.verts[keep_v])


def sphere_mesh_contact(mesh: Mesh, p0, p1, r, near=False):
    """The first :class:`Contact` of the moving sphere with ``mesh``, or None.
    ``near``: the mesh was built for this sweep's box (no broad phase again).
    Raises ValueError for a negative radius or a non-finite input."""
    if not all(math.isfinite(v) for v in (*p0, *p1, r)):
        raise ValueError("arguments must be finite numbers")
    if r < 0:
        raise ValueError(f"radius {r!r} is negative")
    p0 = np.asarray(p0, dtype=float)
    d = np.asarray(p1, dtype=float) - p0
    if not near:
        mesh = _near(mesh, p0, p0 + d, r)
    best = (_INF, 3, -1)
    tf = side = None
    if len(mesh.tris):
        tf, side = _faces(mesh, p0, d, r)
        i = int(np.argmin(tf))
        best = min(best, (float(tf[i]), 0, i))
    if r > 0.0:
        if len(mesh.edges):
            te = _edges(mesh, p0, d, r)
            i = int(np.argmin(te))
            best = min(best, (float(te[i]), 1, i))
        if len(mesh.verts):
            tv = _corners(mesh, p0, d, r)
            i = int(np.argmin(tv))
            best = min(best, (float(tv[i]), 2, i))
    f, kind, i = best
    if not math.isfinite(f):
        return None
    c = p0 + f * d
    if kind == 0:
        normal = mesh.normals[i] * side[i]
        point = c - normal * (float(np.dot(c - mesh.tris[i, 0], normal)))
    else:
        if kind == 1:
            a, b = mesh.edges[i]
            e = b - a
            point = a + np.clip(np.dot(c - a, e) / np.dot(e, e), 0.0, 1.0) * e
        else:
            point = mesh.verts[i]
        gap = c - point
        length = float(np.linalg.norm(gap))
        normal = gap / length if length > 0.0 else -d / max(float(np.linalg.norm(d)), _EPS)
    return Contact(f, tuple(float(v) for v in normal), tuple(float(v) for v in point))


def sphere_sphere_contact(p0, p1, r1, q0, q1, r2):
    """First-contact fraction of two spheres moving in straight lines during
    the same step (``p0 -> p1`` radius ``r1``, ``q0 -> q1`` radius ``r2``), or
    None; 0 when they already touch and do not move apart."""
    if not all(math.isfinite(v) for v in (*p0, *p1, *q0, *q1, r1, r2)):
        raise ValueError("arguments must be finite numbers")
    if r1 < 0 or r2 < 0:
        raise ValueError("a radius is negative")
    m = np.asarray(p0, float) - np.asarray(q0, float)
    d = (np.asarray(p1, float) - np.asarray(p0, float)) - \
        (np.asarray(q1, float) - np.asarray(q0, float))
    rr = r1 + r2
    t = _first_root(np.array([d @ d]), np.array([2.0 * (m @ d)]),
                    np.array([m @ m - rr * rr]))[0]
    return None if not math.isfinite(t) else float(t)
