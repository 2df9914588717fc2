"""SPEC §17 inside Blender, under the real bpy: free attributes are custom
properties of the primitive's object and survive save/reopen and bake; each
motion bound is a Limit Location/Rotation/Scale constraint, so a hand-posed
or baked rig obeys it; File > Import gives the same."""

from __future__ import annotations

import math
import os

import bpy
import pytest

from script_addon.bridge import bake as B
from test_bridge_util import DATA, ROOT, run_program

pytestmark = pytest.mark.bpy

TESTDATA = ROOT / "tests" / "data"
PROGRAM = """
ldobj("bounded");
script s()
{
    setobj("elbow", "ry", t * 0.5);     /* clamped at 90 degrees from t = 4 */
    setobj("elbow", "px", t);
}
play s();
"""


def check_attributes(stick):
    assert stick["mass"] == 2.5
    assert list(stick["inertia"]) == [1.0, 2.0, 3.0]
    assert stick["label"] == "the green one"
    assert stick["prm_script_name"] == "clash"        # the add-on's names are its own
    assert "shape" not in stick and "color" not in stick


def check_constraints(elbow, stick):
    rot = elbow.constraints["Script Limit Rotation"]
    assert rot.type == "LIMIT_ROTATION" and rot.owner_space == "LOCAL"
    assert (rot.use_limit_x, rot.use_limit_y, rot.use_limit_z) == (True, True, False)
    assert rot.min_y == pytest.approx(-math.pi / 2) and rot.max_y == pytest.approx(math.pi / 2)
    assert rot.min_x == rot.max_x == 0.0
    loc = elbow.constraints["Script Limit Location"]
    assert (loc.use_min_z, loc.use_max_z, loc.use_min_x) == (True, True, False)
    assert (loc.min_z, loc.max_z) == (4.0, 6.0)
    scale = stick.constraints["Script Limit Scale"]
    assert scale.use_min_x and scale.min_x == 0.5 and scale.max_x == 2.0
    assert "Script Limit Location" not in stick.constraints


def local_pose(obj):
    bpy.context.view_layer.update()
    return obj.matrix_local.copy()


def test_attributes_and_bounds_on_the_objects_survive_save_reopen_and_bake(
        addon, tmp_path, monkeypatch):
    # reopened untrusted: the data come from SCRIPT_PATH (SPEC §11)
    monkeypatch.setenv("SCRIPT_PATH", os.pathsep.join((str(TESTDATA), str(DATA))))
    scene = bpy.context.scene
    sess = run_program(PROGRAM, options={"path": [str(TESTDATA), str(DATA)]})
    scene.frame_set(scene.frame_start + 6)           # t == 6: ry 3 -> clamped
    elbow, stick = bpy.data.objects["elbow"], bpy.data.objects["stick"]
    assert sess.world.getobj("elbow", "ry") == pytest.approx(math.pi / 2)
    assert elbow.rotation_euler.y == pytest.approx(math.pi / 2)
    check_attributes(stick)
    check_constraints(elbow, stick)
    # hand-posed beyond the bounds: the constraints hold the rig
    elbow.rotation_euler.y = 2.5
    elbow.location.z = 9.0
    stick.scale.x = 5.0
    bpy.context.view_layer.update()
    e = elbow.matrix_local.to_euler("XYZ")
    assert e.y == pytest.approx(math.pi / 2, abs=1e-5)
    assert elbow.matrix_local.translation.z == pytest.approx(6.0)
    assert stick.matrix_local.to_scale().x == pytest.approx(2.0)
    elbow.rotation_euler.y = 0.0
    elbow.location.z = 5.0
    stick.scale.x = 1.0
    # save and reopen: properties and constraints are in the file
    path = tmp_path / "rig.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(path))
    bpy.ops.wm.read_homefile(use_empty=True)
    bpy.ops.wm.open_mainfile(filepath=str(path))
    scene = bpy.context.scene
    check_attributes(bpy.data.objects["stick"])
    check_constraints(bpy.data.objects["elbow"], bpy.data.objects["stick"])
    # bake: ordinary keyframes, the properties and constraints stay, and a
    # baked key beyond the bound is still held by the constraint
    from script_addon.bridge import session as S
    (resumed,) = S.sessions_of(scene)
    B.bake_session(resumed, scene.frame_start, scene.frame_start + 10)
    elbow, stick = bpy.data.objects["elbow"], bpy.data.objects["stick"]
    check_attributes(stick)
    check_constraints(elbow, stick)
    fc = elbow.animation_data.action
    assert fc is not None
    scene.frame_set(scene.frame_start + 8)
    assert elbow.rotation_euler.y == pytest.approx(math.pi / 2)
    elbow.keyframe_insert("rotation_euler", index=1, frame=scene.frame_start + 9)
    elbow.rotation_euler.y = 3.0                     # a key beyond the bound
    elbow.keyframe_insert("rotation_euler", index=1, frame=scene.frame_start + 9)
    scene.frame_set(scene.frame_start + 9)
    assert elbow.rotation_euler.y == pytest.approx(3.0)
    assert local_pose(elbow).to_euler("XYZ").y == pytest.approx(math.pi / 2, abs=1e-5)


def test_file_import_gives_the_same_properties_and_constraints(addon):
    assert bpy.ops.script_anim.import_object(filepath=str(TESTDATA / "bounded.obj")) \
        == {"FINISHED"}
    elbow, stick = bpy.data.objects["elbow"], bpy.data.objects["stick"]
    check_attributes(stick)
    check_constraints(elbow, stick)
    elbow.location.z = -3.0                          # posed by hand below the bound
    assert local_pose(elbow).translation.z == pytest.approx(4.0)
