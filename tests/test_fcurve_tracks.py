"""Tracks of a program run in Blender are F-curves of the scene (issue 5).

Marks are keyframes; tkinsert / tkdelete / tkload write them; the tk*
queries and the interpolating built-ins read them; the first interpolating
built-in sets how the F-curves interpolate; exact doubles survive the
float32 F-curves; the Graph Editor really lists the channels.
"""

from __future__ import annotations

import bpy
import numpy as np
import pytest

from script_addon.bridge import fcurve_tracks as FT
from script_addon.tracks import Track, accmotion_value, linear_value, spline_value
from script_addon.tracks.vectorized import bezier_handles
from test_fcurve_util import GraphEditor, keyframes, run, tick

#: key k sits at frame k: the scene starts at 0 (conftest.keys_are_frames)
pytestmark = [pytest.mark.bpy, pytest.mark.usefixtures("keys_are_frames")]

PROGRAM = """
track px;
tkinsert(px, 0, 0, 0, 0, 0);
tkinsert(px, 2, 4, 0.5, 0, 0);
tkinsert(px, 6, 2, 0, 0, 0);
real v;
script s() { v = spline(px, t); }
play s();
"""


def test_a_track_is_one_fcurve_per_value_in_a_group_named_after_it(addon):
    sess = run(PROGRAM)
    scene = bpy.context.scene
    px = sess.rt.G["v_px"]
    assert isinstance(px, FT.FCurveTrack) and px.kind == FT.SPLINE
    curves = px.curves()
    assert len(curves) == 4
    for i, fc in enumerate(curves):
        assert fc.data_path == '["script_tracks"]["prog.s"]["px"]' and fc.array_index == i
        assert fc.group.name == "px"
        assert fc.is_valid                     # the path resolves: a real property
        co, _, _ = keyframes(fc)
        assert co[:, 0].tolist() == [0.0, 2.0, 6.0]
    assert keyframes(curves[0])[0][:, 1].tolist() == [0.0, 4.0, 2.0]
    assert keyframes(curves[1])[0][:, 1].tolist() == [0.0, 0.5, 0.0]
    # value 0 is a Bezier curve with FREE handles; T, C, B step and start hidden
    kp = curves[0].keyframe_points
    assert {k.interpolation for k in kp} == {"BEZIER"}
    assert {(k.handle_left_type, k.handle_right_type) for k in kp} == {("FREE", "FREE")}
    assert {k.interpolation for k in curves[1].keyframe_points} == {"CONSTANT"}
    assert [fc.hide for fc in curves] == [False, True, True, True]
    # the animated property follows the F-curve
    scene.frame_set(2)
    assert tuple(scene["script_tracks"]["prog.s"]["px"]) == pytest.approx((4, 0.5, 0, 0))


def test_the_graph_editor_lists_the_tracks_with_only_selected_on(addon):
    run(PROGRAM)
    ge = GraphEditor()
    assert ge.area.spaces.active.dopesheet.show_only_selected
    assert not bpy.context.selected_objects
    ge.op("graph.select_all", action="DESELECT")
    ge.op("graph.select_all", action="SELECT")      # acts on the visible channels only
    from script_addon.bridge import session as S
    track = S.SESSIONS["prog.s"].rt.G["v_px"]
    value, tension = track.curve(0), track.curve(1)
    assert all(k.select_control_point for k in value.keyframe_points)
    assert not any(k.select_control_point for k in tension.keyframe_points)  # hidden
    ge.click(2, 4)
    with ge.ctx() as ctx:
        assert ctx.active_editable_fcurve == value


def test_builtins_read_and_write_the_keyframes(addon):
    sess = run("""
        track px;
        real n, k, g;
        tkinsert(px, 0, 1);
        tkinsert(px, 5, 3);
        tkinsert(px, 9, 2);
        tkdelete(px, 5);
        script s() { n = tklast(px); k = tknext(px, 0); g = tkget(px, 9, 0); }
        play s();
    """)
    px = sess.rt.G["v_px"]
    fc = px.curve(0)
    assert keyframes(fc)[0].tolist() == [[0.0, 1.0], [9.0, 2.0]]
    # an edit of the keyframes (as the Graph Editor makes it) is what tk* see
    fc.keyframe_points[1].co = (12.0, 7.0)
    fc.update()
    bpy.context.scene.frame_set(3)
    G = sess.rt.G
    assert (G["v_n"], G["v_k"]) == (12.0, 12.0)
    assert px.marks() == [(0.0, (1.0,)), (12.0, (7.0,))]


def test_tkload_writes_keyframes_and_tksave_reads_them(addon, tmp_path):
    src = tmp_path / "in.trk"
    src.write_text("trk 2\n0 1 0.25\n4 -2 0\n10 3.5 1\n")
    out = tmp_path / "out.trk"
    sess = run(f"""
        track px;
        tkload(px, "{src}");
        script s() {{ if (t == 2) tksave(px, "{out}"); }}
        play s();
    """)
    px = sess.rt.G["v_px"]
    assert keyframes(px.curve(0))[0].tolist() == [[0, 1], [4, -2], [10, 3.5]]
    # edit in the Graph Editor's way, then play to the tksave
    kp = px.curve(1).keyframe_points
    kp[1].co = (4.0, 0.75)
    px.curve(1).update()
    tick()
    bpy.context.scene.frame_set(5)
    assert out.read_text().splitlines()[1:] == ["trk", "2", "0 1 0.25", "4 -2 0.75",
                                                "10 3.5 1"]


def test_exact_doubles_survive_the_float32_fcurves(addon):
    sess = run("""
        track px;
        real a, b;
        tkinsert(px, 0.1, 0.1);
        tkinsert(px, 1.7, 1e-9 + 1);
        script s() { a = tkget(px, 0.1, 0); b = linear(px, 1.7); }
        play s();
    """)
    bpy.context.scene.frame_set(2)
    assert sess.rt.G["v_a"] == 0.1 and sess.rt.G["v_b"] == 1e-9 + 1
    fc = sess.rt.G["v_px"].curve(0)
    assert fc.keyframe_points[0].co[0] == np.float32(0.1) != 0.1
    # a value the user changes is the F-curve's float32 value
    fc.keyframe_points[0].co = (0.1, 0.3)
    fc.update()
    tick()
    assert sess.rt.G["v_px"].marks()[0] == (0.1, (float(np.float32(0.3)),))


def test_linear_tracks_are_linear_keyframes(addon):
    sess = run("""
        track py;
        real v;
        tkinsert(py, 0, 1, 10);  tkinsert(py, 3, 4, 0);  tkinsert(py, 11, -2, 5);
        script s() { v = linear(py, t, 1); }
        play s();
    """)
    bpy.context.scene.frame_set(4)
    py = sess.rt.G["v_py"]
    assert py.kind == FT.LINEAR
    for i, fc in enumerate(py.curves()):
        assert {k.interpolation for k in fc.keyframe_points} == {"LINEAR"}
        for t in np.linspace(-2, 13, 61):
            assert fc.evaluate(t) == pytest.approx(linear_value(py, t, i), abs=2e-6)


def test_accmotion_tracks_are_exact_parabolas(addon):
    # a bounce: each mark starts where the last parabola arrives
    sess = run("""
        track pz;
        real z;
        tkinsert(pz, 0, 10, 2, -0.98);
        tkinsert(pz, 6, 10 + 2*6 - 0.49*36, 2 - 0.98*6, -0.5);
        tkinsert(pz, 15, 10 + 2*6 - 0.49*36 + (2 - 0.98*6)*9 - 0.25*81, 1, 0);
        script s() { z = accmotion(pz, t); }
        play s();
    """)
    bpy.context.scene.frame_set(3)
    pz = sess.rt.G["v_pz"]
    assert pz.kind == FT.ACCMOTION
    x0, v0, a = pz.curves()
    assert {k.interpolation for k in x0.keyframe_points} == {"BEZIER"}
    assert {k.interpolation for k in v0.keyframe_points} == {"CONSTANT"}
    assert {k.interpolation for k in a.keyframe_points} == {"CONSTANT"}
    keys = pz.keys()
    for t in np.linspace(0, 15, 151):
        assert x0.evaluate(t) == pytest.approx(accmotion_value(pz, t), abs=2e-5)
        m = pz.values_at(keys[max(0, np.searchsorted(keys, t, side="right") - 1)])
        assert (v0.evaluate(t), a.evaluate(t)) == pytest.approx(m[1:], abs=1e-6)


def test_the_first_interpolating_builtin_sets_the_kind_and_it_is_saved(addon):
    sess = run("""
        track px;
        real v;
        tkinsert(px, 0, 1, 0, 0); tkinsert(px, 4, 2, 0, 0); tkinsert(px, 8, 0, 0, 0);
        script s() { v = accmotion(px, t) + spline(px, t); }
        play s();
    """)
    bpy.context.scene.frame_set(2)
    px = sess.rt.G["v_px"]
    assert px.kind == FT.ACCMOTION           # the first call; spline() did not change it
    assert FT.meta(bpy.context.scene, "prog.s", "px")["kind"] == FT.ACCMOTION
    assert {k.interpolation for k in px.curve(2).keyframe_points} == {"CONSTANT"}
    # spline() still computes the spline from the marks
    assert sess.rt.G["v_v"] == accmotion_value(px, 2) + spline_value(px, 2)


def test_spline_tracks_evaluate_to_the_kb_curve_and_handles_are_bezier_handles(addon):
    sess = run(PROGRAM)
    px = sess.rt.G["v_px"]
    co, hl, hr = keyframes(px.curve(0))
    L, R = bezier_handles(px)
    assert np.allclose(hl, L, atol=1e-6) and np.allclose(hr, R, atol=1e-6)
    # the worked example of docs/tracks.md (T = 0.5 at key 2)
    for t, want in ((1, 2.2083333333333335), (4, 3.208333333333333)):
        assert px.curve(0).evaluate(t) == pytest.approx(want, abs=4e-6)
        assert spline_value(px, t) == want


def test_writes_leave_no_phantom_edit_and_version_only_moves_on_change(addon):
    sess = run(PROGRAM)
    px = sess.rt.G["v_px"]
    scene = bpy.context.scene
    for f in (3, 9, 1, 7):
        scene.frame_set(f)
        tick()
    assert not px.edited and px.refresh() is None
    v = px.version
    for t in np.linspace(0, 6, 200):
        spline_value(px, t)
    assert px.version == v
    px.insert(3.0, (1.0, 0.0, 0.0, 0.0))     # a program write: not an edit
    assert px.version != v and px.refresh() is None and not px.edited


def test_plain_tracks_outside_blender_are_untouched():
    # the pure runtime keeps plain Tracks (no factory there)
    from script_addon.runtime.interp import Runtime
    rt = Runtime(out=lambda s: None)
    rt.run_source("track px; tkinsert(px, 0, 1);")
    assert type(rt.G["v_px"]) is Track


def test_a_track_starts_empty_when_its_program_runs_again(addon):
    run("track px; tkinsert(px, 0, 1, 0); tkinsert(px, 30, 2, 0);")
    sess = run("track px; real n; tkinsert(px, 5, 7); n = tklast(px);")
    px = sess.rt.G["v_px"]
    assert sess.rt.G["v_n"] == 5.0 and px.marks() == [(5.0, (7.0,))]
    assert keyframes(px.curve(0))[0].tolist() == [[5.0, 7.0]]
    assert px.curve(1) is None                    # its marks have one value now
    # emptied, a track keeps its F-curves (their channels) with no keys
    py = run("track py; tkinsert(py, 0, 1, 2); tkinsert(py, 4, 3, 4);").rt.G["v_py"]
    py.delete(0.0)
    py.delete(4.0)
    assert [len(fc.keyframe_points) for fc in py.curves()] == [0, 0]
    assert py.refresh() is None and py.nvalues == 2


def test_a_loop_of_tkinsert_at_the_top_level_writes_the_fcurves_once(addon):
    sess = run("track px; real i; for (i = 0; i < 300; i++) tkinsert(px, i, i * i, 0);")
    px = sess.rt.G["v_px"]
    co, _, _ = keyframes(px.curve(0))
    assert co[:, 0].tolist() == list(range(300))
    assert co[:, 1].tolist() == [float(np.float32(i * i)) for i in range(300)]
    assert px.refresh() is None
