"""A Script program running inside Blender, bound to a scene's timeline.

A :class:`Session` owns one interpreter :class:`Runtime` whose object world is
mirrored into Blender. The timeline plays exactly the program the terminal
plays (SPEC §6, runtime/timeline.py): running the program executes its top
level up to its first ``play``; cycle n of the program, counted over all its
plays, is frame ``frame0 + n`` (``frame0`` is the scene's ``frame_start`` at
run time); statements between two plays run at the start of the next play's
first cycle, and those after the last play in the step after its last cycle
(frames past the program's end show that final state). The continuation of
the top level is part of every checkpoint. The frame then decides the state:
:meth:`Session.seek` runs cycles forward from the current state, or restores
the nearest earlier checkpoint and runs forward from there, so any frame,
reached in any order, shows exactly the state that playing from the start
gives. Output of cycles that already ran once is not printed again.

A Script error while seeking is logged once and pauses the session; nothing
is raised into Blender.

Seeking with ``sync=False`` only changes the pure state (the World, globals,
tracks, the event tree); Blender objects are written at the next synced seek,
by a full sync. Baking evaluates a frame range that way, so a Script error
during a bake leaves the scene as it was. Every cycle run is counted in
:attr:`Session.cycles_run` (the cost of a seek is the cycles it runs).

Running a program again (or resuming it when its .blend is opened) reuses its
objects by Script name: the Mirror claims them at the start of the run, the
run shows the current frame, and objects that no node claimed are removed.
A binding keeps its ``frame0`` (the frame of cycle 0) when it is resumed.
"""

from __future__ import annotations

import bisect
import collections
import os

import bpy

from ..errors import ScriptError, ScriptSyntaxError
from ..interface.waiting import WaitForInput
from ..runtime import events as _events
from ..runtime import timeline as _timeline
from ..runtime.interp import Runtime
from ..runtime.watchdog import Watchdog
from . import camera as _camera
from . import program_rate as _program_rate
from . import trust as _trust
from .mirror import BlenderWorld, Mirror
from .running import SESSIONS, factory_of, sessions_of  # noqa: F401  (also S.SESSIONS)
from .track_edits import first_cycle, transforming
from .track_factory import attach as _attach_tracks

CHECKPOINT_EVERY = 20          # cycles between checkpoints (at first: see _checkpoint)
CHECKPOINT_MEMORY = 256 * 2 ** 20   # bytes the checkpoints of one session may hold
LOG_LINES = 2000
LOG_WIDTH = 4096               # longer lines (and unfinished ones) wrap: bounded log
PROP_SESSIONS = "script_sessions"
BUDGET_HINT = "raise it in Edit > Preferences > Add-ons > Script > Time Budget"
MEMORY_HINT = "raise it in Edit > Preferences > Add-ons > Script > Memory Budget"

_WATCHDOG = []


def _watchdog():
    """The runaway guard shared by the sessions (made on first use)."""
    if not _WATCHDOG:
        _WATCHDOG.append(Watchdog())
    return _WATCHDOG[0]


def _wrapped(lines):
    """``lines`` with every line longer than LOG_WIDTH cut into pieces (only
    the last LOG_LINES pieces are kept anyway)."""
    for line in lines:
        if len(line) <= LOG_WIDTH:
            yield line
            continue
        start = max(0, len(line) - LOG_WIDTH * LOG_LINES)
        start -= start % LOG_WIDTH
        for i in range(start, len(line), LOG_WIDTH):
            yield line[i:i + LOG_WIDTH]


class Session:
    """One program bound to one scene."""

    def __init__(self, key, scene, source="", filename=None, text_name="", path="",
                 trusted=True, options=None, budget=None, frame0=None,
                 checkpoint_every=None, echo=None, echo_err=None, checkpoint_memory=None):
        self.key = key
        self.scene_name = scene.name
        self.source = source
        self.filename = filename or key
        self.text_name = text_name
        self.path = path
        self.trusted = trusted
        self.options = dict(options or {})
        self.options.setdefault("display", "none")
        self.options["no_signals"] = True
        # inside Blender the budget is a preference, not --budget
        self.options.setdefault("budget_hint", BUDGET_HINT)
        self.options.setdefault("memory_hint", MEMORY_HINT)
        self.budget = budget
        self.log = collections.deque(maxlen=LOG_LINES)
        self._partial = ""
        self.error = None
        self.error_frame = None
        self.error_reported = False
        self.paused = False
        self._frame0 = frame0         # fixed frame of cycle 0 (a resumed binding)
        self.frame0 = scene.frame_start if frame0 is None else int(frame0)
        self.checkpoint_every = max(1, int(checkpoint_every or CHECKPOINT_EVERY))
        self.checkpoint_memory = int(checkpoint_memory or CHECKPOINT_MEMORY)
        self.cycles_run = 0           # every cycle ever run (the cost of seeks)
        self._needs_full = False      # pure state changed without a sync
        self.done = 0                 # cycles run in the current state
        self.high = 0                 # most cycles ever run (output beyond it is new)
        self.checkpoints = {}         # cycles done -> Runtime snapshot
        self._keys = []               # sorted checkpoint keys
        self.rt = None
        self.mirror = None
        self.world = None
        self._muted = False
        self.echo = echo              # also write program output here (--render)
        self.echo_err = echo_err      # and errors and warnings here, instead of print
        self.length = None            # cycles of the whole program, once it ended
        self.waiting = None           # the WaitForInput the program holds at, or None
        self.stop_cycle = None        # the cycle of the Stop request (kept in the binding)
        self.rate_history = [(0, 1.0)]   # program rate changes (bridge/program_rate.py)

    # -------------------------------------------------------------- setup
    @property
    def scene(self):
        return bpy.data.scenes.get(self.scene_name)

    @property
    def roots(self):
        return self.rt.roots if self.rt is not None else []

    @property
    def bound(self):
        return bool(self.roots)

    def _make_runtime(self):
        kw = {} if self.budget is None else {"budget": self.budget}
        rt = Runtime(out=self._write, err=self._write_err, options=self.options,
                     trusted=self.trusted, **kw)
        # one runaway guard (and its thread) for every session: they all run
        # in Blender's main thread, one at a time
        rt.watchdog = _watchdog()
        self.world = BlenderWorld(find_data=rt.find_data, scene=self.scene, key=self.key)
        rt.world = self.world
        # the hot path: the built-in is the world's own setobj (the one path)
        rt.wrap_builtin("setobj", lambda _builtin: self.world.setobj)
        rt.suspend_plays = True       # a play suspends the top level (SPEC §6)
        _attach_tracks(self, rt)      # track globals are F-curves
        rt.options["mute_display"] = lambda: self._muted  # re-run cycles draw nothing
        if self.path:
            rt.current_dir = os.path.dirname(os.path.abspath(self.path))
        elif bpy.data.filepath:       # a Text kept in a saved .blend: the file's folder
            rt.current_dir = os.path.dirname(bpy.path.abspath(bpy.data.filepath))
        return rt

    def _write(self, text):
        if self._muted:
            return
        if self.echo is not None:
            self.echo(text)
        # the unfinished line is at most LOG_WIDTH long, so a program that
        # prints without newlines costs the same per print at every frame
        lines = (self._partial + text).split("\n")
        partial = lines.pop()
        if len(partial) > LOG_WIDTH:
            cut = len(partial) - len(partial) % LOG_WIDTH
            lines.append(partial[:cut])
            partial = partial[cut:]
        self._partial = partial
        self.log.extend(_wrapped(lines))

    def _write_err(self, text):
        if self.echo_err is not None:
            self.echo_err(text if text.endswith("\n") else text + "\n")
        for line in text.rstrip("\n").split("\n"):
            self.log.append(line)

    def _lock_interface(self):
        scene = self.scene
        if scene is not None and not scene.render.use_lock_interface:
            # the frame handler changes data while rendering: lock the UI
            scene.render.use_lock_interface = True

    def run(self, frame=None):
        """Compile and run the program's top level up to its first play, bind
        the program to the timeline and show ``frame`` (default: the scene's
        current frame). True if the top level ran without error (an error in
        a cycle pauses the session)."""
        scene = self.scene
        if self.mirror is None or self.mirror.scene_name != self.scene_name:
            self.mirror = Mirror(self.key, scene)
        else:
            self.mirror.begin()
        # frame0 first: the program's tracks place their keys by it
        self.frame0 = scene.frame_start if self._frame0 is None else int(self._frame0)
        self.rt = self._make_runtime()
        self.error = None
        self.error_frame = None
        self.error_reported = False
        self.paused = False
        self.waiting = None
        self.stop_cycle = None
        self.done = self.high = 0
        self.length = None
        self.checkpoints.clear()
        self._keys = []
        self._needs_full = False
        saved = scene.get(PROP_SESSIONS) if self._frame0 is not None else None
        _program_rate.start(self, saved.get(self.key) if saved else None)
        try:
            self._load_user_builtins()
            self.rt.run_source(self.source, self.filename)
        except ScriptSyntaxError as e:
            self._fail(e)            # nothing ran: the objects stay as they are
            return False
        except ScriptError as e:
            self._fail(e)
            self.mirror.sync(self.world, full=True)
            _camera.sync_camera(self)
            return False
        if self.rt.tops:
            self._lock_interface()
        else:
            self.length = 0           # no play: the top level has ended
        self._checkpoint()
        self._save_binding()
        self.seek(scene.frame_current if frame is None else frame, sync=False)
        self.mirror.sync(self.world, full=True)
        self._needs_full = False
        self.mirror.prune()
        _camera.sync_camera(self)
        return True

    def _load_user_builtins(self):
        dirs = [self.rt.current_dir] if self.rt.current_dir else []
        dirs += os.environ.get("SCRIPT_PATH", "").split(os.pathsep)
        dirs += list(self.options.get("path") or [])
        self.rt.load_user_builtins_from(dirs)
        for p in self.options.get("builtins") or ():   # --builtins FILE.py
            self.rt.load_builtins_file(p)

    def _fail(self, e, frame=None):
        self.error = e
        self.error_frame = frame   # the frame whose cycle raised it; None: top level
        self.paused = True
        if not self.error_reported:
            self.error_reported = True
            self._write_err(e.format())
            if self.echo_err is None:
                print(e.format())

    # --------------------------------------------------------- checkpoints
    def _checkpoint(self):
        """Keep a snapshot of the state after ``done`` cycles. Past the
        memory budget the spacing doubles and the checkpoints off the new
        spacing go (checkpoint 0 always stays): every seek still costs at most
        ``checkpoint_every - 1`` cycles from the checkpoint before it."""
        if self.done in self.checkpoints:
            return
        self.checkpoints[self.done] = self.rt.snapshot()
        bisect.insort(self._keys, self.done)
        while self.checkpoint_bytes > self.checkpoint_memory and len(self._keys) > 1:
            self.checkpoint_every *= 2
            every = self.checkpoint_every
            for k in [k for k in self._keys if k % every]:
                del self.checkpoints[k]
            self._keys = [k for k in self._keys if k % every == 0]

    @property
    def checkpoint_bytes(self):
        """What the checkpoints hold (an estimate, see Snapshot.nbytes)."""
        return sum(snap.nbytes for snap in self.checkpoints.values())

    def checkpoint_before(self, cycle):
        """The cycles of the last checkpoint at or before ``cycle`` (-1: none)."""
        i = bisect.bisect_right(self._keys, cycle) - 1
        return self._keys[i] if i >= 0 else -1

    def back_to(self, cycle):
        """The one restore path (seeks, waits, edits, the console): restore
        the last checkpoint at or before ``cycle`` cycles; True if it did."""
        if not self._keys:
            return False
        i = bisect.bisect_right(self._keys, cycle) - 1
        k = self._keys[max(i, 0)]
        self.rt.restore(self.checkpoints[k])
        self.done = k
        return True

    def invalidate(self, after=0):
        """Forget checkpoints past ``after`` cycles (tracks or program edited);
        the program may then end elsewhere."""
        if self.length is not None and after < self.length:
            self.length = None
        for k in [k for k in self._keys if k > after]:
            del self.checkpoints[k]
        self._keys = [k for k in self._keys if k <= after]

    # ------------------------------------------------------- track edits
    def refresh_tracks(self, reseek=True):
        """Take in the edits of the F-curves of every track of this run and
        recompute what they changed (:meth:`take_edits`); ``reseek`` shows the
        current frame again. Returns the ``(track, edit)`` pairs."""
        factory = factory_of(self)
        if factory is None:
            return []
        edits = []
        for track in list(factory.tracks.values()):
            edit = track.refresh()
            if edit:
                edits.append((track, edit))
        if edits:
            self.take_edits(edits, reseek)
        return edits

    def take_edits(self, edits, reseek=True):
        """The user edited tracks (``(track, edit)`` pairs): a track the top
        level read runs the program again; otherwise every checkpoint's copy
        of each track takes the edit, the checkpoints from the first affected
        cycle go, the state goes back to the last valid one, and (``reseek``)
        the current frame is shown again."""
        if self.rt is None or self.paused or SESSIONS.get(self.key) is not self:
            return
        if any(track.read_in_top for track, _ in edits):
            self.run()                 # the top level read the track: run it again
            return
        after = min(first_cycle(track, edit) for track, edit in edits)
        for track, edit in edits:
            for snap in self.checkpoints.values():
                snap.edit_track(track.name, edit.apply_to, live=track)
        self.invalidate(after)
        if self.done > after and self.back_to(after):
            self._needs_full = True
        if reseek and self.scene is not None:
            self._seek(self.scene.frame_current)

    # ------------------------------------------------------------- seeking

    def cycles_for(self, frame):
        return max(0, int(frame) - self.frame0 + 1)

    def seek(self, frame, sync=True):
        """Make the state that of ``frame``; returns False on a Script error.

        Backward, it restores the nearest checkpoint at or before ``frame``
        and runs forward from there. With ``sync=False`` Blender is not
        touched (the next synced seek writes everything). It first ends the
        top level's hold on the tracks and takes in Graph Editor edits."""
        if self.rt is None or self.paused:
            return False
        factory = self.rt.track_factory
        if factory is not None and getattr(factory, "top_level", False):
            factory.begin_play()           # pinned tracks take writes again
        if not transforming():
            self.refresh_tracks(reseek=False)
            if self.rt is None or self.paused:
                return False
        return self._seek(frame, sync)

    def _seek(self, frame, sync=True):
        """:meth:`seek` without taking edits in (edits themselves seek so)."""
        target = self.cycles_for(frame)
        if self.waiting is not None:       # a wait holds the program at its cycle
            target = min(target, self.waiting.cycle)
        # backward: from the checkpoint at or before the target; forward: from
        # the current state, unless that is checkpoint_every cycles or more
        # away and a checkpoint is nearer (frames played before). Either way
        # at most checkpoint_every - 1 cycles once the frames were played.
        restored = (target < self.done or (target - self.done >= self.checkpoint_every
                                           and self.checkpoint_before(target) > self.done)) \
            and self.back_to(target)
        ok = True
        try:
            if self.done < target:
                restored = restored or not sync
                self.rt.call_guarded(self._cycles, target)
        except WaitForInput as w:
            restored = True
            ok = self._hold(w)
        except ScriptError as e:
            self._fail(e, self.frame0 + self.done)
            ok = False
        finally:
            self._muted = False
            if sync:
                self.mirror.sync(self.world, full=restored or self._needs_full)
                self._needs_full = False
                _camera.sync_camera(self)
            elif restored:
                self._needs_full = True
        return ok

    def _cycles(self, target, fresh=frozenset()):
        """Run cycles of the program (runtime/timeline.py) until ``target``
        are done or its top level has ended (under one runaway guard call;
        the time budget restarts for every cycle). Output of cycles that
        already ran once is muted, except that of the top levels whose ids
        are in ``fresh`` (console statements run since)."""
        rt = self.rt
        arm, budget = rt.watchdog.arm, rt.budget
        activate = _events.activate
        every = self.checkpoint_every
        before = None
        while self.done < target and not _timeline.finished(rt.tops):
            replayed = self._muted = self.done < self.high
            if fresh:
                def before(top, replayed=replayed):
                    self._muted = replayed and id(top) not in fresh
            arm(budget)
            _program_rate.apply(self)
            _timeline.cycle(list(rt.tops), activate, before)
            rt.clock.frame += 1           # frame() (SPEC §15): cycles run
            if _timeline.finished(rt.tops):
                # this step ran the statements after the last play (SPEC §6)
                self.length = self.done
            self.done += 1
            self.cycles_run += 1
            if self.done > self.high:
                self.high = self.done
            if self.done % every == 0:
                self._checkpoint()
                every = self.checkpoint_every     # the budget may space them out

    def _hold(self, wait):
        """A wait without an answer in cycle ``wait.cycle``: go back to the end
        of the cycle before and hold there (:attr:`waiting`) until the UI
        answers (script_addon/bridge/ui_waits.py); True unless that fails.
        The output of the waiting cycle up to the wait is not printed again."""
        self.waiting = wait
        self.high = max(self.high, wait.cycle + 1)
        self.back_to(wait.cycle)
        try:
            self.rt.call_guarded(self._cycles, wait.cycle)
        except ScriptError as e:
            self._fail(e, self.frame0 + self.done)
            return False
        return True

    def replay(self, target, fresh=()):
        """Run forward to ``target`` cycles from the current state, printing
        again the output of the ``fresh`` top levels; a Script error pauses."""
        try:
            self.rt.call_guarded(self._cycles, target, {id(r) for r in fresh})
        except WaitForInput as w:
            self._hold(w)
        except ScriptError as e:
            self._fail(e, self.frame0 + self.done)
        finally:
            self._muted = False

    def run_ahead(self, limit):
        """Run the program ahead (pure state only) until it ends or ``limit``
        cycles are done; returns its number of cycles (its frames are
        ``frame0`` .. ``frame0 + length - 1``), or None if it goes on longer
        or failed. Ending it runs the statements after its last play."""
        if self.length is None:
            self.seek(self.frame0 + limit, sync=False)
        return None if self.error is not None else self.length

    # ------------------------------------------------------------- control
    def stop(self):
        """The Stop button: interrupt() becomes true for the running plays (the
        request is kept in the binding, so that undo can take it back)."""
        if self.rt is not None:
            self.rt.interrupt()
            if self.stop_cycle is None:
                self.stop_cycle = self.done
                self._save_binding()

    def detach(self):
        """Unbind from the timeline, keep the objects as they are."""
        if self.rt is not None:
            self.rt.tops.clear()
        self._forget_binding()
        SESSIONS.pop(self.key, None)

    def reset(self):
        """Remove what the program created and give back the user's objects."""
        _camera.release_camera(self)
        if self.mirror is not None:
            self.mirror.release(self.world, remove=True)
        self.detach()
        self.rt = None

    def event_rows(self):
        """(depth, script name, t, stopped, rate, effective rate, messages
        waiting) of every instance, for the panel."""
        rows = []
        for root in self.roots:
            for inst, depth in _events.walk(root):
                rows.append((depth, inst.script.name, inst.t, inst.dead, inst.rate,
                             inst.eff, len(inst.inbox or ())))
            if root.dead:
                rows.append((0, root.script.name, root.t, True, root.rate, root.eff, 0))
        return rows

    # --------------------------------------------------------- persistence
    def _save_binding(self):
        scene = self.scene
        if scene is None:
            return
        data = dict(scene.get(PROP_SESSIONS, {}))
        data[self.key] = {"text": self.text_name, "path": self.path,
                          "frame0": self.frame0, "bound": int(self.bound),
                          "search_path": self.options.get("saved_search_path",
                                                          os.pathsep.join(self.options.get("path")
                                                                          or ()))}
        if self.stop_cycle is not None:
            data[self.key]["stopped"] = self.stop_cycle
        _program_rate.save(self, data[self.key])
        scene[PROP_SESSIONS] = data

    def _forget_binding(self):
        scene = self.scene
        if scene is None or PROP_SESSIONS not in scene:
            return
        data = dict(scene[PROP_SESSIONS])
        data.pop(self.key, None)
        scene[PROP_SESSIONS] = data


# ----------------------------------------------------------------- helpers
def run_text(text, scene=None, trusted=True, options=None, budget=None, frame0=None,
             checkpoint_memory=None, key=None, text_path=True):
    """Run a Blender Text data-block as a program; replaces its previous run.

    ``frame0`` fixes the frame of cycle 0 (a resumed binding keeps its own);
    by default it is the scene's ``frame_start``. ``checkpoint_memory``: the
    bytes its checkpoints may hold (default :data:`CHECKPOINT_MEMORY`).
    ``key``: the program key (default: the text's name). ``text_path``: the
    Text's own file path is the program's folder (False for a Text of an
    untrusted file: that path is the file's word, bridge/trust.py)."""
    scene = scene or bpy.context.scene
    key = key or text.name
    source = text.as_string()
    path = bpy.path.abspath(text.filepath) if text.filepath and text_path else ""
    session = Session(key, scene, source, filename=text.name, text_name=text.name,
                      path=path, trusted=trusted, options=options, budget=budget,
                      frame0=frame0, checkpoint_memory=checkpoint_memory)
    return _replace(key, session)


def run_file(path, scene=None, trusted=True, options=None, budget=None, frame0=None,
             echo=None, echo_err=None, checkpoint_memory=None, key=None, source=None):
    """Run a ``.s`` file as a program bound to ``scene`` (``frame0`` as for
    :func:`run_text`); ``echo``/``echo_err`` also get its output and errors.
    ``key``: the program key (default: the file's name); ``source``: the
    file's text, when the caller has read it already."""
    scene = scene or bpy.context.scene
    path = os.path.abspath(path)
    if source is None:
        with open(path, encoding="utf-8") as f:
            source = f.read()
    key = key or os.path.basename(path)
    session = Session(key, scene, source, filename=path, path=path, trusted=trusted,
                      options=options, budget=budget, frame0=frame0, echo=echo,
                      echo_err=echo_err, checkpoint_memory=checkpoint_memory)
    return _replace(key, session)


def _replace(key, session):
    """Make ``session`` the program ``key``'s run, reusing the old run's objects."""
    old = SESSIONS.get(key)
    if old is not None:
        session.mirror = old.mirror
        old.detach()
    SESSIONS[key] = session
    # what it gets if an undo brings its binding back without its session
    _trust.remember(key, session.source, session.trusted)
    session.run()
    return session


def clear():
    """Forget every session (on file load and unregister); objects stay."""
    SESSIONS.clear()
