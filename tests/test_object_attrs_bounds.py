"""SPEC §17: free attributes of .prm files (objattr, objattrs) and motion
bounds in .obj files (setobj clamps, getobj reads the clamped value, locked
axes stay put, malformed bounds are FILE:LINE:COL errors). Pure: no bpy."""

import math
from pathlib import Path

import pytest

from script_addon import errors
from script_addon.errors import ScriptError
from script_addon.formats import parse_obj, parse_prm
from script_addon.runtime import interp
from script_addon.scene import World

DATA = Path(__file__).parent / "data"
SAMPLES = Path(__file__).parent.parent / "samples" / "data"


def write(folder, name, text):
    p = folder / name
    p.write_text(text)
    return p


def run(text, folder):
    out = []
    rt = interp.Runtime(out=out.append, options={})
    rt.current_dir = str(folder)
    rt.run_source(text, str(folder / "prog.s"))
    return rt, "".join(out)


@pytest.fixture
def rig(tmp_path):
    write(tmp_path, "tet.shp", (DATA / "tet.shp").read_text())
    write(tmp_path, "ball.prm", 'shape tet.shp\ncolor 1 0 0\nmass 2.5\n'
                                'label "the red ball"  # a comment\n'
                                'inertia 1 2 3\nmaterial rubber\n')
    write(tmp_path, "rig.obj",
          "rig:\n"
          "elbow: # 0 0 5 { ry -90 90 rx 0 0 pz 4 6 }\n"
          "stick (ball.prm) $ 1 1 2 { sx 0.5 2 }\n"
          "[rig [elbow stick]]\n")
    return tmp_path


def test_prm_free_attributes_are_read_as_written(rig):
    prim = parse_prm((rig / "ball.prm").read_text(), rig / "ball.prm")
    assert prim.attrs["mass"] == ("2.5",)
    assert prim.attrs["label"] == ("the red ball",)
    assert prim.attrs["inertia"] == ("1", "2", "3")
    assert prim.color == (1.0, 0.0, 0.0)


def test_objattr_and_objattrs_from_script(rig):
    rt, out = run('ldobj("rig");\n'
                  'print("%g %g %s|%s|%s\\n", objattr("stick", "mass"), '
                  'objattr("stick", "inertia", 2), objattrs("stick", "label"), '
                  'objattrs("stick", "inertia"), objattrs("stick", "material"));\n'
                  'cpyobj("rig", "rig2");\n'
                  'print("%g\\n", objattr("rig2.stick", "mass"));\n', rig)
    assert out == "2.5 3 the red ball|1 2 3|rubber\n2.5\n"


@pytest.mark.parametrize("call,msg", [
    ('objattr("stick", "weight")', "'stick' has no attribute 'weight'"),
    ('objattr("stick", "label")', "is 'the red ball', not a number"),
    ('objattr("stick", "inertia", 3)', "index 3 is not in 0..2"),
    ('objattr("elbow", "mass")', "'elbow' is a joint"),
    ('objattrs("nobody", "mass")', "no object named 'nobody'"),
])
def test_objattr_errors_carry_the_script_position(rig, call, msg):
    with pytest.raises(ScriptError) as ei:
        use = f'print("%s", {call});' if call.startswith("objattrs") else f"x = {call};"
        run(f'ldobj("rig");\nreal x;\n{use}\n', rig)
    assert msg in ei.value.message
    assert ei.value.line == 3 and ei.value.file == str(rig / "prog.s")


def test_bounds_are_read_in_the_units_of_the_file(rig):
    data = parse_obj((rig / "rig.obj").read_text(), rig / "rig.obj")
    assert data.decls["elbow"].bounds == {"ry": (-math.pi / 2, math.pi / 2),
                                          "rx": (0.0, 0.0), "pz": (4.0, 6.0)}
    assert data.decls["stick"].bounds == {"sx": (0.5, 2.0)}


def test_setobj_clamps_getobj_reads_clamped_locked_axes_stay(rig):
    w = World()
    w.ldobj(str(rig / "rig"))
    w.setobj("elbow", "ry", 3.0)
    assert w.getobj("elbow", "ry") == pytest.approx(math.pi / 2)
    w.setobj("elbow", "ry", -0.25)
    assert w.getobj("elbow", "ry") == -0.25
    w.setobj("elbow", "rx", 1.0)                  # locked
    assert w.getobj("elbow", "rx") == 0.0
    w.setobj("elbow", "rxyz", 1.0, -9.0, 7.0)     # rz is free
    assert w.get("elbow").rot == (0.0, -math.pi / 2, 7.0)
    w.setobj("elbow", "pxyz", 1.0, 2.0, 100.0)
    assert w.get("elbow").loc == (1.0, 2.0, 6.0)
    w.setobj("elbow", "pz", 0)                    # an int: the slow path clamps too
    assert w.getobj("elbow", "pz") == 4.0
    w.setobj("stick", "sx", 0.1)
    assert w.getobj("stick", "sx") == 0.5
    copy = w.cpyobj("rig", "rig2")
    w.setobj("rig2.elbow", "ry", 9.0)
    assert w.getobj("rig2.elbow", "ry") == pytest.approx(math.pi / 2)
    snap = w.snapshot()
    w.delobj("rig2")
    w.restore(snap)
    w.setobj("rig2.elbow", "pz", 9.0)
    assert w.getobj("rig2.elbow", "pz") == 6.0 and copy.id == w.lookup("rig2").id


def test_setobj_clamps_from_script(rig):
    rt, out = run('ldobj("rig");\nsetobj("elbow", "ry", 2);\nsetobj("elbow", "rx", 1);\n'
                  'print("%.6f %g\\n", getobj("elbow", "ry"), getobj("elbow", "rx"));\n',
                  rig)
    assert out == f"{math.pi / 2:.6f} 0\n"


BAD_BOUNDS = [
    ("a: { ry -90 }\nb (tet.prm)\n[a b]\n", "'ry' needs a lower and an upper bound",
     1, 13),
    ("a: { ry 10 -10 }\nb (tet.prm)\n[a b]\n", "upper bound of 'ry' (-10) is below",
     1, 12),
    ("a: { rw 0 1 }\nb (tet.prm)\n[a b]\n", "expected a bound 'PARAM lo hi'", 1, 6),
    ("a: { rx 0 1 rx 0 2 }\nb (tet.prm)\n[a b]\n", "'rx' is bounded twice", 1, 13),
    ("a: { rx 0 x }\nb (tet.prm)\n[a b]\n", "expected a number for the upper bound",
     1, 11),
    ("a: { }\nb (tet.prm)\n[a b]\n", "empty bounds", 1, 4),
    ("a: @ 30 0 0 { rx -10 10 }\nb (tet.prm)\n[a b]\n", "rx = 30, outside its "
     "bounds -10 .. 10", 1, 15),
    ("a: { rx 0 1\nb (tet.prm)\n[a b]\n", "expected a bound 'PARAM lo hi'", 2, 1),
    ("a: { rx 0 1", "the bounds of 'a' are not closed", 1, 12),
]


@pytest.mark.parametrize("text,msg,line,col", BAD_BOUNDS)
def test_malformed_bounds_are_file_line_col_errors(text, msg, line, col):
    path = DATA / "bad.obj"
    with pytest.raises(errors.DataFileError) as ei:
        parse_obj(text, path)
    e = ei.value
    assert msg in e.message
    assert (e.file, e.line, e.col) == (str(path), line, col)
    assert e.source_line is not None and "^" in str(e)


def test_arm_ik_sample_loads_with_its_bounds():
    w = World()
    w.ldobj(str(SAMPLES / "arm_ik"))
    part2 = w.get("part2")
    assert part2.bounds["rot"][1] == (0.0, math.pi)
    w.setobj("part2", "ry", -1.0)
    assert w.getobj("part2", "ry") == 0.0
