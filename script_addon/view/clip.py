"""Vectorised Liang-Barsky clipping of line segments.

:func:`clip_homogeneous` clips segments in homogeneous clip space against the six
planes of the view volume ``-w <= x, y, z <= w`` *before* the perspective divide,
so a segment that passes behind the eye is cut at the near plane instead of
wrapping around through infinity. :func:`clip_box` clips 2-D (or n-D) segments
against an axis-aligned box (the display rectangle). Partly visible segments are
cut, never dropped; fully outside ones are dropped.
"""

from __future__ import annotations

import numpy as np


def _clip_by_distances(a, b, da, db):
    """Clip segments a->b given signed distances (m, k) to k half-spaces (>= 0 inside).

    Returns ``(keep, a2, b2)``: a boolean mask over the m segments and the clipped
    endpoints of the kept ones.
    """
    outside = np.any((da < 0.0) & (db < 0.0), axis=1)
    denom = da - db
    with np.errstate(divide="ignore", invalid="ignore"):
        t = np.where(denom != 0.0, da / denom, 0.0)
    t_enter = np.max(np.where((da < 0.0) & (db >= 0.0), t, 0.0), axis=1,
                     initial=0.0)
    t_leave = np.min(np.where((db < 0.0) & (da >= 0.0), t, 1.0), axis=1,
                     initial=1.0)
    keep = ~outside & (t_enter <= t_leave)
    a, b = a[keep], b[keep]
    t0 = t_enter[keep][:, None]
    t1 = t_leave[keep][:, None]
    d = b - a
    return keep, a + t0 * d, a + t1 * d


def clip_homogeneous(a, b):
    """Clip (m, 4) clip-space segments a->b to the view volume.

    Returns ``(keep, a2, b2)``; ``a2``/``b2`` hold only the kept segments, cut at
    the planes they cross (near and far included).
    """
    a = np.asarray(a, dtype=float).reshape(-1, 4)
    b = np.asarray(b, dtype=float).reshape(-1, 4)

    def dist(p):
        w = p[:, 3:4]
        xyz = p[:, :3]
        return np.concatenate([w + xyz, w - xyz], axis=1)

    return _clip_by_distances(a, b, dist(a), dist(b))


def clip_box(a, b, lo, hi):
    """Clip (m, k) segments a->b to the box ``lo <= p <= hi`` (k-vectors)."""
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    k = a.shape[1] if a.ndim == 2 else len(lo)
    a = a.reshape(-1, k)
    b = b.reshape(-1, k)
    lo = np.asarray(lo, dtype=float)
    hi = np.asarray(hi, dtype=float)
    da = np.concatenate([a - lo, hi - a], axis=1)
    db = np.concatenate([b - lo, hi - b], axis=1)
    return _clip_by_distances(a, b, da, db)
