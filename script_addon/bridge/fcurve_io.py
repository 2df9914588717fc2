"""One F-curve as numpy arrays: read, write, and the handles we give keys.

Owns :class:`Curve` (what an F-curve holds, as Blender stores it),
:func:`read_curve` / :func:`write_curve` (``foreach_get`` / ``foreach_set``,
the selection kept with the keyframes), the flat and accmotion handles, and
the enum values of handle types and interpolations. It knows nothing of
tracks, programs or sessions; the track modules (``fcurve_track``,
``track_displays``) use it.
"""

from __future__ import annotations

import bpy
import numpy as np

F32 = np.float32


def _enum(prop, ident):
    return bpy.types.Keyframe.bl_rna.properties[prop].enum_items[ident].value


FREE = _enum("handle_left_type", "FREE")
IP_CONSTANT = _enum("interpolation", "CONSTANT")
IP_LINEAR = _enum("interpolation", "LINEAR")
IP_BEZIER = _enum("interpolation", "BEZIER")


# --------------------------------------------------------------------------
# One F-curve as arrays


class Curve:
    """What one F-curve holds, as Blender stores it: keyframe frames ``x`` and
    values ``y`` (float32), ``hl`` / ``hr`` handles ((n, 2) float32), handle
    types ``lt`` / ``rt`` and ``ip`` interpolation (int enum values)."""

    __slots__ = ("x", "y", "hl", "hr", "lt", "rt", "ip")

    def __init__(self, x, y, hl, hr, lt, rt, ip):
        self.x, self.y, self.hl, self.hr = x, y, hl, hr
        self.lt, self.rt, self.ip = lt, rt, ip

    def __len__(self):
        return len(self.x)

    def same(self, other):  # NaN equals NaN here: a NaN mark reads back as NaN
        return other is not None and all(np.array_equal(
            getattr(self, a), getattr(other, a), equal_nan=True) for a in self.__slots__)

    def sorted(self):
        """Sorted by frame, one keyframe per frame (the last of equal ones)."""
        order = np.argsort(self.x, kind="stable")
        c = Curve(*(getattr(self, a)[order] for a in self.__slots__))
        if len(c) > 1:
            keep = np.ones(len(c), bool)
            keep[:-1] = c.x[1:] != c.x[:-1]
            if not keep.all():
                c = Curve(*(getattr(c, a)[keep] for a in self.__slots__))
        return c


def read_curve(fc):
    """The :class:`Curve` of an F-curve."""
    kp = fc.keyframe_points
    n = len(kp)
    co = np.empty(2 * n, F32)
    hl = np.empty(2 * n, F32)
    hr = np.empty(2 * n, F32)
    kp.foreach_get("co", co)
    kp.foreach_get("handle_left", hl)
    kp.foreach_get("handle_right", hr)
    lt = np.empty(n, np.int32)
    rt = np.empty(n, np.int32)
    ip = np.empty(n, np.int32)
    kp.foreach_get("handle_left_type", lt)
    kp.foreach_get("handle_right_type", rt)
    kp.foreach_get("interpolation", ip)
    return Curve(co[0::2].copy(), co[1::2].copy(), hl.reshape(n, 2), hr.reshape(n, 2),
                 lt, rt, ip)


_SELECT = ("select_control_point", "select_left_handle", "select_right_handle")


def write_curve(fc, c):
    """Make the F-curve hold ``c``. Selection stays with the keyframes when
    their number is unchanged, else with keyframes at the same frames."""
    kp = fc.keyframe_points
    n = len(c)
    if len(kp) != n:
        old = len(kp)
        flags = {}
        for attr in _SELECT:
            sel = np.empty(old, bool)
            kp.foreach_get(attr, sel)
            if sel.any():
                flags[attr] = sel
        co = np.empty(2 * old, F32)
        if flags:
            kp.foreach_get("co", co)
        kp.clear()
        if n:
            kp.add(n)
            if flags and old:
                ox = co[0::2]
                order = np.argsort(ox, kind="stable")
                pos = np.minimum(np.searchsorted(ox[order], c.x), old - 1)
                hit = ox[order][pos] == c.x
                src = order[pos]
            for attr in _SELECT:
                sel = np.zeros(n, bool)
                if attr in flags and old:
                    sel[hit] = flags[attr][src[hit]]
                kp.foreach_set(attr, sel)
    if n:
        co = np.empty(2 * n, F32)
        co[0::2] = c.x
        co[1::2] = c.y
        kp.foreach_set("co", co)
        kp.foreach_set("handle_left_type", np.asarray(c.lt, np.int32))
        kp.foreach_set("handle_right_type", np.asarray(c.rt, np.int32))
        kp.foreach_set("handle_left", np.asarray(c.hl, F32).ravel())
        kp.foreach_set("handle_right", np.asarray(c.hr, F32).ravel())
        kp.foreach_set("interpolation", np.asarray(c.ip, np.int32))
    fc.update()


def flat_handles(x, y):
    """Flat handles a third of the neighbouring interval away (a third of a
    frame for a single key): ``(left, right)``, (n, 2) double arrays."""
    n = len(x)
    left = np.empty((n, 2))
    right = np.empty((n, 2))
    if n == 1:
        dl = dr = np.array([1.0])
    elif n:
        h = x[1:] - x[:-1]
        dl = np.concatenate([h[:1], h])
        dr = np.concatenate([h, h[-1:]])
    else:
        dl = dr = np.zeros(0)
    left[:, 0] = x - dl / 3.0
    right[:, 0] = x + dr / 3.0
    left[:, 1] = y
    right[:, 1] = y
    return left, right


def accmotion_handles(x, x0, v0, a):
    """Handles of the ``x0`` F-curve of an accmotion group: each segment is
    the mark's parabola ``x0 + v0 d + a d^2/2``, exactly so when the next mark
    starts where the parabola arrives (a continuous motion, as a bounce); a
    mark that restarts elsewhere is reached with the parabola's slope."""
    left, right = flat_handles(x, x0)
    if len(x) > 1:
        h = x[1:] - x[:-1]
        s = h / 3.0
        right[:-1, 1] = x0[:-1] + v0[:-1] * s
        left[1:, 1] = x0[1:] - (v0[:-1] + a[:-1] * h) * s
    return left, right

