"""Clicks on the interface overlay of the 3D Viewport (script_addon/bridge/overlay.py).

``script_anim.overlay_click``  a left click in the viewport: if it lands on a
                               menu item, dial, slider, button or 2-D locator
                               of the program's screen areas, that control
                               takes it (an undo step); anywhere else it
                               passes through to Blender (selection as usual).

The key map item (3D View, left mouse press) is added on register and
removed on unregister. A failure is reported through
``operators/reporting.py``.
"""

from __future__ import annotations

import bpy
from bpy.props import IntProperty
from bpy.types import Operator

from ..script_addon.bridge import overlay
from .keymaps import Keymaps
from .reporting import attempt

_KEYMAPS = Keymaps()


class SCRIPT_ANIM_OT_overlay_click(Operator):
    """Pick a menu item, turn a dial, press a button of the program's screen areas"""

    bl_idname = "script_anim.overlay_click"
    bl_label = "Script Overlay Click"
    bl_options = {"REGISTER", "UNDO", "INTERNAL"}

    x: IntProperty(name="X", description="Region x of the click", options={"SKIP_SAVE"})
    y: IntProperty(name="Y", description="Region y of the click", options={"SKIP_SAVE"})

    @classmethod
    def poll(cls, context):
        return context.scene is not None and overlay.ui_for_scene(context.scene) is not None

    def invoke(self, context, event):
        region = context.region
        if region is None or region.type != "WINDOW":
            return {"PASS_THROUGH"}
        self.x, self.y = event.mouse_region_x, event.mouse_region_y
        inset = overlay.region_insets(context.area)
        ok, taken = attempt(self, overlay.click, context.scene, region.width, region.height,
                            self.x, self.y, inset)
        if not ok:
            return {"CANCELLED"}
        if not taken:
            return {"PASS_THROUGH"}
        return {"FINISHED"}


classes = (SCRIPT_ANIM_OT_overlay_click,)


def register():
    _KEYMAPS.add("3D View", "VIEW_3D", SCRIPT_ANIM_OT_overlay_click.bl_idname, "LEFTMOUSE")


def unregister():
    _KEYMAPS.remove_all()
