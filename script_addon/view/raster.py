"""Vectorised Bresenham lines for bitmap devices.

:func:`line_pixels` returns every pixel of many integer line segments at once:
one pixel per step along the major axis, the minor coordinate being the
Bresenham choice (the pixel nearest the ideal line; exact halves go back towards
the start point's minor coordinate). No Python loop over segments or pixels.
"""

from __future__ import annotations

import numpy as np


def line_pixels(x0, y0, x1, y1):
    """Pixels (xs, ys) of the segments (x0[i], y0[i]) -> (x1[i], y1[i]), endpoints
    included (integer arrays of the same length; output int64 arrays)."""
    x0 = np.asarray(x0, dtype=np.int64).ravel()
    y0 = np.asarray(y0, dtype=np.int64).ravel()
    x1 = np.asarray(x1, dtype=np.int64).ravel()
    y1 = np.asarray(y1, dtype=np.int64).ravel()
    dx, dy = x1 - x0, y1 - y0
    adx, ady = np.abs(dx), np.abs(dy)
    steps = np.maximum(adx, ady)
    counts = steps + 1
    total = int(counts.sum())
    if total == 0:
        e = np.zeros(0, dtype=np.int64)
        return e, e
    seg = np.repeat(np.arange(len(x0)), counts)
    starts = np.cumsum(counts) - counts
    k = np.arange(total, dtype=np.int64) - starts[seg]
    major_x = (adx >= ady)[seg]
    sx, sy = np.sign(dx)[seg], np.sign(dy)[seg]
    a, b = adx[seg], ady[seg]
    # minor offset = ceil((2 k minor - major) / (2 major)), the classic integer rule
    major = np.where(major_x, a, b)
    minor = np.where(major_x, b, a)
    denom = np.maximum(2 * major, 1)
    off = (2 * k * minor + major - 1) // denom
    off = np.maximum(off, 0)
    xs = x0[seg] + sx * np.where(major_x, k, off)
    ys = y0[seg] + sy * np.where(major_x, off, k)
    return xs, ys
