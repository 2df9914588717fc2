"""Exact derivatives of the interpolants (SPEC §14; thesis §2.2.2).

``dspline``/``ddspline`` are the first and second derivative of the
Kochanek-Bartels spline with respect to t (frames), ``dlinear`` the slope of
``linear``, ``daccmotion`` the velocity of ``accmotion``, per call and, for
the Graph Editor's velocity and acceleration views, for whole arrays of times
(the ``*_array`` functions, same formulas).

Which piece a time uses: inside the key range, the segment that starts at
the last key ``<= t`` (the right derivative at a key), except at the last key
itself, which takes the last segment (the left derivative); outside the key
range ``spline`` and ``linear`` hold their end values, so their derivatives
are 0 there. ``daccmotion`` uses the same mark as ``accmotion`` (the first
mark before the first key) and is ``v0 + a*d`` everywhere. A NaN time gives
NaN.
"""

from __future__ import annotations

from bisect import bisect_right

import numpy as np

from .interp import accmotion_group, spline_curve
from .vectorized import kb_tangents, spline_coefficients, tcb_arrays, track_arrays


def _piece(keys, t):
    """Index of the segment whose derivative applies at ``t``, else None."""
    n = len(keys)
    if n < 2 or not keys[0] <= t <= keys[-1]:
        return None
    return min(bisect_right(keys, t) - 1, n - 2)


def _spline_segment(track, t):
    """``(u, h, b, c, d)`` of the spline segment holding ``t`` (u in [0, 1]),
    or None outside the key range."""
    curve = spline_curve(track)
    i = _piece(curve.keys, t)
    if i is None:
        return None
    k, h, _a, b, c, d = curve.segments[i]
    return (t - k) / h, h, b, c, d


def dspline_value(track, t) -> float:
    """d/dt of ``spline(track, t)``."""
    if t != t:
        spline_curve(track)          # an empty track is still an error
        return t
    seg = _spline_segment(track, t)
    if seg is None:
        return 0.0
    u, h, b, c, d = seg
    return (b + u * (2.0 * c + 3.0 * d * u)) / h


def ddspline_value(track, t) -> float:
    """d2/dt2 of ``spline(track, t)``."""
    if t != t:
        spline_curve(track)
        return t
    seg = _spline_segment(track, t)
    if seg is None:
        return 0.0
    u, h, _b, c, d = seg
    return (2.0 * c + 6.0 * d * u) / (h * h)


def dlinear_value(track, t, i=0) -> float:
    """d/dt of ``linear(track, t, i)``: the slope of the segment at ``t``."""
    keys, vals = track.require_marks()
    j = track.check_index(i, len(vals[0]))
    if t != t:
        return t
    s = _piece(keys, t)
    if s is None:
        return 0.0
    return (vals[s + 1][j] - vals[s][j]) / (keys[s + 1] - keys[s])


def daccmotion_value(track, t, i=0) -> float:
    """d/dt of ``accmotion(track, t, i)``: ``v0 + a*d`` of the mark it uses."""
    keys, vals = track.require_marks()
    g = accmotion_group(track, i, len(vals[0]))
    k = max(bisect_right(keys, t) - 1, 0)
    v = vals[k]
    return v[g + 1] + v[g + 2] * (t - keys[k])


# --------------------------------------------------------------------------
# arrays of times


def _pieces(k, t):
    n = len(k)
    j = np.clip(np.searchsorted(k, t, side="right") - 1, 0, max(n - 2, 0))
    inside = (t >= k[0]) & (t <= k[-1])
    return j, inside


def _finish(r, t, inside):
    r = np.where(inside, r, 0.0)
    return np.where(np.isnan(t), np.nan, r)


def spline_derivative_array(track, times, order=1):
    """``dspline`` (order 1) or ``ddspline`` (order 2) at every element of ``times``."""
    k, p, T, C, B = tcb_arrays(track)
    t = np.asarray(times, dtype=np.float64)
    if len(k) < 2:
        return np.where(np.isnan(t), np.nan, 0.0)
    inc, out = kb_tangents(k, p, T, C, B)
    a, b, c, d = spline_coefficients(k, p, inc, out)
    h = k[1:] - k[:-1]
    j, inside = _pieces(k, t)
    with np.errstate(invalid="ignore"):
        hj = h.take(j)
        u = (t - k.take(j)) / hj
        if order == 1:
            r = (b.take(j) + u * (2.0 * c.take(j) + 3.0 * d.take(j) * u)) / hj
        else:
            r = (2.0 * c.take(j) + 6.0 * d.take(j) * u) / (hj * hj)
    return _finish(r, t, inside)


def linear_derivative_array(track, times, i=0):
    """``dlinear`` at every element of ``times``."""
    k, v = track_arrays(track)
    col = v[:, track.check_index(i, v.shape[1])]
    t = np.asarray(times, dtype=np.float64)
    if len(k) < 2:
        return np.where(np.isnan(t), np.nan, 0.0)
    slope = (col[1:] - col[:-1]) / (k[1:] - k[:-1])
    j, inside = _pieces(k, t)
    return _finish(slope.take(j), t, inside)


def accmotion_derivative_array(track, times, i=0, order=1):
    """``daccmotion`` (order 1) or the acceleration (order 2) at every time."""
    k, v = track_arrays(track)
    g = accmotion_group(track, i, v.shape[1])
    t = np.asarray(times, dtype=np.float64)
    idx = np.clip(np.searchsorted(k, t, side="right") - 1, 0, len(k) - 1)
    if order == 2:
        return np.where(np.isnan(t), np.nan, v[:, g + 2].take(idx))
    return v[:, g + 1].take(idx) + v[:, g + 2].take(idx) * (t - k.take(idx))
