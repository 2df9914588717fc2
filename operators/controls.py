"""Operators of the Controls panel.

``script_anim.control_press``   press a program's ``button(NAME)``: it reads 1
                                during the next activation cycle
``script_anim.controls_reset``  give a program's sliders, menus and text fields
                                their default values again
``script_anim.selection_pick``  pick an item of a program's ``selection`` menu
``script_anim.report``          show a queued message in the Info area
                                (``bridge/reports.py``: from property setters)

Sliders, menus and text fields need no operator: they are properties of
``scene.script_anim.controls`` (see ``script_addon/bridge/ui_state.py``).
"""

from __future__ import annotations

from bpy.props import EnumProperty, IntProperty, StringProperty
from bpy.types import Operator

from ..script_addon.bridge import session as S
from ..script_addon.bridge import ui_state
from ..script_addon.bridge.i18n import rpt
from .reporting import attempt


def _session(context, program):
    sess = S.SESSIONS.get(program)
    if sess is None or sess.rt is None or sess.scene_name != context.scene.name:
        return None
    return sess


class SCRIPT_ANIM_OT_control_press(Operator):
    """Press the button: the program's button() reads 1 in the next frame"""

    bl_idname = "script_anim.control_press"
    bl_label = "Press Button"
    bl_options = {"REGISTER", "UNDO"}

    program: StringProperty(name="Program", options={"SKIP_SAVE"})
    control: StringProperty(name="Control", options={"SKIP_SAVE"})

    def execute(self, context):
        sess = _session(context, self.program)
        ui = ui_state.ui_of_session(sess)
        if ui is None or self.control not in getattr(sess.rt, "controls", {}):
            self.report({"WARNING"}, rpt("No running program has a button '%s'") % self.control)
            return {"CANCELLED"}
        ui.press(self.control)
        ui_state.tag_redraw()
        return {"FINISHED"}


class SCRIPT_ANIM_OT_controls_reset(Operator):
    """Give the program's controls their default values again"""

    bl_idname = "script_anim.controls_reset"
    bl_label = "Reset Controls"
    bl_options = {"REGISTER", "UNDO"}

    program: StringProperty(name="Program", options={"SKIP_SAVE"})

    def execute(self, context):
        ui_state.reset_items(context.scene, self.program or None)
        ui_state.tag_redraw()
        return {"FINISHED"}


class SCRIPT_ANIM_OT_selection_pick(Operator):
    """Pick the item of the program's selection menu (it answers a wait_selection)"""

    bl_idname = "script_anim.selection_pick"
    bl_label = "Pick Item"
    bl_options = {"REGISTER", "UNDO", "INTERNAL"}

    program: StringProperty(name="Program", options={"SKIP_SAVE"})
    control: StringProperty(name="Control", options={"SKIP_SAVE"})
    index: IntProperty(name="Index", min=0, options={"SKIP_SAVE"})

    def execute(self, context):
        sess = _session(context, self.program)
        ui = ui_state.ui_of_session(sess)
        if ui is None:
            picked = False
        else:
            ok, picked = attempt(self, ui.pick, self.control, self.index)
            if not ok:
                return {"CANCELLED"}
        if not picked:
            self.report({"WARNING"}, rpt("No running program has a menu '%s'") % self.control)
            return {"CANCELLED"}
        ui_state.tag_redraw()
        return {"FINISHED"}


class SCRIPT_ANIM_OT_report(Operator):
    """Show a message of the Script add-on in the status bar and the Info editor"""

    bl_idname = "script_anim.report"
    bl_label = "Script Report"
    bl_options = {"INTERNAL"}

    level: EnumProperty(name="Level", items=(("INFO", "Info", ""), ("WARNING", "Warning", ""),
                                             ("ERROR", "Error", "")), default="ERROR")
    message: StringProperty(name="Message")

    def execute(self, context):
        self.report({self.level}, rpt(self.message))
        return {"FINISHED"}


classes = (SCRIPT_ANIM_OT_control_press, SCRIPT_ANIM_OT_controls_reset,
           SCRIPT_ANIM_OT_selection_pick, SCRIPT_ANIM_OT_report)
