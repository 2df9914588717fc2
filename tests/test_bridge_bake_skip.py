"""Baking skips the components that hold still (issue 19, point 1), under the real bpy.

A keyed channel gets an F-curve only for the components that change over the
range; the others are written once to the property. What the baked scene
shows must still be what the scripts showed, frame by frame, also for an
object of the user's own that had F-curves on a skipped and on a keyed
component (the scene had evaluated them before the bake), and
for a channel a script set but that never changes (all its components keyed).
"""

from __future__ import annotations

import numpy as np
import pytest

import bpy
from script_addon.bridge import bake as B
from script_addon.bridge import compat
from test_bridge_util import run_program

pytestmark = pytest.mark.bpy

PROGRAM = """
ldobj("cube");
script s()
{
    setobj("cube", "pxyz", t * 0.5, 2, 3);
    setobj("cube", "rz", t * 0.1);
    setobj("cube", "color", t / 10, 0.25, 0.5);
    setobj("cube", "sz", 0.5);
    setobj("mine", "px", t);
}
play s();
"""
START, END = 1, 8


def live(scene):
    """Per frame: the Script world's location, rotation, scale and colour of
    ``cube`` and ``mine``."""
    mine = bpy.data.objects.new("mine", None)
    scene.collection.objects.link(mine)
    mine.location = (0.0, 7.0, 1.0)
    for f, z in ((1, 1.0), (8, 9.0)):          # the user's own keys on location z
        mine.location[2] = z
        mine.keyframe_insert("location", index=2, frame=f)
    for f, x in ((1, 100.0), (8, 200.0)):      # and on x, which the program sets
        mine.location[0] = x
        mine.keyframe_insert("location", index=0, frame=f)
    scene.frame_start, scene.frame_end = START, END
    sess = run_program(PROGRAM)
    assert sess.error is None, sess.error
    want = {}
    for f in range(START, END + 1):
        scene.frame_set(f)
        w = sess.world
        want[f] = {name: (w.get(name).loc, w.get(name).rot, w.get(name).scale,
                          w.get(name).color) for name in ("cube", "mine")}
    return sess, want


def test_a_component_that_holds_still_gets_no_fcurve_and_reads_back_right(addon):
    scene = bpy.context.scene
    sess, want = live(scene)
    assert want[1]["mine"][0][2] == want[END]["mine"][0][2]   # the program holds z
    result = B.bake_session(sess)
    cube, mine = bpy.data.objects["cube"], bpy.data.objects["mine"]
    assert set(result.keyed["cube"]) == {"location", "rotation_euler", "scale", "color"}
    assert set(result.keyed["mine"]) == {"location"}
    # what changes is keyed, what holds still is not
    keyed = {(fc.data_path, fc.array_index)
             for fc in compat.all_fcurves(cube.animation_data.action)}
    assert keyed == {("location", 0), ("rotation_euler", 2), ("color", 0),
                     ("scale", 0), ("scale", 1), ("scale", 2)}   # set, constant: all three
    # the user's F-curve on the skipped component is gone (else it would win);
    # the one on a keyed component is rewritten with the scripts' keys
    assert compat.find_fcurve(mine, "location", 2) is None
    x = compat.find_fcurve(mine, "location", 0)
    assert [tuple(k.co) for k in x.keyframe_points] == [(f, f - 1.0) for f in range(START, END + 1)]
    alpha = cube.color[3]
    for f in range(START, END + 1):
        scene.frame_set(f)
        for name, obj in (("cube", cube), ("mine", mine)):
            loc, rot, scale, color = want[f][name]
            assert tuple(obj.location) == pytest.approx(loc, abs=1e-6), (f, name)
            assert tuple(obj.rotation_euler) == pytest.approx(rot, abs=1e-6), (f, name)
            assert tuple(obj.scale) == pytest.approx(scale, abs=1e-6), (f, name)
        assert tuple(cube.color) == pytest.approx(want[f]["cube"][3] + (alpha,), abs=1e-6)
        m = np.array(mine.matrix_world)
        assert m[:3, 3] == pytest.approx(want[f]["mine"][0], abs=1e-6)
