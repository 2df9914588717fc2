"""A Script track whose marks are keyframes of F-curves of a scene (SPEC §12).

Owns :class:`FCurveTrack`: the marks kept in memory as a plain ``Track``
keeps them, written to F-curves (``fcurve_io``) and the saved data
(``track_paths``) after each change, read back and reconciled when the user
edited the F-curves (``refresh``: an :class:`.track_edits.Edit`), pinned once
edited. The whole design is told in ``bridge/fcurve_tracks.py``. It must not
restore checkpoints or touch a session's state: an edit is handed to the
owning Session (``Session.take_edits``), which does that.
"""

from __future__ import annotations

from bisect import bisect_right

import bpy
import numpy as np

from ..tracks.interp import spline_value
from ..tracks.track import Track, norm_key
from ..tracks.vectorized import bezier_handles
from . import compat
from .fcurve_io import (F32, FREE, IP_BEZIER, IP_CONSTANT, IP_LINEAR, Curve, accmotion_handles,
                        flat_handles, read_curve, write_curve)
from .running import live_track
from .track_displays import refresh_displays
from .track_edits import Edit
from .track_paths import (ACCMOTION, KINDS, LINEAR, SPLINE, ensure_property, group_name, meta,
                          value_path)


# --------------------------------------------------------------------------
# The track


class FCurveTrack(Track):
    """A :class:`Track` whose marks are keyframes of F-curves of a scene.

    ``factory`` is the :class:`TrackFactory` of the running program that owns
    the track, or None for a *detached* track (the Graph Editor's tools on a
    file whose program is not running). ``readonly`` tracks (for drawing
    panels) read the F-curves and never write.
    """

    def __init__(self, name, scene, prog, factory=None, readonly=False):
        Track.__init__(self, name)
        self.scene_name = scene.name
        self.prog = str(prog)
        self.factory = factory
        self.readonly = readonly
        self.path = value_path(self.prog, self.name)
        self._kind = SPLINE
        self._kind_fixed = False
        self._manual = {}            # key -> (hl dx, hl dy, hr dx, hr dy, lt, rt, ip)
        self._written = None         # [Curve or None]: what the F-curves hold
        self._nc = 0                 # F-curves written (an emptied track keeps them)
        self._dirty = False          # marks not written yet (top level)
        self._edited = False
        self._hold = False
        self._held_warned = False
        self.reach = 0.0             # how far ahead of a cycle's t it was read
        self.queried = False         # a tk* query read it while playing
        self.read_in_top = False     # the program's top level read it
        self._off = self._saved_offset(scene)   # frame of track time 0
        self._load(scene)
        if factory is not None and float(factory.session.frame0) != self._off:
            # the program runs with another frame0: its keyframes move along
            self._off = float(factory.session.frame0)
            if self._keys and not readonly:
                self._store(scene)
        self._hold = factory is not None and self._edited

    # ------------------------------------------------- track time and frames
    def _saved_offset(self, scene):
        data = meta(scene, self.prog, self.name)
        if data is not None:
            return float(data.get("frame0", 0.0))     # (older files: key k at k)
        if self.factory is not None:
            return float(self.factory.session.frame0)
        binding = (scene.get("script_sessions") or {}).get(self.prog)
        if binding is not None and "frame0" in binding:
            return float(binding["frame0"])
        return float(scene.frame_start)

    @property
    def frame_offset(self):
        """The frame where track time 0 sits (the program's ``frame0``)."""
        return self._off

    def frame_of(self, key):
        """The Graph Editor frame of track time ``key``."""
        return float(key) + self._off

    def key_of(self, frame):
        """The track time of Graph Editor frame ``frame``."""
        return float(frame) - self._off

    # ------------------------------------------------------------ basics
    @property
    def scene(self):
        return bpy.data.scenes.get(self.scene_name)

    @property
    def version(self):
        return self._version

    @property
    def kind(self):
        return self._kind

    @property
    def edited(self):
        """True once the user edited the track (it is pinned)."""
        return self._edited

    @property
    def manual_keys(self):
        """Keys whose handles the user set (they are not in TCB mode)."""
        return sorted(self._manual)

    def _ncurves(self):
        return max(self.nvalues, 1, self._nc)

    def curve(self, i=0, scene=None):
        """The F-curve of value ``i`` (None if it does not exist)."""
        if self._dirty:
            self.flush()
        scene = scene or self.scene
        return None if scene is None else compat.find_fcurve(scene, self.path, i)

    def flush(self):
        """Write marks that wait for the end of the top level."""
        if self._dirty:
            self._dirty = False
            factory, self.factory = self.factory, None
            try:
                self._store()
            finally:
                self.factory = factory

    def curves(self, scene=None):
        scene = scene or self.scene
        return [self.curve(i, scene) for i in range(self._ncurves())]

    # ------------------------------------------------------ storage hooks
    def _read(self):
        return self._keys, self._vals

    # the marks are kept in memory as by a plain Track (its hooks edit them);
    # each change is then written to the F-curves by _store()
    def _write(self, key, values):
        if self._hold:
            return self._drop()
        Track._write(self, key, values)
        self._store()

    def _erase(self, key):
        if self._hold:
            return self._drop()
        n = self.nvalues
        Track._erase(self, key)
        self._manual.pop(key, None)
        if not self._keys:
            self._declared = n
        self._store()

    def _write_all(self, keys, values, nvalues):
        if self._hold:
            return self._drop()
        Track._write_all(self, keys, values, nvalues)
        present = set(self._keys)
        self._manual = {k: v for k, v in self._manual.items() if k in present}
        self._store()

    def insert(self, key, values):
        if self._hold:
            self._drop()
            return norm_key(key)
        return Track.insert(self, key, values)

    def delete(self, key):
        if self._hold:
            self._drop()
            return float(key) + 0.0
        return Track.delete(self, key)

    def _drop(self):
        """A write of the program's top level to a pinned track: not applied."""
        if not self._held_warned and self.factory is not None:
            self._held_warned = True
            self.factory.rt.warn(
                f"track '{self.name}' keeps the marks edited in the Graph Editor: the "
                "program's changes to it at the top level are not applied (Revert in the "
                "Graph Editor's Track panel gives the track back to the program)")

    # ------------------------------------------------------ kind, reading
    def set_kind(self, kind):
        """Show the track as ``kind`` (the marks do not change)."""
        if kind not in KINDS:
            raise ValueError(kind)
        if kind == self._kind:
            return
        self._kind = kind
        if kind != SPLINE:
            self._manual.clear()
        if not self.readonly:
            self._store()

    def _observe(self, kind, t, factory):
        """An interpolating built-in (``t`` not None) or a query read the track."""
        if kind is not None and not self._kind_fixed:
            self._kind_fixed = True
            self.set_kind(kind)
        if factory.top_level:
            self.read_in_top = True
        elif t is None:
            self.queried = True
        else:
            ahead = t - factory.session.done
            if ahead > self.reach:
                self.reach = ahead

    def manual_spline(self, t):
        """``spline(trk, t)`` of a track with manual keys: the F-curve itself on
        the segments beside a manual key, the Kochanek-Bartels curve elsewhere."""
        keys = self._keys
        if len(keys) > 1 and keys[0] <= t < keys[-1]:
            i = bisect_right(keys, t) - 1
            if keys[i] in self._manual or keys[i + 1] in self._manual:
                fc = self.curve(0)
                if fc is not None:
                    return float(fc.evaluate(t + self._off))
        return spline_value(self, t)

    def manual_mask(self, times):
        """Which of ``times`` (an array) lie on a segment beside a manual key."""
        times = np.asarray(times, float)
        keys = self._keys
        if not self._manual or len(keys) < 2:
            return np.zeros(times.shape, bool)
        k = np.asarray(keys)
        seg = np.searchsorted(k, times, side="right") - 1
        inside = (seg >= 0) & (seg < len(k) - 1)
        manual = np.array([key in self._manual for key in keys])
        beside = np.zeros(len(k), bool)
        beside[:-1] = manual[:-1] | manual[1:]
        return inside & beside[np.clip(seg, 0, len(k) - 1)]

    # ------------------------------------------------------------ arrays
    def curve_arrays(self):
        """The :class:`Curve` each F-curve should hold for the current marks."""
        keys, vals = self._keys, self._vals
        n = len(keys)
        nv = self.nvalues
        x = np.asarray(keys, float) + self._off          # frames
        V = np.asarray(vals, float).reshape(n, nv) if n else np.zeros((0, nv))
        x32 = x.astype(F32)
        out = []
        for i in range(max(nv, 1)):
            y = V[:, i] if nv else np.zeros(n)
            left, right = flat_handles(x, y)
            lt = np.full(n, FREE, np.int32)
            rt = np.full(n, FREE, np.int32)
            ip = np.full(n, IP_CONSTANT, np.int32)
            if n and nv and self._kind == LINEAR:
                ip[:] = IP_LINEAR
            elif n and nv and self._kind == SPLINE and i == 0:
                ip[:] = IP_BEZIER
                left, right = bezier_handles(self)          # (in track time)
                left[:, 0] += self._off
                right[:, 0] += self._off
                for j, key in enumerate(keys):
                    m = self._manual.get(key)
                    if m is not None:
                        left[j] = (x32[j] + m[0], y[j] + m[1])
                        right[j] = (x32[j] + m[2], y[j] + m[3])
                        lt[j], rt[j], ip[j] = m[4], m[5], m[6]
            elif n and self._kind == ACCMOTION and i % 3 == 0 and i + 2 < nv:
                left, right = accmotion_handles(x, y, V[:, i + 1], V[:, i + 2])
                ip[:] = IP_BEZIER
            out.append(Curve(x32.copy(), y.astype(F32), left.astype(F32),
                             right.astype(F32), lt, rt, ip))
        return out

    # ------------------------------------------------------------ writing
    def _store(self, scene=None):
        """Write the marks to the F-curves and the saved data (our own write).
        While the program's top level runs, the write waits for :meth:`flush`
        (the first seek, or any read of the F-curves), so a loop of tkinsert
        costs one write."""
        self._version += 1
        if self.readonly:
            return
        if self.factory is not None and self.factory.top_level:
            self._dirty = True
            return
        self._dirty = False
        scene = scene or self.scene
        if scene is None:
            return
        data = meta(scene, self.prog, self.name, create=True)
        group = group_name(scene, self.prog, self.name, data)
        arrays = self.curve_arrays()
        m = len(arrays)
        old = int(data.get("ncurves", m))
        if not self._keys and old > m:
            # an emptied track keeps its (empty) F-curves: their channels stay
            arrays += [arrays[0]] * (old - m)
            m = old
        ensure_property(scene, self.prog, self.name, m)
        written = []
        for i, c in enumerate(arrays):
            fc = self.curve(i, scene)
            if fc is None:
                fc = compat.new_fcurve(scene, self.path, index=i, group=group)
                fc.extrapolation = "CONSTANT"
                fc.hide = self._kind == SPLINE and i > 0
            write_curve(fc, c)
            written.append(read_curve(fc))
        for i in range(m, old):
            fc = self.curve(i, scene)
            if fc is not None:
                compat.remove_fcurve(scene, fc)
        if self._manual and written:
            w = written[0]   # Blender recomputes AUTO / ALIGNED handles: keep its
            for j, key in enumerate(self._keys):   # positions as the offsets
                if key in self._manual:
                    self._manual[key] = (
                        float(w.hl[j, 0] - w.x[j]), float(w.hl[j, 1] - w.y[j]),
                        float(w.hr[j, 0] - w.x[j]), float(w.hr[j, 1] - w.y[j]),
                        int(w.lt[j]), int(w.rt[j]), int(w.ip[j]))
        self._written = written
        self._nc = m
        self._save(data, m)
        if data.get("derived") or data.get("paths"):
            refresh_displays(self, scene)

    def _save(self, data, ncurves):
        data["kind"] = self._kind
        data["edited"] = int(self._edited)
        data["nvalues"] = self.nvalues
        data["ncurves"] = ncurves
        data["keys"] = [float(k) for k in self._keys]
        data["values"] = [float(v) for vs in self._vals for v in vs]
        data["manual"] = [float(x) for k, m in sorted(self._manual.items())
                          for x in (k, *m)]
        data["frame0"] = self._off

    def set_edited(self, edited):
        """Pin (True) or unpin the track; saved at once."""
        self._edited = bool(edited)
        if not self.readonly and self.scene is not None:
            data = meta(self.scene, self.prog, self.name, create=True)
            data["edited"] = int(self._edited)

    # ------------------------------------------------------------ reading
    def _read_curves(self, scene):
        return [None if fc is None else read_curve(fc) for fc in self.curves(scene)]

    def _load(self, scene):
        """Take the saved marks, then whatever the F-curves say now."""
        data = meta(scene, self.prog, self.name, create=not self.readonly)
        if data is not None:
            kind = data.get("kind", SPLINE)
            self._kind = kind if kind in KINDS else SPLINE
            self._edited = bool(data.get("edited", 0))
            self._nc = int(data.get("ncurves", 0))
            n = int(data.get("nvalues", 0))
            keys = [float(k) for k in data.get("keys", [])]
            flat = [float(v) for v in data.get("values", [])]
            if len(flat) == len(keys) * n:
                self._keys = keys
                self._vals = [tuple(flat[j * n:(j + 1) * n]) for j in range(len(keys))]
                self._declared = n
            manual = [float(v) for v in data.get("manual", [])]
            for j in range(0, len(manual) - 7, 8):
                if manual[j] in set(self._keys):
                    m = manual[j + 1:j + 8]
                    self._manual[manual[j]] = (*m[:4], int(m[4]), int(m[5]), int(m[6]))
        cur = self._read_curves(scene)
        if all(c is None for c in cur) and not self._keys:
            self._written = cur
            return
        expected = self.curve_arrays()
        if all(c is not None and c.same(e) for c, e in zip(cur, expected)):
            self._written = cur
            return
        # the F-curves were edited while nobody watched (or the data is gone)
        self._written = expected
        self._take(cur, scene)

    def refresh(self):
        """Take in an edit of the F-curves; returns the :class:`Edit` (falsy
        when the F-curves hold what we wrote)."""
        self.flush()
        scene = self.scene
        if scene is None:
            return None
        cur = self._read_curves(scene)
        written = self._written or []
        if len(written) == len(cur) and all(
                (c is None and w is None) or (c is not None and c.same(w))
                for c, w in zip(cur, written)):
            return None
        return self._take(cur, scene)

    def _take(self, cur, scene):
        old = list(zip(self._keys, self._vals))
        old_manual = dict(self._manual)
        keys, vals, manual = self._reconcile(cur, scene)
        self._keys, self._vals, self._manual = keys, vals, manual
        edit = Edit(old, list(zip(keys, vals)), old_manual, manual, self.nvalues)
        if edit:
            self._edited = True
        self._store(scene)
        return edit

    def _reconcile(self, cur, scene):
        """New marks from the F-curves ``cur``, against the cached marks."""
        nv = self.nvalues
        c0 = cur[0] if cur else None
        if c0 is None or not len(c0):
            return [], [], {}
        c0 = c0.sorted()
        x = c0.x
        old_keys, old_vals = self._keys, self._vals
        old32 = (np.asarray(old_keys, float) + self._off).astype(F32)   # their frames
        if len(x) == len(old_keys):
            src = np.arange(len(x))          # the same keyframes, maybe moved
        else:                                # keys added or deleted: match frames
            src = np.full(len(x), -1)
            if len(old32):
                pos = np.minimum(np.searchsorted(old32, x), len(old32) - 1)
                hit = old32[pos] == x
                src[hit] = pos[hit]
        attrs = [None] + [None if c is None else dict(zip(c.x.tolist(), c.y.tolist()))
                          for c in cur[1:]]
        w0 = self._written[0] if self._written else None
        if w0 is None or len(w0) != len(x) or not np.array_equal(w0.x, x):
            # keys were added, deleted or moved: Blender reshapes the handles of
            # their neighbours itself (an insert keeps the curve's shape), so
            # moved handles say nothing; only a drag of handles keeps the frames
            w0 = None
        keys, vals, manual = [], [], {}
        for j, xj in enumerate(x.tolist()):
            o = int(src[j])
            key = old_keys[o] if o >= 0 and float(old32[o]) == xj else xj - self._off
            row = []
            for i in range(nv):
                if i == 0:
                    y = float(c0.y[j])
                else:
                    d = attrs[i] if i < len(attrs) else None
                    y = None if d is None else d.get(xj)
                    if y is None and d is not None and o >= 0:
                        y = d.get(float(old32[o]))
                prev = old_vals[o][i] if o >= 0 else None
                if y is None:
                    y = prev if prev is not None else self._default(i, xj, scene)
                elif prev is not None and (float(F32(prev)) == y or (y != y and prev != prev)):
                    y = prev
                row.append(float(y))
            keys.append(key + 0.0)
            vals.append(tuple(row))
            if self._kind == SPLINE and nv:
                if self._is_manual(c0, j, o, w0):
                    manual[key] = (
                        float(c0.hl[j, 0] - xj), float(c0.hl[j, 1] - c0.y[j]),
                        float(c0.hr[j, 0] - xj), float(c0.hr[j, 1] - c0.y[j]),
                        int(c0.lt[j]), int(c0.rt[j]), int(c0.ip[j]))
        return keys, vals, manual

    def _is_manual(self, c0, j, o, w0):
        if o < 0:
            return False                     # a new key (any handle type): TCB
        if c0.lt[j] != FREE or c0.rt[j] != FREE or c0.ip[j] != IP_BEZIER:
            return True
        was = self._keys[o] in self._manual
        if w0 is not None and w0.y[o] == c0.y[j]:
            # no key moved and this one kept its value: handles that moved were
            # moved by hand
            return was or not (np.array_equal(w0.hl[o], c0.hl[j])
                               and np.array_equal(w0.hr[o], c0.hr[j]))
        return was                           # a moved key takes its handles along

    def _default(self, i, frame, scene):
        """Value ``i`` of a mark the user added on the value F-curve."""
        if self._kind == SPLINE and i <= 3:
            return 0.0                       # a new key is a plain (T = C = B = 0) key
        fc = self.curve(i, scene)
        return 0.0 if fc is None or not len(fc.keyframe_points) else float(fc.evaluate(frame))

    # ---------------------------------------------------- edits by the user
    def user_replace(self, marks, nvalues=None, tcb_keys=()):
        """Make ``marks`` the track's marks as an edit of the user's: the track
        is pinned and the session recomputes. ``tcb_keys`` return to TCB mode.
        Returns the :class:`Edit`."""
        pending = self.refresh()
        if pending:
            self.tell_session(pending)
        old = self.marks()
        old_manual = dict(self._manual)
        pairs = sorted((norm_key(k), tuple(float(v) for v in vs)) for k, vs in marks)
        if nvalues is None:
            nvalues = len(pairs[0][1]) if pairs else self.nvalues
        self._keys = [k for k, _ in pairs]
        self._vals = [v for _, v in pairs]
        self._declared = nvalues
        present = set(self._keys)
        drop = set(tcb_keys)
        self._manual = {k: v for k, v in self._manual.items()
                        if k in present and k not in drop}
        self._edited = True
        self._store()
        edit = Edit(old, self.marks(), old_manual, self._manual, nvalues)
        if edit:
            self.tell_session(edit)
        return edit

    def tell_session(self, edit):
        """Tell the running program whose track this is about ``edit`` (the
        Session drops the checkpoints it made stale and shows the frame
        again). A detached track's F-curves are the running program's track's
        too: that track takes them in first."""
        track, factory = self, self.factory
        if factory is None:
            live = live_track(self.scene, self.prog, self.name) if self.scene else None
            if live is None or live is self or live.factory is None:
                return
            edit = live.refresh() or edit
            track, factory = live, live.factory
        factory.session.take_edits([(track, edit)])

    def __repr__(self):
        return "<FCurve" + Track.__repr__(self)[1:]
