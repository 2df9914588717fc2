"""Baking: what the scripts do, written as ordinary keyframes (SPEC §12).

:func:`bake_session` evaluates a frame range and keys every object property
the scripts set, so the .blend animates, renders (with motion blur) and
travels to a render farm without the add-on:

1. *Evaluate* (:func:`evaluate`). Every frame of the range is reached with
   ``session.seek(frame, sync=False)``, which changes only the pure state,
   and the pure World is recorded (:mod:`.bake_samples`): each node's local
   transform, effective visibility, colour and parent, by Script name. Nothing in Blender is
   written, so a Script error here leaves the scene exactly as it was: the
   error is raised as :class:`BakeError` and the session is put back at the
   scene's current frame.
2. *Write* (:func:`write`). The session is detached from the timeline. Every
   object that existed at some frame of the range gets its Blender object; a
   channel (location, rotation_euler, scale, hide_viewport + hide_render,
   color) is keyed when a script set it (``setobj`` during the range) or its
   value changes over the range, else its one value is written directly;
   in a keyed channel only the components that change get F-curves (all of
   them when none changes). Keys go through :mod:`.compat` (slotted actions in 4.4+/5.x,
   ``action.fcurves`` in 4.2), one per frame, with ``keyframe_points.add`` +
   ``foreach_set``: LINEAR interpolation for transforms and colour (motion
   blur sees the motion between frames), CONSTANT for the hide flags. An
   object is hidden at the frames where it does not exist.

Parents: an object whose parent is the same over the range keeps that
parent and gets local keys; one whose parent changes (``attachobj`` /
``detachobj`` during the range) is unparented and keyed in world space
(decomposed into location, XYZ Euler rotation and scale; a sheared world
matrix loses its shear). The Script camera (when the program has a view) is
keyed too: location, rotation_quaternion and, when they change, the lens,
shift and clipping of its camera data. Actions the bake creates are marked
``script_baked`` with the program key; running the program again removes
them (the scripts drive the objects again).

Owns turning a session's frames into keyframes; it must not write Blender
data before the whole range evaluated without a Script error.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import bpy
import numpy as np
from mathutils import Matrix, Quaternion

from ..errors import ScriptError
from ..scene.transforms import local_matrix
from . import camera as _camera
from . import compat
from . import session as S
from .bake_samples import Recorder, Series
from .mirror import PROP_ADOPTED, PROP_BAKED

GROUP = "Object Transforms"
_INTERP = {e.identifier: e.value
           for e in bpy.types.Keyframe.bl_rna.properties["interpolation"].enum_items}
LINEAR = _INTERP["LINEAR"]
CONSTANT = _INTERP["CONSTANT"]


class BakeError(Exception):
    """A bake that could not run; ``error`` is the Script error, if any."""

    def __init__(self, message, error=None):
        super().__init__(message)
        self.error = error


@dataclass
class Evaluation:
    """What :func:`evaluate` found over ``frame_start..frame_end``."""

    frame_start: int
    frame_end: int
    samples: dict                  # Script name -> Sample
    touched: set                   # (Script name, attribute) set by setobj
    views: list                    # per frame: blender_camera_params or None
    cycles: int = 0                # cycles run to evaluate the range
    timings: dict = field(default_factory=dict)  # phase -> seconds (see bake_session)


@dataclass
class BakeResult:
    """What :func:`bake_session` wrote."""

    frame_start: int
    frame_end: int
    objects: dict                  # Script name -> Blender object
    keyed: dict                    # Script name -> keyed data paths
    cycles: int = 0                # cycles run to evaluate the range
    timings: dict = field(default_factory=dict)  # phase -> seconds (see bake_session)


# --------------------------------------------------------------------------
# 1. evaluate (pure)


def evaluate(session, frame_start, frame_end, step=None):
    """An :class:`Evaluation` of ``session`` over the range. Writes nothing
    to Blender. Raises :class:`BakeError` on a Script error, after putting
    the session back at the scene's current frame. ``step(i)``, if given, is
    called with the number of frames evaluated so far (progress)."""
    if session.rt is None:
        raise BakeError(f"'{session.key}' is not running")
    if session.paused:
        err = session.error
        raise BakeError(f"'{session.key}' stopped with an error"
                        + (f": {err.format()}" if err is not None else ""), err)
    world = session.world
    n = frame_end - frame_start + 1
    rec = Recorder(world, n)
    clock = time.perf_counter
    t_start, t_scripts = clock(), 0.0
    saved = (session.paused, session.error, session.error_reported)
    before = session.cycles_run
    touched = world.record(True)
    # the session is detached after a bake: checkpoints past the ones it has
    # would never be used (on an error it goes back to the current frame)
    every, session.checkpoint_every = session.checkpoint_every, 1 << 62
    failed = None
    views = [None] * n
    size = None
    last_sig, last_params = None, None
    try:
        for i in range(n):
            t0 = clock()
            ok = session.seek(frame_start + i, sync=False)
            t_scripts += clock() - t0
            if not ok:
                failed = session.error
                break
            if session.waiting is not None:   # a wait nobody answered: no frames past it
                failed = session.waiting
                failed.message = (f"the program waits for '{failed.name}' at frame "
                                  f"{session.frame0 + failed.cycle}: answer it, then bake")
                break
            rec.frame(i)
            if step is not None:
                step(i + 1)
            view = session.rt.view
            if view is not None:
                sig = _camera.signature(view)
                if sig != last_sig:
                    if size is None:
                        size = _camera.render_size(session.scene.render)
                    last_sig, last_params = sig, view.blender_camera_params(size)
                views[i] = last_params
    finally:
        world.record(False)
        session.checkpoint_every = every
    cycles = session.cycles_run - before
    if failed is not None or session.paused:
        # put the session back where the scene shows it; Blender was not touched
        session.paused, session.error, session.error_reported = saved
        scene = session.scene
        if scene is not None:
            session.seek(scene.frame_current, sync=False)
        msg = failed.format() if isinstance(failed, ScriptError) else str(failed)
        raise BakeError(msg, failed)
    samples = rec.samples()
    timings = {"scripts": t_scripts, "record": clock() - t_start - t_scripts}
    return Evaluation(frame_start, frame_end, samples, touched, views, cycles, timings)


# --------------------------------------------------------------------------
# 2. write


def _varies(a):
    return bool((a != a[0]).any())


class _Keys:
    """Writes one key per frame of the range into F-curves: the (frame,
    value) buffer and the interpolation lists are made once per bake."""

    def __init__(self, frames):
        n = self.n = len(frames)
        self.co = np.empty(2 * n, dtype=np.float32)
        self.co[0::2] = frames
        # uint8, the type of Blender's BezTriple.ipo: foreach_set copies it
        # straight in (a list, or another int type, goes item by item)
        self.ip = {ip: np.full(n, ip, dtype=np.uint8) for ip in (LINEAR, CONSTANT)}
        self.curves = 0            # F-curves written
        self.seconds = 0.0         # time spent writing them

    def write(self, fc, values, interpolation):
        t0 = time.perf_counter()
        points = fc.keyframe_points
        if len(points):
            points.clear()
        points.add(self.n)
        co = self.co
        co[1::2] = values
        points.foreach_set("co", co)
        points.foreach_set("interpolation", self.ip[interpolation])
        # the keys are in frame order: of FCurve.update() (sort, then the
        # handles) only the handles are left to do
        points.handles_recalc()
        self.curves += 1
        self.seconds += time.perf_counter() - t0


class _ObjectKeys:
    """The keys of one ID: its F-curves are made through one
    :class:`compat.CurveWriter`, created when the first channel is keyed."""

    def __init__(self, id_data, keys):
        self.id_data = id_data
        self.keys = keys
        self.had = _has_action(id_data)
        self._writer = None

    @property
    def writer(self):
        if self._writer is None:
            self._writer = compat.CurveWriter(self.id_data)
        return self._writer

    def one(self, path, index, values, interpolation, group=GROUP):
        self.keys.write(self.writer.curve(path, index, group), values, interpolation)

    def channel(self, path, arr, changes=None, interpolation=LINEAR, group=GROUP):
        """Key ``path`` from ``arr`` (frames x components; ``changes``: which
        components change, a list of bools, if known): the value of the first
        frame is written to the property, and each component that changes
        over the range gets its F-curve (every component when none changes:
        a script set the channel); a component that holds one value gets
        none, and an earlier F-curve of it is removed."""
        first = arr[0]
        setattr(self.id_data, path, first.tolist())
        if changes is None:
            changes = (arr != first).any(axis=0).tolist()
        every = not any(changes)
        for k, changed in enumerate(changes):
            if changed or every:
                self.one(path, k, arr[:, k], interpolation, group)
            elif self.had:
                self.writer.drop(path, k)


def _mark(id_data, keyed, had_action, key):
    """Mark the action the bake made, so that running the program again can
    take the object back."""
    ad = id_data.animation_data
    if keyed and ad is not None and ad.action is not None and not had_action:
        ad.action[PROP_BAKED] = key


def _has_action(id_data):
    ad = id_data.animation_data
    return ad is not None and ad.action is not None


class _WorldMatrices:
    """World matrices of Script objects per frame, from the series."""

    def __init__(self, series, base):
        self.series = series
        self.base = base           # adopted object -> its Blender parent's matrix
        self.cache = {}

    def get(self, name, i):
        key = (name, i)
        m = self.cache.get(key)
        if m is None:
            s = self.series[name]
            m = local_matrix(s.loc[i], s.rot[i], s.scale[i])
            parent = s.parent[i]
            if parent is not None and parent in self.series:
                m = self.get(parent, i) @ m
            elif parent is None and name in self.base:
                m = self.base[name] @ m
            self.cache[key] = m
        return m


def _objects(session, ev):
    """A Blender object for every Script name of the evaluation."""
    world, mirror = session.world, session.mirror
    mirror.sync(world, full=True)
    objects = {}
    for name, s in ev.samples.items():
        node = world.get(name)
        obj = mirror.objects.get(node.id) if node is not None else None
        if obj is None:
            obj = mirror._object_for(world, s.node)
        if obj is not None:
            objects[name] = obj
    return objects


def _parents(objects, series):
    """Parent objects whose parent is fixed; unparent the others. Returns
    (mode per name, base matrices of adopted objects)."""
    modes, base = {}, {}
    for name, s in series.items():
        obj = objects[name]
        if len(s.parents) == 1:
            (pname,) = s.parents
            modes[name] = "local"
            if pname is None:
                if PROP_ADOPTED in obj:
                    if obj.parent is not None:   # under the user's own parent
                        base[name] = (np.array(obj.parent.matrix_world)
                                      @ np.array(obj.matrix_parent_inverse))
                elif obj.parent is not None:
                    obj.parent = None
            else:
                pobj = objects.get(pname)
                if pobj is not None and obj.parent != pobj:
                    obj.parent = pobj
                    obj.matrix_parent_inverse.identity()
        else:
            modes[name] = "world"
            if obj.parent is not None:
                obj.parent = None
            obj.matrix_parent_inverse.identity()
    return modes, base


def _world_channels(wm, name, n):
    loc = np.empty((n, 3))
    rot = np.empty((n, 3))
    scale = np.empty((n, 3))
    prev = None
    for i in range(n):
        t, q, sc = Matrix(wm.get(name, i).tolist()).decompose()
        e = q.to_euler("XYZ", prev) if prev is not None else q.to_euler("XYZ")
        prev = e
        loc[i], rot[i], scale[i] = t, e, sc
    return loc, rot, scale


def write(session, ev, stats=None):
    """Detach the session and key its objects (see the module docstring).
    Returns (objects, keyed) by Script name; ``stats`` (a dict), if given,
    gets the number of F-curves written and the seconds spent in them."""
    n = ev.frame_end - ev.frame_start + 1
    frames = np.arange(ev.frame_start, ev.frame_end + 1, dtype=np.float64)
    session.detach()
    objects = _objects(session, ev)
    series = {name: Series(s, n) for name, s in ev.samples.items() if name in objects}
    modes, base = _parents(objects, series)
    wm = _WorldMatrices(series, base)
    touched = {}
    for name, attr in ev.touched:
        touched.setdefault(name, set()).add(attr)
    keyed = {}
    keys = _Keys(frames)
    for name, s in series.items():
        obj = objects[name]
        set_here = touched.get(name, ())
        paths = keyed[name] = []
        ok = _ObjectKeys(obj, keys)
        if obj.rotation_mode != "XYZ":
            obj.rotation_mode = "XYZ"
        ch = s.changes.tolist()
        if modes[name] == "world":
            loc, rot, scale = _world_channels(wm, name, n)
            force, ch = True, (None, None, None)
        else:
            loc, rot, scale = s.loc, s.rot, s.scale
            force, ch = False, (ch[0:3], ch[3:6], ch[6:9])
        for attr, path, arr, changes in (("loc", "location", loc, ch[0]),
                                         ("rot", "rotation_euler", rot, ch[1]),
                                         ("scale", "scale", scale, ch[2])):
            if force or attr in set_here or any(changes):
                ok.channel(path, arr, changes)
                paths.append(path)
            else:
                setattr(obj, path, arr[0].tolist())
        hidden = s.hidden
        if "visible" in set_here or _varies(hidden):
            vals = hidden.astype(np.float64)
            ok.one("hide_viewport", 0, vals, CONSTANT, group="Visibility")
            ok.one("hide_render", 0, vals, CONSTANT, group="Visibility")
            paths += ["hide_viewport", "hide_render"]
        else:
            obj.hide_viewport = obj.hide_render = bool(hidden[0])
        if obj.type == "MESH":
            alpha = obj.color[3]
            changes = s.changes[9:12].tolist()
            if "color" in set_here or any(changes):
                rgba = np.empty((n, 4))
                rgba[:, :3], rgba[:, 3] = s.color, alpha
                ok.channel("color", rgba, changes + [False], group="Color")
                paths.append("color")
            else:
                obj.color = s.color[0].tolist() + [alpha]
        _mark(obj, paths, ok.had, session.key)
    if any(v is not None for v in ev.views):
        cam = _bake_camera(session, ev.views, keys)
        if cam is not None:
            objects[cam.name] = cam
            keyed[cam.name] = ["location", "rotation_quaternion"]
    if stats is not None:
        stats.update(fcurves=keys.curves, keys=keys.seconds)
    return objects, keyed


def _fill(values):
    """Absent entries (None) take the nearest present value."""
    out = list(values)
    last = None
    for i, v in enumerate(out):
        if v is None:
            out[i] = last
        else:
            last = v
    nxt = None
    for i in range(len(out) - 1, -1, -1):
        if out[i] is None:
            out[i] = nxt
        else:
            nxt = out[i]
    return out


def _bake_camera(session, views, keys):
    """Key the Script camera from per-frame ``blender_camera_params``."""
    views = _fill(views)
    cam = _camera.sync_camera(session)
    if cam is None:
        return None
    ok = _ObjectKeys(cam, keys)
    cam.rotation_mode = "QUATERNION"
    loc = np.asarray([v["location"] for v in views], dtype=np.float64)
    quats, prev = [], None
    for v in views:
        q = Quaternion(v["rotation_quaternion"])
        if prev is not None:
            q.make_compatible(prev)
        quats.append(tuple(q))
        prev = q
    quat = np.asarray(quats, dtype=np.float64)
    for k in range(3):
        ok.one("location", k, loc[:, k], LINEAR)
    for k in range(4):
        ok.one("rotation_quaternion", k, quat[:, k], LINEAR)
    _mark(cam, True, ok.had, session.key)
    data = cam.data
    ok = _ObjectKeys(data, keys)
    paths = []
    for prop in ("lens", "shift_x", "shift_y", "clip_start", "clip_end"):
        values = np.asarray([v[prop] for v in views], dtype=np.float64)
        if _varies(values):
            ok.one(prop, 0, values, LINEAR, group="Camera")
            paths.append(prop)
        else:
            setattr(data, prop, float(values[0]))
    _mark(data, paths, ok.had, session.key)
    return cam


# --------------------------------------------------------------------------


def _range(scene, frame_start, frame_end):
    a = scene.frame_start if frame_start is None else int(frame_start)
    b = scene.frame_end if frame_end is None else int(frame_end)
    if b < a:
        raise BakeError(f"empty frame range {a}..{b}")
    return a, b


def bake_session(session, frame_start=None, frame_end=None):
    """Bake one session over ``frame_start..frame_end`` (default: the scene
    range). Returns a :class:`BakeResult`; raises :class:`BakeError`."""
    scene = session.scene
    if scene is None:
        raise BakeError(f"the scene of '{session.key}' no longer exists")
    a, b = _range(scene, frame_start, frame_end)
    ev = evaluate(session, a, b)
    current = scene.frame_current
    clock = time.perf_counter
    t0 = clock()
    stats = {}
    objects, keyed = write(session, ev, stats)
    t1 = clock()
    scene.frame_set(current)
    timings = dict(ev.timings, write=t1 - t0, frame_set=clock() - t1, **stats)
    return BakeResult(a, b, objects, keyed, ev.cycles, timings)


def bake_scene(scene, frame_start=None, frame_end=None, progress=None):
    """Bake every session bound to ``scene``. All are evaluated first, so a
    Script error in any of them leaves the scene as it was. ``progress``
    (``step(done)``) counts the frames evaluated over all the sessions."""
    sessions = [s for s in S.sessions_of(scene) if s.bound]
    if not sessions:
        raise BakeError("no Script program is bound to this scene's timeline")
    a, b = _range(scene, frame_start, frame_end)
    evaluated = []
    try:
        n = b - a + 1
        for k, s in enumerate(sessions):
            step = None if progress is None else (lambda i, k=k: progress.step(k * n + i))
            evaluated.append((s, evaluate(s, a, b, step)))
    except BakeError:
        for s, _ in evaluated:       # put the ones already evaluated back too
            s.seek(scene.frame_current, sync=False)
        raise
    current = scene.frame_current
    results = []
    for s, ev in evaluated:
        objects, keyed = write(s, ev)
        results.append(BakeResult(a, b, objects, keyed, ev.cycles))
    scene.frame_set(current)
    return results
