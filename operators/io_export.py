"""File > Export > ReGIS (VT125) animation (.rgs) and VS100 bitmap frames (.xbm).

Both draw the scene's visible objects as wireframes through the Script viewing
pipeline, from the scene camera (the Script camera when a Script program set a
view), over a frame range (the scene's unless given), into the Script display
devices: one ``.rgs`` ReGIS stream (the setup, then a frame per line), or one
XBM file per frame (``shot.xbm`` gives ``shot_0001.xbm``, ``shot_0002.xbm``...; a run of
``#`` in the name is replaced by the number). The scene returns to its frame
afterwards. The work is done by ``script_addon.bridge.export``.

Thin: failures are reported through ``operators/reporting.py``.
"""

from __future__ import annotations

import bpy
from bpy.props import BoolProperty, IntProperty, StringProperty
from bpy_extras.io_utils import ExportHelper

from ..script_addon.bridge import export as _export
from ..script_addon.bridge.i18n import rpt
from .reporting import attempt


class _ExportScript(ExportHelper):
    """Shared options and execution of the two exports."""

    kind = ""

    frame_start: IntProperty(
        name="Start", description="First frame to export (default: the scene's)",
        default=1)
    frame_end: IntProperty(
        name="End", description="Last frame to export (default: the scene's)",
        default=250)
    use_backface: BoolProperty(
        name="Backface Culling",
        description="Leave out the edges of polygons that turn their back to the "
                    "camera (as setbackface(1) does)",
        default=False)
    use_mono: BoolProperty(
        name="Monochrome",
        description="ReGIS: draw every line white instead of in the VT125 colour "
                    "nearest to the object's colour",
        default=False)

    @classmethod
    def poll(cls, context):
        return context.scene is not None

    def invoke(self, context, event):
        scene = context.scene
        props = self.properties
        if not props.is_property_set("frame_start"):
            self.frame_start = scene.frame_start
        if not props.is_property_set("frame_end"):
            self.frame_end = scene.frame_end
        return ExportHelper.invoke(self, context, event)

    def draw(self, context):
        layout = self.layout
        layout.use_property_split = True
        col = layout.column(align=True)
        col.prop(self, "frame_start")
        col.prop(self, "frame_end")
        layout.prop(self, "use_backface")
        if self.kind == "regis":
            layout.prop(self, "use_mono")

    def execute(self, context):
        scene = context.scene
        props = self.properties
        start = self.frame_start if props.is_property_set("frame_start") \
            else scene.frame_start
        end = self.frame_end if props.is_property_set("frame_end") else scene.frame_end
        path = bpy.path.abspath(self.filepath)
        if not path:
            self.report({"ERROR"}, rpt("Choose a file to export to"))
            return {"CANCELLED"}
        ok, dev = attempt(self, _export.export_scene, scene, self.kind, path, start, end,
                          backface=self.use_backface, mono=self.use_mono)
        if not ok:
            return {"CANCELLED"}
        where = path if self.kind == "regis" else \
            (dev.paths[0] + (" ..." if len(dev.paths) > 1 else "") if dev.paths else path)
        self.report({"INFO"}, rpt("Wrote %d frame(s) to %s") % (dev.frames, where))
        return {"FINISHED"}


class SCRIPT_ANIM_OT_export_regis(bpy.types.Operator, _ExportScript):
    """Export the scene's wireframes from its camera as DEC VT125 ReGIS frames"""

    bl_idname = "script_anim.export_regis"
    bl_label = "Export ReGIS (VT125)"
    bl_options = {"REGISTER", "UNDO"}

    kind = "regis"
    filename_ext = ".rgs"
    filter_glob: StringProperty(default="*.rgs", options={"HIDDEN"})


class SCRIPT_ANIM_OT_export_vs100(bpy.types.Operator, _ExportScript):
    """Export the scene's wireframes from its camera as DEC VS100 XBM bitmaps"""

    bl_idname = "script_anim.export_vs100"
    bl_label = "Export VS100 (XBM)"
    bl_options = {"REGISTER", "UNDO"}

    kind = "vs100"
    filename_ext = ".xbm"
    filter_glob: StringProperty(default="*.xbm", options={"HIDDEN"})


def menu_export(self, context):
    layout = self.layout
    layout.operator(SCRIPT_ANIM_OT_export_regis.bl_idname,
                    text="ReGIS (VT125) animation (.rgs)")
    layout.operator(SCRIPT_ANIM_OT_export_vs100.bl_idname,
                    text="VS100 bitmap frames (.xbm)")


classes = (SCRIPT_ANIM_OT_export_regis, SCRIPT_ANIM_OT_export_vs100)


def register():
    bpy.types.TOPBAR_MT_file_export.remove(menu_export)     # never twice
    bpy.types.TOPBAR_MT_file_export.append(menu_export)


def unregister():
    bpy.types.TOPBAR_MT_file_export.remove(menu_export)
