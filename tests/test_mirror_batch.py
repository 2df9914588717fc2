"""Batched transform writes (bridge/batch_writes.py, issue 19 point 5), under the real bpy.

The Mirror writes the first changed transform property of an object through
RNA (which tags it for the depsgraph) and the others of many objects with one
``foreach_set`` over ``bpy.data.objects``. What Blender stores and evaluates
must be exactly what RNA writes give, at every frame reached in any order,
with objects renamed (the order of ``bpy.data.objects`` changes), added and
deleted between frames, for the user's adopted objects too, and the objects
nobody writes must keep their values to the bit.
"""

from __future__ import annotations

import bpy
import numpy as np
import pytest

from test_bridge_util import run_program

pytestmark = pytest.mark.bpy

N = 40

PROGRAM = "\n".join(
    ['ldobj("cube");']
    + [f'cpyobj("cube", "c{i}");' for i in range(N)]
    + ['''
script drive(string name; real k;)
{
    setobj(name, "pxyz", k + sin(t * 0.3), cos(t * 0.2 + k), 0.5 * k);
    setobj(name, "rxyz", 0.1 * t, 0.01 * k * t, t * 0.02 + k);
    setobj(name, "sxyz", 1 + 0.01 * t, 1, 1 + 0.001 * k * t);
}
script spin(string name)
{
    setobj(name, "rz", 0.25 * t);       // a rotation alone: written through RNA
    setobj(name, "sx", 1 + 0.5 * t);    // its scale then batched
}
script all()
{
    on (t == 0) {''']
    + [f'        start drive("c{i}", {i});' for i in range(N)]
    + ['        start drive("Mine", 7);', '        start spin("cube");',
       "    }\n}\nplay all();"])


def f32(values):
    return tuple(float(np.float32(v)) for v in values)


def check(sess):
    """Every object of the world as the world says, in what Blender stores
    and in what it evaluates."""
    world, objects = sess.world, sess.mirror.objects
    depsgraph = bpy.context.evaluated_depsgraph_get()
    for node in world.nodes():
        obj = objects[node.id]
        # exactly: Blender stores floats, an RNA write rounds to the nearest
        assert tuple(obj.location) == f32(node.loc), node.name
        assert tuple(obj.rotation_euler) == f32(node.rot), node.name
        assert tuple(obj.scale) == f32(node.scale), node.name
        assert np.allclose(np.array(obj.evaluated_get(depsgraph).matrix_world),
                           world.world_matrix(node.name), atol=1e-4), node.name


def test_batched_writes_store_and_evaluate_what_rna_writes_would(addon):
    scene = bpy.context.scene
    mine = bpy.data.objects.new("Mine", None)          # the user's, adopted
    other = bpy.data.objects.new("Other", None)        # the user's, never named
    for o in (mine, other):
        scene.collection.objects.link(o)
    other.rotation_euler = (0.1, 0.2, 0.3)
    other.scale = (2.0, 3.0, 4.0)
    kept = (tuple(other.location), tuple(other.rotation_euler), tuple(other.scale))
    sess = run_program(PROGRAM)
    assert sess.error is None, sess.error
    batch = sess.mirror._batch
    for frame in (2, 3, 9, 4, 15, 1, 16):               # forward, back, restored
        scene.frame_set(frame)
        assert not sess.paused and sess.error is None
        check(sess)
    assert batch.batched > 0                            # the foreach_set path ran
    assert (tuple(other.location), tuple(other.rotation_euler), tuple(other.scale)) == kept
    # the order of bpy.data.objects changes (it is by name), objects come and go
    bpy.data.objects[sess.mirror.objects[sess.world.lookup("c3").id].name].name = "zz"
    bpy.data.objects.remove(bpy.data.objects["c5"])
    scene.collection.objects.link(bpy.data.objects.new("a_new_one", None))
    for frame in (17, 18, 12):
        scene.frame_set(frame)
        assert not sess.paused and sess.error is None
        check(sess)
    assert bpy.data.objects["zz"].get("script_name") == "c3"
    assert (tuple(other.location), tuple(other.rotation_euler), tuple(other.scale)) == kept
    sess.reset()                                        # the adopted one given back
    assert tuple(mine.location) == (0.0, 0.0, 0.0) and tuple(mine.scale) == (1.0, 1.0, 1.0)


def test_a_few_objects_in_a_big_file_are_written_through_rna(addon):
    scene = bpy.context.scene
    for i in range(200):
        scene.collection.objects.link(bpy.data.objects.new(f"user{i}", None))
    sess = run_program('ldobj("cube");\nscript s() { setobj("cube", "pxyz", t, 0, 0);\n'
                       '  setobj("cube", "rxyz", t, 0.5 * t, 0); }\nplay s();')
    for frame in (3, 6, 2):
        scene.frame_set(frame)
        check(sess)
    assert sess.mirror._batch.batched == 0
    cube = sess.mirror.objects[sess.world.lookup("cube").id]
    assert tuple(cube.rotation_euler) == pytest.approx((1.0, 0.5, 0.0))


def test_after_undo_the_batched_writes_find_the_objects_again(addon):
    from script_addon.bridge import handlers

    scene = bpy.context.scene
    sess = run_program(PROGRAM.replace('        start drive("Mine", 7);\n', ''))
    scene.frame_set(5)
    check(sess)
    before = sess.mirror._batch.batched
    # what an undo can do: data-blocks replaced, changes of ours reverted
    bpy.data.objects.remove(bpy.data.objects["c7"])
    bpy.data.objects["c8"].rotation_euler = (0.0, 0.0, 0.0)
    handlers.on_undo()
    check(sess)
    for frame in (6, 2, 7):
        scene.frame_set(frame)
        check(sess)
    assert sess.mirror._batch.batched > 0 and sess.error is None
    assert before > 0


def test_a_batch_blender_refuses_is_written_through_rna(addon, capsys):
    from script_addon.bridge.batch_writes import WriteBatch

    scene = bpy.context.scene
    objs = [bpy.data.objects.new(f"o{i}", None) for i in range(20)]
    for o in objs:
        scene.collection.objects.link(o)
    batch = WriteBatch()
    # a bool property: foreach_get into the float buffer of a batch fails
    lost = batch.flush({"lock_location": [(o, (True, False, True), o.name) for o in objs]})
    assert lost == [] and batch.off and batch.batched == 0
    assert all(tuple(o.lock_location) == (True, False, True) for o in objs)
    assert "writing lock_location through RNA" in capsys.readouterr().out
    batch.flush({"rotation_euler": [(o, (0.5, 0.25, 1.0), o.name) for o in objs]})
    assert batch.batched == 0                       # stays off
    assert all(tuple(o.rotation_euler) == (0.5, 0.25, 1.0) for o in objs)
