"""Handler hygiene (issue 4, point 9): after unregister() nothing of ours is
left in Blender — no handler, property, class, operator or menu entry — even
after sessions ran, played, baked and imported; and the frame handler no
longer drives anything."""

from __future__ import annotations

import signal

import bpy
import pytest

from test_bridge_util import DATA, run_program

pytestmark = pytest.mark.bpy

MENUS = ("TOPBAR_MT_file_import", "TOPBAR_MT_file_export", "TEXT_MT_editor_menus",
         "TEXT_MT_text", "GRAPH_MT_key", "VIEW3D_MT_add")
TYPES = ("Scene", "Object", "Text", "Action", "WindowManager", "Collection", "Camera",
         "Mesh", "FCurve", "Keyframe", "Preferences")


def ours(fn):
    mod = getattr(fn, "__module__", "") or ""
    return mod.startswith(("script_addon", "script_animation", "bl_ext"))


def state():
    handlers = {name: [fn for fn in getattr(bpy.app.handlers, name) if ours(fn)]
                for name in dir(bpy.app.handlers)
                if isinstance(getattr(bpy.app.handlers, name), list)}
    return {
        "handlers": {k: v for k, v in handlers.items() if v},
        "types": sorted(n for n in dir(bpy.types) if n.startswith("SCRIPT_ANIM")),
        "props": {t: sorted(getattr(bpy.types, t).bl_rna.properties.keys()) for t in TYPES},
        "menus": {m: [f for f in (getattr(getattr(bpy.types, m).draw, "_draw_funcs", None)
                                  or ()) if ours(f)] for m in MENUS if hasattr(bpy.types, m)},
        "ops": sorted(dir(bpy.ops.script_anim)),
    }


def test_nothing_of_ours_is_left_after_unregister(addon_module, empty_scene, tmp_path):
    from script_addon.bridge import bake, session as S
    from script_addon.runtime import watchdog as W

    W.restore_signal()          # an earlier test of this process may have armed it
    alarm = signal.getsignal(signal.SIGALRM)
    before = state()
    assert before["handlers"] == {} and before["ops"] == [] and before["types"] == []
    addon_module.register()
    try:
        during = state()
        assert "frame_change_pre" in during["handlers"] and "load_post" in during["handlers"]
        assert {"import_object", "bake"} <= set(during["ops"])
        assert "SCRIPT_ANIM_OT_import_object" in during["types"]
        assert "SCRIPT_ANIM_OT_bake" in during["types"]
        assert during["menus"]["TOPBAR_MT_file_import"]
        # use everything: run, play, seek, bake, import, save
        scene = bpy.context.scene
        sess = run_program('ldobj("ball");\nscript s() { setobj("ball", "px", t); }\nplay s();')
        scene.frame_set(5)
        bake.bake_session(sess, 1, 5)
        run_program('ldobj("arm");\nscript s() { setobj("arm", "pz", t); }\nplay s();',
                    name="second.s")
        scene.frame_set(3)
        bpy.ops.script_anim.import_object(filepath=str(DATA / "cube.prm"))
        bpy.ops.wm.save_as_mainfile(filepath=str(tmp_path / "x.blend"))
        assert S.SESSIONS
        assert signal.getsignal(signal.SIGALRM) == W._Alarm.handler   # the guard ran
    finally:
        addon_module.unregister()
    assert state() == before
    assert S.SESSIONS == {}
    assert signal.getsignal(signal.SIGALRM) == alarm    # the disposition is given back
    # the timeline drives nothing now: the objects keep their state
    arm = bpy.data.objects["arm"]
    z = arm.location.z
    bpy.context.scene.frame_set(40)
    assert arm.location.z == z
    # registering again works, and adds each handler once
    addon_module.register()
    try:
        again = state()
        assert again["handlers"] == during["handlers"]
        assert all(len(v) == len(set(v)) for v in again["handlers"].values())
    finally:
        addon_module.unregister()
    assert state() == before
