"""The Controls panel: the interface a running program declared (thesis §3.3).

Shown in the Text Editor sidebar (``TEXT_PT_script_controls``, *Script* tab)
and in the 3D Viewport sidebar (``VIEW3D_PT_script_controls``, *Script*
tab). For every program running in the scene it draws the prompt area (the
last ``prompt()`` line) and each control in the order the program declared
it: a slider as a number field limited to its range, a button, a menu, a
text field, a locator's current position, a dial (a number field), a
selection menu (toggle buttons) and a 2-D locator's point. A program waiting
for input says so. A change takes effect at the
next frame (see ``script_addon/bridge/ui_state.py``); values are saved in the
.blend.

:func:`control_rows` computes what the panel shows, for the panel and tests.
"""

from __future__ import annotations

from bpy.types import Panel

from ..script_addon.bridge import session as S
from ..script_addon.bridge import ui_state
from ..script_addon.bridge.i18n import iface as _t
from ..script_addon.builtins.ui import inclusive_menu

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
            elif control.kind == "locator2":
                extra = ui.point2(control) if ui is not None else None
            if control.kind not in ("button", "locator", "locator2"):
                item = ui_state.find_item(scene, sess.key, control.name)
            rows.append((control, item, extra))
        result.append((sess, ui.current_prompt() if ui is not None else "", rows))
    return result


#: What the empty panel lists: every kind of control a program can declare.
EMPTY_LINES = (
    "No controls: a running program declares them:",
    "slider, dial, button, menu, selection,",
    "textfield, locator, locator2",
    "(menus, dials, bars and plots are drawn",
    "in the 3D Viewport: docs/interface.md)",
)


def waiting_line(sess):
    """The panel's line for a session that waits for input, or ''."""
    w = getattr(sess, "waiting", None)
    if w is None:
        return ""
    line = {"pick": _t("Waiting for a pick in '%s'"),
            "press": _t("Waiting for a press of '%s'"),
            "value": _t("Waiting for a new value of '%s'"),
            "text": _t("Waiting for an edit of '%s'"),
            "point": _t("Waiting for a point in '%s'")}.get(w.how)
    return (line or _t("Waiting for input for '%s'")) % w.name


def draw_controls(layout, context):
    scene = context.scene
    programs = control_rows(scene)
    if not programs:
        for line in EMPTY_LINES:
            layout.label(text=_t(line), translate=False)
        return
    for sess, prompt, rows in programs:
        box = layout.box()
        head = box.row()
        head.label(text=sess.key, icon="TEXT", translate=False)
        op = head.operator("script_anim.controls_reset", text="", icon="LOOP_BACK")
        op.program = sess.key
        if prompt:                       # the prompt area: text, not an error
            box.row().label(text=prompt, icon="INFO", translate=False)
        wait = waiting_line(sess)
        if wait:
            box.row().label(text=wait, icon="TIME", translate=False)
        col = box.column(align=True)
        for control, item, extra in rows:
            if control.kind == "button":
                op = col.operator("script_anim.control_press", text=control.name,
                                  translate=False)
                op.program = sess.key
                op.control = control.name
            elif control.kind == "locator":
                where = _t("3D cursor") if control.name == "cursor" else control.name
                if extra is None:
                    col.label(text=_t("%s: not read yet") % where, icon="EMPTY_AXIS",
                              translate=False)
                else:
                    x, y, z = extra
                    col.label(text=f"{where}: {x:.3g}, {y:.3g}, {z:.3g}", icon="EMPTY_AXIS",
                              translate=False)
            elif control.kind == "locator2":
                u, v = extra if extra is not None else (0.5, 0.5)
                col.label(text=f"{control.name}: {u:.2f}, {v:.2f}", icon="PIVOT_CURSOR",
                          translate=False)
            elif item is None:
                col.label(text=_t("%s: not read yet") % control.name, translate=False)
            elif control.kind == "selection":
                _draw_selection(col, sess, control, item)
            elif control.kind in ("slider", "dial"):
                col.prop(item, "value", text=control.label, translate=False)
            elif control.kind == "menu":
                col.prop(item, "choice", text=control.name, translate=False)
            elif control.kind == "textfield":
                col.prop(item, "text", text=control.name, translate=False)


def _draw_selection(col, sess, control, item):
    """A selection menu as a row of toggle buttons (pressed: selected)."""
    value = int(item.value)
    row = col.row(align=True)
    row.label(text=control.name, translate=False)
    for i, word in enumerate(control.items):
        on = bool(value >> i & 1) if inclusive_menu(control) else value == i
        op = row.operator("script_anim.selection_pick", text=word, depress=on,
                          translate=False)
        op.program = sess.key
        op.control = control.name
        op.index = i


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
