"""The Text Editor sidebar's *Script* tab: running a program, its log, its events.

``TEXT_PT_script_run``     Run, Play/Pause, Rewind, Stop, Bake, Reset; the
                           display device and output path of the scene; the
                           status, the error and the last lines of the log
``TEXT_PT_script_events``  the live event tree (script, ``t``, children
                           indented, stopped ones marked) and the globals,
                           redrawn as the timeline moves (a ``frame_change_post``
                           handler of ``bridge/ui_state.py`` tags the editors)

The functions :func:`status_lines`, :func:`log_tail`, :func:`event_lines` and
:func:`global_lines` compute what the panels show, for the panels and tests.
"""

from __future__ import annotations

import bpy
from bpy.types import Panel

from ..script_addon.bridge import session as S
from ..script_addon.bridge import ui_state
from ..script_addon.bridge.i18n import iface as _t
from ..script_addon.runtime import events as _events

LOG_LINES = 12
CATEGORY = "Script"


def operator_available(idname):
    """Is the operator ``module.name`` registered (another part may be absent)?"""
    module, _, name = idname.partition(".")
    try:
        return name in dir(getattr(bpy.ops, module))
    except Exception:  # noqa: BLE001
        return False


def _trust_from_ui(context):
    return bool(getattr(ui_state.preferences(context), "trusted", True))


def session_of_text(text):
    return S.SESSIONS.get(text.name) if text is not None else None


# ------------------------------------------------------------- data
def status_lines(sess, scene):
    """One or two lines on the state of the program of the panel's text."""
    if sess is None or sess.rt is None:
        return [_t("Not running: press Run Program")]
    frame = scene.frame_current
    live = sum(1 for r in sess.roots if not r.dead)
    lines = []
    if sess.error is not None:
        lines.append(_t("Stopped by an error"))
    elif sess.roots:
        begun = sum(top.plays for top in sess.rt.tops)   # the program's plays so far
        state = _t("Play %d of the program running, frame %d (cycle %d)") if live else \
            _t("Play %d of the program has stopped, frame %d (cycle %d)")
        lines.append(state % (begun, frame, sess.cycles_for(frame)))
    else:
        lines.append(_t("Ran; no play is bound to the timeline"))
    if sess.rt.interrupted:
        lines.append(_t("Stop requested: interrupt() is 1"))
    return lines


def untrusted_lines(sess, trust_from_ui=True):
    """What a user must know when a program stopped because its Python
    built-ins were not loaded (a .blend opened with Auto Run off), or []."""
    if sess is None or sess.rt is None or sess.error is None or sess.trusted:
        return []
    skipped = getattr(sess.rt, "skipped_builtins", [])
    if not skipped or "undeclared function" not in sess.error.message:
        return []
    import os
    names = ", ".join(sorted({os.path.basename(p) for p in skipped}))
    lines = [_t("This program needs the Python built-ins of %s") % names,
             _t("(in %s), which were not loaded:") % (os.path.dirname(skipped[0]) or "."),
             _t("the file was opened with Auto Run Python Scripts off, so"),
             _t("its Python code is not trusted and the program stopped.")]
    if trust_from_ui:
        lines.append(_t("If you trust this file, press Run Program: it runs as yours."))
    else:
        lines.append(_t("If you trust this file, turn on Trust Programs Run from the UI"))
        lines.append(_t("in the add-on's preferences, then press Run Program."))
    return lines


def log_tail(sess, n=LOG_LINES, without_error=False):
    """The last ``n`` lines of the program's output log (prints and errors);
    ``without_error``: leave out the lines of the error the panel shows in its
    own box (an error appears once)."""
    if sess is None:
        return []
    log = list(sess.log)
    if without_error and sess.error is not None:
        err = sess.error.format().split("\n")
        k = len(err)
        for i in range(len(log) - k, -1, -1):
            if log[i:i + k] == err:
                del log[i:i + k]
                break
    partial = getattr(sess, "_partial", "")
    if partial:
        log.append(partial)
    return log[-n:] if n else log


def event_lines(sess, with_state=False):
    """``(depth, text)`` of every instance of the event tree, depth first
    (``with_state``: ``(depth, text, stopped)``)."""
    if sess is None:
        return []
    rows = []
    for depth, name, t, stopped in sess.event_rows():
        text = _t("%s  stopped") % name if stopped else "%s  t=%g" % (name, t)
        rows.append((depth, text, stopped) if with_state else (depth, text))
    return rows


def describe(value):
    """A global's value as the panel shows it."""
    if isinstance(value, float):
        return f"{value:g}"
    if isinstance(value, str):
        return '"' + value.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'
    if value is None:
        return _t("(unset)")
    if isinstance(value, tuple):
        return _t("vector (%s)") % ", ".join(f"{c:g}" for c in value)
    if isinstance(value, dict):
        return _t("array of %d") % len(value)
    if isinstance(value, _events.Instance):
        return (_t("event %s stopped") % value.script.name if value.dead
                else _t("event %s t=%g") % (value.script.name, value.t))
    try:
        n = len(value)
    except TypeError:
        return type(value).__name__
    return _t("track, %d mark") % n if n == 1 else _t("track, %d marks") % n


def global_lines(sess):
    """``name = value`` of every global of the program, sorted by name."""
    if sess is None or sess.rt is None:
        return []
    return [f"{name} = {describe(value)}" for name, value in sorted(sess.rt.globals.items())]


# ------------------------------------------------------------- panels
class _ScriptTab:
    bl_space_type = "TEXT_EDITOR"
    bl_region_type = "UI"
    bl_category = CATEGORY


def _lines_box(layout, lines, alert=False):
    box = layout.box()
    col = box.column(align=True)
    col.alert = alert
    for line in lines:
        col.label(text=line.replace("\t", "    "), translate=False)
    return box


class TEXT_PT_script_run(_ScriptTab, Panel):
    bl_label = "Script"
    bl_order = 0

    def draw(self, context):
        layout = self.layout
        scene = context.scene
        text = getattr(context.space_data, "text", None)
        sess = session_of_text(text)

        col = layout.column(align=True)
        row = col.row(align=True)
        row.enabled = text is not None
        row.scale_y = 1.3
        # not "Run Script": that is Blender's Text > Run Script, which runs Python
        row.operator("script_anim.run_text", text="Run Program", icon="TIME")

        row = col.row(align=True)
        playing = bool(context.screen and context.screen.is_animation_playing)
        row.operator("screen.animation_play", text="Pause" if playing else "Play",
                     icon="PAUSE" if playing else "PLAY")
        row.operator("script_anim.rewind", text="Rewind", icon="REW")
        row.operator("script_anim.stop", text="Stop", icon="CANCEL")

        row = col.row(align=True)
        if operator_available("script_anim.bake"):
            row.operator("script_anim.bake", text="Bake", icon="KEYINGSET")
        else:
            sub = row.row(align=True)
            sub.enabled = False
            sub.label(text="Bake (unavailable)")
        row.operator("script_anim.reset", text="Reset", icon="LOOP_BACK")

        settings = scene.script_anim
        col = layout.column()
        col.use_property_split = True
        col.prop(settings, "display")
        col.prop(settings, "output")

        if text is None:
            layout.label(text="Open or create a text to run it")
            return
        for line in status_lines(sess, scene):
            layout.label(text=line, translate=False)
        # the preferences are looked at only when there is something to say
        why = untrusted_lines(sess) and untrusted_lines(sess, _trust_from_ui(context))
        if why:
            _lines_box(layout, why, alert=True)
            row = layout.row()
            row.scale_y = 1.3
            row.operator("script_anim.run_text", text="Trust and Run Program", icon="PLAY")
        elif sess is not None and sess.error is not None:
            _lines_box(layout, sess.error.format().split("\n"), alert=True)
        tail = log_tail(sess, without_error=True)
        if tail:
            row = layout.row()
            row.label(text="Output")
            row.operator("script_anim.log_to_text", text="", icon="TEXT")
            _lines_box(layout, tail)


class TEXT_PT_script_events(_ScriptTab, Panel):
    bl_label = "Events"
    bl_order = 2
    bl_options = {"DEFAULT_CLOSED"}

    def draw(self, context):
        layout = self.layout
        sess = session_of_text(getattr(context.space_data, "text", None))
        rows = event_lines(sess, with_state=True)
        col = layout.column(align=True)
        if not rows:
            col.label(text="No events")
        for depth, line, stopped in rows:
            row = col.row(align=True)
            if depth:
                row.separator(factor=2.0 * depth)
            row.label(text=line, icon="X" if stopped else "DOT", translate=False)
        glob = global_lines(sess)
        if glob:
            layout.label(text="Globals")
            _lines_box(layout, glob)


classes = (TEXT_PT_script_run, TEXT_PT_script_events)
