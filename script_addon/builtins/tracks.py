"""Track built-ins (group "tracks"): tkload ... tkget, linear, mkspline, spline, accmotion,
and the derivatives dspline ddspline dlinear daccmotion (SPEC §14, not reserved).

See docs/tracks.md. Every query on an empty track is an error naming the
track; an unset ``tkptr`` arrives as ``None`` and gives "tkptr is not set".
"""

from __future__ import annotations

import os

from ..errors import ScriptRuntimeError
from ..memory import MARK_BYTES, track_bytes
from ..tracks.derivatives import daccmotion_value, ddspline_value, dlinear_value, \
    dspline_value
from ..tracks.interp import accmotion_value, linear_value, mkspline as _mkspline, \
    spline_value
from ..tracks.track import Track
from ..tracks.trkfile import read_trk, save_trk
from .registry import builtin

GROUP = "tracks"


def as_track(k) -> Track:
    """``k`` if it is a track, else the error a Script user should see."""
    if isinstance(k, Track):
        return k
    if k is None:
        raise ScriptRuntimeError("tkptr is not set")
    what = "a number" if isinstance(k, float) else \
        "a string" if isinstance(k, str) else "an event"
    raise ScriptRuntimeError(f"expected a track, got {what}")


def hold(rt, trk, extra=0):
    """Tell the memory budget what ``trk`` holds (``extra``: what it is about to)."""
    memory = getattr(rt, "memory", None)
    if memory is not None:
        memory.hold(id(trk), track_bytes(trk) + extra, trk)


def save_path(rt, name: str) -> str:
    """Where ``tksave(trk, name)`` writes: ``name``, with ``.trk`` added when it
    has no suffix; a relative name is taken in the folder of the running program
    (``rt.current_dir``, the first folder ``tkload`` searches, so that saving
    then loading a name gives the saved marks back), or in the current working
    directory when the program has no folder (interactive input)."""
    if not name:
        raise ScriptRuntimeError("tksave: empty file name")
    if not os.path.splitext(name)[1]:
        name += ".trk"
    base = getattr(rt, "current_dir", None)
    if base and not os.path.isabs(name):
        name = os.path.join(base, name)
    return name


@builtin("tkload", "k s", "Replace the marks of a track by those of a .trk file; "
         "returns the number of marks.", GROUP)
def tkload(rt, trk, name):
    trk = as_track(trk)
    path = rt.find_data(name, ".trk")
    marks, n = read_trk(path)          # parses the whole file first
    hold(rt, trk, len(marks) * (MARK_BYTES + 8 * max(1, n)) - track_bytes(trk))
    trk.replace_all(marks, n)
    hold(rt, trk)
    return float(len(marks))


@builtin("tksave", "k s", "Write a track to a .trk file (.trk added when the name has "
         "no suffix; relative to the program's folder); returns the number of marks.",
         GROUP)
def tksave(rt, trk, name):
    trk = as_track(trk)
    return float(save_trk(trk, rt.files.check_write(save_path(rt, name))))


@builtin("tkkey", "k", "Key of the first mark.", GROUP)
def tkkey(rt, trk):
    return as_track(trk).first_key()


@builtin("tklast", "k", "Key of the last mark.", GROUP)
def tklast(rt, trk):
    return as_track(trk).last_key()


@builtin("tkinsert", "k r r*", "Create the mark at key with the given values, or "
         "replace the mark with that key; returns the key.", GROUP)
def tkinsert(rt, trk, key, *values):
    trk = as_track(trk)
    key = trk.insert(key, values)       # one mark more at most: counted right after
    memory = getattr(rt, "memory", None)
    if memory is not None and memory.limit:
        memory.hold(id(trk), len(trk) * (MARK_BYTES + 8 * max(1, len(values))), trk)
    return key


@builtin("tkdelete", "k r", "Remove the mark at exactly key; returns the key.", GROUP)
def tkdelete(rt, trk, key):
    trk = as_track(trk)
    key = trk.delete(key)
    hold(rt, trk)
    return key


@builtin("tkprev", "k r", "Key of the nearest mark before key, else the first key.",
         GROUP)
def tkprev(rt, trk, key):
    return as_track(trk).prev_key(key)


@builtin("tknext", "k r", "Key of the nearest mark after key, else the last key.", GROUP)
def tknext(rt, trk, key):
    return as_track(trk).next_key(key)


@builtin("tkget", "k r r", "Value i of the mark at exactly key.", GROUP)
def tkget(rt, trk, key, i):
    return as_track(trk).value(key, i)


@builtin("linear", "k r r?", "Value i (default 0) at time t, linear between marks.",
         GROUP)
def linear(rt, trk, t, i=0.0):
    return linear_value(as_track(trk), t, i)


@builtin("mkspline", "k", "Recompute the spline tangents of a track (spline also does "
         "so by itself); returns the number of marks.", GROUP)
def mkspline(rt, trk):
    return float(len(_mkspline(as_track(trk)).keys))


@builtin("spline", "k r", "Kochanek-Bartels spline of value 0 at time t (marks: key "
         "value [tension [continuity [bias]]]).", GROUP)
def spline(rt, trk, t):
    if trk.__class__ is not Track:
        as_track(trk)
    return spline_value(trk, t)


@builtin("accmotion", "k r r?", "Constant-acceleration motion at time t (marks: key x0 "
         "v0 a; i picks the i-th group of three values).", GROUP)
def accmotion(rt, trk, t, i=0.0):
    return accmotion_value(as_track(trk), t, i)


@builtin("dspline", "k r", "First derivative of spline(trk, t) with respect to t "
         "(0 outside the key range).", GROUP, reserved=False)
def dspline(rt, trk, t):
    return dspline_value(as_track(trk), t)


@builtin("ddspline", "k r", "Second derivative of spline(trk, t) with respect to t "
         "(0 outside the key range).", GROUP, reserved=False)
def ddspline(rt, trk, t):
    return ddspline_value(as_track(trk), t)


@builtin("dlinear", "k r r?", "Slope of linear(trk, t, i) at time t (0 outside the key "
         "range).", GROUP, reserved=False)
def dlinear(rt, trk, t, i=0.0):
    return dlinear_value(as_track(trk), t, i)


@builtin("daccmotion", "k r r?", "Velocity of accmotion(trk, t, i) at time t "
         "(v0 + a*d of the mark it uses).", GROUP, reserved=False)
def daccmotion(rt, trk, t, i=0.0):
    return daccmotion_value(as_track(trk), t, i)
