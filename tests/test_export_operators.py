"""File > Export > ReGIS (VT125) / VS100: the operators, their menu entries and
what they write, compared with the Script display devices' own output."""

import math

import numpy as np
import pytest

import bpy
from mathutils import Matrix  # noqa: E402
from PIL import Image  # noqa: E402

import regis_reader as rr  # noqa: E402
from script_addon.bridge.compat import all_fcurves  # noqa: E402
from script_addon.devices.regis import SETUP, RegisDevice  # noqa: E402
from script_addon.devices.replay import split_frames  # noqa: E402
from script_addon.devices.vs100 import HEIGHT, WIDTH, draw_segments  # noqa: E402
from script_addon.view.pipeline import Viewing  # noqa: E402
from script_addon.view.wireframe import wireframe_segments  # noqa: E402

pytestmark = pytest.mark.bpy

CUBE_VERTS = np.array([(x, y, z) for z in (-1, 1) for y in (-1, 1) for x in (-1, 1)],
                      dtype=float)
CUBE_FACES = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2),
              (1, 3, 7, 5)]


def the_view():
    v = Viewing()
    v.lookat(6, -5, 4, 0.5, 0, 0, 0.1)
    v.perspective(0.8, 4 / 3, 0.5, 100)
    return v


def set_camera(scene, v):
    """A scene camera set from a pure view (independently of the add-on)."""
    p = v.blender_camera_params()
    cam = bpy.data.cameras.new("Cam")
    obj = bpy.data.objects.new("Cam", cam)
    scene.collection.objects.link(obj)
    obj.matrix_world = Matrix(p["matrix_world"])
    cam.sensor_fit, cam.sensor_width, cam.angle = "HORIZONTAL", p["sensor_width"], p["angle"]
    cam.shift_x, cam.shift_y = p["shift_x"], p["shift_y"]
    cam.clip_start, cam.clip_end = p["clip_start"], p["clip_end"]
    r = scene.render
    r.resolution_x, r.resolution_y = 640, 480
    r.pixel_aspect_x = r.pixel_aspect_y = 1.0
    scene.camera = obj
    return obj


@pytest.fixture
def scene(addon):
    """A cube moving along x over frames 1..3 (keyframes), seen by a camera."""
    sc = bpy.context.scene
    me = bpy.data.meshes.new("Cube")
    me.from_pydata([tuple(v) for v in CUBE_VERTS], [], CUBE_FACES)
    me.update()
    obj = bpy.data.objects.new("Cube", me)
    sc.collection.objects.link(obj)
    for f, x in ((1, 0.0), (3, 2.0), (9, 8.0)):
        obj.location = (x, 0.0, 0.0)
        obj.keyframe_insert("location", index=0, frame=f)
    for fc in all_fcurves(obj.animation_data.action):
        for k in fc.keyframe_points:
            k.interpolation = "LINEAR"
    set_camera(sc, the_view())
    sc.frame_start, sc.frame_end = 1, 3
    sc.frame_set(1)
    return sc


def expected_segments(x, backface=False):
    v = the_view()
    v.set_backface(backface)
    return wireframe_segments(v, [(CUBE_VERTS + (x, 0, 0), CUBE_FACES, None)])


def expected_regis_frame(x, backface=False):
    out = []
    dev = RegisDevice(out.append)
    dev.clear()
    dev.lines(expected_segments(x, backface))
    dev.flush()
    assert out[0] == SETUP
    return out[1]


def same_lines(a, b, tol=1):
    """Two ReGIS frames draw the same lines (addresses within ``tol``), in any
    order and direction (a rounding apart can chain them differently)."""
    fa, fb = rr.read_frames(SETUP + a)[0], rr.read_frames(SETUP + b)[0]
    assert fa.erased and fb.erased
    assert len(fa.lines) == len(fb.lines) > 0
    lb = np.array(fb.lines)
    for line in fa.lines:
        fwd = np.abs(lb - np.array(line)).max(axis=1)
        rev = np.abs(lb - np.array(line)[[2, 3, 0, 1]]).max(axis=1)
        assert min(fwd.min(), rev.min()) <= tol, line
    return len(fa.lines)


def test_menu_entries_follow_registration(addon):
    io_export = addon.operators.io_export
    menu = bpy.types.TOPBAR_MT_file_export
    funcs = menu._dyn_ui_initialize()
    mine = [f for f in funcs if getattr(f, "__name__", "") == "menu_export"
            and f.__module__.endswith("operators.io_export")]
    assert len(mine) == 1
    assert hasattr(bpy.types, "SCRIPT_ANIM_OT_export_regis")
    assert hasattr(bpy.types, "SCRIPT_ANIM_OT_export_vs100")
    addon.unregister()
    try:
        funcs = menu._dyn_ui_initialize()
        assert not [f for f in funcs if getattr(f, "__name__", "") == "menu_export"
                    and f.__module__.endswith("operators.io_export")]
        assert not hasattr(bpy.types, "SCRIPT_ANIM_OT_export_regis")
        assert not hasattr(bpy.types, "SCRIPT_ANIM_OT_export_vs100")
    finally:
        addon.register()
    assert io_export.SCRIPT_ANIM_OT_export_regis.bl_idname == "script_anim.export_regis"


def test_regis_export_frames_match_the_pipeline(scene, tmp_path):
    out = tmp_path / "anim.rgs"
    assert bpy.ops.script_anim.export_regis(filepath=str(out)) == {"FINISHED"}
    text = out.read_text(encoding="ascii")
    frames = split_frames(text)
    assert text.startswith(SETUP)
    assert len(frames) == 3 == len(rr.read_frames(text))     # the scene's range 1..3
    n = same_lines(frames[0], expected_regis_frame(0.0))
    assert n == 12                                           # all cube edges, once
    same_lines(frames[2], expected_regis_frame(2.0))         # frame 3: moved
    assert frames[0] != frames[2]
    # the very text the Script device writes for the same segments
    assert frames[0] == expected_regis_frame(0.0)


def test_frame_range_backface_and_restored_frame(scene, tmp_path):
    scene.frame_set(7)
    out = tmp_path / "part.rgs"
    res = bpy.ops.script_anim.export_regis(filepath=str(out), frame_start=2,
                                           frame_end=5, use_backface=True)
    assert res == {"FINISHED"}
    frames = split_frames(out.read_text(encoding="ascii"))
    assert len(frames) == 4
    n = same_lines(frames[0], expected_regis_frame(1.0, backface=True))
    assert 6 <= n < 12                                       # the hidden edges culled
    assert scene.frame_current == 7
    assert scene.objects["Cube"].location.x == pytest.approx(6.0)   # frame 7's state


def test_vs100_export_writes_xbm_frames(scene, tmp_path):
    out = tmp_path / "shot.xbm"
    res = bpy.ops.script_anim.export_vs100(filepath=str(out), frame_start=1,
                                           frame_end=2)
    assert res == {"FINISHED"}
    files = sorted(p.name for p in tmp_path.iterdir())
    assert files == ["shot_0001.xbm", "shot_0002.xbm"]
    for name, x in zip(files, (0.0, 1.0)):
        with Image.open(tmp_path / name) as im:
            assert im.size == (1088, 864)
            got = np.array(im.convert("1"), dtype=bool)
        want = np.zeros((HEIGHT, WIDTH), dtype=bool)
        draw_segments(want, expected_segments(x))
        assert want.sum() > 500
        # the same picture, up to pixels where float32 camera data rounds apart
        assert (got != want).sum() <= 0.02 * want.sum()


def test_errors_are_reports_not_tracebacks(scene, tmp_path):
    out = tmp_path / "x.rgs"
    with pytest.raises(RuntimeError, match="ends .* before it starts"):
        bpy.ops.script_anim.export_regis(filepath=str(out), frame_start=5,
                                         frame_end=2)
    (tmp_path / "file").write_text("x")
    with pytest.raises(RuntimeError, match="cannot open"):
        bpy.ops.script_anim.export_regis(filepath=str(tmp_path / "file" / "x.rgs"))
    scene.camera = None
    with pytest.raises(RuntimeError, match="no camera"):
        bpy.ops.script_anim.export_regis(filepath=str(out))
    assert not out.exists()
    assert scene.frame_current == 1


def test_the_regis_export_makes_missing_folders_as_the_vs100_export_does(scene, tmp_path):
    out = tmp_path / "new" / "folder" / "x.rgs"
    assert bpy.ops.script_anim.export_regis(filepath=str(out), frame_start=1,
                                            frame_end=2) == {"FINISHED"}
    assert len(rr.read_frames(out.read_text())) == 2


def test_script_program_exports_from_the_script_camera(addon, tmp_path):
    """A scene made by a Script program: the export draws it from the Script
    camera, frame by frame, as the program's own display would."""
    from pathlib import Path

    from script_addon.bridge import session as S

    data = Path(__file__).resolve().parent / "data"
    sc = bpy.context.scene
    sc.render.resolution_x, sc.render.resolution_y = 640, 480
    sc.frame_start, sc.frame_end = 1, 4
    prog = tmp_path / "spin.s"
    pure_out = tmp_path / "pure.rgs"
    prog.write_text(
        'ldobj("tet"); lookat(3, -2.5, 2, 0.3, 0.3, 0.3, 0);\n'
        'perspective(1.0, 4/3, 0.5, 100);\n'
        'initdisplay();\n'
        'script spin() { setobj("tet", "rz", t * 0.3);'
        ' cleardisplay(); displayobj("tet"); flushdisplay(); }\n'
        'play spin();\n')
    S.run_file(str(prog), sc, options={"path": [str(data)], "display": "regis",
                                       "output": str(pure_out)})
    try:
        out = tmp_path / "export.rgs"
        assert bpy.ops.script_anim.export_regis(filepath=str(out)) == {"FINISHED"}
        exported = split_frames(out.read_text(encoding="ascii"))
        drawn = split_frames(pure_out.read_text(encoding="ascii"))
        assert len(exported) == 4 and len(drawn) == 4
        for a, b in zip(exported, drawn):
            assert same_lines(a, b) == 6                     # a tetrahedron
        assert exported[0] != exported[3]
    finally:
        S.clear()


def test_export_of_a_wide_render_is_letterboxed(scene, tmp_path):
    scene.render.resolution_x, scene.render.resolution_y = 1600, 900
    out = tmp_path / "wide.rgs"
    assert bpy.ops.script_anim.export_regis(filepath=str(out), frame_start=1,
                                            frame_end=1) == {"FINISHED"}
    fr = rr.read_frames(out.read_text(encoding="ascii"))[0]
    ys = np.array(fr.lines)[:, [1, 3]]
    # 640 x 360 centred: VT125 rows of display y 60..420
    assert ys.min() >= math.floor(479 - 420 * 479 / 480) and ys.max() <= 479 - 59


def test_regis_export_colours_and_monochrome(scene, tmp_path):
    """The object's Color picks the nearest VT125 writing colour (red: register
    1); Monochrome draws the same pixels in register 3 only."""
    scene.objects["Cube"].color = (0.8, 0.1, 0.05, 1.0)
    colour, mono = tmp_path / "colour.rgs", tmp_path / "mono.rgs"
    for path, flag in ((colour, False), (mono, True)):
        assert bpy.ops.script_anim.export_regis(filepath=str(path), frame_start=1,
                                                frame_end=2, use_mono=flag) == {"FINISHED"}
    fc = rr.read_frames(colour.read_text(encoding="ascii"))
    fm = rr.read_frames(mono.read_text(encoding="ascii"))
    assert len(fc) == len(fm) == 2
    for c, m in zip(fc, fm):
        assert set(c.colors) == {1} and set(m.colors) == {3} and len(c.lines) == 12
        assert np.array_equal(c.lit(), m.lit())
