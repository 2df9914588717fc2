"""The vectorised Bresenham rasteriser."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from script_addon.view.raster import line_pixels


def classic(x0, y0, x1, y1):
    """Textbook integer Bresenham stepping from (x0, y0), one octant at a time."""
    dx, dy = abs(x1 - x0), abs(y1 - y0)
    sx = 1 if x1 >= x0 else -1
    sy = 1 if y1 >= y0 else -1
    pts = []
    if dx >= dy:
        d, y = 2 * dy - dx, y0
        for i in range(dx + 1):
            pts.append((x0 + sx * i, y))
            if d > 0:
                y += sy
                d -= 2 * dx
            d += 2 * dy
    else:
        d, x = 2 * dx - dy, x0
        for i in range(dy + 1):
            pts.append((x, y0 + sy * i))
            if d > 0:
                x += sx
                d -= 2 * dy
            d += 2 * dx
    return pts


c = st.integers(-60, 60)


@settings(max_examples=100, deadline=None)
@given(st.lists(st.tuples(c, c, c, c), min_size=1, max_size=10))
def test_matches_classic_bresenham(segs):
    s = np.array(segs)
    xs, ys = line_pixels(s[:, 0], s[:, 1], s[:, 2], s[:, 3])
    want = [p for seg in segs for p in classic(*seg)]
    assert list(zip(xs.tolist(), ys.tolist())) == want


@settings(max_examples=100, deadline=None)
@given(c, c, c, c)
def test_line_properties(x0, y0, x1, y1):
    xs, ys = line_pixels([x0], [y0], [x1], [y1])
    n = max(abs(x1 - x0), abs(y1 - y0))
    assert len(xs) == n + 1
    assert (xs[0], ys[0]) == (x0, y0) and (xs[-1], ys[-1]) == (x1, y1)
    # 8-connected, one step at a time
    assert np.all(np.maximum(np.abs(np.diff(xs)), np.abs(np.diff(ys))) == 1) or n == 0
    # every pixel within half a pixel of the ideal line along the minor axis
    if n:
        k = np.arange(n + 1)
        if abs(x1 - x0) >= abs(y1 - y0):
            ideal = y0 + k * (y1 - y0) / abs(x1 - x0)
            assert np.all(np.abs(ys - ideal) <= 0.5 + 1e-12)
        else:
            ideal = x0 + k * (x1 - x0) / abs(y1 - y0)
            assert np.all(np.abs(xs - ideal) <= 0.5 + 1e-12)


def test_empty_and_single_pixel():
    xs, ys = line_pixels([], [], [], [])
    assert len(xs) == 0 and len(ys) == 0
    xs, ys = line_pixels([3], [4], [3], [4])
    assert xs.tolist() == [3] and ys.tolist() == [4]
