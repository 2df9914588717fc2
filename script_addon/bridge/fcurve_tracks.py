"""Script tracks as F-curves: inside Blender the F-curve is the truth (SPEC §12).

Where a track lives
    Every global track of a program run in Blender is a set of F-curves of
    the **scene** the program is bound to: one F-curve per mark value, in an
    F-curve group named after the track. The F-curves animate a float array
    custom property of the scene, ``scene["script_tracks"][PROGRAM][TRACK]``,
    so their data path is ``["script_tracks"]["hello.s"]["px"]`` with array
    index *i* for mark value *i* (they resolve, so the Graph Editor shows them
    as valid channels). Each mark is a keyframe: x = the frame where a
    program started at the timeline's first frame reads the key, y = value.
    That is ``frame0 + key`` (SPEC §6: cycle n is frame ``frame0 + n``, and a
    script reads ``tkget(trk, t)`` with ``t == n``), so scrubbing to a key's
    frame shows the object at that key's value; marks themselves, the
    built-ins and ``.trk`` files keep track times. ``frame0`` is the program's
    binding's (the scene's ``frame_start`` when it ran), saved with the track
    as ``frame0``; F-curves saved without it (older files) have key k at
    frame k and are moved when their program runs.

    Why the scene: the Graph Editor lists a scene's own animation whatever is
    selected ("Only Show Selected", on by default, filters objects only) and
    nothing has to be added to the view layer, the viewport or the render.
    An object (an Empty) would show only while it is visible and selected.

What is saved with the .blend (``scene["script_track_data"][PROGRAM][TRACK]``)
    ``kind`` (SPLINE, LINEAR or ACCMOTION: how the F-curves interpolate),
    ``edited`` (1 once the user edited the track: it is *pinned*, see below),
    ``nvalues``, the exact double ``keys`` and ``values`` (F-curves store
    float32; a double is used only while its float32 rounding is what the
    F-curve holds, so ``tkget(px, 0.1, 0)`` stays exactly 0.1 while an edited
    value is the F-curve's), ``manual`` (keys whose handles the user set),
    ``frame0`` (the frame of key 0) and ``group``.

Interpolation kinds
    The first interpolating built-in called on a track in a run sets its kind
    (``spline``/``mkspline``: SPLINE, ``linear``: LINEAR, ``accmotion``:
    ACCMOTION); a new track is SPLINE. SPLINE: value 0 is a BEZIER F-curve
    with FREE handles at one third of each interval computed from the marks'
    tension, continuity and bias (values 1..3, CONSTANT F-curves, hidden at
    first), so it evaluates to the Kochanek-Bartels curve. LINEAR: every
    value is a LINEAR F-curve. ACCMOTION: ``x0`` of each group is a Bezier
    F-curve whose segments are exactly the marks' parabolas (between marks;
    past the last mark the F-curve holds), ``v0`` and ``a`` are CONSTANT. The
    built-ins always compute from the marks, in double.

Edits flow back
    :meth:`FCurveTrack.refresh` compares the F-curves with what they held
    after our last write (a read-back of keys, handles, handle types and
    interpolation). A difference is the user's edit: the marks are taken from
    the value F-curve (its keyframes are the marks; the other F-curves give
    the mark's other values at the same frame), the track is normalised (the
    handles of TCB keys re-derived) and pinned, and the session is told (its
    checkpoints from the first affected cycle are dropped). Refreshes happen
    at the start of every :meth:`Session.seek` (see :func:`before_seek`),
    after every depsgraph update that touched an Action or a Scene (a
    Graph Editor edit) unless a modal transform is running, and after undo
    (those two from the handlers of :mod:`script_addon.bridge.handlers`).
    Between refreshes ``version`` is a plain counter: ``spline()`` stays O(1).

Manual handles
    A SPLINE key whose handle types are not FREE/FREE, whose interpolation is
    not BEZIER, or whose handles the user moved (the key itself unmoved) leaves
    TCB mode: its handles are the user's and are kept; ``spline()`` evaluates
    the F-curve on the two segments beside it. :func:`track_tools.use_tcb`
    brings it back.

Pinning
    When a program runs again its tracks start empty (SPEC §2). A track the
    user edited instead keeps its marks when the program runs again or the
    .blend is reopened: while the program's top level runs, its writes to a
    pinned track are dropped (logged once). Writes while playing still apply.
    :func:`track_tools.revert` unpins and runs the program again.

Writes of the top level wait until the first seek (:meth:`FCurveTrack.flush`),
so a loop of ``tkinsert`` writes the F-curves once. No bpy object is kept
between calls (undo and file loading free them): F-curves are found again by
data path each time. See docs/tracks_blender.md.
"""

from __future__ import annotations

import math
import re
from bisect import bisect_right

import bpy
import numpy as np

from ..runtime.data import track_named
from ..tracks.interp import spline_value
from ..tracks.track import Track, norm_key
from ..tracks.vectorized import bezier_handles
from . import compat

PROP_VALUES = "script_tracks"
PROP_DATA = "script_track_data"

SPLINE, LINEAR, ACCMOTION = "SPLINE", "LINEAR", "ACCMOTION"
KINDS = (SPLINE, LINEAR, ACCMOTION)
#: Derived (read-only) curves a track can show, see :mod:`.track_tools`.
DERIVED = ("velocity", "acceleration", "motion")

F32 = np.float32


def _enum(prop, ident):
    return bpy.types.Keyframe.bl_rna.properties[prop].enum_items[ident].value


FREE = _enum("handle_left_type", "FREE")
IP_CONSTANT = _enum("interpolation", "CONSTANT")
IP_LINEAR = _enum("interpolation", "LINEAR")
IP_BEZIER = _enum("interpolation", "BEZIER")


# --------------------------------------------------------------------------
# Data paths


def value_path(prog, name):
    """Data path of the F-curves of track ``name`` of program ``prog``."""
    esc = bpy.utils.escape_identifier
    return f'["{PROP_VALUES}"]["{esc(str(prog))}"]["{esc(str(name))}"]'


def derived_path(prog, name, what):
    """Data path of a derived curve (``what`` in :data:`DERIVED`)."""
    return value_path(prog, f"{name}:{what}")


_PATH = re.compile(r'\["' + PROP_VALUES + r'"\]\["((?:[^"\\]|\\.)*)"\]\["((?:[^"\\]|\\.)*)"\]\Z')


def parse_path(path):
    """``(prog, track, what)`` of one of our data paths (``what`` is None for a
    track's own F-curves, else the derived curve), or None."""
    m = _PATH.match(path or "")
    if m is None:
        return None
    unesc = bpy.utils.unescape_identifier
    prog, name = unesc(m.group(1)), unesc(m.group(2))
    what = None
    base, sep, tail = name.rpartition(":")
    if sep and tail in DERIVED:
        name, what = base, tail
    return prog, name, what


# --------------------------------------------------------------------------
# Scene storage: the animated property and the saved track data


def _child(group, key, create):
    value = group.get(key)
    if value is None and create:
        group[key] = {}
        value = group[key]
    return value


def meta(scene, prog, name, create=False):
    """The saved data of a track (an ID property group), or None."""
    root = scene.get(PROP_DATA)
    if root is None:
        if not create:
            return None
        scene[PROP_DATA] = {}
        root = scene[PROP_DATA]
    progs = _child(root, str(prog), create)
    if progs is None:
        return None
    data = progs.get(str(name))
    if data is None and create:
        progs[str(name)] = {"kind": SPLINE, "edited": 0, "nvalues": 0}
        data = progs[str(name)]
    return data


def track_names(scene):
    """``(prog, name)`` of every track saved in ``scene``, in order."""
    root = scene.get(PROP_DATA)
    if root is None:
        return []
    return [(prog, name) for prog in root.keys() for name in root[prog].keys()]


def ensure_property(scene, prog, name, length):
    """Make the animated property an array of ``length`` floats (0 for a scalar
    property, which derived curves use)."""
    root = scene.get(PROP_VALUES)
    if root is None:
        scene[PROP_VALUES] = {}
        root = scene[PROP_VALUES]
    group = _child(root, str(prog), True)
    current = group.get(str(name))
    if length == 0:
        if not isinstance(current, float):
            group[str(name)] = 0.0
        return
    if current is None or isinstance(current, (float, int)) or len(current) != length:
        group[str(name)] = [0.0] * length


def _group_name(scene, prog, name, data):
    """The F-curve group of a track: its name, or ``name (prog)`` when another
    program of the scene already shows a track with that name."""
    group = data.get("group")
    if group:
        return group
    taken = set()
    for other, other_name in track_names(scene):
        if other != prog and other_name == name:
            got = meta(scene, other, other_name)
            if got is not None and got.get("group"):
                taken.add(got["group"])
    group = name if name not in taken else f"{name} ({prog})"
    data["group"] = group
    return group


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


# --------------------------------------------------------------------------
# An edit, as the session needs it


class Edit:
    """The difference between two mark lists (and manual-handle sets)."""

    def __init__(self, old, new, old_manual=None, new_manual=None, nvalues=None):
        om, nm = dict(old), dict(new)
        old_manual, new_manual = old_manual or {}, new_manual or {}
        self.new = list(new)
        self.nvalues = nvalues
        self.removed = [k for k in om if k not in nm]
        self.changed = {k: v for k, v in nm.items() if om.get(k) != v}
        self.handles = {k for k in set(old_manual) | set(new_manual)
                        if old_manual.get(k) != new_manual.get(k)}
        touched = set(self.removed) | set(self.changed) | self.handles
        if not touched:
            self.affected_from = math.inf
        else:
            keys = sorted(set(om) | set(nm))
            i = keys.index(min(touched))
            # a key's tangent depends on its neighbours: the spline changes from
            # two marks before the first changed one (holds before the first key)
            self.affected_from = keys[i - 2] if i >= 2 else -math.inf

    def __bool__(self):
        return self.affected_from != math.inf

    def apply_to(self, track):
        """Apply the edit to another copy of the track (a checkpoint's)."""
        marks = dict(track.marks())
        for k in self.removed:
            marks.pop(k, None)
        marks.update(self.changed)
        counts = {len(v) for v in marks.values()}
        if len(counts) > 1:
            track.replace_all(self.new, self.nvalues)
            return
        n = counts.pop() if counts else self.nvalues
        track.replace_all(marks.items(), n)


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
        group = _group_name(scene, self.prog, self.name, data)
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
            from . import track_tools
            track_tools.refresh_displays(self, scene)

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
            apply_edit(self, pending)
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
            apply_edit(self, edit)
        return edit

    def __repr__(self):
        return "<FCurve" + Track.__repr__(self)[1:]


# --------------------------------------------------------------------------
# Programs: the factory, the built-ins that tell a track how it is used


class TrackFactory:
    """Creates the :class:`FCurveTrack` of every ``track`` global of a session."""

    def __init__(self, session, rt):
        self.session = session
        self.rt = rt
        self.tracks = {}
        self.top_level = True        # until the first seek

    def __call__(self, name):
        scene = self.session.scene
        if scene is None:
            return Track(name)
        track = FCurveTrack(name, scene, self.session.key, factory=self)
        if not track.edited and (len(track) or track._declared):
            # a track starts empty (SPEC §2): what an earlier run left goes,
            # unless the user edited it (pinned)
            track._write_all([], [], None)
        self.tracks[name] = track
        return track

    def begin_play(self):
        self.top_level = False
        for track in self.tracks.values():
            track._hold = False
            track.flush()


_INTERPOLATING = {"linear": LINEAR, "accmotion": ACCMOTION}
_QUERIES = ("tkkey", "tklast", "tkprev", "tknext", "tkget")
#: read the track at a time, like the interpolating ones, without fixing its kind
_DERIVATIVES = ("dspline", "ddspline", "dlinear", "daccmotion")


def _interpolating(fn, kind, factory):
    session = factory.session

    def call(trk, t, *rest):
        if trk.__class__ is FCurveTrack:
            if trk._kind_fixed and not factory.top_level:
                ahead = t - session.done
                if ahead > trk.reach:
                    trk.reach = ahead
            else:
                trk._observe(kind, t, factory)
        return fn(trk, t, *rest)
    return call


def _spline(fn, factory):
    session = factory.session

    def spline(trk, t):
        if trk.__class__ is FCurveTrack:
            if trk._kind_fixed and not factory.top_level:
                ahead = t - session.done
                if ahead > trk.reach:
                    trk.reach = ahead
            else:
                trk._observe(SPLINE, t, factory)
            if trk._manual:
                return trk.manual_spline(t)
            return spline_value(trk, t)
        return fn(trk, t)
    return spline


def _mkspline(fn, factory):
    def call(trk):
        if trk.__class__ is FCurveTrack:
            trk._observe(SPLINE, None, factory)
        return fn(trk)
    return call


def _reading(fn, factory):
    def call(trk, t, *rest):
        if trk.__class__ is FCurveTrack:
            trk._observe(None, t, factory)
        return fn(trk, t, *rest)
    return call


def _query(fn, factory):
    def call(trk, *args):
        if trk.__class__ is FCurveTrack:
            trk._observe(None, None, factory)
        return fn(trk, *args)
    return call


def attach(session, rt):
    """Give ``rt`` F-curve tracks (``rt.track_factory``) and the built-ins that
    learn how each track is used. Called by :class:`Session` for each run."""
    factory = TrackFactory(session, rt)
    rt.track_factory = factory
    G = rt.G
    for name, kind in _INTERPOLATING.items():
        fn = G.get("b_" + name)
        if fn is not None:
            G["b_" + name] = _interpolating(fn, kind, factory)
    for name, wrap in (("spline", _spline), ("mkspline", _mkspline)):
        fn = G.get("b_" + name)
        if fn is not None:
            G["b_" + name] = wrap(fn, factory)
    for name in _QUERIES:
        fn = G.get("b_" + name)
        if fn is not None:
            G["b_" + name] = _query(fn, factory)
    for name in _DERIVATIVES:
        fn = G.get("b_" + name)
        if fn is not None:
            G["b_" + name] = _reading(fn, factory)
    return factory


def factory_of(session):
    f = getattr(getattr(session, "rt", None), "track_factory", None)
    return f if isinstance(f, TrackFactory) else None


# --------------------------------------------------------------------------
# Telling the session


_BUSY = set()


def before_seek(session):
    """Called at the start of every :meth:`Session.seek`: the top level is over
    (pinned tracks take writes again) and edits of the F-curves are taken in
    before the seek picks its checkpoint."""
    f = factory_of(session)
    if f is None:
        return
    if f.top_level:
        f.begin_play()
    if not transforming():
        refresh_session(session, reseek=False)


def refresh_session(session, reseek=True):
    """Refresh every track of ``session``; recompute what the edits changed.
    ``reseek`` shows the current frame again (not wanted inside a seek)."""
    f = factory_of(session)
    if f is None or id(session) in _BUSY:
        return []
    _BUSY.add(id(session))
    try:
        edits = []
        for track in list(f.tracks.values()):
            edit = track.refresh()
            if edit:
                edits.append((track, edit))
        if edits:
            _apply(session, edits, reseek)
        return edits
    finally:
        _BUSY.discard(id(session))


def apply_edit(track, edit):
    """Session effects of an edit of one track (tools, user_replace)."""
    f = track.factory
    if f is None:
        live = live_track(track.scene, track.prog, track.name) if track.scene else None
        if live is None or live is track:
            return
        edit = live.refresh() or edit    # the live track takes the F-curves in
        f = live.factory
        track = live
    session = f.session
    if id(session) in _BUSY:
        return
    _BUSY.add(id(session))
    try:
        _apply(session, [(track, edit)], reseek=True)
    finally:
        _BUSY.discard(id(session))


def first_cycle(track, edit):
    """The number of cycles whose checkpoints stay valid after ``edit``.

    Key ``k`` of a track that is read at a cycle's own ``t`` (or up to
    ``track.reach`` frames ahead of it) is first read in cycle ``k - reach +
    1``; a track a tk* query read while playing may be read anywhere (0)."""
    if track.queried:
        return 0
    x = edit.affected_from - max(0.0, track.reach)
    if not math.isfinite(x):
        return 0
    return max(0, math.floor(x))


def _apply(session, edits, reseek):
    from . import session as S
    if session.rt is None or session.paused or S.SESSIONS.get(session.key) is not session:
        return
    if any(track.read_in_top for track, _ in edits):
        session.run()                # the top level read the track: run it again
        return
    after = min(first_cycle(track, edit) for track, edit in edits)
    for track, edit in edits:
        patch_checkpoints(session, track, edit)
    rewind(session, after)
    if reseek and session.scene is not None:
        session.seek(session.scene.frame_current)


def patch_checkpoints(session, track, edit):
    """Apply ``edit`` to the track in every checkpoint, so that restoring one
    keeps the user's edit (restore makes the live track equal to its copy)."""
    for snap in session.checkpoints.values():
        try:
            copy = track_named(snap[0][0], track.name)
        except (TypeError, IndexError, AttributeError, KeyError):
            continue
        if isinstance(copy, Track) and copy is not track:
            edit.apply_to(copy)


def rewind(session, after):
    """Forget the checkpoints past ``after`` cycles; if the state is past
    them, go back to the last valid checkpoint (the next seek runs forward)."""
    session.invalidate(after)
    if session.done > after and session.checkpoints:
        valid = [k for k in session.checkpoints if k <= after]
        if valid:
            k = max(valid)
            session.rt.restore(session.checkpoints[k])
            session.done = k
            if hasattr(session, "_needs_full"):
                session._needs_full = True


# --------------------------------------------------------------------------
# Finding tracks


def live_tracks(scene):
    """The tracks of the programs running on ``scene``."""
    from . import session as S
    out = []
    for sess in S.sessions_of(scene):
        f = factory_of(sess)
        if f is not None:
            out.extend(f.tracks.values())
    return out


def live_track(scene, prog, name):
    if scene is None:
        return None
    for track in live_tracks(scene):
        if track.prog == prog and track.name == name:
            return track
    return None


def get_track(scene, prog, name, readonly=False):
    """The running program's track, else a detached one on the F-curves."""
    live = live_track(scene, prog, name)
    if live is not None:
        return live
    return FCurveTrack(name, scene, prog, readonly=readonly)


def track_of_fcurve(fc, scene, readonly=False):
    """``(track, what)`` of one of our F-curves (``what``: None or a derived
    curve's name), or ``(None, None)``."""
    if fc is None:
        return None, None
    parsed = parse_path(fc.data_path)
    if parsed is None:
        return None, None
    prog, name, what = parsed
    if readonly:
        live = live_track(scene, prog, name)
        if live is None and meta(scene, prog, name) is None:
            return None, None
    return get_track(scene, prog, name, readonly=readonly), what


# --------------------------------------------------------------------------
# Modal edits (bridge/handlers.py takes edits in when none is running)


_MODAL = ("TRANSFORM_OT", "GRAPH_OT", "ACTION_OT", "ANIM_OT", "transform.", "graph.")


def transforming():
    """Whether a modal edit (a Graph Editor transform, a slider) is running:
    edits are taken in when it ends."""
    wm = getattr(bpy.context, "window_manager", None)
    for win in getattr(wm, "windows", ()):
        for op in getattr(win, "modal_operators", ()):
            if op.bl_idname.startswith(_MODAL):
                return True
    return False
