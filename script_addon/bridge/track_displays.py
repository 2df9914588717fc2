"""What a track looks like beyond its own F-curves: its values, derived curves and paths.

Owns :func:`value_at` / :func:`sample` (what the track's interpolating
built-in gives), the derived curves (velocity, acceleration and, for
accmotion, the motion: locked, sampled F-curves in the track's group) and
the path objects through three tracks, and :func:`refresh_displays`, which
``FCurveTrack`` calls after every write. Displays are read-only: this module
never changes a track's marks, never tells a session, and never makes an
``FCurveTrack`` class of its own (another track of a path is made as the
changed track's own class).
"""

from __future__ import annotations

import bpy
import numpy as np

from ..tracks.derivatives import accmotion_derivative_array, linear_derivative_array, \
    spline_derivative_array
from ..tracks.interp import accmotion_value, linear_value, spline_value
from ..tracks.vectorized import accmotion_array, linear_array, spline_array
from . import compat
from .fcurve_io import FREE, IP_LINEAR, Curve, write_curve
from .running import live_track
from .track_edits import TrackEditError
from .track_paths import ACCMOTION, DERIVED, LINEAR, SPLINE, derived_path, ensure_property, meta

PROP_PATH = "script_path"          # on a path object: [prog, name, index] * 3
SAMPLES_PER_FRAME = 4
MAX_SAMPLES = 8000


def require_marks(track):
    if not len(track):
        raise TrackEditError(f"track '{track.name}' is empty")


# --------------------------------------------------------------------------
# Values of a track as its built-ins see them


def value_at(track, t, index=0):
    """What the track's interpolating built-in gives at ``t`` (value or group
    ``index``)."""
    if track.kind == SPLINE:
        return track.manual_spline(t) if track.manual_keys else spline_value(track, t)
    if track.kind == LINEAR:
        return linear_value(track, t, index)
    return accmotion_value(track, t, index)


def sample(track, times, index=0):
    """:func:`value_at` for an array of times."""
    times = np.asarray(times, float)
    if track.kind == SPLINE:
        out = spline_array(track, times)
        mask = track.manual_mask(times)
        if mask.any():                    # the F-curve itself beside manual keys
            fc = track.curve(0)
            out[mask] = [fc.evaluate(track.frame_of(t)) for t in times[mask].tolist()]
        return out
    if track.kind == LINEAR:
        return linear_array(track, times, index)
    return accmotion_array(track, times, index)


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
    if track.kind == SPLINE:
        out = spline_derivative_array(track, times, order)
        mask = track.manual_mask(times)
        if mask.any():
            out[mask] = _differences(track, times[mask], index, order)
        return out
    if track.kind == LINEAR:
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
    return ("velocity", "acceleration", "motion") if track.kind == ACCMOTION else \
        ("velocity", "acceleration")


def _remove_derived(track, scene):
    for what in DERIVED:
        fc = compat.find_fcurve(scene, derived_path(track.prog, track.name, what), 0)
        if fc is not None:
            compat.remove_fcurve(scene, fc)


def _write_derived(track, scene, index):
    data = meta(scene, track.prog, track.name, create=True)
    group = data.get("group") or track.name
    _remove_derived(track, scene)
    if not len(track):
        return
    for what in _derived_kinds(track):
        times = _times(track, scene, extend=what == "motion")
        values = derived_values(track, what, times, index)
        name = f"{track.name}:{what}"
        ensure_property(scene, track.prog, name, 0)
        fc = compat.new_fcurve(scene, derived_path(track.prog, track.name, what),
                               index=0, group=group)
        n = len(times)
        x = (times + track.frame_offset).astype(np.float32)      # frames
        y = values.astype(np.float32)
        hl = np.column_stack([x, y]).astype(np.float32)
        c = Curve(x, y, hl, hl.copy(), np.full(n, FREE, np.int32),
                     np.full(n, FREE, np.int32), np.full(n, IP_LINEAR, np.int32))
        write_curve(fc, c)
        kp = fc.keyframe_points
        kp.foreach_set("select_control_point", np.zeros(n, bool))
        fc.lock = True                # read-only in the Graph Editor
        fc.select = False


def show_derivatives(track, show=True, index=0):
    """Show (or remove) the velocity and acceleration curves of ``track``."""
    scene = track.scene
    data = meta(scene, track.prog, track.name, create=True)
    data["derived"] = int(bool(show))
    data["derived_index"] = int(index)
    if show:
        require_marks(track)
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
        require_marks(t)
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
        meta(scene, t.prog, t.name, create=True)["paths"] = 1
    return obj


def _other_track(track, scene, prog, name):
    """Another track of a path: the running program's, else a read-only one
    on its F-curves (of the changed track's own class)."""
    live = live_track(scene, prog, name)
    return live if live is not None else track.__class__(name, scene, prog, readonly=True)


def refresh_displays(track, scene):
    """Rebuild the derived curves and paths of ``track`` (after it changed)."""
    data = meta(scene, track.prog, track.name)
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
                    _other_track(track, scene, prog, name)
                tracks.append(t)
                indexes.append(int(axes[i + 2]))
            try:
                _fill_path(obj, tracks, indexes, scene)
            except Exception:  # noqa: BLE001 - an emptied track leaves the path as it was
                pass
