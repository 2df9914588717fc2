"""The compact ReGIS encoding of integer VT125 segments, and the plain one.

:func:`compact_commands` writes the lines of one writing colour as few, short
commands (see docs/display.md, "Compact encoding"):

1. the segments are made unique: the same two addresses in either direction
   are drawn once, and a zero-length segment (one point) only where no other
   segment ends;
2. they are chained into polylines: for every connected group of segments,
   the fewest polylines that cover each segment once (an Euler circuit of the
   group with the odd-degree points paired up by extra edges, cut at those
   edges: ``max(1, odd / 2)`` polylines), reversing segments as needed;
3. each polyline is one ``P[x,y]`` and one ``V`` followed by all its points;
   ``P`` is absolute (it omits a coordinate equal to the current one); each
   point after ``V`` gives each coordinate the shortest of: omitted (unchanged),
   absolute, or relative ``+d`` / ``-d`` (absolute on a tie); a step that is
   horizontal, vertical or exactly diagonal and short enough is written as
   ReGIS pixel-vector digits (``0`` right, ``1`` up right, ... ``7`` down
   right), one unit step each.

Every one of these leaves the set of points the terminal draws unchanged:
a segment is drawn between the same two integer addresses (a line's pixels do
not depend on its direction), and a run of unit steps along an axis or a
diagonal lights the same addresses as one vector.

:func:`plain_commands` is the encoding the device used before (one ``P`` and
``V`` per line, ``V`` alone when a line starts where the previous ended); the
tests and the benchmark compare the two.
"""

from __future__ import annotations

import numpy as np

#: ReGIS pixel-vector digit of each unit step (dx, dy), y downward.
DIGITS = {(1, 0): "0", (1, -1): "1", (0, -1): "2", (-1, -1): "3",
          (-1, 0): "4", (-1, 1): "5", (0, 1): "6", (1, 1): "7"}


def plain_commands(x0, y0, x1, y1, start=None):
    """The plain encoding of integer segments (lists or arrays).

    ``start`` is the current position before them or None. Returns the text
    and the position after it."""
    parts = []
    pos = start
    for a, b, c, d in zip(list(x0), list(y0), list(x1), list(y1)):
        parts.append(f"V[{c},{d}]" if pos == (a, b) else f"P[{a},{b}]V[{c},{d}]")
        pos = (c, d)
    return "".join(parts), pos


def unique_segments(x0, y0, x1, y1):
    """Integer segments made unique (step 1 of the module docstring).

    Returns a list of ``((xa, ya), (xb, yb))`` in order of first occurrence,
    each with the direction it first had."""
    x0, y0, x1, y1 = (np.asarray(v, dtype=np.int64).ravel() for v in (x0, y0, x1, y1))
    if len(x0) == 0:
        return []
    xs, ys = np.concatenate([x0, x1]), np.concatenate([y0, y1])
    xs, ys = xs - xs.min(), ys - ys.min()
    span = int(ys.max()) + 1
    keys = xs * span + ys                    # each point one int, in order
    pa, pb = keys[:len(x0)], keys[len(x0):]
    lo, hi = np.minimum(pa, pb), np.maximum(pa, pb)
    point = pa == pb
    ends = np.concatenate([pa[~point], pb[~point]])
    keep = ~point | ~np.isin(pa, ends)
    idx = np.nonzero(keep)[0]
    n_keys = int(keys.max()) + 1
    if n_keys < 3 << 30:                     # one int per pair fits in int64
        _, first = np.unique(lo[idx] * n_keys + hi[idx], return_index=True)
    else:
        _, first = np.unique(np.column_stack([lo[idx], hi[idx]]), axis=0,
                             return_index=True)
    idx = idx[np.sort(first)]
    return [((a, b), (c, d)) for a, b, c, d in
            zip(x0[idx].tolist(), y0[idx].tolist(), x1[idx].tolist(), y1[idx].tolist())]


def polylines(segments):
    """Chain unique segments into the fewest polylines (lists of points).

    A zero-length segment is a polyline of its point twice. Deterministic:
    groups in order of their first segment."""
    out = []
    adj = {}                  # point -> edge ids
    ends = []                 # edge id -> (a, b)
    for a, b in segments:
        if a == b:
            out.append([a, a])
            continue
        e = len(ends)
        ends.append((a, b))
        adj.setdefault(a, []).append(e)
        adj.setdefault(b, []).append(e)
    n_real = len(ends)
    groups = _groups(adj, ends)
    for group in groups:               # pair the odd points with extra edges
        odd = [v for v in group if len(adj[v]) % 2]
        for a, b in zip(odd[0::2], odd[1::2]):
            e = len(ends)
            ends.append((a, b))
            adj[a].append(e)
            adj[b].append(e)
    used = [False] * len(ends)
    ptr = dict.fromkeys(adj, 0)
    for group in groups:
        verts, edges = _circuit(group[0], adj, ends, used, ptr)
        out.extend(_cut(verts, edges, n_real))
    return out


def _groups(adj, ends):
    """The connected groups of points, each a list in order of discovery."""
    seen = set()
    groups = []
    for v in adj:
        if v in seen:
            continue
        seen.add(v)
        group, stack = [], [v]
        while stack:
            u = stack.pop()
            group.append(u)
            for e in adj[u]:
                a, b = ends[e]
                w = b if a == u else a
                if w not in seen:
                    seen.add(w)
                    stack.append(w)
        groups.append(group)
    return groups


def _circuit(start, adj, ends, used, ptr):
    """Hierholzer's Euler circuit from ``start`` (every degree even).

    Returns the points ``v[0..n]`` (closed: ``v[n] == v[0]``) and ``e[j]``, the
    edge from ``v[j-1]`` to ``v[j]`` (``e[0]`` is -1)."""
    stack, estack = [start], [-1]
    verts, edges = [], []
    while stack:
        u = stack[-1]
        lst = adj[u]
        p = ptr[u]
        while p < len(lst) and used[lst[p]]:
            p += 1
        ptr[u] = p
        if p == len(lst):
            verts.append(stack.pop())
            edges.append(estack.pop())
        else:
            e = lst[p]
            used[e] = True
            a, b = ends[e]
            stack.append(b if a == u else a)
            estack.append(e)
    verts.reverse()
    edges.reverse()
    return verts, edges


def _cut(verts, edges, n_real):
    """Cut a closed circuit at its extra edges (ids >= ``n_real``)."""
    n = len(verts) - 1
    virtual = [j for j in range(1, n + 1) if edges[j] >= n_real]
    if not virtual:
        return [verts]
    ring = verts[:n]
    into = [edges[n]] + edges[1:n]          # into[j]: the edge arriving at ring[j]
    j0 = virtual[0] % n
    trails, cur = [], [ring[j0]]
    for k in range(1, n):
        j = (j0 + k) % n
        if into[j] >= n_real:
            trails.append(cur)
            cur = [ring[j]]
        else:
            cur.append(ring[j])
    trails.append(cur)
    return [t for t in trails if len(t) > 1]


def _part(new, cur):
    """One coordinate: '' if unchanged, else the shorter of absolute and relative."""
    if new == cur:
        return ""
    absolute = str(new)
    relative = f"+{new - cur}" if new > cur else str(new - cur)
    return relative if len(relative) < len(absolute) else absolute


def _bracket(xp, yp):
    return f"[{xp},{yp}]" if yp else f"[{xp}]"


def step_text(nx, ny, cx, cy) -> str:
    """The shortest text after ``V`` that draws from (cx, cy) to (nx, ny)."""
    dx, dy = nx - cx, ny - cy
    if dx == 0 and dy == 0:
        return f"[{nx}]"                    # a point: an explicit zero-length vector
    text = _bracket(_part(nx, cx), _part(ny, cy))
    n = max(abs(dx), abs(dy))
    if n < len(text) and (dx == 0 or dy == 0 or abs(dx) == abs(dy)):
        return DIGITS[(dx // n, dy // n)] * n
    return text


def compact_commands(x0, y0, x1, y1, start=None):
    """The compact encoding (module docstring) of integer segments.

    ``start`` is the current position before them, or None when unknown.
    Returns the text and the position after it."""
    parts = []
    pos = start
    for line in polylines(unique_segments(x0, y0, x1, y1)):
        (x, y) = line[0]
        if pos is None:
            parts.append(f"P[{x},{y}]V")
        else:
            xp = "" if x == pos[0] else str(x)
            yp = "" if y == pos[1] else str(y)
            parts.append(("P" + _bracket(xp, yp) if xp or yp else "") + "V")
        cx, cy = x, y
        for nx, ny in line[1:]:
            parts.append(step_text(nx, ny, cx, cy))
            cx, cy = nx, ny
        pos = (cx, cy)
    return "".join(parts), pos
