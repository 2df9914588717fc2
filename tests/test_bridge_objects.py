"""Script objects as Blender objects (issue 4, point 2), under the real bpy.

ldobj builds the hierarchy; every object built-in and every setobj parameter
acts on the Blender objects; the Script name stays the identity when Blender
renames an object; running a program twice leaves one copy of everything;
the user's objects are touched only when a script names them, and
Session.reset gives them back as they were.
"""

from __future__ import annotations

import math
import re

import bpy
import pytest

from script_addon.bridge.mirror import MATERIAL, PROP_ADOPTED, PROP_NAME, PROP_PROGRAM
from test_bridge_util import run_program, scene_dump

pytestmark = pytest.mark.bpy


def obj(sess, name):
    return sess.mirror.objects[sess.world.lookup(name).id]


def approx(v, want):
    return tuple(v) == pytest.approx(tuple(want), abs=1e-6)


def test_ldobj_builds_the_hierarchy(addon):
    sess = run_program('ldobj("arm");')
    assert sess.error is None, sess.error
    arm, part0, part1, part2 = (obj(sess, n) for n in ("arm", "part0", "part1", "part2"))
    base, link1, link2 = (obj(sess, n) for n in ("base", "link1", "link2"))
    for joint in (arm, part0, part1, part2):
        assert joint.type == "EMPTY" and joint.data is None
    for prim in (base, link1, link2):
        assert prim.type == "MESH"
    assert link1.data == link2.data                 # one mesh per shape file, shared
    assert link1.data != base.data
    assert len(link1.data.vertices) == 8 and len(link1.data.polygons) == 6
    assert [(o.parent.name if o.parent else None) for o in
            (arm, part0, base, part1, link1, part2, link2)] == \
        [None, "arm", "part0", "part0", "part1", "part1", "part2"]
    # local transforms, as declared (degrees in the file, radians here)
    assert approx(base.location, (0, 0, 0.25)) and approx(base.scale, (1.5, 1.5, 0.25))
    assert approx(part1.rotation_euler, (0, -math.pi / 2, 0))
    assert approx(link1.rotation_euler, (0, math.pi / 2, 0)) and approx(link1.scale, (1, 1, 10))
    assert approx(part2.location, (10, 0, 0))
    # the world matrix Blender computes is the pure world's
    import numpy as np
    bpy.context.view_layer.update()
    for name in ("link2", "base", "part2"):
        assert np.allclose(np.array(obj(sess, name).matrix_world),
                           sess.world.world_matrix(name), atol=1e-6)
    # in a collection of the program's own, linked to the scene
    coll = bpy.data.collections["Script: prog.s"]
    assert coll.name in bpy.context.scene.collection.children
    assert {o.name for o in coll.objects} == {"arm", "part0", "part1", "part2", "base",
                                              "link1", "link2"}
    # primitives carry the shared colour material (object colour -> base colour)
    mat = bpy.data.materials[MATERIAL]
    assert link1.data.materials[0] == mat
    info = next(n for n in mat.node_tree.nodes if n.type == "OBJECT_INFO")
    assert info.outputs["Color"].is_linked
    assert approx(link1.color[:3], (0.95, 0.55, 0.1))


def test_every_setobj_parameter(addon):
    sess = run_program("""
ldobj("arm");
setobj("part0", "px", 1); setobj("part0", "py", 2); setobj("part0", "pz", 3);
setobj("part1", "pxyz", 4, 5, 6);
setobj("part0", "rx", 0.1); setobj("part0", "ry", 0.2); setobj("part0", "rz", 0.3);
setobj("part2", "rxyz", 0.4, 0.5, 0.6);
setobj("base", "sx", 2); setobj("base", "sy", 3); setobj("base", "sz", 4);
setobj("link2", "sxyz", 0.5, 0.6, 0.7);
setobj("part2", "visible", 0);
setobj("base", "color", 0.1, 0.2, 0.3);
setobj("part1", "color", 0.9, 0.8, 0.7);
print("%g %g %g %g\\n", getobj("part0", "py"), getobj("part2", "ry"),
      getobj("base", "sz"), getobj("part2", "visible"));
""")
    assert sess.error is None, sess.error
    assert approx(obj(sess, "part0").location, (1, 2, 3))
    assert approx(obj(sess, "part1").location, (4, 5, 6))
    assert approx(obj(sess, "part0").rotation_euler, (0.1, 0.2, 0.3))
    assert approx(obj(sess, "part2").rotation_euler, (0.4, 0.5, 0.6))
    assert approx(obj(sess, "base").scale, (2, 3, 4))
    assert approx(obj(sess, "link2").scale, (0.5, 0.6, 0.7))
    # visible 0 on a joint hides its whole subtree, in the viewport and the render
    for name in ("part2", "link2"):
        o = obj(sess, name)
        assert o.hide_viewport and o.hide_render, name
    for name in ("arm", "part1", "link1", "base"):
        o = obj(sess, name)
        assert not o.hide_viewport and not o.hide_render, name
    # colour: the object colour (the shared material shows it); a joint's colour
    # paints its subtree
    assert approx(obj(sess, "base").color, (0.1, 0.2, 0.3, 1))
    assert approx(obj(sess, "link1").color, (0.9, 0.8, 0.7, 1))
    assert approx(obj(sess, "link2").color, (0.9, 0.8, 0.7, 1))
    assert sess.log[0] == "2 0.5 4 0"


def test_structure_built_ins(addon):
    scene = bpy.context.scene
    sess = run_program("""
ldobj("arm");
ldobj("ball");
aliasobj("ball", "b");
cpyobj("arm", "arm2");
groupobj("pair", "arm", "b");
script s()
{
    setobj("b", "px", t);
    on (t == 2) detachobj("pair", "ball");
    on (t == 3) attachobj("part2", "ball");
    on (t == 4) delobj("arm2");
}
play s();
""")
    assert sess.error is None, sess.error
    ball = obj(sess, "ball")
    assert obj(sess, "b") == ball                       # an alias is the same object
    assert ball.parent.name == "pair" and obj(sess, "arm").parent.name == "pair"
    assert obj(sess, "pair").type == "EMPTY"
    copy = obj(sess, "arm2")
    assert copy.name == "arm2" and copy.parent is None
    assert obj(sess, "arm2.link1").data == obj(sess, "link1").data   # shares the mesh
    assert obj(sess, "arm2.link1").parent == obj(sess, "arm2.part1")
    scene.frame_set(3)                                   # t == 2 ran: detached
    assert ball.parent is None and approx(ball.location, (2, 0, 0))
    scene.frame_set(4)                                   # t == 3 ran: attached to part2
    assert ball.parent == obj(sess, "part2")
    n_before = len(bpy.data.objects)
    scene.frame_set(5)                                   # t == 4 ran: the copy is deleted
    assert len(bpy.data.objects) == n_before - 7
    assert bpy.data.objects.get("arm2") is None and bpy.data.objects.get("arm2.link2") is None
    scene.frame_set(2)                                   # back: everything as it was
    assert bpy.data.objects.get("arm2") is not None and ball.parent.name == "pair"


def test_script_name_survives_a_blender_rename(addon):
    scene = bpy.context.scene
    sess = run_program('ldobj("ball");\nscript s() { setobj("ball", "px", t); }\nplay s();')
    ball = obj(sess, "ball")
    ball.name = "Renamed by the user"
    scene.frame_set(6)
    assert bpy.data.objects["Renamed by the user"].location.x == 5.0
    assert bpy.data.objects["Renamed by the user"][PROP_NAME] == "ball"
    # and running the program again keeps using that object
    sess = run_program('ldobj("ball");\nscript s() { setobj("ball", "px", 2 * t); }\nplay s();')
    assert obj(sess, "ball").name == "Renamed by the user"
    assert bpy.data.objects.get("ball") is None
    assert bpy.data.objects["Renamed by the user"].location.x == 10.0


def test_running_twice_leaves_one_copy_of_everything(addon):
    scene = bpy.context.scene
    src = ('ldobj("arm");\nldobj("ball");\nscript s() { setobj("ball", "px", t);\n'
           '  on (t == 3) cpyobj("ball", "late"); }\nplay s();')
    run_program(src)
    scene.frame_set(10)
    first = scene_dump()
    objects = set(first["objects"])
    assert "late" in objects
    for _ in range(2):
        run_program(src)
    again = scene_dump()
    assert again == first                               # same objects, same state, no .001
    assert not any(re.search(r"\.\d{3}$", n) for n in again["objects"])
    # a changed program: what it no longer makes is removed, the rest is reused
    arm_before = bpy.data.objects["arm"]
    run_program('ldobj("arm");')
    assert sorted(o.name for o in bpy.data.objects) == sorted(
        ["arm", "part0", "part1", "part2", "base", "link1", "link2"])
    assert bpy.data.objects["arm"] == arm_before
    assert sorted(m.name for m in bpy.data.meshes) == ["cylinder", "link"]


def _user_scene():
    scene = bpy.context.scene
    me = bpy.data.meshes.new("UserMesh")
    me.from_pydata([(0, 0, 0), (1, 0, 0), (0, 1, 0)], [], [(0, 1, 2)])
    cube = bpy.data.objects.new("Cube", me)
    lamp = bpy.data.objects.new("Lamp", bpy.data.lights.new("Lamp", "POINT"))
    holder = bpy.data.objects.new("Holder", None)
    for o in (cube, lamp, holder):
        scene.collection.objects.link(o)
    cube.parent = holder
    holder.location = (0, 0, 3)
    cube.location = (1, 2, 3)
    cube.rotation_mode = "QUATERNION"
    cube.rotation_quaternion = (0.9, 0.1, 0.3, 0.2)
    cube.scale = (2, 2, 2)
    cube.color = (0.5, 0.5, 0.5, 0.25)
    lamp.location = (7, 7, 7)
    bpy.context.view_layer.update()
    return scene, cube, lamp


def test_user_objects_adopted_by_name_and_given_back(addon):
    scene, cube, lamp = _user_scene()
    before = scene_dump()
    sess = run_program("""
ldobj("ball");
script s()
{
    on (t == 2) setobj("Cube", "px", 10);
    if (t >= 2) setobj("Cube", "rz", t);
    on (t == 3) setobj("Cube", "visible", 0);
    on (t == 4) setobj("Cube", "color", 1, 0, 0);
    on (t == 5) attachobj("ball", "Cube");
    setobj("ball", "py", t);
}
play s();
""")
    assert sess.error is None, sess.error
    # not named yet: untouched
    assert scene_dump()["objects"]["Cube"] == before["objects"]["Cube"]
    scene.frame_set(3)                          # t == 2: adopted and moved
    assert cube.location.x == 10.0 and cube.location.y == 2.0
    assert cube.parent.name == "Holder"         # its own parent stays
    assert PROP_ADOPTED in cube and PROP_PROGRAM not in cube
    assert cube.rotation_euler.z == 2.0
    scene.frame_set(7)                          # hidden, coloured, attached to the ball
    assert cube.hide_viewport and cube.hide_render
    assert approx(cube.color, (1, 0, 0, 0.25))
    assert cube.parent == obj(sess, "ball")
    assert scene_dump()["objects"]["Lamp"] == before["objects"]["Lamp"]   # never named
    scene.frame_set(2)                          # a frame before the adoption: as it was
    assert scene_dump()["objects"]["Cube"] == before["objects"]["Cube"]
    scene.frame_set(7)
    sess.reset()                                # gives it back, removes the program's objects
    after = scene_dump()
    assert after["objects"] == before["objects"]
    assert after["collections"] == before["collections"]
    assert after["meshes"] == before["meshes"] and after["materials"] == before["materials"]


def test_delobj_of_a_user_object_hides_it_and_reset_brings_it_back(addon):
    scene, cube, lamp = _user_scene()
    before = scene_dump()
    sess = run_program('script s() { on (t == 1) delobj("Cube"); }\nplay s();\n'
                       'script later() { if (t == 3) setobj("Cube", "px", 1); }')
    scene.frame_set(3)
    assert bpy.data.objects.get("Cube") is not None     # never deleted: hidden
    assert cube.hide_viewport and cube.hide_render
    assert sess.world.get("Cube") is None
    scene.frame_set(1)                                  # before the delobj
    assert scene_dump()["objects"]["Cube"] == before["objects"]["Cube"]
    scene.frame_set(4)
    sess.reset()
    assert scene_dump()["objects"] == before["objects"]


def test_a_deleted_user_object_is_unknown_to_the_script(addon):
    scene, cube, lamp = _user_scene()
    sess = run_program('script s() { on (t == 1) delobj("Cube");\n'
                       '  on (t == 2) setobj("Cube", "px", 1); }\nplay s();')
    scene.frame_set(5)
    assert sess.paused and "no object named 'Cube'" in sess.error.format()


def test_objects_deleted_by_the_user_come_back_at_the_next_frame(addon):
    scene = bpy.context.scene
    sess = run_program('ldobj("arm");\nscript s() { setobj("part1", "rz", t);\n'
                       '  setobj("link2", "px", t); }\nplay s();')
    scene.frame_set(3)
    # with the Delete operator (as in the viewport), and through the Python API
    part1 = bpy.data.objects["part1"]
    with bpy.context.temp_override(selected_objects=[part1], active_object=part1):
        bpy.ops.object.delete()
    bpy.data.objects.remove(bpy.data.objects["link2"])
    assert bpy.data.objects.get("part1") is None and bpy.data.objects.get("link2") is None
    scene.frame_set(5)                          # no error, nothing raised: made again
    assert not sess.paused and sess.error is None
    part1 = bpy.data.objects["part1"]
    link2 = bpy.data.objects["link2"]
    assert part1.rotation_euler.z == 4.0 and link2.location.x == 4.0
    assert part1.parent == bpy.data.objects["part0"]
    assert bpy.data.objects["link1"].parent == part1 and bpy.data.objects["part2"].parent == part1
    assert link2.parent == bpy.data.objects["part2"]
    import numpy as np
    bpy.context.view_layer.update()
    assert np.allclose(np.array(link2.matrix_world), sess.world.world_matrix("link2"), atol=1e-5)


def test_after_undo_the_objects_are_found_again_by_script_name(addon):
    from script_addon.bridge import handlers

    scene = bpy.context.scene
    scene_cube = bpy.data.objects.new("Cube", None)
    scene.collection.objects.link(scene_cube)
    sess = run_program('ldobj("arm");\nscript s() { setobj("part1", "rz", t);\n'
                       '  setobj("Cube", "px", t); }\nplay s();')
    scene.frame_set(4)
    assert "on_undo" in [f.__name__ for f in bpy.app.handlers.undo_post]
    # what an undo can do: data-blocks replaced, a change of ours reverted
    bpy.data.objects.remove(bpy.data.objects["link1"])
    bpy.data.objects["part1"].rotation_euler.z = 0.0
    scene_cube.location.x = 0.0
    handlers.on_undo()
    assert bpy.data.objects["link1"].parent == bpy.data.objects["part1"]
    assert bpy.data.objects["part1"].rotation_euler.z == 3.0
    assert scene_cube.location.x == 3.0
    assert sorted(o.name for o in bpy.data.objects) == sorted(
        ["arm", "part0", "part1", "part2", "base", "link1", "link2", "Cube"])
    scene.frame_set(6)
    assert bpy.data.objects["part1"].rotation_euler.z == 5.0
    sess.reset()
    assert scene_cube.location.x == 0.0 and len(bpy.data.objects) == 1
