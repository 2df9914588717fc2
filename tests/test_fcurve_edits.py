"""Edits flow back (issue 5, point 3): keys moved, added or deleted in the
Graph Editor (its own operators, or the data API as it does it) are what the
next spline(), linear() and tk* calls see; TCB keys get their handles
re-derived, hand-set handles leave TCB mode; the session drops exactly the
checkpoints the edit made stale; an edited track is pinned."""

from __future__ import annotations

import bpy
import numpy as np
import pytest

from script_addon.bridge import fcurve_tracks as FT
from script_addon.bridge import session as S
from script_addon.bridge import track_tools as tools
from script_addon.tracks import Track, spline_value
from script_addon.tracks.vectorized import bezier_handles
from test_fcurve_util import GraphEditor, keyframes, run, tick

#: key k sits at frame k: the scene starts at 0 (conftest.keys_are_frames)
pytestmark = [pytest.mark.bpy, pytest.mark.usefixtures("keys_are_frames")]

PROGRAM = """
track px;
tkinsert(px, 0, 0, 0, 0, 0);
tkinsert(px, 10, 4, 0.5, 0, 0);
tkinsert(px, 20, 2, 0, 0, 0);
tkinsert(px, 30, 6, 0, 0, 0);
real v;
script s() { v = spline(px, t); }
play s();
"""


def handles_are_tcb(track):
    _, hl, hr = keyframes(track.curve(0))
    L, R = bezier_handles(track)
    return np.allclose(hl, L, atol=1e-5) and np.allclose(hr, R, atol=1e-5)


def test_a_key_dragged_in_the_graph_editor_moves_its_mark(addon):
    sess = run(PROGRAM)
    px = sess.rt.G["v_px"]
    scene = bpy.context.scene
    scene.frame_set(15)
    ge = GraphEditor()
    ge.click(10, 4)
    assert tools.selected_keys(px) == [10.0]
    ge.drag(2, 1)                      # the key to frame 12, value 5
    tick()
    assert px.marks() == [(0.0, (0, 0, 0, 0)), (12.0, (5, 0.5, 0, 0)),
                          (20.0, (2, 0, 0, 0)), (30.0, (6, 0, 0, 0))]
    assert px.edited and px.manual_keys == []
    assert handles_are_tcb(px)         # the moved key and its neighbours re-derived
    # the tension curve's key moved with the mark
    assert keyframes(px.curve(1))[0][:, 0].tolist() == [0, 12, 20, 30]
    # the current frame was recomputed: v is the new spline at t = 15
    assert sess.rt.G["v_v"] == spline_value(px, 15.0)
    fresh = Track("px", px.marks())
    assert sess.rt.G["v_v"] == spline_value(fresh, 15.0)


def test_a_data_api_edit_is_seen_by_the_next_spline_call(addon):
    sess = run(PROGRAM)
    px = sess.rt.G["v_px"]
    scene = bpy.context.scene
    scene.frame_set(12)
    before = sess.rt.G["v_v"]
    fc = px.curve(0)
    fc.keyframe_points[2].co = (20.0, -3.0)          # as the Graph Editor does it
    fc.update()
    scene.frame_set(13)                               # no depsgraph update between
    assert px.values_at(20.0)[0] == -3.0
    assert sess.rt.G["v_v"] == spline_value(Track("px", px.marks()), 13.0) != before
    # and the depsgraph route (an edit, then Blender's update, same frame)
    fc.keyframe_points[2].co = (20.0, 8.0)
    fc.update()
    tick()
    assert sess.rt.G["v_v"] == spline_value(Track("px", px.marks()), 13.0)
    assert handles_are_tcb(px)


def test_keys_added_and_deleted_in_the_graph_editor(addon):
    sess = run(PROGRAM)
    px = sess.rt.G["v_px"]
    ge = GraphEditor()
    ge.click(10, 4)
    with ge.ctx():
        assert bpy.ops.graph.click_insert(frame=25, value=1.5) == {"FINISHED"}
    tick()
    assert px.keys() == [0.0, 10.0, 20.0, 25.0, 30.0]
    assert px.values_at(25.0) == (1.5, 0.0, 0.0, 0.0)     # a new plain TCB key
    kp = px.curve(0).keyframe_points[3]
    assert (kp.handle_left_type, kp.handle_right_type) == ("FREE", "FREE")
    assert handles_are_tcb(px) and px.manual_keys == []
    ge.click(10, 4)
    with ge.ctx():
        assert bpy.ops.graph.delete() == {"FINISHED"}
    tick()
    assert px.keys() == [0.0, 20.0, 25.0, 30.0]
    for fc in px.curves():                            # T, C, B keys went too
        assert keyframes(fc)[0][:, 0].tolist() == [0, 20, 25, 30]
    bpy.context.scene.frame_set(11)
    assert sess.rt.G["v_v"] == spline_value(Track("px", px.marks()), 11.0)


def test_a_handle_set_by_hand_leaves_tcb_mode(addon):
    sess = run(PROGRAM)
    px = sess.rt.G["v_px"]
    fc = px.curve(0)
    ge = GraphEditor()
    ge.deselect()
    fc.keyframe_points[2].select_right_handle = True
    ge.drag(0, 3)                                     # drag the right handle of key 20
    tick()
    assert px.manual_keys == [20.0]
    assert px.marks()[2] == (20.0, (2.0, 0.0, 0.0, 0.0))   # the mark itself is the same
    right = tuple(fc.keyframe_points[2].handle_right)
    # spline() is the F-curve beside the manual key, the KB curve elsewhere
    scene = bpy.context.scene
    scene.frame_set(25)
    assert sess.rt.G["v_v"] == pytest.approx(fc.evaluate(25.0), abs=1e-6)
    assert sess.rt.G["v_v"] != pytest.approx(spline_value(px, 25.0), abs=1e-3)
    assert px.manual_spline(5.0) == spline_value(px, 5.0)
    # a neighbour moves: the manual handles keep their shape, TCB ones re-derive
    fc.keyframe_points[1].co = (9.0, 4.0)
    fc.update()
    tick()
    k = fc.keyframe_points[2]
    assert tuple(k.handle_right) == pytest.approx(right, abs=1e-5)
    # back to TCB
    tools.use_tcb(px, [20.0])
    assert px.manual_keys == [] and handles_are_tcb(px)
    scene.frame_set(26)
    assert sess.rt.G["v_v"] == spline_value(px, 26.0)


def test_a_handle_type_set_by_hand_leaves_tcb_mode(addon):
    sess = run(PROGRAM)
    px = sess.rt.G["v_px"]
    k = px.curve(0).keyframe_points[1]
    k.handle_left_type = "AUTO_CLAMPED"
    k.handle_right_type = "AUTO_CLAMPED"
    px.curve(0).update()
    tick()
    assert px.manual_keys == [10.0]
    k = px.curve(0).keyframe_points[1]
    assert k.handle_left_type == "AUTO_CLAMPED"       # kept, Blender places it
    # the tension slider puts it back in TCB mode
    tools.set_tcb(px, [10.0], tension=0.25)
    assert px.manual_keys == [] and px.values_at(10.0) == (4.0, 0.25, 0.0, 0.0)
    assert handles_are_tcb(px)


# ------------------------------------------------------------------ session

LONG = """
track px;
real acc, k;
for (k = 0; k <= 100; k = k + 10) tkinsert(px, k, sin(k));
script s() { acc = acc + spline(px, t); }
play s();
"""


def kept_checkpoints(sess, before):
    """The checkpoints that survived an edit (the others were computed again)."""
    assert sorted(sess.checkpoints) == sorted(before)
    return sorted(k for k in before if sess.checkpoints[k] is before[k])


def test_an_edit_drops_the_checkpoints_after_the_edited_key(addon):
    sess = run(LONG)
    px = sess.rt.G["v_px"]
    scene = bpy.context.scene
    scene.frame_set(100)                              # 101 cycles: t = 0 .. 100
    before = dict(sess.checkpoints)
    assert sorted(before) == [0, 20, 40, 60, 80, 100]
    fc = px.curve(0)
    fc.keyframe_points[7].co = (70.0, 3.0)            # key 70; the spline changes from 50
    fc.update()
    tick()                                            # recomputes frame 101 from cycle 40
    assert kept_checkpoints(sess, before) == [0, 20, 40]
    edited = sess.rt.G["v_acc"]
    # the same as a run from scratch with the edited track (the track is pinned)
    again = run(LONG)
    assert again.rt.G["v_px"].marks() == px.marks()
    scene.frame_set(99)
    scene.frame_set(100)
    assert again.rt.G["v_acc"] == edited
    expected = sum(spline_value(Track("px", px.marks()), float(t)) for t in range(101))
    assert edited == pytest.approx(expected, rel=1e-12)


def test_reading_ahead_drops_earlier_checkpoints(addon):
    sess = run(LONG.replace("spline(px, t)", "spline(px, t + 25)"))
    scene = bpy.context.scene
    scene.frame_set(101)
    before = dict(sess.checkpoints)
    fc = sess.rt.G["v_px"].curve(0)
    fc.keyframe_points[7].co = (70.0, 3.0)
    fc.update()
    tick()
    assert kept_checkpoints(sess, before) == [0, 20]  # from 50 - 25


def test_a_tk_query_while_playing_drops_all_but_the_first_checkpoint(addon):
    sess = run(LONG.replace("spline(px, t)", "tkget(px, 90, 0)"))
    scene = bpy.context.scene
    scene.frame_set(100)
    before = dict(sess.checkpoints)
    fc = sess.rt.G["v_px"].curve(0)
    fc.keyframe_points[9].co = (90.0, 3.0)
    fc.update()
    tick()
    assert kept_checkpoints(sess, before) == [0]
    assert sess.rt.G["v_acc"] == 3.0 * 101


def test_a_track_the_top_level_read_reruns_the_program(addon):
    sess = run("""
        track px;
        real n, last;
        tkinsert(px, 0, 1); tkinsert(px, 8, 2);
        n = tklast(px);
        script s() { last = n; }
        play s();
    """)
    px = sess.rt.G["v_px"]
    px.curve(0).keyframe_points[1].co = (12.0, 2.0)
    px.curve(0).update()
    tick()
    now = S.SESSIONS["prog.s"]
    assert now.rt.G["v_n"] == 12.0 and now.rt.G["v_px"].keys() == [0.0, 12.0]


def test_an_edited_track_keeps_its_edits_when_the_program_runs_again(addon):
    sess = run(PROGRAM)
    px = sess.rt.G["v_px"]
    fc = px.curve(0)
    fc.keyframe_points[1].co = (10.0, 9.0)
    fc.update()
    tick()
    assert FT.meta(bpy.context.scene, "prog.s", "px")["edited"] == 1
    again = run(PROGRAM)
    px2 = again.rt.G["v_px"]
    assert px2 is not px and px2.values_at(10.0)[0] == 9.0 and px2.edited
    assert any("keeps the marks edited in the Graph Editor" in line for line in again.log)
    # a write while playing still applies (it is undone by seeking back)
    # and Revert gives the track back to the program
    tools.revert(px2)
    back = S.SESSIONS["prog.s"].rt.G["v_px"]
    assert back.values_at(10.0)[0] == 4.0 and not back.edited


def test_sampling_a_track_with_manual_keys_is_spline_with_the_fcurve_beside_them(addon):
    sess = run(PROGRAM)
    px = sess.rt.G["v_px"]
    k = px.curve(0).keyframe_points[1]
    k.handle_right_type = "VECTOR"
    px.curve(0).update()
    tick()
    assert px.manual_keys == [10.0]
    t = np.linspace(-2, 33, 141)
    assert tools.sample(px, t).tolist() == [px.manual_spline(x) for x in t.tolist()]
    assert px.manual_mask(t).tolist() == [0 <= x < 20 for x in t.tolist()]


def test_undo_of_a_graph_editor_edit_flows_back(addon):
    sess = run("""
        track px; real v;
        tkinsert(px, 0, 1); tkinsert(px, 3, 2);
        script s() { v = linear(px, t); }
        play s();
    """)
    px = sess.rt.G["v_px"]
    scene = bpy.context.scene
    scene.frame_set(4)
    ge = GraphEditor()
    ge.op("ed.undo_push", message="before the drag")
    ge.click(3, 2)
    ge.drag(0, 5)
    ge.op("ed.undo_push", message="drag")
    tick()
    assert px.marks()[1] == (3.0, (7.0,)) and sess.rt.G["v_v"] == 7.0
    assert ge.op("ed.undo") == {"FINISHED"}           # replaces the F-curves
    assert px.marks()[1] == (3.0, (2.0,)) and sess.rt.G["v_v"] == 2.0
