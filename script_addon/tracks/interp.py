"""Per-call interpolation of a track: linear, Kochanek-Bartels spline, accmotion.

These are the functions behind the Script built-ins ``linear``, ``spline``,
``mkspline`` and ``accmotion`` (SPEC section 8). Times and keys are frames.
Outside the key range ``linear`` and ``spline`` hold the end values;
``accmotion`` follows the parabola of the mark it uses in both directions.

The spline's segment coefficients are derived once per ``track.version`` and
cached on the track, so a ``spline()`` call is a version check, a bisection
and a cubic in Horner form. The same numbers, for whole arrays of times, come
from :mod:`.vectorized`.
"""

from __future__ import annotations

from bisect import bisect_right

from ..errors import ScriptRuntimeError
from .track import fmt_num

# --------------------------------------------------------------------------
# linear


def linear_value(track, t, i=0) -> float:
    """Value ``i`` of ``track`` at time ``t``, linear between marks."""
    keys, vals = track.require_marks()
    j = track.check_index(i, len(vals[0]))
    if t != t:                      # NaN in, NaN out
        return t
    if t >= keys[-1]:
        return vals[-1][j]
    k = bisect_right(keys, t) - 1
    if k < 0:
        return vals[0][j]
    k0 = keys[k]
    v0 = vals[k][j]
    return v0 + (vals[k + 1][j] - v0) * ((t - k0) / (keys[k + 1] - k0))


# --------------------------------------------------------------------------
# Kochanek-Bartels spline


def mark_tcb(values):
    """(value, tension, continuity, bias) of a mark; missing parameters are 0."""
    n = len(values)
    return (values[0],
            values[1] if n > 1 else 0.0,
            values[2] if n > 2 else 0.0,
            values[3] if n > 3 else 0.0)


def kb_tangents(keys, p, tension, continuity, bias):
    """Incoming and outgoing Kochanek-Bartels tangents at every key.

    The tangents are with respect to the segment parameter u in [0, 1] and
    include the uneven-spacing factors ``2*N1/(N0+N1)`` (outgoing) and
    ``2*N0/(N0+N1)`` (incoming); at the first and last keys the missing chord
    is 0 and no factor applies. Returns two lists ``(incoming, outgoing)``.
    """
    n = len(keys)
    tin = [0.0] * n
    tout = [0.0] * n
    for i in range(n):
        d0 = p[i] - p[i - 1] if i > 0 else 0.0
        d1 = p[i + 1] - p[i] if i < n - 1 else 0.0
        T, C, B = tension[i], continuity[i], bias[i]
        out = ((1.0 - T) * (1.0 + C) * (1.0 + B) * d0
               + (1.0 - T) * (1.0 - C) * (1.0 - B) * d1) / 2.0
        inc = ((1.0 - T) * (1.0 - C) * (1.0 + B) * d0
               + (1.0 - T) * (1.0 + C) * (1.0 - B) * d1) / 2.0
        if 0 < i < n - 1:
            n0 = keys[i] - keys[i - 1]
            n1 = keys[i + 1] - keys[i]
            out = out * (2.0 * n1 / (n0 + n1))
            inc = inc * (2.0 * n0 / (n0 + n1))
        tin[i] = inc
        tout[i] = out
    return tin, tout


def hermite_coefficients(p0, p1, m0, m1):
    """(a, b, c, d) with ``a + b*u + c*u^2 + d*u^3`` the cubic Hermite
    from ``p0`` (tangent ``m0``) at u=0 to ``p1`` (tangent ``m1``) at u=1."""
    return (p0, m0, 3.0 * (p1 - p0) - 2.0 * m0 - m1, 2.0 * (p0 - p1) + m0 + m1)


class SplineCurve:
    """The Kochanek-Bartels curve of a set of marks, ready to evaluate.

    ``keys``, ``values`` (value 0 of each mark), ``tension``, ``continuity``,
    ``bias``, ``incoming`` and ``outgoing`` (tangents per segment parameter)
    are lists, one entry per key. ``segments[i]`` is
    ``(key_i, length_i, a, b, c, d)`` for the segment from key i to key i+1;
    one extra constant segment at the end makes a NaN time give NaN.
    """

    __slots__ = ("keys", "values", "tension", "continuity", "bias",
                 "incoming", "outgoing", "segments")

    def __init__(self, keys, values, tension, continuity, bias):
        self.keys = list(keys)
        self.values = list(values)
        self.tension = list(tension)
        self.continuity = list(continuity)
        self.bias = list(bias)
        self.incoming, self.outgoing = kb_tangents(self.keys, self.values,
                                                   self.tension, self.continuity,
                                                   self.bias)
        segs = []
        k, p = self.keys, self.values
        for i in range(len(k) - 1):
            segs.append((k[i], k[i + 1] - k[i])
                        + hermite_coefficients(p[i], p[i + 1], self.outgoing[i],
                                               self.incoming[i + 1]))
        segs.append((k[-1], 1.0, p[-1], 0.0, 0.0, 0.0))
        self.segments = segs

    @classmethod
    def from_marks(cls, keys, vals):
        rows = [mark_tcb(v) for v in vals]
        return cls(keys, [r[0] for r in rows], [r[1] for r in rows],
                   [r[2] for r in rows], [r[3] for r in rows])

    def __call__(self, t) -> float:
        keys = self.keys
        if t >= keys[-1]:
            return self.values[-1]
        i = bisect_right(keys, t) - 1
        if i < 0:
            return self.values[0]
        k, h, a, b, c, d = self.segments[i]
        u = (t - k) / h
        return a + u * (b + u * (c + u * d))

    def derivative(self, t, side=1) -> float:
        """d/dt (real time) at ``t``; at a key ``side`` > 0 gives the right
        derivative, ``side`` < 0 the left one. 0 outside the key range."""
        keys = self.keys
        i = bisect_right(keys, t) - 1
        if side < 0 and 0 <= i < len(keys) and keys[i] == t:
            i -= 1
        if i < 0 or i >= len(keys) - 1:
            return 0.0
        k, h, a, b, c, d = self.segments[i]
        u = (t - k) / h
        return (b + u * (2.0 * c + 3.0 * d * u)) / h


def spline_curve(track) -> SplineCurve:
    """The track's :class:`SplineCurve`, rebuilt whenever its version changed."""
    version = track.version
    entry = track._cache.get("spline")
    if entry is not None and entry[0] == version:
        return entry[1]
    return _rebuild(track, version)


def _rebuild(track, version) -> SplineCurve:
    keys, vals = track.require_marks()
    if not vals[0]:
        raise ScriptRuntimeError(
            f"track '{track.name}' has no values: spline uses value 0 of each mark")
    curve = SplineCurve.from_marks(keys, vals)
    track._cache["spline"] = (version, curve)
    return curve


def mkspline(track) -> SplineCurve:
    """Recompute the tangents now (``spline`` also does so by itself)."""
    track._cache.pop("spline", None)
    return _rebuild(track, track.version)


def spline_value(track, t) -> float:
    """The Kochanek-Bartels spline of ``track`` at time ``t``."""
    entry = track._cache.get("spline")
    if entry is None or entry[0] != track.version:
        curve = _rebuild(track, track.version)
    else:
        curve = entry[1]
    keys = curve.keys
    if t >= keys[-1]:
        return curve.values[-1]
    i = bisect_right(keys, t) - 1
    if i < 0:
        return curve.values[0]
    k, h, a, b, c, d = curve.segments[i]
    u = (t - k) / h
    return a + u * (b + u * (c + u * d))


# --------------------------------------------------------------------------
# accmotion


def accmotion_group(track, i, n) -> int:
    """First value index of group ``i`` (``x0 v0 a``) of marks with ``n`` values."""
    if isinstance(i, float) and not i.is_integer():
        raise ScriptRuntimeError(
            f"accmotion: group {fmt_num(i)} of track '{track.name}' is not a whole number")
    if not (0 <= i and 3 * i + 3 <= n):
        raise ScriptRuntimeError(
            f"accmotion: track '{track.name}' has {n} value{'s' if n != 1 else ''} "
            f"per mark; group {fmt_num(i)} needs values {fmt_num(3 * i)} to "
            f"{fmt_num(3 * i + 2)} (key x0 v0 a)")
    return 3 * int(i)


def accmotion_value(track, t, i=0) -> float:
    """Constant-acceleration motion: ``x0 + v0*d + a*d*d/2`` with ``d = t - key``
    of the last mark with ``key <= t`` (the first mark before the first key)."""
    keys, vals = track.require_marks()
    g = accmotion_group(track, i, len(vals[0]))
    k = bisect_right(keys, t) - 1
    if k < 0:
        k = 0
    v = vals[k]
    x0, v0, a = v[g], v[g + 1], v[g + 2]
    d = t - keys[k]
    return x0 + v0 * d + a * d * d / 2.0
