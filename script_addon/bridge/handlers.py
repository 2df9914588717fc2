"""Application handlers: the timeline drives the event tree; bindings reload.

``frame_change_pre`` seeks every session bound to the scene to the new frame
before Blender evaluates it (so renders see the scripts' state).
``load_post`` forgets the sessions of the previous file and resumes the
bindings saved in the new one, under the trust rules of SPEC §11: a program
that runs because a file was opened is trusted only if Blender's Auto Run
Python Scripts allows that file; a resumed binding keeps its ``frame0``.
``undo_post`` / ``redo_post`` make the sessions those the scenes' bindings
name (an undone Run is forgotten, an undone Reset runs again), and make every
session find its objects again at the scene's frame (undo replaces Blender's
data, so cached references must not be used).
All are ``@persistent`` and are added once; none raises into Blender.
"""

from __future__ import annotations

import fnmatch
import os

import bpy
from bpy.app.handlers import persistent

from . import add_handler, remove_handler, session as S


@persistent
def on_frame_change(scene, depsgraph=None):
    for sess in S.sessions_of(scene):
        try:
            sess.seek(scene.frame_current)
        except Exception as e:  # never raise into Blender; report once, pause
            if not sess.paused:
                sess.paused = True
                print(f"Script: internal error while seeking: {type(e).__name__}: {e}")


def autoexec_allowed(filepath):
    """Would Blender's Auto Run Python Scripts run scripts of this file?"""
    prefs = bpy.context.preferences.filepaths
    if not prefs.use_scripts_auto_execute:
        return False
    path = os.path.abspath(filepath) if filepath else ""
    for item in getattr(bpy.context.preferences, "autoexec_paths", []):
        pat = bpy.path.abspath(item.path)
        if not pat:
            continue
        if getattr(item, "use_glob", False):
            if fnmatch.fnmatch(path, pat):
                return False
        elif path.startswith(pat):
            return False
    return True


def _run_settings(scene, info):
    """The scene's and preferences' run settings, with the binding's own
    data search path first (trust is decided by the caller)."""
    try:
        from . import ui_state
        kw = dict(ui_state.run_settings(scene))
    except Exception:  # noqa: BLE001 - settings not registered: the defaults
        kw = {}
    options = dict(kw.get("options") or {})
    saved = [p for p in str(info.get("search_path") or "").split(os.pathsep) if p]
    options["path"] = saved + [p for p in options.get("path") or () if p not in saved]
    kw["options"] = options
    kw.pop("trusted", None)
    return kw


def resume_bindings(trusted=None, missing_only=False):
    """Re-run the programs saved in the open file's scenes (``missing_only``:
    only those no session runs, after an undo)."""
    if trusted is None:
        trusted = autoexec_allowed(bpy.data.filepath)
    resumed = []
    for scene in bpy.data.scenes:
        data = scene.get(S.PROP_SESSIONS)
        if not data:
            continue
        for key, info in dict(data).items():
            if missing_only and key in S.SESSIONS:
                continue
            info = dict(info)
            text = bpy.data.texts.get(info.get("text", "")) if info.get("text") else None
            frame0 = info.get("frame0")
            frame0 = int(frame0) if isinstance(frame0, (int, float)) else None
            kw = _run_settings(scene, info)
            kw.update(trusted=trusted, frame0=frame0)
            try:
                if text is not None:
                    sess = S.run_text(text, scene, **kw)
                elif info.get("path") and os.path.isfile(info["path"]):
                    sess = S.run_file(info["path"], scene, **kw)
                else:
                    print(f"Script: cannot resume '{key}': its program is missing")
                    continue
            except Exception as e:  # noqa: BLE001 - a bad file must not break loading
                print(f"Script: cannot resume '{key}': {e}")
                continue
            resumed.append(sess)
    return resumed


@persistent
def on_load_post(*_args):
    S.clear()
    try:
        resume_bindings()
    except Exception as e:  # noqa: BLE001 - never raise into Blender
        print(f"Script: cannot resume the programs of this file: {type(e).__name__}: {e}")


def reconcile_bindings():
    """After an undo or redo, make the sessions those the scenes' bindings say:
    a session whose binding the undo took away (the undo of its Run) is
    forgotten, its objects are Blender's undo's business; a binding with no
    session (the undo of a Reset) runs again."""
    for key, sess in list(S.SESSIONS.items()):
        scene = sess.scene
        data = scene.get(S.PROP_SESSIONS) if scene is not None else None
        if sess.checkpoints and (not data or key not in data):
            if sess.rt is not None:
                sess.rt.roots.clear()
            S.SESSIONS.pop(key, None)
    for key, sess in list(S.SESSIONS.items()):
        _reconcile_stop(sess)
    try:                      # the user ran it from the UI: the UI's trust
        from . import ui_state
        trusted = bool(ui_state.preferences().trusted)
    except Exception:  # noqa: BLE001 - settings not registered: trusted, as the UI
        trusted = True
    resume_bindings(trusted=trusted, missing_only=True)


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


@persistent
def on_undo(*_args):
    try:
        reconcile_bindings()
    except Exception as e:  # noqa: BLE001 - never raise into Blender
        print(f"Script: cannot restore the programs after undo: {type(e).__name__}: {e}")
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


def register():
    add_handler("frame_change_pre", on_frame_change)
    add_handler("load_post", on_load_post)
    add_handler("undo_post", on_undo)
    add_handler("redo_post", on_undo)


def unregister():
    remove_handler("frame_change_pre", on_frame_change)
    remove_handler("load_post", on_load_post)
    remove_handler("undo_post", on_undo)
    remove_handler("redo_post", on_undo)
    S.clear()
