"""Issue 15 inside Blender: deep event trees survive checkpoints, output
without newlines stays cheap and bounded, a NaN mark is no Graph Editor edit."""

from __future__ import annotations

import bpy
import pytest

from script_addon.bridge import session as S
from test_fcurve_util import run, tick

pytestmark = pytest.mark.bpy

DEEP = """
real deepest;
script s(real d) {
    if (t == 0 && d < 900) start s(d + 1);
    if (d > deepest) deepest = d;
}
play s(0);
"""


def test_a_900_level_event_tree_survives_checkpoints_and_seeks(addon):
    sess = run(DEEP)
    scene = bpy.context.scene
    scene.frame_set(scene.frame_start + 45)        # past two checkpoints
    assert sess.error is None, sess.error and sess.error.format()
    assert sess.checkpoints
    scene.frame_set(scene.frame_start + 3)         # restores a checkpoint (or the start)
    scene.frame_set(scene.frame_start + 27)
    assert sess.error is None, sess.error and sess.error.format()
    assert sess.rt.G["v_deepest"] == 900.0
    depth, inst = 0, sess.roots[0]
    while inst.children:
        inst = inst.children[0]
        depth += 1
    assert depth == 900 and inst.t == 28.0        # t counts on after each activation


def test_printing_without_newlines_keeps_the_log_bounded(addon):
    sess = run('script s() { print("x"); if (t == 199) stop; }\nplay s();')
    scene = bpy.context.scene
    scene.frame_set(scene.frame_start + 150)
    assert sess.error is None
    assert sess._partial == "x" * 151 and not sess.log
    big = run('script s() { print("%9000s", "y"); if (t == 99) stop; }\nplay s();',
              name="big.s")
    assert big.error is None                       # at frame +150: all its 100 cycles
    assert len(big._partial) <= S.LOG_WIDTH
    assert all(len(line) <= S.LOG_WIDTH for line in big.log)
    assert sum(map(len, big.log)) + len(big._partial) == 9000 * 100


def test_a_nan_mark_is_not_taken_for_a_graph_editor_edit(addon):
    sess = run("""
        track k;
        real v;
        x = 1e308 * 10 - 1e308 * 10;
        tkinsert(k, 0, x);
        tkinsert(k, 10, 1);
        script s() { if (t == 3) tkinsert(k, 10, 5); v = tkget(k, 10, 0); }
        play s();
    """)
    k = sess.rt.G["v_k"]
    scene = bpy.context.scene
    scene.frame_set(scene.frame_start + 1)
    tick()
    assert not k.refresh() and not k.edited
    scene.frame_set(scene.frame_start + 5)
    tick()
    assert not k.edited
    assert sess.rt.G["v_v"] == 5.0                 # the program's change took effect


def test_an_object_nested_300_levels_deep_loads_in_blender(addon, tmp_path):
    from test_hardening_data import deep_obj
    import shutil
    from conftest import ROOT
    for f in ("tet.prm", "tet.shp"):
        shutil.copy(ROOT / "tests" / "data" / f, tmp_path / f)
    (tmp_path / "deep.obj").write_text(deep_obj(300))
    sess = run('ldobj("deep");\nscript s() { setobj("j0", "px", t); }\nplay s();',
               options={"path": [str(tmp_path)]})
    scene = bpy.context.scene
    scene.frame_set(scene.frame_start + 2)
    assert sess.error is None, sess.error and sess.error.format()
    obj = bpy.data.objects["tip"]
    depth, p = 0, obj.parent
    while p is not None:
        depth, p = depth + 1, p.parent
    assert depth == 300
    assert obj.matrix_world.translation.x == 2.0
    assert obj.matrix_world.translation.z == 300.0


def test_the_memory_budget_follows_seeks(addon):
    from script_addon.runtime import events
    from script_addon.memory import track_bytes
    sess = run("""
        track k;
        script kid() { if (t == 30) stop; }
        script s() { tkinsert(k, t, t); start kid(); }
        play s();
    """)
    scene = bpy.context.scene
    rt = sess.rt
    k = rt.G["v_k"]
    for frame in (45, 7, 33, 2):
        scene.frame_set(scene.frame_start + frame)
        assert sess.error is None
        assert rt.memory.held(id(k)) == track_bytes(k) and len(k) == frame + 1
        assert rt.memory.events == sum(events.held_bytes(r) for r in sess.roots)
        assert rt.memory.held("objects") == 0


def test_growing_strings_and_local_arrays_stop_at_the_budget_and_blender_goes_on(addon):
    scene = bpy.context.scene
    sess = run("""
        string a[1000];
        script s() { a[t] = sprintf("%100000s", "y"); }
        play s();
    """, options={"memory": 1 << 20})
    scene.frame_set(scene.frame_start + 30)
    err = sess.error
    assert err is not None and (err.line, err.col) == (3, 29)
    assert "memory budget of 1 MiB exceeded by the string sprintf() made" in err.message
    assert "Preferences > Add-ons > Script > Memory Budget" in err.message
    text = bpy.data.texts.new("local.s")
    text.write("""
        script s() real a[100000]; { if (t == 0) start s(); }
        play s();
    """)
    local = S.run_text(text, scene, options={"memory": 16 << 20})
    scene.frame_set(scene.frame_start + 2)
    assert local.error is not None and local.error.line == 2
    assert "exceeded by a local array of 100000 elements" in local.error.message
    ok = run('script s() real b[1000]; { b[t] = t; }\nplay s();', name="ok.s",
             options={"memory": 16 << 20})
    scene.frame_set(scene.frame_start + 40)          # Blender and other sessions go on
    scene.frame_set(scene.frame_start + 5)
    assert ok.error is None and ok.roots[0].t == 6.0
