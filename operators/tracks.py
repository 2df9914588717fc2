"""The thesis's track-editor commands (§3.3) as Graph Editor operators.

Each works on the *active track*: the track of the Graph Editor's active
F-curve (a track's value curve, one of its T/C/B curves or a derived curve).
"Selected marks" are the marks with a selected keyframe on any of the track's
F-curves. The work is done by :mod:`script_addon.bridge.track_tools`; a
command that cannot be done reports why and changes nothing.

Thin: failures are reported through ``operators/reporting.py``.
"""

from __future__ import annotations

import bpy
from bpy.props import BoolProperty, EnumProperty, FloatProperty, IntProperty

from ..script_addon.bridge import track_tools as tools
from ..script_addon.bridge.i18n import rpt, tip
from .reporting import attempt

_ITEMS = []      # Blender needs the strings of dynamic enum items kept alive


def track_items(self, context):
    """Enum items: every track of the scene."""
    scene = getattr(context, "scene", None) if context is not None else None
    items = []
    if scene is not None:
        for prog, name in tools.tracks_of(scene):
            items.append((tools.track_id(prog, name), f"{name}  ({prog})",
                          tip("Track %s of %s") % (name, prog)))
    if not items:
        items = [("NONE", "No tracks", "")]
    _ITEMS[:] = items
    return _ITEMS


class _TrackOperator:
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context):
        track, _ = tools.active_track(context, readonly=True)
        return track is not None

    def track(self, context):
        return tools.active_track(context)[0]

    def execute(self, context):
        track = self.track(context)
        if track is None:
            self.report({"ERROR"}, rpt("The active F-curve is not a Script track"))
            return {"CANCELLED"}
        ok, message = attempt(self, self.run, context, track,
                              user_errors=(tools.TrackEditError,))
        if not ok:
            return {"CANCELLED"}
        if message:
            self.report({"INFO"}, message)
        return {"FINISHED"}


class SCRIPT_ANIM_OT_track_insert(_TrackOperator, bpy.types.Operator):
    """Insert a mark at the current frame into the active track; the curve stays where it is"""

    bl_idname = "script_anim.track_insert"
    bl_label = "Insert Mark"

    def run(self, context, track):
        key = tools.insert_at(track, context.scene.frame_current)
        return rpt("Inserted a mark at key %g in track '%s'") % (key, track.name)


class SCRIPT_ANIM_OT_track_delete(_TrackOperator, bpy.types.Operator):
    """Delete the selected marks of the active track"""

    bl_idname = "script_anim.track_delete"
    bl_label = "Delete Marks"

    def run(self, context, track):
        n = tools.delete_keys(track, tools.selected_keys(track))
        return rpt("Deleted %d mark(s) of track '%s'") % (n, track.name)


class SCRIPT_ANIM_OT_track_merge(_TrackOperator, bpy.types.Operator):
    """Merge another track's marks into the active track (the other's mark wins where both have one)"""

    bl_idname = "script_anim.track_merge"
    bl_label = "Merge Tracks"

    source: EnumProperty(name="Track", description="The track to merge in",
                         items=track_items)

    def invoke(self, context, event):
        return context.window_manager.invoke_props_dialog(self)

    def run(self, context, track):
        source = tools.track_by_id(context.scene, self.source)
        n = tools.merge(track, source)
        return rpt("Track '%s' has %d marks") % (track.name, n)


class SCRIPT_ANIM_OT_track_scale_interval(_TrackOperator, bpy.types.Operator):
    """Contract or expand the interval between the first and last selected marks; later marks shift"""

    bl_idname = "script_anim.track_scale_interval"
    bl_label = "Scale Interval"

    factor: FloatProperty(name="Factor", default=2.0, min=1e-6, soft_max=10.0,
                          description="New length of the interval / its length "
                                      "(below 1 contracts it)")

    def run(self, context, track):
        keys = tools.selected_keys(track)
        if len(keys) < 2:
            raise tools.TrackEditError("select the keyframes of two marks")
        shift = tools.scale_interval(track, keys[0], keys[-1], self.factor)
        return rpt("The marks after key %g moved by %g frames") % (keys[-1], shift)


class SCRIPT_ANIM_OT_track_move_mark(_TrackOperator, bpy.types.Operator):
    """Move the selected mark inside its interval; its neighbours stay"""

    bl_idname = "script_anim.track_move_mark"
    bl_label = "Move Mark in Interval"

    offset: FloatProperty(name="Offset", default=1.0, description="Frames to move by")

    def run(self, context, track):
        keys = tools.selected_keys(track)
        if len(keys) != 1:
            raise tools.TrackEditError("select the keyframe of one mark")
        new = tools.move_mark(track, keys[0], self.offset)
        return rpt("The mark is at key %g") % new


class SCRIPT_ANIM_OT_track_use_tcb(_TrackOperator, bpy.types.Operator):
    """Give the selected marks their tension/continuity/bias handles back"""

    bl_idname = "script_anim.track_use_tcb"
    bl_label = "Use TCB Handles"

    def run(self, context, track):
        keys = tools.selected_keys(track) or track.manual_keys
        tools.use_tcb(track, keys)
        return None


class SCRIPT_ANIM_OT_track_revert(_TrackOperator, bpy.types.Operator):
    """Drop the Graph Editor edits of the active track: its program's marks apply again"""

    bl_idname = "script_anim.track_revert"
    bl_label = "Revert to Program"

    def run(self, context, track):
        tools.revert(track)
        return rpt("Track '%s' follows its program again") % track.name


class SCRIPT_ANIM_OT_track_derivatives(_TrackOperator, bpy.types.Operator):
    """Show or hide the active track's velocity and acceleration as read-only curves"""

    bl_idname = "script_anim.track_derivatives"
    bl_label = "Show Velocity and Acceleration"

    show: BoolProperty(name="Show", default=True)
    index: IntProperty(name="Value", default=0, min=0,
                       description="Value index (linear) or group (accmotion)")

    def run(self, context, track):
        tools.show_derivatives(track, self.show, self.index)
        return None


class SCRIPT_ANIM_OT_track_path(bpy.types.Operator):
    """Show the 3D path of three tracks used as x, y and z (a curve object)"""

    bl_idname = "script_anim.track_path"
    bl_label = "Show 3D Path"
    bl_options = {"REGISTER", "UNDO"}

    x: EnumProperty(name="X", items=track_items)
    y: EnumProperty(name="Y", items=track_items)
    z: EnumProperty(name="Z", items=track_items)
    x_index: IntProperty(name="X value", default=0, min=0)
    y_index: IntProperty(name="Y value", default=0, min=0)
    z_index: IntProperty(name="Z value", default=0, min=0)

    @classmethod
    def poll(cls, context):
        return getattr(context, "scene", None) is not None and \
            bool(tools.tracks_of(context.scene))

    def invoke(self, context, event):
        return context.window_manager.invoke_props_dialog(self)

    def execute(self, context):
        scene = context.scene

        def make_path():
            axes = [(tools.track_by_id(scene, getattr(self, a)), getattr(self, a + "_index"))
                    for a in "xyz"]
            return tools.show_path(scene, axes)

        ok, obj = attempt(self, make_path, user_errors=(tools.TrackEditError,))
        if not ok:
            return {"CANCELLED"}
        self.report({"INFO"}, rpt("Made the path '%s'") % obj.name)
        return {"FINISHED"}


classes = (
    SCRIPT_ANIM_OT_track_insert,
    SCRIPT_ANIM_OT_track_delete,
    SCRIPT_ANIM_OT_track_merge,
    SCRIPT_ANIM_OT_track_scale_interval,
    SCRIPT_ANIM_OT_track_move_mark,
    SCRIPT_ANIM_OT_track_use_tcb,
    SCRIPT_ANIM_OT_track_revert,
    SCRIPT_ANIM_OT_track_derivatives,
    SCRIPT_ANIM_OT_track_path,
)
