"""The Bake operator: ``script_anim.bake`` (see :mod:`script_addon.bridge.bake`).

Evaluates every program bound to the scene over a frame range (the scene's
by default), then writes what the scripts set as ordinary keyframes and
detaches the programs from the timeline, so the .blend renders the same
without the add-on. A Script error during the evaluation is reported and
leaves the scene exactly as it was. The evaluation reports its progress
(the window's progress cursor; a bar on a terminal in background mode).

Thin: the work is ``bridge/bake.py``'s; failures are reported through
``operators/reporting.py``.
"""

from __future__ import annotations

import bpy
from bpy.props import BoolProperty, IntProperty

from ..script_addon.bridge import bake as _bake
from ..script_addon.bridge import progress as _progress
from ..script_addon.bridge import session as _session
from ..script_addon.bridge.i18n import rpt
from .reporting import attempt


class SCRIPT_ANIM_OT_bake(bpy.types.Operator):
    """Write what the Script programs of this scene do as keyframes and detach them from the timeline"""

    bl_idname = "script_anim.bake"
    bl_label = "Bake Script Animation"
    bl_options = {"REGISTER", "UNDO"}

    use_scene_range: BoolProperty(name="Scene Frame Range", default=True,
                                  description="Bake the scene's frame range")
    frame_start: IntProperty(name="Start", default=1, min=0,
                             description="First frame to bake")
    frame_end: IntProperty(name="End", default=250, min=0,
                           description="Last frame to bake")

    @classmethod
    def poll(cls, context):
        scene = context.scene
        if scene is None or not any(s.bound for s in _session.sessions_of(scene)):
            cls.poll_message_set("No Script program is bound to this scene's timeline")
            return False
        return True

    def execute(self, context):
        scene = context.scene
        if self.use_scene_range:
            a, b = scene.frame_start, scene.frame_end
        else:
            a, b = self.frame_start, self.frame_end
        n = len([s for s in _session.sessions_of(scene) if s.bound])
        prog = _progress.progress("baking", max(n, 1) * max(b - a + 1, 1))
        try:
            ok, results = attempt(self, _bake.bake_scene, scene, a, b, progress=prog,
                                  user_errors=(_bake.BakeError,))
        finally:
            prog.end()
        if not ok:
            return {"CANCELLED"}
        count = sum(len(r.objects) for r in results)
        self.report({"INFO"}, rpt("Baked %d objects over frames %d-%d") % (count, a, b))
        return {"FINISHED"}


classes = (SCRIPT_ANIM_OT_bake,)
