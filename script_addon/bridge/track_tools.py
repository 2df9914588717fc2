"""The track editor of the thesis (§3.3), on F-curve tracks.

Every command here is a user's edit of a track (:meth:`FCurveTrack.user_replace`):
the track is pinned, its F-curves are rewritten, and the running program
recomputes the frames the edit changed. The operators of
``operators/tracks.py`` and the Graph Editor's Track panel call these
functions; errors are :class:`TrackEditError` with a message for the user.

Commands: insert a mark at a frame (:func:`insert_at`), delete marks
(:func:`delete_keys`), merge two tracks (:func:`merge`), contract or expand
the interval between two marks, shifting the marks after it
(:func:`scale_interval`), move a mark inside its interval without changing
it (:func:`move_mark`), set tension / continuity / bias (:func:`set_tcb`),
bring hand-set handles back to TCB mode (:func:`use_tcb`), give a track back
to its program (:func:`revert`), import and export ``.trk`` files.

Displays (read-only, rebuilt whenever their tracks change) live in
``track_displays.py`` and are re-exported here, the tools' one face:
:func:`show_derivatives` adds locked, sampled F-curves of a track's velocity
and acceleration (and, for an accmotion track, its motion, which the F-curve
itself cannot draw past the last mark) to the track's group;
:func:`show_path` makes a curve object through three tracks used as x, y, z.

Owns the track commands; it edits tracks only through
``FCurveTrack.user_replace`` (the Session then recomputes) and must not
restore checkpoints itself.
"""

from __future__ import annotations

import json

import numpy as np

from ..tracks.interp import linear_value
from ..tracks.track import fmt_num
from ..tracks.trkfile import read_trk, save_trk
from .running import SESSIONS, factory_of, live_tracks, sessions_of
from .track_displays import (PROP_PATH, require_marks, derived_values, refresh_displays,  # noqa: F401
                             sample, show_derivatives, show_path, value_at)
from .track_edits import TrackEditError
from .track_lookup import get_track, track_of_fcurve
from .track_paths import ACCMOTION, LINEAR, SPLINE, track_names  # noqa: F401

DEFAULT_PROGRAM = "Tracks"         # program of tracks imported with no program


# --------------------------------------------------------------------------
# Finding the track and its selected marks


def active_track(context, readonly=False):
    """``(track, what)`` of the Graph Editor's active F-curve (``what`` names a
    derived curve, else None); ``(None, None)`` if it is not one of ours."""
    fc = getattr(context, "active_editable_fcurve", None) or \
        getattr(context, "active_fcurve", None)
    scene = getattr(context, "scene", None)
    if fc is None or scene is None:
        return None, None
    return track_of_fcurve(fc, scene, readonly=readonly)


def selected_keys(track):
    """Keys of the marks with a selected keyframe on any of the track's
    F-curves (control point or handle), in key order."""
    frames = set()
    for fc in track.curves():
        if fc is None:
            continue
        kp = fc.keyframe_points
        n = len(kp)
        co = np.empty(2 * n, np.float32)
        kp.foreach_get("co", co)
        sel = np.zeros(n, bool)
        for attr in ("select_control_point", "select_left_handle", "select_right_handle"):
            s = np.empty(n, bool)
            kp.foreach_get(attr, s)
            sel |= s
        frames.update(co[0::2][sel].tolist())
    return [k for k in track.keys() if float(np.float32(track.frame_of(k))) in frames]


def track_id(prog, name):
    """An enum identifier for track ``name`` of program ``prog``."""
    return json.dumps([str(prog), str(name)])


def parse_track_id(ident):
    try:
        prog, name = json.loads(ident)
        return str(prog), str(name)
    except (ValueError, TypeError):
        return None


def tracks_of(scene):
    """``(prog, name)`` of every track of the scene (saved or running)."""
    seen = list(track_names(scene))
    for t in live_tracks(scene):
        if (t.prog, t.name) not in seen:
            seen.append((t.prog, t.name))
    return seen


def track_by_id(scene, ident):
    parsed = parse_track_id(ident)
    if parsed is None or parsed not in tracks_of(scene):
        raise TrackEditError("no such track")
    return get_track(scene, *parsed)


def default_program(context):
    """The program a new (imported) track belongs to: that of the active
    track, else the program running on the scene, else the Text being
    edited, else ``Tracks``."""
    track, _ = active_track(context, readonly=True)
    if track is not None:
        return track.prog
    running = sessions_of(context.scene)
    if running:
        return running[0].key
    space = getattr(context, "space_data", None)
    text = getattr(space, "text", None)
    if text is not None:
        return text.name
    return DEFAULT_PROGRAM


def _marks(track):
    return dict(track.marks())


# --------------------------------------------------------------------------
# Editing commands


def insert_at(track, frame):
    """Insert a mark at Graph Editor ``frame`` (track time
    ``track.key_of(frame)``) whose values keep the curve where it is: the
    interpolated value (spline or linear), or for an accmotion track the
    position, velocity and acceleration of the motion there (which leaves the
    motion unchanged); tension, continuity and bias 0."""
    key = track.key_of(frame)
    marks = _marks(track)
    if key in marks:
        raise TrackEditError(f"track '{track.name}' already has a mark at key {fmt_num(key)}")
    n = track.nvalues
    if not marks:
        values = (0.0,) * max(n, 1)
    elif track.kind == ACCMOTION:
        keys = track.keys()
        j = max(0, int(np.searchsorted(keys, key, side="right")) - 1)
        mark, d = marks[keys[j]], key - keys[j]
        values = []
        for g in range(n // 3):
            x0, v0, a = mark[3 * g:3 * g + 3]
            values += [x0 + v0 * d + a * d * d / 2.0, v0 + a * d, a]
        values += [linear_value(track, key, i) for i in range(3 * (n // 3), n)]
        values = tuple(values)
    elif track.kind == LINEAR:
        values = tuple(linear_value(track, key, i) for i in range(n))
    else:
        values = tuple(value_at(track, key) if i == 0 else 0.0 if i <= 3 else
                       linear_value(track, key, i) for i in range(n))
    marks[key] = values
    track.user_replace(marks.items(), len(values))
    return key


def delete_keys(track, keys):
    """Delete the marks at ``keys``."""
    require_marks(track)
    keys = set(keys)
    if not keys:
        raise TrackEditError("select the keyframes of the marks to delete")
    marks = [(k, v) for k, v in track.marks() if k not in keys]
    track.user_replace(marks, track.nvalues)
    return len(keys)


def merge(target, source):
    """Put the marks of ``source`` into ``target`` (``source``'s mark wins at a
    key both have; marks are padded with zeros to the larger value count)."""
    if target.prog == source.prog and target.name == source.name:
        raise TrackEditError("choose another track to merge")
    require_marks(source)
    n = max(target.nvalues, source.nvalues)
    marks = {k: v + (0.0,) * (n - len(v)) for k, v in target.marks()}
    marks.update({k: v + (0.0,) * (n - len(v)) for k, v in source.marks()})
    target.user_replace(marks.items(), n)
    return len(marks)


def scale_interval(track, first, last, factor):
    """Contract (``factor`` < 1) or expand the interval from mark ``first`` to
    mark ``last``: marks inside it are spaced by ``factor`` too and the marks
    after it shift by the change of its length."""
    require_marks(track)
    if not factor > 0.0:
        raise TrackEditError("the factor must be positive")
    first, last = sorted((first, last))
    marks = _marks(track)
    if first == last or first not in marks or last not in marks:
        raise TrackEditError("select the keyframes of two marks")
    shift = (last - first) * (factor - 1.0)
    out = []
    for k, v in marks.items():
        if first < k <= last:
            k = first + (k - first) * factor
        elif k > last:
            k = k + shift
        out.append((k, v))
    track.user_replace(out, track.nvalues)
    return shift


def move_mark(track, key, offset):
    """Move the mark at ``key`` by ``offset`` frames inside its interval (between
    its neighbours, which do not move)."""
    require_marks(track)
    keys = track.keys()
    if key not in keys:
        raise TrackEditError(f"track '{track.name}' has no mark at key {fmt_num(key)}")
    i = keys.index(key)
    new = key + offset
    lo = keys[i - 1] if i > 0 else -np.inf
    hi = keys[i + 1] if i + 1 < len(keys) else np.inf
    if not lo < new < hi:
        raise TrackEditError(
            f"key {fmt_num(new)} is outside the interval of the mark "
            f"({fmt_num(lo)} to {fmt_num(hi)})")
    marks = [(new if k == key else k, v) for k, v in track.marks()]
    track.user_replace(marks, track.nvalues)
    return new


TCB = ("tension", "continuity", "bias")


def set_tcb(track, keys, tension=None, continuity=None, bias=None):
    """Set tension, continuity and/or bias (mark values 1, 2, 3) of the marks
    at ``keys``; marks with fewer values are widened to ``key value T C B``
    (the missing ones 0). The keys return to TCB mode."""
    require_marks(track)
    keys = set(keys)
    if not keys:
        raise TrackEditError("select the keyframes of the marks to change")
    if track.nvalues == 0:
        raise TrackEditError(f"track '{track.name}' has no values")
    n = max(track.nvalues, 4)
    new = {1: tension, 2: continuity, 3: bias}
    marks = []
    for k, v in track.marks():
        v = list(v) + [0.0] * (n - len(v))
        if k in keys:
            for i, x in new.items():
                if x is not None:
                    v[i] = float(x)
        marks.append((k, tuple(v)))
    track.user_replace(marks, n, tcb_keys=keys)


def use_tcb(track, keys):
    """Keys whose handles were set by hand get their TCB handles back."""
    track.user_replace(track.marks(), track.nvalues, tcb_keys=keys)


def revert(track):
    """Unpin the track and run its program again: the program's marks apply."""
    track.set_edited(False)
    for sess in SESSIONS.values():
        if sess.key == track.prog and sess.scene_name == track.scene_name:
            f = factory_of(sess)
            live = f.tracks.get(track.name) if f else None
            if live is not None:
                live.set_edited(False)
            sess.run()
            return sess
    return None


# --------------------------------------------------------------------------
# .trk files


def import_trk(scene, path, prog, name):
    """Replace the marks of track ``prog``/``name`` (created if needed) by a
    ``.trk`` file; raises the file's ``DataFileError`` (FILE:LINE:COL) as is."""
    marks, n = read_trk(path)
    track = get_track(scene, prog, name)
    track.user_replace(marks, n)
    return track


def export_trk(track, path):
    """Write what the F-curves show now to a ``.trk`` file."""
    edit = track.refresh()
    if edit:
        track.tell_session(edit)
    return save_trk(track, path)
