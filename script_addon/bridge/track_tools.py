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

Displays (read-only, rebuilt whenever their tracks change):
:func:`show_derivatives` adds locked, sampled F-curves of a track's velocity
and acceleration (and, for an accmotion track, its motion, which the F-curve
itself cannot draw past the last mark) to the track's group;
:func:`show_path` makes a curve object through three tracks used as x, y, z.

Owns the track commands and displays; it edits tracks only through
``FCurveTrack.user_replace`` and must not restore checkpoints itself.
"""

from __future__ import annotations

import json

import bpy
import numpy as np

from ..tracks.derivatives import accmotion_derivative_array, linear_derivative_array, \
    spline_derivative_array
from ..tracks.interp import accmotion_value, linear_value, spline_value
from ..tracks.track import fmt_num
from ..tracks.trkfile import read_trk, save_trk
from ..tracks.vectorized import accmotion_array, linear_array, spline_array
from . import compat
from . import fcurve_tracks as FT

PROP_PATH = "script_path"          # on a path object: [prog, name, index] * 3
DEFAULT_PROGRAM = "Tracks"         # program of tracks imported with no program
SAMPLES_PER_FRAME = 4
MAX_SAMPLES = 8000


class TrackEditError(Exception):
    """A track command that cannot be done (the message says why)."""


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
    return FT.track_of_fcurve(fc, scene, readonly=readonly)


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
    seen = list(FT.track_names(scene))
    for t in FT.live_tracks(scene):
        if (t.prog, t.name) not in seen:
            seen.append((t.prog, t.name))
    return seen


def track_by_id(scene, ident):
    parsed = parse_track_id(ident)
    if parsed is None or parsed not in tracks_of(scene):
        raise TrackEditError("no such track")
    return FT.get_track(scene, *parsed)


def default_program(context):
    """The program a new (imported) track belongs to: that of the active
    track, else the program running on the scene, else the Text being
    edited, else ``Tracks``."""
    track, _ = active_track(context, readonly=True)
    if track is not None:
        return track.prog
    from . import session as S
    running = S.sessions_of(context.scene)
    if running:
        return running[0].key
    space = getattr(context, "space_data", None)
    text = getattr(space, "text", None)
    if text is not None:
        return text.name
    return DEFAULT_PROGRAM


# --------------------------------------------------------------------------
# Values of a track as its built-ins see them


def value_at(track, t, index=0):
    """What the track's interpolating built-in gives at ``t`` (value or group
    ``index``)."""
    if track.kind == FT.SPLINE:
        return track.manual_spline(t) if track.manual_keys else spline_value(track, t)
    if track.kind == FT.LINEAR:
        return linear_value(track, t, index)
    return accmotion_value(track, t, index)


def sample(track, times, index=0):
    """:func:`value_at` for an array of times."""
    times = np.asarray(times, float)
    if track.kind == FT.SPLINE:
        out = spline_array(track, times)
        mask = track.manual_mask(times)
        if mask.any():                    # the F-curve itself beside manual keys
            fc = track.curve(0)
            out[mask] = [fc.evaluate(track.frame_of(t)) for t in times[mask].tolist()]
        return out
    if track.kind == FT.LINEAR:
        return linear_array(track, times, index)
    return accmotion_array(track, times, index)


def _require(track):
    if not len(track):
        raise TrackEditError(f"track '{track.name}' is empty")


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
    elif track.kind == FT.ACCMOTION:
        keys = track.keys()
        j = max(0, int(np.searchsorted(keys, key, side="right")) - 1)
        mark, d = marks[keys[j]], key - keys[j]
        values = []
        for g in range(n // 3):
            x0, v0, a = mark[3 * g:3 * g + 3]
            values += [x0 + v0 * d + a * d * d / 2.0, v0 + a * d, a]
        values += [linear_value(track, key, i) for i in range(3 * (n // 3), n)]
        values = tuple(values)
    elif track.kind == FT.LINEAR:
        values = tuple(linear_value(track, key, i) for i in range(n))
    else:
        values = tuple(value_at(track, key) if i == 0 else 0.0 if i <= 3 else
                       linear_value(track, key, i) for i in range(n))
    marks[key] = values
    track.user_replace(marks.items(), len(values))
    return key


def delete_keys(track, keys):
    """Delete the marks at ``keys``."""
    _require(track)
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
    _require(source)
    n = max(target.nvalues, source.nvalues)
    marks = {k: v + (0.0,) * (n - len(v)) for k, v in target.marks()}
    marks.update({k: v + (0.0,) * (n - len(v)) for k, v in source.marks()})
    target.user_replace(marks.items(), n)
    return len(marks)


def scale_interval(track, first, last, factor):
    """Contract (``factor`` < 1) or expand the interval from mark ``first`` to
    mark ``last``: marks inside it are spaced by ``factor`` too and the marks
    after it shift by the change of its length."""
    _require(track)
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
    _require(track)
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
    _require(track)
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
    from . import session as S
    for sess in S.SESSIONS.values():
        if sess.key == track.prog and sess.scene_name == track.scene_name:
            f = FT.factory_of(sess)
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
    track = FT.get_track(scene, prog, name)
    track.user_replace(marks, n)
    return track


def export_trk(track, path):
    """Write what the F-curves show now to a ``.trk`` file."""
    edit = track.refresh()
    if edit:
        FT.apply_edit(track, edit)
    return save_trk(track, path)


# --------------------------------------------------------------------------
# Derived displays


def _times(track, scene, extend=False):
    keys = track.keys()
    lo, hi = keys[0], keys[-1]
    if extend:                        # accmotion goes on past its last mark
        hi = max(hi + (hi - lo if hi > lo else 10.0), track.key_of(scene.frame_end))
    if hi <= lo:
        hi = lo + 1.0
    count = min(MAX_SAMPLES, int((hi - lo) * SAMPLES_PER_FRAME) + 1)
    return np.linspace(lo, hi, max(count, 2))


def derived_values(track, what, times, index=0):
    """Samples of a derived curve (``velocity``, ``acceleration`` per frame,
    or the accmotion ``motion``) of value/group ``index``: the exact
    derivatives of the interpolant, the numbers ``dspline``/``ddspline``,
    ``dlinear`` and ``daccmotion`` give (tracks/derivatives.py); beside a
    manual key of a spline track (where the F-curve itself is the curve) a
    central difference of the F-curve."""
    times = np.asarray(times, float)
    if what == "motion":
        return accmotion_array(track, times, index)
    order = 1 if what == "velocity" else 2
    if track.kind == FT.SPLINE:
        out = spline_derivative_array(track, times, order)
        mask = track.manual_mask(times)
        if mask.any():
            out[mask] = _differences(track, times[mask], index, order)
        return out
    if track.kind == FT.LINEAR:
        if order == 2:        # piecewise linear: no acceleration between keys
            return np.where(np.isnan(times), np.nan, 0.0)
        return linear_derivative_array(track, times, index)
    return accmotion_derivative_array(track, times, index, order)


def _differences(track, times, index, order):
    eps = 1e-3
    f0 = sample(track, times, index)
    fp = sample(track, times + eps, index)
    fm = sample(track, times - eps, index)
    if order == 1:
        return (fp - fm) / (2 * eps)
    return (fp - 2 * f0 + fm) / (eps * eps)


def _derived_kinds(track):
    return ("velocity", "acceleration", "motion") if track.kind == FT.ACCMOTION else \
        ("velocity", "acceleration")


def _remove_derived(track, scene):
    for what in FT.DERIVED:
        fc = compat.find_fcurve(scene, FT.derived_path(track.prog, track.name, what), 0)
        if fc is not None:
            compat.remove_fcurve(scene, fc)


def _write_derived(track, scene, index):
    data = FT.meta(scene, track.prog, track.name, create=True)
    group = data.get("group") or track.name
    _remove_derived(track, scene)
    if not len(track):
        return
    for what in _derived_kinds(track):
        times = _times(track, scene, extend=what == "motion")
        values = derived_values(track, what, times, index)
        name = f"{track.name}:{what}"
        FT.ensure_property(scene, track.prog, name, 0)
        fc = compat.new_fcurve(scene, FT.derived_path(track.prog, track.name, what),
                               index=0, group=group)
        n = len(times)
        x = (times + track.frame_offset).astype(np.float32)      # frames
        y = values.astype(np.float32)
        hl = np.column_stack([x, y]).astype(np.float32)
        c = FT.Curve(x, y, hl, hl.copy(), np.full(n, FT.FREE, np.int32),
                     np.full(n, FT.FREE, np.int32), np.full(n, FT.IP_LINEAR, np.int32))
        FT.write_curve(fc, c)
        kp = fc.keyframe_points
        kp.foreach_set("select_control_point", np.zeros(n, bool))
        fc.lock = True                # read-only in the Graph Editor
        fc.select = False


def show_derivatives(track, show=True, index=0):
    """Show (or remove) the velocity and acceleration curves of ``track``."""
    scene = track.scene
    data = FT.meta(scene, track.prog, track.name, create=True)
    data["derived"] = int(bool(show))
    data["derived_index"] = int(index)
    if show:
        _require(track)
        _write_derived(track, scene, int(index))
    else:
        _remove_derived(track, scene)


def _path_objects(scene, prog, name):
    for obj in scene.objects:
        axes = obj.get(PROP_PATH)
        if axes is not None:
            axes = list(axes)
            if any(axes[i] == prog and axes[i + 1] == name for i in range(0, len(axes), 3)):
                yield obj


def _fill_path(obj, tracks, indexes, scene):
    for t in tracks:
        _require(t)
    lo = min(t.keys()[0] for t in tracks)
    hi = max(t.keys()[-1] for t in tracks)
    if hi <= lo:
        hi = lo + 1.0
    count = min(MAX_SAMPLES, int((hi - lo) * SAMPLES_PER_FRAME) + 1)
    times = np.linspace(lo, hi, max(count, 2))
    xyz = np.column_stack([sample(t, times, i) for t, i in zip(tracks, indexes)])
    curve = obj.data
    curve.splines.clear()
    spline = curve.splines.new("POLY")
    spline.points.add(len(times) - 1)
    co = np.column_stack([xyz, np.ones(len(times))]).astype(np.float32)
    spline.points.foreach_set("co", co.ravel())


def show_path(scene, axes, name=None):
    """A curve object through three tracks used as x, y, z: ``axes`` is three
    ``(track, index)`` pairs (``index``: the value, or the accmotion group)."""
    if len(axes) != 3:
        raise TrackEditError("a path needs three tracks (x, y, z)")
    tracks = [t for t, _ in axes]
    indexes = [int(i) for _, i in axes]
    name = name or "Script Path " + " ".join(t.name for t in tracks)
    data = bpy.data.curves.new(name, "CURVE")
    data.dimensions = "3D"
    obj = bpy.data.objects.new(name, data)
    try:
        _fill_path(obj, tracks, indexes, scene)
    except TrackEditError:
        bpy.data.objects.remove(obj)
        bpy.data.curves.remove(data)
        raise
    scene.collection.objects.link(obj)
    obj[PROP_PATH] = [str(x) for t, i in zip(tracks, indexes) for x in (t.prog, t.name, i)]
    for t in tracks:
        FT.meta(scene, t.prog, t.name, create=True)["paths"] = 1
    return obj


def refresh_displays(track, scene):
    """Rebuild the derived curves and paths of ``track`` (after it changed)."""
    data = FT.meta(scene, track.prog, track.name)
    if data is None:
        return
    if data.get("derived"):
        try:
            _write_derived(track, scene, int(data.get("derived_index", 0)))
        except Exception:  # noqa: BLE001 - a display must never break an edit
            _remove_derived(track, scene)
    if data.get("paths"):
        for obj in list(_path_objects(scene, track.prog, track.name)):
            axes = list(obj[PROP_PATH])
            tracks, indexes = [], []
            for i in range(0, len(axes), 3):
                prog, name = axes[i], axes[i + 1]
                t = track if (prog, name) == (track.prog, track.name) else \
                    FT.get_track(scene, prog, name, readonly=True)
                tracks.append(t)
                indexes.append(int(axes[i + 2]))
            try:
                _fill_path(obj, tracks, indexes, scene)
            except Exception:  # noqa: BLE001 - an emptied track leaves the path as it was
                pass
