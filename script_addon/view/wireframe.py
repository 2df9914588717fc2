"""Object geometry -> the display segments of its wireframe (what ``displayobj`` draws).

Input: the primitives ``rt.world.geometry(name)`` yields, each
``(verts_world (n,3), polygons [tuple of vertex indices, CCW seen from outside],
color)``. For every primitive: the edges of its polygons, each shared edge once
(the first time it is met, in polygon order, so consecutive edges chain into
polylines); with backface culling on, only the edges of polygons that face the
eye; then every edge clipped against the view volume in homogeneous space and
mapped through the viewport. Output: an (m, 4) array of display segments
``x0 y0 x1 y1`` (:func:`wireframe_segments`), and with
:func:`wireframe_colored` also each segment's colour, its primitive's (m, 3).
All of it is vectorised.

Backface test: a polygon faces the eye when its Newell normal (outward, from the
CCW order) points towards the eye: ``dot(N, eye - centroid) > 0``. For a planar
polygon in front of the eye this is exactly "its projected winding is counter-
clockwise on the display"; unlike a test on projected points it stays right for
polygons that reach behind the eye. Polygons of fewer than three vertices are
never culled; edge-on and degenerate polygons are culled.
"""

from __future__ import annotations

from itertools import chain

import numpy as np

from ..errors import ScriptRuntimeError
from .clip import clip_homogeneous


def polygon_arrays(polygons):
    """Flatten polygons: (flat vertex indices, start of each polygon, sizes)."""
    sizes = np.fromiter((len(p) for p in polygons), dtype=np.int64,
                        count=len(polygons))
    flat = np.fromiter(chain.from_iterable(polygons), dtype=np.int64,
                       count=int(sizes.sum()))
    starts = np.cumsum(sizes) - sizes
    return flat, starts, sizes


def facing(verts, polygons, eye):
    """Boolean mask: which polygons face ``eye`` (see the module docstring)."""
    verts = np.asarray(verts, dtype=float).reshape(-1, 3)
    flat, starts, sizes = polygon_arrays(polygons)
    if len(sizes) == 0:
        return np.zeros(0, dtype=bool)
    nonempty = sizes > 0
    keep = np.ones(len(sizes), dtype=bool)
    if not nonempty.any():
        return keep
    idx = np.arange(len(flat))
    poly = np.repeat(np.arange(len(sizes)), sizes)
    nxt = idx + 1
    last = starts + sizes - 1
    nxt[last[nonempty]] = starts[nonempty]
    p = verts[flat]
    q = verts[flat[nxt]]
    cross = np.cross(p, q)
    normal = np.zeros((len(sizes), 3))
    centroid = np.zeros((len(sizes), 3))
    np.add.at(normal, poly, cross)
    np.add.at(centroid, poly, p)
    centroid /= np.maximum(sizes, 1)[:, None]
    d = np.einsum("ij,ij->i", normal, np.asarray(eye, dtype=float) - centroid)
    big = sizes >= 3
    keep[big] = d[big] > 0.0
    return keep


def unique_edges(polygons, mask=None):
    """(e, 2) vertex-index pairs of the polygons' edges (optionally only the polygons
    where ``mask`` is true), each undirected edge once, in order of first use."""
    if mask is not None:
        polygons = [p for p, m in zip(polygons, mask) if m]
    flat, starts, sizes = polygon_arrays(polygons)
    if len(flat) == 0:
        return np.zeros((0, 2), dtype=np.int64)
    idx = np.arange(len(flat))
    nxt = idx + 1
    nz = sizes > 0
    nxt[(starts + sizes - 1)[nz]] = starts[nz]
    a, b = flat, flat[nxt]
    ok = a != b
    a, b = a[ok], b[ok]
    lo, hi = np.minimum(a, b), np.maximum(a, b)
    key = lo * (int(hi.max(initial=0)) + 1) + hi
    _, first = np.unique(key, return_index=True)
    first.sort()
    return np.column_stack([a[first], b[first]])


def segments_of(view, verts, edges, keep_mask=False):
    """Clip and map the edges (e, 2) of ``verts`` (n, 3): (m, 4) display segments
    (and, with ``keep_mask``, which of the e edges they are: a bool mask)."""
    keep = np.zeros(len(edges), dtype=bool)
    segs = np.zeros((0, 4))
    if len(edges):
        c = view.to_clip(verts)
        keep, a, b = clip_homogeneous(c[edges[:, 0]], c[edges[:, 1]])
        if len(a):
            pa = view.ndc_to_display(a[:, :2] / a[:, 3:4])
            pb = view.ndc_to_display(b[:, :2] / b[:, 3:4])
            segs = np.hstack([pa, pb])
    return (segs, keep) if keep_mask else segs


def wireframe_segments(view, parts):
    """Display segments (m, 4) of the primitives ``parts`` seen through ``view``.

    Edges are found per primitive; then all primitives are transformed and
    clipped together in one vectorised pass.
    """
    return wireframe_colored(view, parts)[0]


def wireframe_colored(view, parts):
    """:func:`wireframe_segments` and the colour of each segment: ``(segs (m, 4),
    colors (m, 3))``, each segment's the ``color`` of its primitive (white for
    None)."""
    all_verts, all_edges, all_colors = [], [], []
    offset = 0
    for verts, polygons, color in parts:
        verts = np.asarray(verts, dtype=float).reshape(-1, 3)
        polygons = list(polygons)
        mask = facing(verts, polygons, view.eye) if view.backface else None
        edges = unique_edges(polygons, mask)
        if len(edges) == 0:
            continue
        if edges.min() < 0 or edges.max() >= len(verts):
            raise ScriptRuntimeError(
                f"a polygon refers to a vertex index outside the shape's "
                f"{len(verts)} vertices")
        all_verts.append(verts)
        all_edges.append(edges + offset)
        rgb = (1.0, 1.0, 1.0) if color is None else color
        all_colors.append(np.broadcast_to(np.asarray(rgb, dtype=float).reshape(3),
                                          (len(edges), 3)))
        offset += len(verts)
    if not all_edges:
        return np.zeros((0, 4)), np.zeros((0, 3))
    segs, keep = segments_of(view, np.concatenate(all_verts),
                             np.concatenate(all_edges), keep_mask=True)
    return segs, np.concatenate(all_colors)[keep]
