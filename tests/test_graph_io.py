"""File > Import / Export of .trk files (issue 5, point 5)."""

from __future__ import annotations

import bpy
import pytest

from script_addon.bridge import fcurve_tracks as FT
from script_addon.bridge import session as S
from script_addon.bridge import track_tools as tools
from script_addon.tracks import spline_value
from test_fcurve_util import GraphEditor, keyframes, run, tick

#: key k sits at frame k: the scene starts at 0 (conftest.keys_are_frames)
pytestmark = [pytest.mark.bpy, pytest.mark.usefixtures("keys_are_frames")]

PROGRAM = """
track px;
real v;
tkinsert(px, 0, 0);  tkinsert(px, 10, 1);
script s() { v = spline(px, t); }
play s();
"""


def test_the_menus_have_the_entries(addon):
    from script_animation.operators import io_trk
    assert io_trk.menu_import in bpy.types.TOPBAR_MT_file_import.draw._draw_funcs
    assert io_trk.menu_export in bpy.types.TOPBAR_MT_file_export.draw._draw_funcs


def test_import_replaces_a_running_programs_track(addon, tmp_path):
    sess = run(PROGRAM)
    path = tmp_path / "px.trk"
    path.write_text("trk\n1\n0 5\n4 -1\n8 2\n")
    assert bpy.ops.script_anim.import_trk(filepath=str(path)) == {"FINISHED"}
    px = sess.rt.G["v_px"]
    assert px.marks() == [(0.0, (5.0,)), (4.0, (-1.0,)), (8.0, (2.0,))] and px.edited
    assert keyframes(px.curve(0))[0].tolist() == [[0, 5], [4, -1], [8, 2]]
    bpy.context.scene.frame_set(3)
    assert sess.rt.G["v_v"] == spline_value(px, 3.0)


def test_an_imported_track_is_in_the_graph_editor_at_once(addon, tmp_path):
    path = tmp_path / "lz.trk"
    path.write_text("trk 2\n1 3 0.5\n6 4 0\n")
    assert bpy.ops.script_anim.import_trk(filepath=str(path)) == {"FINISHED"}
    scene = bpy.context.scene
    assert ("Tracks", "lz") in FT.track_names(scene)        # no program: "Tracks"
    fc = FT.get_track(scene, "Tracks", "lz").curve(0)
    assert fc.group.name == "lz"
    ge = GraphEditor()
    ge.deselect()
    ge.op("graph.select_all", action="SELECT")
    assert all(k.select_control_point for k in fc.keyframe_points)
    # a program that declares it later finds it in its own namespace only if
    # imported there: the Program field says where
    path2 = tmp_path / "other.trk"
    path2.write_text("trk 1\n0 1\n")
    bpy.ops.script_anim.import_trk(filepath=str(path2), program="prog.s", track_name="px")
    sess = run(PROGRAM)
    assert sess.rt.G["v_px"].marks() == [(0.0, (1.0,))]     # pinned: the import wins


def test_a_malformed_file_is_reported_with_its_position_and_changes_nothing(addon,
                                                                            tmp_path):
    sess = run(PROGRAM)
    bad = tmp_path / "px.trk"
    bad.write_text("trk\n1\n0 5\n4 x\n")
    with pytest.raises(RuntimeError, match=r"px\.trk:4:3: error: value 'x' is not a number"):
        bpy.ops.script_anim.import_trk(filepath=str(bad))
    assert sess.rt.G["v_px"].marks() == [(0.0, (0.0,)), (10.0, (1.0,))]
    assert not sess.rt.G["v_px"].edited


def test_export_writes_what_the_fcurves_show(addon, tmp_path):
    sess = run(PROGRAM)
    px = sess.rt.G["v_px"]
    fc = px.curve(0)
    fc.keyframe_points[1].co = (12.5, 0.75)          # no depsgraph update yet
    fc.update()
    out = tmp_path / "out.trk"
    ident = tools.track_id("prog.s", "px")
    assert bpy.ops.script_anim.export_trk(filepath=str(out), track=ident) == {"FINISHED"}
    assert out.read_text() == "# track px\ntrk\n1\n0 0\n12.5 0.75\n"
    tick()
    assert S.SESSIONS["prog.s"].rt.G["v_px"].keys() == [0.0, 12.5]


def test_export_needs_a_track(addon):
    assert not bpy.ops.script_anim.export_trk.poll()
