"""Baking (issue 4, point 5), under the real bpy.

The bake writes what the scripts set as keyframes (LINEAR transforms,
CONSTANT hide flags) through compat.py, detaches the tree, and the saved
.blend plays the same without the add-on; a Script error during a bake
leaves the scene exactly as it was.
"""

from __future__ import annotations

import numpy as np
import pytest

import bpy
from script_addon.bridge import bake as B
from script_addon.bridge import compat
from script_addon.bridge import session as S
from script_addon.bridge.mirror import PROP_BAKED, PROP_NAME
from test_bridge_util import run_blender, run_program, scene_dump

pytestmark = pytest.mark.bpy

PROGRAM = """
ldobj("arm");
ldobj("ball");
script s()
{
    setobj("arm", "pxyz", t * 0.5, sin(t), 0);
    setobj("part0", "rz", t * 0.2);
    setobj("ball", "visible", t % 4 < 2);
    setobj("link1", "color", t / 20, 0.5, 0.5);
    setobj("base", "sz", 0.25);
    on (t == 3) attachobj("part2", "ball");
    on (t == 6) cpyobj("link2", "extra");
    on (t == 9) delobj("extra");
}
play s();
"""
START, END = 1, 12


def matrices():
    """Per frame of the range: (matrix_world, hide_render) of every object by
    name. Blender does not evaluate hidden objects: their matrix is None."""
    scene = bpy.context.scene
    out = {}
    for f in range(START, END + 1):
        scene.frame_set(f)
        out[f] = {o.name: (None if o.hide_render else np.array(o.matrix_world).tolist(),
                           o.hide_render)
                  for o in bpy.data.objects}
    return out


def live(scene):
    """The live session, and per frame the Script world's matrix and
    visibility of every object that exists then (by Script name)."""
    sess = run_program(PROGRAM)
    assert sess.error is None, sess.error
    scene.frame_start, scene.frame_end = START, END
    want = {}
    for f in range(START, END + 1):
        scene.frame_set(f)
        w = sess.world
        want[f] = {n.name: (w.world_matrix(n).tolist(), not w.effective_visible(n))
                   for n in w.nodes()}
        for name, (m, hidden) in want[f].items():   # what the live scene shows
            o = sess.mirror.objects[w.get(name).id]
            assert o.hide_render == hidden
            if not hidden:
                assert np.allclose(np.array(o.matrix_world), m, atol=1e-5)
    return sess, want


def check(got, want):
    """Baked frames ``got`` (from :func:`matrices`) show the live ``want``."""
    for f in range(START, END + 1):
        for name, (m, hidden) in want[f].items():
            g, g_hidden = got[f][name]
            assert g_hidden == hidden, (f, name)
            if not hidden:
                assert np.allclose(g, m, atol=1e-5), (f, name)
        for name in set(got[f]) - set(want[f]):    # not there at that frame: hidden
            assert got[f][name][1], (f, name)


def curve(obj, path, index=0):
    fc = compat.find_fcurve(obj, path, index)
    assert fc is not None, (obj.name, path, index)
    return fc


def test_bake_keys_what_the_scripts_set(addon):
    scene = bpy.context.scene
    sess, before = live(scene)
    scene.frame_set(5)
    result = B.bake_session(sess)
    assert (result.frame_start, result.frame_end) == (START, END)
    # back to the checkpoint at cycle 0, then one cycle per frame of the range
    assert result.cycles == END - START + 1
    arm = bpy.data.objects["arm"]
    assert set(result.keyed["arm"]) == {"location"}
    assert set(result.keyed["part0"]) == {"rotation_euler"}
    assert set(result.keyed["base"]) == {"scale"}        # set every frame, constant: keyed
    assert "location" not in result.keyed["base"]          # never set: not keyed
    fc = curve(arm, "location", 0)
    assert len(fc.keyframe_points) == END - START + 1
    assert [tuple(k.co) for k in fc.keyframe_points][:3] == [(1.0, 0.0), (2.0, 0.5), (3.0, 1.0)]
    assert {k.interpolation for k in fc.keyframe_points} == {"LINEAR"}
    # linear between frames: motion blur sees the motion
    assert fc.evaluate(2.5) == pytest.approx(0.75)
    ball = bpy.data.objects["ball"]
    hide = curve(ball, "hide_render")
    assert {k.interpolation for k in hide.keyframe_points} == {"CONSTANT"}
    assert [k.co[1] for k in hide.keyframe_points][:5] == [0, 0, 1, 1, 0]
    assert curve(ball, "hide_viewport").keyframe_points[2].co[1] == 1
    link1 = bpy.data.objects["link1"]
    assert curve(link1, "color", 0).evaluate(11) == pytest.approx(0.5, abs=1e-6)
    # through compat.py: a slot on Blender 4.4+/5.x, action.fcurves on 4.2 LTS
    action = arm.animation_data.action
    if compat.SLOTTED:
        assert arm.animation_data.action_slot is not None
    else:
        assert {fc.data_path for fc in action.fcurves} == {"location"}
    assert action[PROP_BAKED] == sess.key
    assert {fc.data_path for fc in compat.all_fcurves(action)} == {"location"}
    # the channel groups, one per kind of channel (made with the curve on 5.0)
    groups = {(fc.data_path, fc.group.name if fc.group else None)
              for o in ("arm", "ball", "link1") for fc in
              compat.all_fcurves(bpy.data.objects[o].animation_data.action)}
    assert {("location", "Object Transforms"), ("hide_render", "Visibility"),
            ("hide_viewport", "Visibility"), ("color", "Color")} <= groups
    assert {g for _path, g in groups} == {"Object Transforms", "Visibility", "Color"}
    # detached: no session drives the scene any more, and the binding is gone
    assert S.sessions_of(scene) == [] and sess.key not in dict(scene.get(S.PROP_SESSIONS, {}))
    runs = sess.cycles_run
    assert scene.frame_current == 5
    after = matrices()
    assert sess.cycles_run == runs
    check(after, before)                  # every frame shows what the live scripts showed


def test_objects_that_exist_part_of_the_range_are_hidden_elsewhere(addon):
    scene = bpy.context.scene
    sess, before = live(scene)
    B.bake_session(sess)
    extra = bpy.data.objects["extra"]
    hidden = [k.co[1] for k in curve(extra, "hide_render").keyframe_points]
    # created at t == 6 (frame 7), deleted at t == 9 (frame 10)
    assert hidden == [1, 1, 1, 1, 1, 1, 0, 0, 0, 1, 1, 1]
    for f in (7, 8, 9):
        assert not before[f]["extra"][1]
    assert "extra" not in before[6] and "extra" not in before[10]
    # a parent that changes (attachobj at t == 3): world-space keys, unparented;
    # the keys hold the world transform also at the frames where it is hidden
    ball = bpy.data.objects["ball"]
    assert ball.parent is None
    for f in range(START, END + 1):
        loc = [curve(ball, "location", k).evaluate(f) for k in range(3)]
        assert loc == pytest.approx(np.array(before[f]["ball"][0])[:3, 3], abs=1e-5), f
    scene.frame_set(9)
    assert np.allclose(np.array(ball.matrix_world), before[9]["ball"][0], atol=1e-5)


def test_running_the_program_again_takes_the_objects_back_from_the_bake(addon):
    scene = bpy.context.scene
    sess, before = live(scene)
    B.bake_session(sess)
    baked = [a.name for a in bpy.data.actions if a.get(PROP_BAKED)]
    assert baked
    sess = run_program(PROGRAM)
    assert not [a for a in bpy.data.actions if a.get(PROP_BAKED)]
    assert bpy.data.objects["arm"].animation_data is None or \
        bpy.data.objects["arm"].animation_data.action is None
    scene.frame_set(7)
    assert bpy.data.objects["arm"].location.x == 3.0       # the scripts drive it again


def test_a_script_error_during_the_bake_leaves_the_scene_exactly_as_it_was(addon):
    scene = bpy.context.scene
    bpy.ops.mesh.primitive_cube_add()
    sess = run_program(PROGRAM.replace("play s();", """
track trk;
script late() { if (t % 3 == 0) tkinsert(trk, t, t * t);
                if (t == 8) setobj("arm", "px", sqrt(-1)); }
script both() { on (t == 0) { start s(); start late(); } }
play both();"""), name="late.s")
    assert sess.error is None
    scene.frame_start, scene.frame_end = START, END
    scene.frame_set(4)
    before = scene_dump()
    runs = sess.cycles_run
    with pytest.raises(B.BakeError) as info:
        B.bake_session(sess)
    assert "late.s:" in str(info.value) and ": error: math domain error" in str(info.value)
    assert sess.cycles_run > runs                  # it did evaluate, up to the error
    assert scene_dump() == before                  # and touched nothing
    assert before["scene_curves"]                  # (the track's F-curves included)
    # the session is back at the current frame and still drives the timeline
    assert S.sessions_of(scene) == [sess] and not sess.paused
    scene.frame_set(6)
    assert bpy.data.objects["arm"].location.x == 2.5
    # the operator reports it the same way
    scene.frame_set(4)
    before = scene_dump()
    with pytest.raises(RuntimeError) as info:
        bpy.ops.script_anim.bake()
    assert "math domain error" in str(info.value)
    assert scene_dump() == before


def test_bake_operator(addon):
    scene = bpy.context.scene
    with pytest.raises(RuntimeError, match="poll"):
        bpy.ops.script_anim.bake()                 # nothing bound: the operator is greyed out
    sess, before = live(scene)
    assert bpy.ops.script_anim.bake(use_scene_range=False, frame_start=2,
                                    frame_end=6) == {"FINISHED"}
    fc = curve(bpy.data.objects["arm"], "location", 0)
    assert [k.co[0] for k in fc.keyframe_points] == [2, 3, 4, 5, 6]
    assert S.sessions_of(scene) == []


def test_baked_blend_renders_the_same_without_the_addon(addon, tmp_path):
    scene = bpy.context.scene
    sess, before = live(scene)
    B.bake_session(sess)
    path = tmp_path / "baked.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(path))
    names = {o.name: o[PROP_NAME] for o in bpy.data.objects if PROP_NAME in o}
    results = run_blender(f"""
        import numpy as np
        assert "script_animation" not in sys.modules
        bpy.ops.wm.open_mainfile(filepath={str(path)!r})
        scene = bpy.context.scene
        out = {{}}
        for f in range({START}, {END} + 1):
            scene.frame_set(f)
            out[f] = {{o.name: (None if o.hide_render else np.array(o.matrix_world).tolist(),
                               o.hide_render) for o in bpy.data.objects}}
        print("RESULT " + json.dumps(out))
    """, addon=False)
    (got,) = results
    assert set(names) <= set(got[str(START)])
    check({int(f): v for f, v in got.items()}, before)
