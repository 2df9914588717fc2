"""The interface's display list as line segments, for the ReGIS and VS100 devices.

The thesis's terminals draw vectors, so a :class:`layout.Layout` is drawn
with lines only: frames as their four sides, filled rectangles and polygons
as their outline plus horizontal hatching (every ``HATCH`` units; a
selected, inverted item as a double frame, so its text stays readable), and text in a small stroke font (capital
letters, digits and common signs on a 4 x 6 grid; lower case is drawn as
upper case, other characters as a box).

:func:`layout_lines` gives each segment its colour as well, for
``Device.lines(segs, colors)``: a primitive's ``color``, else white.
"""

from __future__ import annotations

import functools

import numpy as np

from .layout import TEXT

WHITE = (1.0, 1.0, 1.0)

HATCH = 3.0

_GLYPHS = {
    "A": "0,0 0,4 2,6 4,4 4,0;0,3 4,3", "B": "0,0 0,6 3,6 4,5 3,3 0,3;3,3 4,2 4,1 3,0 0,0",
    "C": "4,0 0,0 0,6 4,6", "D": "0,0 0,6 3,6 4,5 4,1 3,0 0,0", "E": "4,0 0,0 0,6 4,6;0,3 3,3",
    "F": "0,0 0,6 4,6;0,3 3,3", "G": "4,5 4,6 0,6 0,0 4,0 4,3 2,3", "H": "0,0 0,6;4,0 4,6;0,3 4,3",
    "I": "1,0 3,0;2,0 2,6;1,6 3,6", "J": "0,1 1,0 3,0 4,1 4,6", "K": "0,0 0,6;4,6 0,3 4,0",
    "L": "0,6 0,0 4,0", "M": "0,0 0,6 2,3 4,6 4,0", "N": "0,0 0,6 4,0 4,6",
    "O": "0,0 0,6 4,6 4,0 0,0", "P": "0,0 0,6 4,6 4,3 0,3", "Q": "0,0 0,6 4,6 4,0 0,0;2,2 4,0",
    "R": "0,0 0,6 4,6 4,3 0,3;1,3 4,0", "S": "4,6 0,6 0,3 4,3 4,0 0,0", "T": "0,6 4,6;2,6 2,0",
    "U": "0,6 0,0 4,0 4,6", "V": "0,6 2,0 4,6", "W": "0,6 1,0 2,3 3,0 4,6",
    "X": "0,0 4,6;0,6 4,0", "Y": "0,6 2,3 4,6;2,3 2,0", "Z": "0,6 4,6 0,0 4,0",
    "0": "0,0 0,6 4,6 4,0 0,0;0,0 4,6", "1": "1,5 2,6 2,0;1,0 3,0", "2": "0,6 4,6 4,3 0,3 0,0 4,0",
    "3": "0,6 4,6 4,0 0,0;1,3 4,3", "4": "0,6 0,3 4,3;3,6 3,0", "5": "4,6 0,6 0,3 4,3 4,0 0,0",
    "6": "4,6 0,6 0,0 4,0 4,3 0,3", "7": "0,6 4,6 2,0", "8": "0,0 0,6 4,6 4,0 0,0;0,3 4,3",
    "9": "4,3 0,3 0,6 4,6 4,0 0,0", ".": "2,0 2,1", ",": "2,1 1,-1", ":": "2,1 2,2;2,4 2,5",
    "-": "0,3 4,3", "+": "0,3 4,3;2,1 2,5", "=": "0,2 4,2;0,4 4,4", "/": "0,0 4,6",
    ">": "0,5 4,3 0,1", "<": "4,5 0,3 4,1", "[": "3,0 1,0 1,6 3,6", "]": "1,0 3,0 3,6 1,6",
    "(": "3,0 2,1 2,5 3,6", ")": "1,0 2,1 2,5 1,6", "~": "0,3 1,4 3,2 4,3", "_": "0,0 4,0",
    "!": "2,0 2,1;2,2 2,6", "?": "0,5 1,6 3,6 4,5 2,3 2,2;2,0 2,1", "'": "2,6 2,4",
    "%": "0,0 4,6;0,5 1,5;3,1 4,1", "*": "0,1 4,5;0,5 4,1;2,0 2,6", "#": "1,0 1,6;3,0 3,6;0,2 4,2;0,4 4,4",
    "\"": "1,6 1,4;3,6 3,4", "|": "2,0 2,6", "&": "4,0 0,5 1,6 2,5 0,2 1,0 2,0 4,3",
    "@": "3,2 2,2 2,4 3,4 3,1 4,1 4,6 0,6 0,0 4,0",
}
_BOX = "0,0 4,0 4,6 0,6 0,0"


def _parse(spec):
    lines = []
    for part in spec.split(";"):
        pts = [tuple(float(v) for v in p.split(",")) for p in part.split()]
        lines += [(a[0], a[1], b[0], b[1]) for a, b in zip(pts, pts[1:])]
    return np.array(lines, dtype=float).reshape(-1, 4)


_FONT = {ch: _parse(spec) for ch, spec in _GLYPHS.items()}
_BOXGLYPH = _parse(_BOX)


@functools.lru_cache(maxsize=2048)
def _text_at_origin(text, size):
    s = size * 0.6 / 6.0 * 1.2           # glyph grid unit: 6 units ~ 0.72 size
    advance = 0.6 * size
    out = []
    for i, ch in enumerate(text.upper()):
        if ch == " ":
            continue
        seg = _FONT.get(ch, _BOXGLYPH) * s
        seg[:, 0] += i * advance
        seg[:, 2] += i * advance
        out.append(seg)
    segs = np.concatenate(out) if out else np.zeros((0, 4))
    segs.setflags(write=False)
    return segs


def text_segments(text, x, y, size=TEXT):
    """Segments of ``text`` drawn from ``(x, y)`` (baseline), ``size`` high-ish."""
    return _text_at_origin(text, float(size)) + np.array([x, y, x, y], dtype=float)


def _outline(pts):
    xy = list(zip(pts[0::2], pts[1::2]))
    return [(a[0], a[1], b[0], b[1]) for a, b in zip(xy, xy[1:] + xy[:1])]


def _hatch_poly(pts, step=HATCH):
    """Horizontal lines filling a convex polygon."""
    xy = list(zip(pts[0::2], pts[1::2]))
    ys = [p[1] for p in xy]
    lo, hi = min(ys), max(ys)
    out = []
    y = lo + step / 2
    edges = list(zip(xy, xy[1:] + xy[:1]))
    while y < hi:
        xs = []
        for (ax, ay), (bx, by) in edges:
            if (ay <= y < by) or (by <= y < ay):
                xs.append(ax + (y - ay) * (bx - ax) / (by - ay))
        if len(xs) >= 2:
            out.append((min(xs), y, max(xs), y))
        y += step
    return out


def _prim_segments(p):
    """The segments of one primitive (none for the overlay's backdrop)."""
    if p.kind == "backdrop":              # the overlay's ground: not on a terminal
        return None
    if p.kind == "text":
        t = text_segments(p.text, p.pts[0], p.pts[1])
        return t if len(t) else None
    if p.kind in ("frame", "rect"):
        x0, y0, x1, y1 = p.pts
        rect = (x0, y0, x1, y0, x1, y1, x0, y1)
        lines = _outline(rect)
        if p.kind == "rect" and p.role == "fg":      # inverted: a double frame
            lines += _outline((x0 + 2, y0 + 2, x1 - 2, y0 + 2, x1 - 2, y1 - 2,
                               x0 + 2, y1 - 2))
        elif p.kind == "rect":
            lines += _hatch_poly(rect)
    elif p.kind == "poly":
        lines = _outline(p.pts) + _hatch_poly(p.pts)
    else:                                      # lines
        q = p.pts
        lines = [tuple(q[i:i + 4]) for i in range(0, len(q) - 3, 4)]
    return np.array(lines, dtype=float) if lines else None


def layout_lines(lay):
    """``(segs, colors)``: the (m, 4) segments that draw ``lay`` on a line
    device and their (m, 3) colours (a primitive's ``color``, else white)."""
    segs, colors = [], []
    for p in lay.prims:
        s = _prim_segments(p)
        if s is None:
            continue
        segs.append(s)
        colors.append(np.broadcast_to(np.asarray(p.color or WHITE, dtype=float), (len(s), 3)))
    if not segs:
        return np.zeros((0, 4)), np.zeros((0, 3))
    return np.concatenate(segs), np.concatenate(colors)


def layout_segments(lay):
    """An (m, 4) array of the segments that draw ``lay`` on a line device."""
    segs = [s for s in map(_prim_segments, lay.prims) if s is not None]
    return np.concatenate(segs) if segs else np.zeros((0, 4))
