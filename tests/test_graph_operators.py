"""The track-editor operators (issue 5, point 4), run in a Graph Editor: the
active track is the one whose keyframe was clicked."""

from __future__ import annotations

import bpy
import numpy as np
import pytest

from script_addon.bridge import compat
from script_addon.bridge import fcurve_tracks as FT
from script_addon.bridge import track_tools as tools
from script_addon.tracks import Track, accmotion_value, linear_value, spline_value
from script_addon.tracks.interp import spline_curve
from test_fcurve_util import GraphEditor, keyframes, run, tick

#: key k sits at frame k: the scene starts at 0 (conftest.keys_are_frames)
pytestmark = [pytest.mark.bpy, pytest.mark.usefixtures("keys_are_frames")]

PROGRAM = """
track px, py, pz;
real x, y, z;
tkinsert(px, 0, 0);  tkinsert(px, 10, 4);  tkinsert(px, 20, 2);  tkinsert(px, 30, 6);
tkinsert(py, 0, 1, 5);  tkinsert(py, 15, 3, 0);  tkinsert(py, 30, -1, 2);
tkinsert(pz, 0, 10, 2, -0.5);  tkinsert(pz, 12, 4, -1, 0);
script s() { x = spline(px, t); y = linear(py, t); z = accmotion(pz, t); }
play s();
"""


@pytest.fixture
def ge(addon):
    sess = run(PROGRAM)
    bpy.context.scene.frame_set(2)            # the kinds are known once played
    g = GraphEditor()
    g.sess = sess
    g.G = sess.rt.G
    return g


def op(ge, name, **props):
    with ge.ctx():
        return getattr(bpy.ops.script_anim, name)(**props)


def test_insert_a_mark_at_the_current_frame(ge):
    px, py, pz = ge.G["v_px"], ge.G["v_py"], ge.G["v_pz"]
    scene = bpy.context.scene
    scene.frame_current = 15
    ge.click(10, 4)
    before = spline_value(px, 15.0)
    assert op(ge, "track_insert") == {"FINISHED"}
    assert px.values_at(15.0) == (before,) and px.edited
    # a linear track: the value on the line; an accmotion track: the same motion
    ge.click(30, -1)
    scene.frame_current = 6
    line = [linear_value(py, 6.0, i) for i in range(2)]
    op(ge, "track_insert")
    assert list(py.values_at(6.0)) == line
    motion = [accmotion_value(pz, t) for t in np.linspace(-3, 20, 47)]
    ge.click(0, 10)
    scene.frame_current = 5
    op(ge, "track_insert")
    assert pz.keys() == [0.0, 5.0, 12.0]
    assert [accmotion_value(pz, t) for t in np.linspace(-3, 20, 47)] == pytest.approx(motion)
    with pytest.raises(RuntimeError, match="already has a mark at key 5"):
        op(ge, "track_insert")


def test_delete_the_selected_marks(ge):
    px = ge.G["v_px"]
    ge.click(20, 2)
    assert op(ge, "track_delete") == {"FINISHED"}
    assert px.keys() == [0.0, 10.0, 30.0]
    assert keyframes(px.curve(0))[0][:, 0].tolist() == [0, 10, 30]
    ge.deselect()
    with pytest.raises(RuntimeError, match="select the keyframes"):
        op(ge, "track_delete")


def test_operators_need_a_track_curve(ge):
    obj = bpy.data.objects.new("Thing", None)
    bpy.context.scene.collection.objects.link(obj)
    obj.keyframe_insert("location", index=0, frame=1)
    other = compat.all_fcurves(obj.animation_data.action)[0]
    with ge.ctx(active_editable_fcurve=other):
        assert not bpy.ops.script_anim.track_insert.poll()
        assert not bpy.ops.script_anim.track_delete.poll()
    with ge.ctx(active_editable_fcurve=ge.G["v_py"].curve(1)):    # any value's curve
        assert bpy.ops.script_anim.track_insert.poll()


def test_merge_two_tracks(ge):
    px, py = ge.G["v_px"], ge.G["v_py"]
    ge.click(10, 4)
    assert op(ge, "track_merge", source=tools.track_id("prog.s", "py")) == {"FINISHED"}
    assert px.marks() == [(0.0, (1.0, 5.0)), (10.0, (4.0, 0.0)), (15.0, (3.0, 0.0)),
                          (20.0, (2.0, 0.0)), (30.0, (-1.0, 2.0))]
    assert py.marks() == [(0.0, (1.0, 5.0)), (15.0, (3.0, 0.0)), (30.0, (-1.0, 2.0))]
    with pytest.raises(RuntimeError, match="another track"):
        op(ge, "track_merge", source=tools.track_id("prog.s", "px"))


def _select(ge, track, keys):
    ge.deselect()
    for k in track.curve(0).keyframe_points:
        k.select_control_point = k.co[0] in keys


def test_contract_or_expand_an_interval(ge):
    px = ge.G["v_px"]
    ge.click(10, 4)
    _select(ge, px, (10.0, 20.0))
    assert op(ge, "track_scale_interval", factor=2.0) == {"FINISHED"}
    assert px.keys() == [0.0, 10.0, 30.0, 40.0]
    assert [v[0] for _, v in px.marks()] == [0, 4, 2, 6]
    _select(ge, px, (0.0, 30.0))                   # a wider interval, contracted
    op(ge, "track_scale_interval", factor=0.5)
    assert px.keys() == [0.0, 5.0, 15.0, 25.0]
    _select(ge, px, (5.0,))
    with pytest.raises(RuntimeError, match="two marks"):
        op(ge, "track_scale_interval", factor=2.0)


def test_move_a_mark_inside_its_interval(ge):
    px = ge.G["v_px"]
    ge.click(20, 2)
    assert op(ge, "track_move_mark", offset=-4.5) == {"FINISHED"}
    assert px.keys() == [0.0, 10.0, 15.5, 30.0]
    assert px.values_at(15.5) == (2.0,)
    ge.click(15.5, 2)
    with pytest.raises(RuntimeError, match="outside the interval"):
        op(ge, "track_move_mark", offset=20.0)
    assert px.keys() == [0.0, 10.0, 15.5, 30.0]


def test_velocity_and_acceleration_curves_follow_the_track(ge):
    px = ge.G["v_px"]
    scene = bpy.context.scene
    ge.click(10, 4)
    assert op(ge, "track_derivatives") == {"FINISHED"}
    vel = compat.find_fcurve(scene, FT.derived_path("prog.s", "px", "velocity"), 0)
    acc = compat.find_fcurve(scene, FT.derived_path("prog.s", "px", "acceleration"), 0)
    assert vel is not None and acc is not None and vel.lock and acc.lock
    assert vel.group.name == "px"
    curve = spline_curve(px)
    for t in (3.3, 12.0, 25.5):
        assert vel.evaluate(t) == pytest.approx(curve.derivative(t), abs=1e-3)
        seg = curve.segments[int(np.searchsorted(px.keys(), t)) - 1]
        k, h, a, b, c, d = seg
        u = (t - k) / h
        assert acc.evaluate(t) == pytest.approx((2 * c + 6 * d * u) / h / h, abs=1e-2)
    # an edit of the track redraws them
    px.curve(0).keyframe_points[1].co = (10.0, 9.0)
    px.curve(0).update()
    tick()
    curve = spline_curve(px)
    vel = compat.find_fcurve(scene, FT.derived_path("prog.s", "px", "velocity"), 0)
    assert vel.evaluate(5.0) == pytest.approx(curve.derivative(5.0), abs=1e-3)
    # the derived curves are not tracks: the track's marks are unchanged by them
    assert px.keys() == [0.0, 10.0, 20.0, 30.0]
    op(ge, "track_derivatives", show=False)
    assert compat.find_fcurve(scene, FT.derived_path("prog.s", "px", "velocity"),
                                    0) is None


def test_an_accmotion_track_shows_its_motion_past_the_last_mark(ge):
    pz = ge.G["v_pz"]
    scene = bpy.context.scene
    ge.click(0, 10)
    op(ge, "track_derivatives")
    motion = compat.find_fcurve(scene, FT.derived_path("prog.s", "pz", "motion"), 0)
    for t in (3.0, 12.0, 20.0):
        assert motion.evaluate(t) == pytest.approx(accmotion_value(pz, t), abs=1e-3)


def test_the_3d_path_of_three_tracks(ge):
    px, py, pz = ge.G["v_px"], ge.G["v_py"], ge.G["v_pz"]
    ids = {a: tools.track_id("prog.s", n) for a, n in zip("xyz", ("px", "py", "pz"))}
    with ge.ctx():
        assert bpy.ops.script_anim.track_path(**ids) == {"FINISHED"}
    obj = bpy.data.objects["Script Path px py pz"]
    assert obj.name in bpy.context.scene.objects and obj.type == "CURVE"
    points = obj.data.splines[0].points
    co = np.array([tuple(p.co)[:3] for p in points])
    t = np.linspace(0, 30, len(points))
    assert co[:, 0] == pytest.approx([spline_value(px, x) for x in t], abs=1e-4)
    assert co[:, 1] == pytest.approx([linear_value(py, x) for x in t], abs=1e-4)
    assert co[:, 2] == pytest.approx([accmotion_value(pz, x) for x in t], abs=1e-4)
    # it follows edits of its tracks
    py.curve(0).keyframe_points[1].co = (15.0, 8.0)
    py.curve(0).update()
    tick()
    co = np.array([tuple(p.co)[:3] for p in obj.data.splines[0].points])
    assert co[:, 1] == pytest.approx([linear_value(py, x) for x in t], abs=1e-4)
    assert py.values_at(15.0)[0] == 8.0


def test_use_tcb_and_revert_as_operators(ge):
    px = ge.G["v_px"]
    fc = px.curve(0)
    ge.deselect()
    fc.keyframe_points[1].select_right_handle = True
    ge.drag(0, 2)
    tick()
    assert px.manual_keys == [10.0]
    ge.click(10, 4)
    assert op(ge, "track_use_tcb") == {"FINISHED"}
    assert px.manual_keys == [] and px.edited
    assert op(ge, "track_revert") == {"FINISHED"}
    from script_addon.bridge import session as S
    track = S.SESSIONS["prog.s"].rt.G["v_px"]
    assert not track.edited and track.marks() == Track("px", [
        (0, (0,)), (10, (4,)), (20, (2,)), (30, (6,))]).marks()
