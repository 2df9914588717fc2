"""File > Import > Script Object (issue 4, point 1), under the real bpy.

The operator builds the same hierarchy ldobj builds, from the same readers;
a .shp alone is one mesh object; a Wavefront OBJ is refused with a message
that says so; a malformed file is reported with file, line and column and
leaves nothing of itself in the scene.
"""

from __future__ import annotations

import math

import bpy
import pytest

from script_addon.bridge.mirror import PROP_NAME, PROP_PROGRAM
from test_bridge_util import DATA, scene_dump

pytestmark = pytest.mark.bpy


def do_import(path):
    return bpy.ops.script_anim.import_object(filepath=str(path))


def test_import_compound_object_builds_the_hierarchy(addon):
    assert do_import(DATA / "arm.obj") == {"FINISHED"}
    objs = {o.name: o for o in bpy.data.objects}
    assert set(objs) == {"arm", "part0", "part1", "part2", "base", "link1", "link2"}
    assert all(objs[n].type == "EMPTY" for n in ("arm", "part0", "part1", "part2"))
    assert all(objs[n].type == "MESH" for n in ("base", "link1", "link2"))
    assert objs["link1"].data == objs["link2"].data          # one mesh per shape file
    assert objs["link2"].parent == objs["part2"] and objs["part2"].parent == objs["part1"]
    assert tuple(objs["part1"].rotation_euler) == pytest.approx((0, -math.pi / 2, 0))
    assert tuple(objs["link2"].scale) == pytest.approx((0.8, 0.8, 11))
    coll = bpy.data.collections["arm"]                       # its own collection
    assert coll.name in bpy.context.scene.collection.children
    assert {o.name for o in coll.objects} == set(objs)
    # the imported objects are the user's: a Script name, no program owns them
    assert objs["link1"][PROP_NAME] == "link1"
    assert not any(PROP_PROGRAM in o for o in objs.values())
    assert PROP_PROGRAM not in coll
    assert bpy.context.view_layer.objects.active == objs["arm"]
    # importing again makes a second copy, as importers do
    assert do_import(DATA / "arm.obj") == {"FINISHED"}
    assert len(bpy.data.objects) == 14 and "arm.001" in bpy.data.collections


def test_import_primitive_and_bare_shape(addon):
    assert do_import(DATA / "ball.prm") == {"FINISHED"}
    ball = bpy.data.objects["ball"]
    assert ball.type == "MESH" and ball.parent is None
    assert tuple(ball.color[:3]) == pytest.approx((0.9, 0.15, 0.1), abs=1e-6)
    assert do_import(DATA / "cube.shp") == {"FINISHED"}
    cube = bpy.data.objects["cube"]
    assert cube.type == "MESH" and cube.parent is None and not cube.children
    assert len(cube.data.vertices) == 8 and len(cube.data.polygons) == 6
    assert tuple(cube.color) == (1.0, 1.0, 1.0, 1.0)


def test_imported_objects_can_be_named_by_a_script(addon):
    from test_bridge_util import run_program

    do_import(DATA / "ball.obj")
    sess = run_program('script s() { setobj("ball", "px", t); }\nplay s();')
    bpy.context.scene.frame_set(4)
    assert bpy.data.objects["ball"].location.x == 3.0
    sess.reset()                                  # given back as imported
    assert bpy.data.objects["ball"].location.x == 0.0


def test_wavefront_obj_is_refused_with_a_message_that_says_so(addon, tmp_path):
    wf = tmp_path / "mesh.obj"
    wf.write_text("# exported\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    before = scene_dump()
    with pytest.raises(RuntimeError) as info:
        do_import(wf)
    msg = str(info.value)
    assert f"{wf}:2:1: error:" in msg and "Wavefront OBJ" in msg
    assert scene_dump() == before


@pytest.mark.parametrize("case", ["shp", "prm", "obj", "missing-prm", "structure"])
def test_malformed_file_is_an_error_with_position_and_leaves_nothing(addon, tmp_path, case):
    (tmp_path / "tri.shp").write_text("shp\n3 1\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")
    (tmp_path / "tri.prm").write_text("shape tri.shp\ncolor 1 0 0\n")
    if case == "shp":
        target, text, where = "bad.shp", "shp\n3 1\n0 0 0\n1 0 zero\n0 1 0\n3 0 1 2\n", ":4:5:"
    elif case == "prm":
        target, text, where = "bad.prm", "shape tri.shp\ncolor 1 0 0 0\n", ":2:13:"
    elif case == "obj":
        # the error is in a .shp the object's .prm names: its own position
        (tmp_path / "bad.shp").write_text("shp\n3 1\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n")
        (tmp_path / "badshape.prm").write_text("shape bad.shp\n")
        target = "thing.obj"
        text = "thing:\nok (tri.prm)\nworse (badshape.prm) # 1 0 0\n[thing ok worse]\n"
        where = ":6:7:"
    elif case == "missing-prm":
        target, text, where = "thing.obj", "thing:\na (nowhere.prm)\n[thing a]\n", ":2:4:"
    else:
        target, text, where = "thing.obj", "thing:\na (tri.prm)\n[thing a\n", ":4:1:"
    path = tmp_path / target
    path.write_text(text)
    bpy.ops.mesh.primitive_cube_add()              # the user's own things stay as they are
    before = scene_dump()
    with pytest.raises(RuntimeError) as info:
        do_import(path)
    msg = str(info.value)
    assert ": error: " in msg and where in msg, msg
    bad_file = tmp_path / "bad.shp" if case == "obj" else path
    assert f"{bad_file}{where}" in msg, msg
    assert scene_dump() == before
    assert len(bpy.data.meshes) == 1 and len(bpy.data.collections) == 0


def test_import_menu_entry_is_added_and_removed(addon_module, empty_scene):
    def entries():
        return list(getattr(bpy.types.TOPBAR_MT_file_import.draw, "_draw_funcs", []) or [])

    before = entries()
    addon_module.register()
    try:
        module = addon_module.operators.io_import
        assert module.menu_func_import in entries()
        assert "import_object" in dir(bpy.ops.script_anim)
    finally:
        addon_module.unregister()
    assert module.menu_func_import not in entries()
    assert entries() == before
