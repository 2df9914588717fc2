"""File > Import / Export of Script track files (.trk, SPEC §9).

Import replaces (or creates) a track's F-curves from the file, so the track
appears in the Graph Editor at once; a running program that has the track
sees the marks at the next frame (the track is pinned, as after any edit).
Export writes what the track's F-curves show now.

Thin: the work is ``bridge/track_tools.py``'s; failures are reported
through ``operators/reporting.py``.
"""

from __future__ import annotations

import os

import bpy
from bpy.props import EnumProperty, StringProperty
from bpy_extras.io_utils import ExportHelper, ImportHelper

from ..script_addon.bridge import track_tools as tools
from ..script_addon.bridge.i18n import rpt
from .reporting import attempt
from .tracks import track_items


class SCRIPT_ANIM_OT_import_trk(bpy.types.Operator, ImportHelper):
    """Import a Script track file (.trk) as the F-curves of a track"""

    bl_idname = "script_anim.import_trk"
    bl_label = "Import Script Track"
    bl_options = {"REGISTER", "UNDO"}

    filename_ext = ".trk"
    filter_glob: StringProperty(default="*.trk", options={"HIDDEN"})
    track_name: StringProperty(name="Track", default="",
                               description="Name of the track (default: the file's name)")
    program: StringProperty(name="Program", default="",
                            description="Program the track belongs to (default: the "
                                        "active track's, or the running program's)")

    def execute(self, context):
        path = bpy.path.abspath(self.filepath)
        name = self.track_name or os.path.splitext(os.path.basename(path))[0]
        prog = self.program or tools.default_program(context)
        ok, track = attempt(self, tools.import_trk, context.scene, path, prog, name,
                            user_errors=(tools.TrackEditError,))
        if not ok:
            return {"CANCELLED"}
        self.report({"INFO"}, rpt("Imported %d marks into track '%s' (%s)") % (len(track), name, prog))
        return {"FINISHED"}


class SCRIPT_ANIM_OT_export_trk(bpy.types.Operator, ExportHelper):
    """Export a track's F-curves as a Script track file (.trk)"""

    bl_idname = "script_anim.export_trk"
    bl_label = "Export Script Track"

    filename_ext = ".trk"
    filter_glob: StringProperty(default="*.trk", options={"HIDDEN"})
    track: EnumProperty(name="Track", items=track_items)

    @classmethod
    def poll(cls, context):
        return getattr(context, "scene", None) is not None and \
            bool(tools.tracks_of(context.scene))

    def invoke(self, context, event):
        active, _ = tools.active_track(context, readonly=True)
        if active is not None:
            self.track = tools.track_id(active.prog, active.name)
        parsed = tools.parse_track_id(self.track)
        if parsed and not self.filepath:
            self.filepath = parsed[1] + self.filename_ext
        return ExportHelper.invoke(self, context, event)

    def execute(self, context):
        path = bpy.path.abspath(self.filepath)
        ok, n = attempt(self, lambda: tools.export_trk(
            tools.track_by_id(context.scene, self.track), path),
            user_errors=(tools.TrackEditError,))
        if not ok:
            return {"CANCELLED"}
        self.report({"INFO"}, rpt("Wrote %d marks to %s") % (n, os.path.basename(path)))
        return {"FINISHED"}


def menu_import(self, context):
    self.layout.operator(SCRIPT_ANIM_OT_import_trk.bl_idname, text="Script Track (.trk)")


def menu_export(self, context):
    self.layout.operator(SCRIPT_ANIM_OT_export_trk.bl_idname, text="Script Track (.trk)")


classes = (SCRIPT_ANIM_OT_import_trk, SCRIPT_ANIM_OT_export_trk)


def register():
    bpy.types.TOPBAR_MT_file_import.remove(menu_import)     # never twice
    bpy.types.TOPBAR_MT_file_import.append(menu_import)
    bpy.types.TOPBAR_MT_file_export.remove(menu_export)
    bpy.types.TOPBAR_MT_file_export.append(menu_export)


def unregister():
    bpy.types.TOPBAR_MT_file_import.remove(menu_import)
    bpy.types.TOPBAR_MT_file_export.remove(menu_export)
