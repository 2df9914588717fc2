"""numpy evaluation of a track for a whole array of times.

``linear_array``, ``spline_array`` and ``accmotion_array`` give the numbers of
the per-call functions in :mod:`.interp` (same formulas, same operation order)
for every element of ``times``. ``kb_tangents`` and ``bezier_handles`` give the
Kochanek-Bartels tangents per key and the F-curve Bezier handles that make a
Blender F-curve evaluate to exactly the spline (handles at one third of each
interval). Exporters and the F-curve mapping use these.

Two evaluation paths give identical numbers: ascending times (timeline
sampling, the common case) are cut into one slice per segment and evaluated
with the segment's scalar coefficients in place; any other array gathers the
coefficients per sample. Results agree with the per-call functions bit for
bit for finite mark values.
"""

from __future__ import annotations

import functools

import numpy as np

from ..errors import ScriptRuntimeError
from .interp import accmotion_group


def track_arrays(track):
    """``(keys, values)``: keys as an (n,) array, values as an (n, nvalues) array."""
    keys, vals = track.require_marks()
    k = np.array(keys, dtype=np.float64)
    v = np.array(vals, dtype=np.float64).reshape(len(keys), len(vals[0]))
    return k, v


def tcb_arrays(track):
    """``(keys, p, tension, continuity, bias)`` arrays of a spline track
    (mark layout ``key value [T [C [B]]]``, missing parameters 0)."""
    k, v = track_arrays(track)
    if v.shape[1] == 0:
        raise ScriptRuntimeError(
            f"track '{track.name}' has no values: spline uses value 0 of each mark")
    cols = [v[:, j] if j < v.shape[1] else np.zeros(len(k)) for j in range(4)]
    return (k, *cols)


def kb_tangents(keys, p, tension=None, continuity=None, bias=None):
    """Incoming and outgoing KB tangents per key, per segment parameter u.

    Same definition as :func:`.interp.kb_tangents` (SPEC section 8): chords
    ``d0 = P[i]-P[i-1]``, ``d1 = P[i+1]-P[i]`` (0 where missing), spacing
    factors ``2*N1/(N0+N1)`` (outgoing) and ``2*N0/(N0+N1)`` (incoming) at
    interior keys. Returns ``(incoming, outgoing)`` float arrays.
    """
    k = np.asarray(keys, dtype=np.float64)
    p = np.asarray(p, dtype=np.float64)
    n = len(k)
    zero = np.zeros(n)
    T = zero if tension is None else np.asarray(tension, dtype=np.float64)
    C = zero if continuity is None else np.asarray(continuity, dtype=np.float64)
    B = zero if bias is None else np.asarray(bias, dtype=np.float64)
    chord = p[1:] - p[:-1]
    d0 = np.zeros(n)
    d1 = np.zeros(n)
    d0[1:] = chord
    d1[:-1] = chord
    out = ((1.0 - T) * (1.0 + C) * (1.0 + B) * d0
           + (1.0 - T) * (1.0 - C) * (1.0 - B) * d1) / 2.0
    inc = ((1.0 - T) * (1.0 - C) * (1.0 + B) * d0
           + (1.0 - T) * (1.0 + C) * (1.0 - B) * d1) / 2.0
    if n > 2:
        n0 = k[1:-1] - k[:-2]
        n1 = k[2:] - k[1:-1]
        out[1:-1] = out[1:-1] * (2.0 * n1 / (n0 + n1))
        inc[1:-1] = inc[1:-1] * (2.0 * n0 / (n0 + n1))
    return inc, out


def track_tangents(track):
    """:func:`kb_tangents` of a spline track: ``(incoming, outgoing)``."""
    k, p, T, C, B = tcb_arrays(track)
    return kb_tangents(k, p, T, C, B)


def bezier_handles(track):
    """Bezier handles ``(left, right)``, each an (n, 2) array of (frame, value),
    such that the F-curve through the keys is exactly the KB spline.

    Inside the key range the handles sit at one third of the neighbouring
    interval: right of key i at ``(k_i + h_i/3, P_i + out_i/3)``, left of key
    i+1 at ``(k_i+1 - h_i/3, P_i+1 - in_i+1/3)``. The outer handles of the
    first and last keys are flat (the track holds its end values), a third of
    the adjacent interval long (a third of a frame for a single mark).
    """
    k, p, T, C, B = tcb_arrays(track)
    inc, out = kb_tangents(k, p, T, C, B)
    n = len(k)
    left = np.empty((n, 2))
    right = np.empty((n, 2))
    if n == 1:
        left[0] = (k[0] - 1.0 / 3.0, p[0])
        right[0] = (k[0] + 1.0 / 3.0, p[0])
        return left, right
    h = k[1:] - k[:-1]
    right[:-1, 0] = k[:-1] + h / 3.0
    right[:-1, 1] = p[:-1] + out[:-1] / 3.0
    left[1:, 0] = k[1:] - h / 3.0
    left[1:, 1] = p[1:] - inc[1:] / 3.0
    left[0] = (k[0] - h[0] / 3.0, p[0])
    right[-1] = (k[-1] + h[-1] / 3.0, p[-1])
    return left, right


def spline_coefficients(keys, p, incoming, outgoing):
    """Per segment ``(a, b, c, d)`` arrays of ``a + b*u + c*u^2 + d*u^3``."""
    p0, p1 = p[:-1], p[1:]
    m0, m1 = outgoing[:-1], incoming[1:]
    return p0, m0, 3.0 * (p1 - p0) - 2.0 * m0 - m1, 2.0 * (p0 - p1) + m0 + m1


#: Sorted times take the slice path when there are at least this many samples
#: per piece of the track (a piece: a segment, or the part before / after the keys).
SLICE_PATH_MIN = 8


def _quiet(fn):
    """Run ``fn`` with numpy's warnings for inf/NaN arithmetic off: infinite
    or NaN times give the same inf/NaN results as the per-call functions."""
    @functools.wraps(fn)
    def wrapper(*args, **kwargs):
        with np.errstate(invalid="ignore", over="ignore", divide="ignore"):
            return fn(*args, **kwargs)
    return wrapper


def _use_slices(t, npieces) -> bool:
    """Whether ``t`` is a 1-D ascending array (no NaN) worth the slice path."""
    return (t.ndim == 1 and t.size >= SLICE_PATH_MIN * npieces
            and bool((t[1:] >= t[:-1]).all()))


def _piece_bounds(t, k):
    """For ascending ``t``: piece p (0 before the first key, i+1 for segment i,
    n for ``t >= k[-1]``) covers ``t[bounds[p]:bounds[p+1]]``."""
    return [0] + np.searchsorted(t, k, side="left").tolist() + [t.size]


def _clipped_index(k, t):
    """(times clipped to the key range, index of the mark at or before each).

    Clipping makes times before the first key evaluate segment 0 at u = 0 (the
    first value) and times after the last key the final constant piece; NaN
    stays NaN and lands in the final piece, so it gives NaN.
    """
    tc = np.clip(t, k[0], k[-1])
    return tc, np.searchsorted(k, tc, side="right") - 1


@_quiet
def spline_array(track, times):
    """The KB spline of ``track`` at every element of ``times`` (an array)."""
    k, p, T, C, B = tcb_arrays(track)
    t = np.asarray(times, dtype=np.float64)
    n = len(k)
    if n == 1:
        return np.where(np.isnan(t), np.nan, p[0])
    inc, out = kb_tangents(k, p, T, C, B)
    a, b, c, d = spline_coefficients(k, p, inc, out)
    h = k[1:] - k[:-1]
    if _use_slices(t, n + 1):
        res = np.empty_like(t)
        u = np.empty_like(t)
        bounds = _piece_bounds(t, k)
        res[:bounds[1]] = p[0]
        rows = zip(k.tolist(), h.tolist(), a.tolist(), b.tolist(), c.tolist(),
                   d.tolist())
        for i, (ki, hi, ai, bi, ci, di) in enumerate(rows):
            lo, up = bounds[i + 1], bounds[i + 2]
            if lo == up:
                continue
            uu, r = u[lo:up], res[lo:up]
            np.subtract(t[lo:up], ki, out=uu)
            uu /= hi                       # u = (t - k) / h
            np.multiply(uu, di, out=r)     # a + u*(b + u*(c + u*d)), innermost first
            r += ci
            r *= uu
            r += bi
            r *= uu
            r += ai
        res[bounds[n]:] = p[-1]
        return res
    # general order: one constant piece appended for t >= the last key
    K = k
    H = np.append(h, 1.0)
    A, Bc = np.append(a, p[-1]), np.append(b, 0.0)
    Cc, D = np.append(c, 0.0), np.append(d, 0.0)
    tc, j = _clipped_index(k, t)
    u = (tc - K.take(j)) / H.take(j)
    return A.take(j) + u * (Bc.take(j) + u * (Cc.take(j) + u * D.take(j)))


@_quiet
def linear_array(track, times, i=0):
    """Value ``i`` of ``track``, linear between marks, at every element of ``times``."""
    k, v = track_arrays(track)
    col = v[:, track.check_index(i, v.shape[1])]
    t = np.asarray(times, dtype=np.float64)
    n = len(k)
    if n == 1:
        return np.where(np.isnan(t), np.nan, col[0])
    h = k[1:] - k[:-1]
    dv = col[1:] - col[:-1]
    if _use_slices(t, n + 1):
        res = np.empty_like(t)
        bounds = _piece_bounds(t, k)
        res[:bounds[1]] = col[0]
        rows = zip(k.tolist(), h.tolist(), col.tolist(), dv.tolist())
        for s, (ks, hs, vs, dvs) in enumerate(rows):
            lo, up = bounds[s + 1], bounds[s + 2]
            if lo == up:
                continue
            r = res[lo:up]
            np.subtract(t[lo:up], ks, out=r)   # v0 + (v1 - v0) * ((t - k0) / h)
            r /= hs
            r *= dvs
            r += vs
        res[bounds[n]:] = col[-1]
        return res
    H = np.append(h, 1.0)
    DV = np.append(dv, 0.0)
    tc, j = _clipped_index(k, t)
    return col.take(j) + DV.take(j) * ((tc - k.take(j)) / H.take(j))


@_quiet
def accmotion_array(track, times, i=0):
    """Constant-acceleration motion of group ``i`` at every element of ``times``."""
    k, v = track_arrays(track)
    g = accmotion_group(track, i, v.shape[1])
    t = np.asarray(times, dtype=np.float64)
    X0, V0, A = v[:, g], v[:, g + 1], v[:, g + 2]
    n = len(k)
    if _use_slices(t, n + 1):
        res = np.empty_like(t)
        dd = np.empty_like(t)
        tmp = np.empty_like(t)
        bounds = _piece_bounds(t, k)
        bounds[1] = 0                          # the first mark also covers t < k[0]
        rows = zip(k.tolist(), X0.tolist(), V0.tolist(), A.tolist())
        for m, (km, x0, v0, a) in enumerate(rows):
            lo, up = bounds[m + 1], bounds[m + 2]
            if lo == up:
                continue
            d, r, w = dd[lo:up], res[lo:up], tmp[lo:up]
            np.subtract(t[lo:up], km, out=d)   # x0 + v0*d + a*d*d/2
            np.multiply(d, a, out=r)
            r *= d
            r /= 2.0
            np.multiply(d, v0, out=w)
            w += x0
            r += w
        return res
    idx = np.clip(np.searchsorted(k, t, side="right") - 1, 0, n - 1)
    d = t - k.take(idx)
    return X0.take(idx) + V0.take(idx) * d + A.take(idx) * d * d / 2.0
