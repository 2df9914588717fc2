"""Application handlers: every ``bpy.app.handlers`` entry of the add-on, in one place.

Owns which Blender events the add-on listens to and, when one event has
several jobs, the order they run in. The jobs themselves live with the state
they change (sessions, the mirror, controls, F-curve tracks); this module
only dispatches. No other module adds an application handler
(tests/test_architecture.py checks).

``frame_change_pre``
    seeks every session bound to the scene to the new frame before Blender
    evaluates it (so renders see the scripts' state).
``frame_change_post``
    samples the locators (``bridge/ui_state``), holds the timeline of a
    session that waits for the user (``bridge/ui_waits``) and redraws the
    panels.
``depsgraph_update_post``
    1. locators that moved are recorded as control changes (and the panels
       redraw, as they do when an Action changed: its program's log and
       events are computed again);
    2. a Graph Editor edit (an update of an Action or a Scene, once no modal
       transform runs) is taken into the running tracks
       (``Session.refresh_tracks``).
``undo_post`` / ``redo_post``
    undo replaces Blender's data, so in this order:
    0. the sessions become those the scenes' bindings name (an undone Run is
       forgotten, an undone Reset runs again, an undone Stop is taken back);
    1. every session finds its objects again (the mirror) at the frame the
       undo gave back;
    2. the controls take the stored values back (``ui_state``);
    3. the tracks read their F-curves again, and changed ones rewind the
       session (this seeks, so it comes after 1 and 2).
``load_post``
    forgets the sessions of the previous file and resumes the bindings saved
    in the new one, under the trust rules of SPEC §11: a program that runs
    because a file was opened is trusted only if Blender's Auto Run Python
    Scripts allows that file; a resumed binding keeps its ``frame0``.
``render_write``
    tells the listeners :func:`on_frames_written` adds (``--render``'s
    progress bar, ``bridge/headless``) that a frame was written.

All are ``@persistent`` and added once (:func:`register`), removed on
unregister; none raises into Blender: each job of a handler runs on its own,
and a failure is printed (repeated failures of the track refresh once).
"""

from __future__ import annotations

import os
from contextlib import contextmanager

import bpy
from bpy.app.handlers import persistent

from ..runtime.fileaccess import inside
from . import add_handler, program_rate, remove_handler, session as S, ui_state, ui_waits
from . import trust as _trust
from .trust import autoexec_allowed  # noqa: F401  (handlers.autoexec_allowed)
from .track_edits import transforming


# --------------------------------------------------------------------------
# Frame changes


@persistent
def on_frame_change(scene, depsgraph=None):
    for sess in S.sessions_of(scene):
        try:
            sess.seek(scene.frame_current)
        except Exception as e:  # never raise into Blender; report once, pause
            if not sess.paused:
                sess.paused = True
                print(f"Script: internal error while seeking: {type(e).__name__}: {e}")


@persistent
def on_frame_change_post(scene, depsgraph=None):
    try:
        ui_state.check_locators(scene)
        for sess in S.sessions_of(scene):
            if sess.waiting is not None:
                ui_waits.hold_timeline(sess)
        ui_state.tag_redraw()
    except Exception as e:  # noqa: BLE001 - never raise into Blender
        print(f"Script: internal error in the panel update: {type(e).__name__}: {e}")


# --------------------------------------------------------------------------
# Depsgraph updates


_reported = set()


def _report_tracks(exc):
    text = f"{type(exc).__name__}: {exc}"
    if text not in _reported:
        _reported.add(text)
        print(f"Script: internal error while reading tracks: {text}")


def _animation_changed(depsgraph):
    """Did an Action change (a Graph Editor edit of a track)?"""
    return depsgraph is not None and any(isinstance(u.id, bpy.types.Action)
                                         for u in depsgraph.updates)


def _touches_animation(depsgraph):
    for update in depsgraph.updates:
        if isinstance(update.id, (bpy.types.Action, bpy.types.Scene)):
            return True
    return False


@persistent
def on_depsgraph_update(scene, depsgraph=None):
    # a scene without a Script session costs one lookup: the depsgraph's
    # updates (a Python object each) are not read at all
    sessions = S.sessions_of(scene)
    if not sessions:
        return
    try:
        moved = ui_state.check_locators(scene)
        # a Graph Editor edit recomputes the program: its log and events redraw
        if moved or _animation_changed(depsgraph):
            ui_state.tag_redraw()
    except Exception as e:  # noqa: BLE001 - never raise into Blender
        print(f"Script: internal error while reading locators: {type(e).__name__}: {e}")
    try:
        if depsgraph is not None and not _touches_animation(depsgraph):
            return
        if transforming():
            return
        for sess in sessions:
            sess.refresh_tracks(reseek=True)
    except Exception as exc:  # noqa: BLE001 - never raise into Blender
        _report_tracks(exc)


# --------------------------------------------------------------------------
# Undo and redo


def reconcile_bindings():
    """After an undo or redo, make the sessions those the scenes' bindings say:
    a session whose binding the undo took away (the undo of its Run) is
    forgotten, its objects are Blender's undo's business; a binding with no
    session (the undo of a Reset) runs again."""
    for key, sess in list(S.SESSIONS.items()):
        scene = sess.scene
        data = scene.get(S.PROP_SESSIONS) if scene is not None else None
        named = {_program_key(k, dict(v)) for k, v in dict(data).items()} if data else ()
        if sess.checkpoints and key not in named:
            if sess.rt is not None:
                sess.rt.tops.clear()
            S.SESSIONS.pop(key, None)
    for key, sess in list(S.SESSIONS.items()):
        _reconcile_stop(sess)
        _reconcile_rate(sess)
    # a binding brought back without its session runs again with the trust
    # it ran with in this file's life, else the file's: never the UI's
    resume_bindings(missing_only=True)


def _reconcile_stop(sess):
    """The Stop request as the binding says: an undone Stop is taken back (the
    frames after it are computed again), a redone one is made again."""
    scene = sess.scene
    data = scene.get(S.PROP_SESSIONS) if scene is not None else None
    if sess.rt is None or not data or sess.key not in data:
        return
    stopped = dict(data[sess.key]).get("stopped")
    if sess.rt.interrupted and stopped is None:
        sess.rt.interrupted = False
        sess.rt._interrupts = 0
        sess.invalidate(sess.stop_cycle or 0)
        sess.stop_cycle = None
    elif not sess.rt.interrupted and stopped is not None:
        sess.rt.interrupt()
        sess.stop_cycle = int(stopped)
        sess.invalidate(sess.stop_cycle)


def _reconcile_rate(sess):
    """The program rate history as the binding says (an undone or redone
    Program Rate press, bridge/program_rate.py)."""
    scene = sess.scene
    data = scene.get(S.PROP_SESSIONS) if scene is not None else None
    if sess.rt is None or not data or sess.key not in data:
        return
    program_rate.reconcile(sess, data[sess.key])


def _refresh_objects():
    for sess in list(S.SESSIONS.values()):
        try:
            if sess.mirror is not None and sess.world is not None:
                sess.mirror.refresh()
                scene = sess.scene
                if scene is not None:         # the frame the undo gave back
                    sess.seek(scene.frame_current, sync=False)
                sess.mirror.sync(sess.world, full=True)
                sess.mirror.prune()
        except Exception as e:  # noqa: BLE001 - never raise into Blender
            print(f"Script: cannot refresh '{sess.key}' after undo: {type(e).__name__}: {e}")


@persistent
def on_undo(*_args):
    """Undo and redo: bindings, objects, then controls, then tracks (see the
    module docstring)."""
    try:
        reconcile_bindings()
    except Exception as e:  # noqa: BLE001 - never raise into Blender
        print(f"Script: cannot restore the programs after undo: {type(e).__name__}: {e}")
    _refresh_objects()
    try:
        ui_state.resync_controls()
    except Exception as e:  # noqa: BLE001
        print(f"Script: internal error while restoring controls: {type(e).__name__}: {e}")
    try:
        for sess in list(S.SESSIONS.values()):
            sess.refresh_tracks(reseek=True)
    except Exception as exc:  # noqa: BLE001
        _report_tracks(exc)


# --------------------------------------------------------------------------
# Loading a file


def _run_settings(scene, info, trusted=True):
    """The scene's and preferences' run settings, with the binding's own
    data search path first (trust is decided by the caller). The saved path
    and the scene's output come from the file: for an untrusted file, only
    the saved folders inside the file's own folder are kept (SPEC §11)."""
    try:
        kw = dict(ui_state.run_settings(scene))
    except Exception:  # noqa: BLE001 - settings not registered: the defaults
        kw = {}
    options = dict(kw.get("options") or {})
    saved = [p for p in str(info.get("search_path") or "").split(os.pathsep) if p]
    if not trusted:
        home = os.path.dirname(os.path.abspath(bpy.data.filepath)) if bpy.data.filepath \
            else None
        kept = [p for p in saved if home and inside(p, home)]
        if kept != saved:
            # the binding keeps what the file said, for when the file is trusted
            options["saved_search_path"] = str(info.get("search_path") or "")
            print(f"Script: this file is not trusted (Auto Run Python Scripts is off): "
                  f"its data folders outside the file's folder are not searched: "
                  f"{', '.join(p for p in saved if p not in kept)}")
        saved = kept
    options["path"] = saved + [p for p in options.get("path") or () if p not in saved]
    kw["options"] = options
    kw.pop("trusted", None)
    return kw


def _program_key(key, info):
    """The key the binding ``key``'s program runs as: its Text's name, or its
    file's name (a key stored in the file that differs is not believed)."""
    if info.get("text"):
        return str(info["text"])
    if info.get("path"):
        return os.path.basename(str(info["path"]))
    return key


def resume_bindings(trusted=None, missing_only=False):
    """Re-run the programs saved in the open file's scenes (``missing_only``:
    only those no session runs, after an undo or redo).

    Each runs with the trust of bridge/trust.py: what it ran with before in
    this file's life, else the file's, decided when the file was opened
    (``trusted`` can only lower it). An untrusted program runs only if it is
    stored in the .blend: a binding's path to a file on disk is not run."""
    resumed = []
    for scene in bpy.data.scenes:
        data = scene.get(S.PROP_SESSIONS)
        if not data:
            continue
        for key, info in dict(data).items():
            info = dict(info)
            run_as = _program_key(key, info)
            if missing_only and run_as in S.SESSIONS:
                continue
            sess = _resume(scene, key, run_as, info, trusted)
            if sess is None:
                continue
            if key != run_as:          # the binding is the session's own from now on
                _rekey_binding(scene, key, run_as)
            resumed.append(sess)
    return resumed


def _resume(scene, key, run_as, info, trusted):
    text = bpy.data.texts.get(info.get("text", "")) if info.get("text") else None
    path = str(info.get("path") or "")
    frame0 = info.get("frame0")
    frame0 = int(frame0) if isinstance(frame0, (int, float)) else None
    try:
        if text is None:
            if path and not _trust.may_run_file(run_as):
                print(f"Script: '{key}' is not resumed: this file is not trusted (Auto Run "
                      f"Python Scripts is off), and an untrusted file runs only programs "
                      f"stored in the .blend, not the file on disk it names")
                return None
            if not path or not os.path.isfile(path):
                print(f"Script: cannot resume '{key}': its program is missing")
                return None
            with open(path, encoding="utf-8") as f:
                source = f.read()
        else:
            source = text.as_string()
        allowed = _trust.of(run_as, source) and trusted is not False
        if text is None and not allowed:
            print(f"Script: '{key}' is not resumed: its program on disk is not the one "
                  f"that ran trusted")
            return None
        kw = _run_settings(scene, info, allowed)
        kw.update(trusted=allowed, frame0=frame0)
        if text is not None:
            return S.run_text(text, scene, key=run_as, text_path=_own_path(text, allowed),
                              **kw)
        return S.run_file(path, scene, key=run_as, source=source, **kw)
    except Exception as e:  # noqa: BLE001 - a bad file must not break loading
        print(f"Script: cannot resume '{key}': {e}")
        return None


def _own_path(text, trusted):
    """May ``text``'s own file path be its program's folder? For an untrusted
    file only where it lies inside the .blend's folder: the path is the
    file's word (SPEC §11)."""
    if trusted or not text.filepath:
        return True
    home = os.path.dirname(os.path.abspath(bpy.data.filepath)) if bpy.data.filepath else None
    return bool(home) and inside(bpy.path.abspath(text.filepath), home)


def _rekey_binding(scene, key, run_as):
    """The binding stored under ``key`` is ``run_as``'s (its session's key)."""
    data = dict(scene.get(S.PROP_SESSIONS) or {})
    info = data.pop(key, None)
    if info is None:
        return
    data.setdefault(run_as, info)
    scene[S.PROP_SESSIONS] = data


@persistent
def on_load_post(*_args):
    S.clear()
    try:
        _trust.decide(bpy.data.filepath)      # once, for the file's whole life
    except Exception as e:  # noqa: BLE001 - never raise into Blender; untrusted then
        _trust.hold(False)
        print(f"Script: cannot read the Auto Run setting, this file is not trusted: "
              f"{type(e).__name__}: {e}")
    try:
        resume_bindings()
    except Exception as e:  # noqa: BLE001 - never raise into Blender
        print(f"Script: cannot resume the programs of this file: {type(e).__name__}: {e}")


# --------------------------------------------------------------------------
# Rendering

_render_listeners = []


@persistent
def on_render_write(*_args):
    for listener in list(_render_listeners):
        try:
            listener()
        except Exception as e:  # noqa: BLE001 - never raise into Blender
            print(f"Script: internal error after a frame was written: "
                  f"{type(e).__name__}: {e}")


@contextmanager
def on_frames_written(listener):
    """Within the block, ``listener()`` is called after each rendered frame
    is written (the handler itself is registered with the others)."""
    _render_listeners.append(listener)
    try:
        yield
    finally:
        if listener in _render_listeners:
            _render_listeners.remove(listener)


# --------------------------------------------------------------------------
# Registration: (kind, handler) in the order they are added

HANDLERS = (
    ("frame_change_pre", on_frame_change),
    ("frame_change_post", on_frame_change_post),
    ("depsgraph_update_post", on_depsgraph_update),
    ("load_post", on_load_post),
    ("undo_post", on_undo),
    ("redo_post", on_undo),
    ("render_write", on_render_write),
)


def register():
    for kind, handler in HANDLERS:
        add_handler(kind, handler)


def unregister():
    for kind, handler in reversed(HANDLERS):
        remove_handler(kind, handler)
    S.clear()
    _trust.forget()
