"""Application handlers: the timeline drives the event tree; bindings reload.

``frame_change_pre`` seeks every session bound to the scene to the new frame
before Blender evaluates it (so renders see the scripts' state).
``load_post`` forgets the sessions of the previous file and resumes the
bindings saved in the new one, under the trust rules of SPEC §11: a program
that runs because a file was opened is trusted only if Blender's Auto Run
Python Scripts allows that file. Both are ``@persistent`` and are added once.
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


def resume_bindings(trusted=None):
    """Re-run the programs saved in the open file's scenes."""
    if trusted is None:
        trusted = autoexec_allowed(bpy.data.filepath)
    resumed = []
    for scene in bpy.data.scenes:
        data = scene.get(S.PROP_SESSIONS)
        if not data:
            continue
        for key, info in dict(data).items():
            info = dict(info)
            text = bpy.data.texts.get(info.get("text", "")) if info.get("text") else None
            try:
                if text is not None:
                    sess = S.run_text(text, scene, trusted=trusted)
                elif info.get("path") and os.path.isfile(info["path"]):
                    sess = S.run_file(info["path"], scene, trusted=trusted)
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
    resume_bindings()


def register():
    add_handler("frame_change_pre", on_frame_change)
    add_handler("load_post", on_load_post)


def unregister():
    remove_handler("frame_change_pre", on_frame_change)
    remove_handler("load_post", on_load_post)
    S.clear()
