"""The Graph Editor's Track panel (sidebar, Script tab): the active track's
marks, tension / continuity / bias sliders for its selected marks (the
handles follow live), and the track-editor commands.

The active track is the track of the active F-curve. The sliders are
properties of ``WindowManager.script_anim_track`` whose getters read the
first selected mark and whose setters edit every selected mark (through
:func:`track_tools.set_tcb`, so the F-curve handles are re-derived at once
and the running program recomputes).
"""

from __future__ import annotations

import bisect

import bpy
from bpy.props import FloatProperty, PointerProperty

from ..script_addon.bridge.running import live_track
from ..script_addon.bridge.track_paths import ACCMOTION, LINEAR, SPLINE
from ..script_addon.bridge import track_tools as tools
from ..script_addon.bridge import reports
from ..script_addon.bridge.i18n import iface as _t, rpt
from ..script_addon.errors import ScriptError

MAX_ROWS = 12          # marks listed around the selection / current frame


def active_marks(context, readonly=True):
    """``(track, selected keys)`` of the active track (None, [] if none)."""
    track, what = tools.active_track(context, readonly=readonly)
    if track is None:
        return None, []
    return track, tools.selected_keys(track)


def _getter(index):
    def get(self):
        try:
            track, keys = active_marks(bpy.context)
            values = track.values_at(keys[0]) if track is not None and keys else None
        except Exception:  # noqa: BLE001 - drawing must never fail
            return 0.0
        return float(values[index]) if values is not None and len(values) > index else 0.0
    return get


def _setter(name):
    def set_(self, value):
        track, keys = active_marks(bpy.context, readonly=False)
        if track is None:
            return
        try:                             # no keys selected: set_tcb says so
            tools.set_tcb(track, keys, **{name: value})
        except (tools.TrackEditError, ScriptError) as e:
            reports.report_info(rpt("Script: %s") % e)   # the Info area, not the console
        except Exception as e:  # noqa: BLE001 - a slider must never raise into Blender
            reports.report_info(rpt("Script: internal error while setting %s: %s: %s")
                                % (name, type(e).__name__, e))
    return set_


class SCRIPT_ANIM_PG_track(bpy.types.PropertyGroup):
    """Tension, continuity and bias of the active track's selected marks."""

    tension: FloatProperty(name="Tension", soft_min=-1.0, soft_max=1.0, step=5,
                           get=_getter(1), set=_setter("tension"),
                           description="Tension of the selected marks (1 stops the "
                                       "curve at the key, -1 doubles its speed)")
    continuity: FloatProperty(name="Continuity", soft_min=-1.0, soft_max=1.0, step=5,
                              get=_getter(2), set=_setter("continuity"),
                              description="Continuity of the selected marks "
                                          "(non-zero makes a corner)")
    bias: FloatProperty(name="Bias", soft_min=-1.0, soft_max=1.0, step=5,
                        get=_getter(3), set=_setter("bias"),
                        description="Bias of the selected marks (1 overshoots, "
                                    "-1 undershoots)")


def mark_rows(track, selected, frame, limit=MAX_ROWS):
    """``(key, values, selected, manual)`` of the marks the panel lists: a
    window of ``limit`` marks around the first selected mark (or ``frame``),
    and whether marks were left out before / after it."""
    marks = track.marks()
    manual = set(track.manual_keys)
    chosen = set(selected)
    centre = selected[0] if selected else frame
    keys = [k for k, _ in marks]
    i = bisect.bisect_left(keys, centre)
    lo = max(0, min(i - limit // 2, len(marks) - limit))
    hi = min(len(marks), lo + limit)
    rows = [(k, v, k in chosen, k in manual) for k, v in marks[lo:hi]]
    return rows, lo > 0, hi < len(marks)


def _num(x):
    return f"{x:.4g}"


class GRAPH_PT_script_track(bpy.types.Panel):
    """The active Script track: marks, T/C/B, track-editor commands."""

    bl_space_type = "GRAPH_EDITOR"
    bl_region_type = "UI"
    bl_category = "Script"
    bl_label = "Track"

    @classmethod
    def poll(cls, context):
        try:
            return tools.active_track(context, readonly=True)[0] is not None
        except Exception:  # noqa: BLE001
            return False

    def draw(self, context):
        layout = self.layout
        track, keys = active_marks(context)
        if track is None:
            layout.label(text="The active F-curve is not a Script track")
            return
        live = live_track(context.scene, track.prog, track.name) is not None
        col = layout.column(align=True)
        col.label(text=f"{track.name}  ({track.prog})", icon="GRAPH", translate=False)
        kind = {LINEAR: _t("Linear"), SPLINE: _t("Spline"),
                ACCMOTION: _t("Accmotion")}.get(track.kind, track.kind)
        col.label(text=(_t("%s, %d marks of %d values") if live else
                        _t("%s, %d marks of %d values (program not running)"))
                  % (kind, len(track), track.nvalues), translate=False)
        if track.edited:
            box = layout.box()
            box.label(text="Edited here: the program's top level", icon="PINNED")
            box.label(text="does not change it")
            box.operator("script_anim.track_revert", icon="LOOP_BACK")

        box = layout.box()
        rows, before, after = mark_rows(track, keys,
                                        track.key_of(context.scene.frame_current))
        if not rows:
            box.label(text="No marks")
        if before:
            box.label(text="...")
        for key, values, selected, manual in rows:
            text = f"{_num(key)}:  " + "  ".join(_num(v) for v in values)
            icon = "ERROR" if manual else ("KEYFRAME_HLT" if selected else "KEYFRAME")
            box.label(text=text, icon=icon, translate=False)
        if after:
            box.label(text="...")

        if track.kind == SPLINE and track.nvalues:
            col = layout.column(align=True)
            if keys:
                ui = context.window_manager.script_anim_track
                col.prop(ui, "tension", slider=True)
                col.prop(ui, "continuity", slider=True)
                col.prop(ui, "bias", slider=True)
                manual = [k for k in keys if k in set(track.manual_keys)]
                if manual:
                    col.label(text=_t("%d selected mark(s) with hand-set handles (not TCB)")
                              % len(manual), icon="ERROR", translate=False)
                    col.operator("script_anim.track_use_tcb", icon="HANDLE_AUTO")
            else:
                col.label(text="Select keyframes to set T, C, B", icon="INFO")

        col = layout.column(align=True)
        col.operator("script_anim.track_insert", icon="KEYFRAME_HLT")
        col.operator("script_anim.track_delete", icon="X")
        col.operator("script_anim.track_scale_interval", icon="ARROW_LEFTRIGHT")
        col.operator("script_anim.track_move_mark", icon="CENTER_ONLY")
        col.operator("script_anim.track_merge", icon="AUTOMERGE_ON")
        col = layout.column(align=True)
        col.operator("script_anim.track_derivatives", icon="GRAPH")
        col.operator("script_anim.track_path", icon="CURVE_PATH")
        row = layout.row(align=True)
        row.operator("script_anim.import_trk", text="Import", icon="IMPORT")
        row.operator("script_anim.export_trk", text="Export", icon="EXPORT")


classes = (SCRIPT_ANIM_PG_track, GRAPH_PT_script_track)


def register():
    bpy.types.WindowManager.script_anim_track = PointerProperty(type=SCRIPT_ANIM_PG_track)


def unregister():
    del bpy.types.WindowManager.script_anim_track
