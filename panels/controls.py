"""The Controls panel: the interface a running program declared (thesis §3.3).

Shown in the Text Editor sidebar (``TEXT_PT_script_controls``, *Script* tab)
and in the 3D Viewport sidebar (``VIEW3D_PT_script_controls``, *Script*
tab). For every program running in the scene it draws the prompt area (the
last ``prompt()`` line) and each control in the order the program declared
it: a slider as a number field limited to its range, a button, a menu, a
text field, and a locator's current position. A change takes effect at the
next frame (see ``script_addon/bridge/ui_state.py``); values are saved in the
.blend.

:func:`control_rows` computes what the panel shows, for the panel and tests.
"""

from __future__ import annotations

from bpy.types import Panel

from ..script_addon.bridge import session as S
from ..script_addon.bridge import ui_state

CATEGORY = "Script"


def control_rows(scene):
    """``[(session, prompt, [(control, item, extra)])]`` for the programs of ``scene``.

    ``item`` is the stored :class:`SCRIPT_ANIM_PG_control` (None for buttons
    and locators, or before the program first read the control); ``extra``
    is the current position of a locator, else None."""
    result = []
    for sess in S.sessions_of(scene):
        if sess.rt is None:
            continue
        controls = getattr(sess.rt, "controls", None) or {}
        ui = ui_state.ui_of_session(sess)
        if not controls and (ui is None or not ui.current_prompt()):
            continue
        rows = []
        for control in controls.values():
            item = extra = None
            if control.kind == "locator":
                hist = ui.points.get(control.name) if ui is not None else None
                extra = ui_state.value_at(hist, ui.cycle) if hist else None
            elif control.kind != "button":
                item = ui_state.find_item(scene, sess.key, control.name)
            rows.append((control, item, extra))
        result.append((sess, ui.current_prompt() if ui is not None else "", rows))
    return result


def draw_controls(layout, context):
    scene = context.scene
    programs = control_rows(scene)
    if not programs:
        layout.label(text="No controls: a running program declares them")
        layout.label(text="with slider, button, menu, textfield")
        return
    for sess, prompt, rows in programs:
        box = layout.box()
        head = box.row()
        head.label(text=sess.key, icon="TEXT")
        op = head.operator("script_anim.controls_reset", text="", icon="LOOP_BACK")
        op.program = sess.key
        if prompt:
            sub = box.row()
            sub.alert = True
            sub.label(text=prompt, icon="INFO")
        col = box.column(align=True)
        for control, item, extra in rows:
            if control.kind == "button":
                op = col.operator("script_anim.control_press", text=control.name)
                op.program = sess.key
                op.control = control.name
            elif control.kind == "locator":
                where = "3D cursor" if control.name == "cursor" else control.name
                if extra is None:
                    col.label(text=f"{where}: not read yet", icon="EMPTY_AXIS")
                else:
                    x, y, z = extra
                    col.label(text=f"{where}: {x:.3g}, {y:.3g}, {z:.3g}", icon="EMPTY_AXIS")
            elif item is None:
                col.label(text=f"{control.name}: not read yet")
            elif control.kind == "slider":
                col.prop(item, "value", text=control.label)
            elif control.kind == "menu":
                col.prop(item, "choice", text=control.name)
            elif control.kind == "textfield":
                col.prop(item, "text", text=control.name)


class TEXT_PT_script_controls(Panel):
    bl_space_type = "TEXT_EDITOR"
    bl_region_type = "UI"
    bl_category = CATEGORY
    bl_label = "Controls"
    bl_order = 1

    def draw(self, context):
        draw_controls(self.layout, context)


class VIEW3D_PT_script_controls(Panel):
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = CATEGORY
    bl_label = "Script Controls"

    def draw(self, context):
        draw_controls(self.layout, context)


classes = (TEXT_PT_script_controls, VIEW3D_PT_script_controls)
