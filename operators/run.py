"""Running a Text as a Script program, and the timeline buttons of the panel.

``script_anim.run_text``  compile the text, run its top level, bind its plays
                          to the timeline (running it again replaces the run)
``script_anim.run_script_text``  the same, for Alt P and Text > Run as Script
                          Program: only on a Script text (``.s``), so that
                          Blender's own Run Script still runs Python texts
``script_anim.rewind``    go to the scene's first frame
``script_anim.stop``      the Stop button: ``interrupt()`` becomes 1
``script_anim.program_rate``  the program rate (forward, stop, reverse, slow
                          motion): multiplies every root's rate from the next
                          frame on (``bridge/program_rate.py``)
``script_anim.reset``     remove what the program created, unbind it
``script_anim.log_to_text``  copy the program's whole output log into a Text

Run, Rewind, Stop, Program Rate and Reset are undo steps (bridge/handlers.py keeps the
sessions in step with the scene after an undo).

On a Script error the text cursor goes to the error's line and column, the
message is reported and the panel shows it; nothing is raised into Blender.

Thin: the work is the session's (``bridge/session.py``); failures are
reported through ``operators/reporting.py``.
"""

from __future__ import annotations

import bpy
from bpy.props import FloatProperty, StringProperty
from bpy.types import Operator

from ..script_addon.bridge import program_rate as _program_rate
from ..script_addon.bridge import session as S
from ..script_addon.bridge.i18n import rpt
from ..script_addon.bridge import ui_state
from .keymaps import Keymaps
from .reporting import attempt


def text_of(context, name=""):
    """The Text named ``name``, else the one of the Text Editor in ``context``."""
    if name:
        return bpy.data.texts.get(name)
    text = getattr(context, "edit_text", None)
    if text is None:
        space = getattr(context, "space_data", None)
        text = getattr(space, "text", None) if space is not None else None
    return text


def session_of(context, name=""):
    text = text_of(context, name)
    return S.SESSIONS.get(text.name) if text is not None else None


def first_line(error):
    return error.format().split("\n", 1)[0]


def jump_to_error(text, error, space=None):
    """Put ``text``'s cursor on the error's line and column; True if it moved.

    Only errors located in ``text`` itself move the cursor (an error in a
    data file names that file instead)."""
    if error is None or error.line is None or error.file != text.name:
        return False
    nlines = len(text.lines)
    line = min(max(int(error.line) - 1, 0), max(nlines - 1, 0))
    length = len(text.lines[line].body) if nlines else 0
    col = min(max(int(error.col or 1) - 1, 0), length)
    text.current_line_index = line
    text.cursor_set(line, character=col)
    text.select_set(line, col, line, col)
    if space is not None and getattr(space, "type", "") == "TEXT_EDITOR":
        visible = max(int(getattr(space, "visible_lines", 0) or 0), 1)
        if not space.top <= line < space.top + visible:
            space.top = max(0, line - visible // 2)
    return True


class SCRIPT_ANIM_OT_run_text(Operator):
    """Run the text as a Script program: its top level now, its plays on the timeline"""

    bl_idname = "script_anim.run_text"
    bl_label = "Run Script Program"
    bl_options = {"REGISTER", "UNDO"}

    text: StringProperty(name="Text", description="Text to run (default: the edited one)",
                         options={"SKIP_SAVE"})

    @classmethod
    def poll(cls, context):
        return context.scene is not None

    def execute(self, context):
        text = text_of(context, self.text)
        if text is None:
            self.report({"ERROR"}, rpt("No text to run: open a Script program in the Text Editor"))
            return {"CANCELLED"}
        scene = context.scene
        ok, sess = attempt(self, lambda: S.run_text(text, scene,
                                                    **ui_state.run_settings(scene, context)))
        if not ok:
            return {"CANCELLED"}
        ui_state.tag_redraw()
        if sess.error is not None:
            jump_to_error(text, sess.error, getattr(context, "space_data", None))
            self.report({"ERROR"}, rpt(first_line(sess.error)))
            return {"CANCELLED"}
        plays = len(sess.roots)
        self.report({"INFO"}, rpt("Ran %s: %d play(s) on the timeline") % (text.name, plays)
                    if plays else rpt("Ran %s") % text.name)
        return {"FINISHED"}


class SCRIPT_ANIM_OT_rewind(Operator):
    """Go to the first frame of the scene"""

    bl_idname = "script_anim.rewind"
    bl_label = "Rewind"
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context):
        return context.scene is not None

    def execute(self, context):
        scene = context.scene
        scene.frame_set(scene.frame_start)
        return {"FINISHED"}


def running_sessions(op, context, text):
    """The running session of ``text``, or every running one of the scene;
    none: ``op`` reports that no program runs."""
    sess = session_of(context, text)
    sessions = [sess] if sess is not None else S.sessions_of(context.scene)
    sessions = [s for s in sessions if s.rt is not None]
    if not sessions:
        op.report({"WARNING"}, rpt("No Script program is running"))
    return sessions


class SCRIPT_ANIM_OT_stop(Operator):
    """Stop: interrupt() becomes 1 for the program's plays, which may end themselves"""

    bl_idname = "script_anim.stop"
    bl_label = "Stop"
    bl_options = {"REGISTER", "UNDO"}

    text: StringProperty(name="Text", options={"SKIP_SAVE"})

    def execute(self, context):
        sessions = running_sessions(self, context, self.text)
        if not sessions:
            return {"CANCELLED"}
        for s in sessions:
            s.stop()
        ui_state.tag_redraw()
        return {"FINISHED"}


class SCRIPT_ANIM_OT_program_rate(Operator):
    """Set the program rate (forward 1, stop 0, reverse -1, slow motion 0.5): it
multiplies the rate of every root from the next frame on; part of the program's
state, not Blender's playback speed"""

    bl_idname = "script_anim.program_rate"
    bl_label = "Program Rate"
    bl_options = {"REGISTER", "UNDO"}

    text: StringProperty(name="Text", options={"SKIP_SAVE"})
    rate: FloatProperty(name="Rate", default=1.0, soft_min=-4.0, soft_max=4.0,
                        options={"SKIP_SAVE"})

    def execute(self, context):
        sessions = running_sessions(self, context, self.text)
        if not sessions:
            return {"CANCELLED"}
        for s in sessions:
            ok, _ = attempt(self, _program_rate.set_rate, s, self.rate,
                            user_errors=(ValueError,))
            if not ok:
                return {"CANCELLED"}
        ui_state.tag_redraw()
        return {"FINISHED"}


class SCRIPT_ANIM_OT_reset(Operator):
    """Remove the objects the program created, give back the scene's own, unbind it"""

    bl_idname = "script_anim.reset"
    bl_label = "Reset"
    bl_options = {"REGISTER", "UNDO"}

    text: StringProperty(name="Text", options={"SKIP_SAVE"})

    def execute(self, context):
        sess = session_of(context, self.text)
        if sess is None:
            self.report({"WARNING"}, rpt("This text has not been run"))
            return {"CANCELLED"}
        ok, _ = attempt(self, sess.reset)
        if not ok:
            return {"CANCELLED"}
        ui_state.tag_redraw()
        return {"FINISHED"}


class SCRIPT_ANIM_OT_log_to_text(Operator):
    """Copy the program's whole output log into a text block"""

    bl_idname = "script_anim.log_to_text"
    bl_label = "Log to Text"

    text: StringProperty(name="Text", options={"SKIP_SAVE"})

    def execute(self, context):
        sess = session_of(context, self.text)
        if sess is None:
            self.report({"WARNING"}, rpt("This text has not been run"))
            return {"CANCELLED"}
        name = f"{sess.key} log"
        log = bpy.data.texts.get(name) or bpy.data.texts.new(name)
        log.from_string("\n".join(sess.log) + "\n")
        self.report({"INFO"}, rpt("Log copied to the text '%s'") % log.name)
        return {"FINISHED"}


def is_script_text(text):
    """Is ``text`` a Script program (not Python)? Its name or file ends in
    ``.s``, or it has been run as one."""
    if text is None:
        return False
    names = (text.name, text.filepath or "")
    return any(n.lower().endswith(".s") for n in names) or text.name in S.SESSIONS


class SCRIPT_ANIM_OT_run_script_text(Operator):
    """Run the Script text as a Script program (Alt P on a .s text; a Python text runs as Python)"""

    bl_idname = "script_anim.run_script_text"
    bl_label = "Run Script Program"
    bl_options = {"REGISTER", "UNDO"}

    text: StringProperty(name="Text", description="Text to run (default: the edited one)",
                         options={"SKIP_SAVE"})

    @classmethod
    def poll(cls, context):
        return context.scene is not None and is_script_text(text_of(context, ""))

    execute = SCRIPT_ANIM_OT_run_text.execute


def _text_menu(self, context):
    self.layout.separator()
    self.layout.operator(SCRIPT_ANIM_OT_run_script_text.bl_idname,
                         text="Run as Script Program", icon="TIME")


classes = (SCRIPT_ANIM_OT_run_text, SCRIPT_ANIM_OT_rewind, SCRIPT_ANIM_OT_stop,
           SCRIPT_ANIM_OT_program_rate,
           SCRIPT_ANIM_OT_reset, SCRIPT_ANIM_OT_log_to_text, SCRIPT_ANIM_OT_run_script_text)
_KEYMAPS = Keymaps()


def register():
    bpy.types.TEXT_MT_text.append(_text_menu)
    # Alt P, Blender's Run Script key: on a Script text this operator runs it as
    # Script; on any other text its poll fails and Blender's own runs the Python
    _KEYMAPS.add("Text", "TEXT_EDITOR", SCRIPT_ANIM_OT_run_script_text.bl_idname, "P",
                 alt=True)


def unregister():
    _KEYMAPS.remove_all()
    bpy.types.TEXT_MT_text.remove(_text_menu)
