"""The Graph Editor's Track panel (issue 5, point 4): the active track's marks,
T / C / B sliders for the selected marks with the handles following live,
and the track-editor commands.

``draw()`` is given :class:`Layout`, a recorder standing in for the UILayout
Blender passes while a window draws; it checks every property, operator and
icon against the real RNA of the running bpy.
"""

from __future__ import annotations

import types

import bpy
import numpy as np
import pytest

from script_addon.bridge import compat
from script_addon.tracks import spline_value
from script_addon.tracks.vectorized import bezier_handles
from test_fcurve_util import GraphEditor, keyframes, run, tick

#: key k sits at frame k: the scene starts at 0 (conftest.keys_are_frames)
pytestmark = [pytest.mark.bpy, pytest.mark.usefixtures("keys_are_frames")]

ICONS = set(bpy.types.UILayout.bl_rna.functions["label"].parameters["icon"].enum_items.keys())

PROGRAM = """
track px;
real v;
tkinsert(px, 0, 0, 0, 0, 0);
tkinsert(px, 10, 4, 0.5, 0, 0);
tkinsert(px, 20, 2, 0, 0, 0);
tkinsert(px, 30, 6, 0, 0, 0);
script s() { v = spline(px, t); }
play s();
"""


class Layout:
    def __init__(self, log):
        self.log = log

    def _child(self, *args, **kw):
        return Layout(self.log)

    row = column = box = split = _child

    def separator(self, *args, **kw):
        pass

    def label(self, text="", icon="NONE", **kw):
        assert icon in ICONS, icon
        assert set(kw) <= set(bpy.types.UILayout.bl_rna.functions["label"].parameters.keys())
        self.log.append(("label", text, icon))

    def prop(self, data, prop, text=None, icon="NONE", **kw):
        assert icon in ICONS, icon
        assert prop in data.bl_rna.properties, prop
        self.log.append(("prop", prop, getattr(data, prop)))

    def operator(self, idname, text=None, icon="NONE", **kw):
        assert icon in ICONS, icon
        module, _, name = idname.partition(".")
        assert name in dir(getattr(bpy.ops, module)), idname
        self.log.append(("operator", idname))
        return types.SimpleNamespace()


def draw(ge):
    from script_animation.panels.graph import GRAPH_PT_script_track as panel
    log = []
    with ge.ctx() as ctx:
        assert panel.poll(ctx)
        panel.draw(types.SimpleNamespace(layout=Layout(log)), ctx)
    return log


def labels(log):
    return [(e[1], e[2]) for e in log if e[0] == "label"]


@pytest.fixture
def ge(addon):
    sess = run(PROGRAM)
    bpy.context.scene.frame_set(2)
    g = GraphEditor()
    g.sess, g.px = sess, sess.rt.G["v_px"]
    return g


def test_the_panel_shows_the_marks_and_the_commands(ge):
    ge.click(10, 4)
    log = draw(ge)
    rows = labels(log)
    assert ("px  (prog.s)", "GRAPH") in rows
    assert ("0:  0  0  0  0", "KEYFRAME") in rows
    assert ("10:  4  0.5  0  0", "KEYFRAME_HLT") in rows        # the selected mark
    ops = [e[1] for e in log if e[0] == "operator"]
    for name in ("track_insert", "track_delete", "track_merge", "track_scale_interval",
                 "track_move_mark", "track_derivatives", "track_path", "import_trk",
                 "export_trk"):
        assert "script_anim." + name in ops
    assert [e[1:] for e in log if e[0] == "prop"] == [
        ("tension", 0.5), ("continuity", 0.0), ("bias", 0.0)]
    assert "script_anim.track_revert" not in ops                 # not edited yet


def test_the_panel_needs_a_track_curve(ge):
    from script_animation.panels.graph import GRAPH_PT_script_track as panel
    obj = bpy.data.objects.new("Thing", None)
    bpy.context.scene.collection.objects.link(obj)
    obj.keyframe_insert("location", index=0, frame=1)
    other = compat.all_fcurves(obj.animation_data.action)[0]
    with ge.ctx(active_editable_fcurve=other) as ctx:
        assert not panel.poll(ctx)


def test_sliders_set_tcb_and_the_handles_follow(ge):
    px, sess = ge.px, ge.sess
    scene = bpy.context.scene
    scene.frame_set(13)
    before = sess.rt.G["v_v"]
    ge.click(10, 4)
    with ge.ctx() as ctx:
        ui = ctx.window_manager.script_anim_track
        assert ui.tension == 0.5
        ui.tension = -0.75
        ui.bias = 0.3
        b = float(np.float32(0.3))                   # RNA float properties are float32
        assert (ui.tension, ui.continuity, ui.bias) == (-0.75, 0.0, b)
    assert px.values_at(10.0) == (4.0, -0.75, 0.0, b)
    _, hl, hr = keyframes(px.curve(0))
    L, R = bezier_handles(px)
    assert np.allclose(hl, L, atol=1e-5) and np.allclose(hr, R, atol=1e-5)
    assert sess.rt.G["v_v"] == spline_value(px, 13.0) != before
    rows = labels(draw(ge))
    assert any("Edited here" in text for text, _ in rows)
    assert ("10:  4  -0.75  0  0.3", "KEYFRAME_HLT") in rows


def test_sliders_on_several_selected_marks_and_widening(addon):
    sess = run("track py; tkinsert(py, 0, 1); tkinsert(py, 5, 2); tkinsert(py, 9, 0);")
    py = sess.rt.G["v_py"]
    ge = GraphEditor()
    ge.deselect()
    for k in py.curve(0).keyframe_points:
        k.select_control_point = k.co[0] in (0.0, 9.0)
    with ge.ctx(active_editable_fcurve=py.curve(0)) as ctx:
        ctx.window_manager.script_anim_track.continuity = 0.5
    assert py.marks() == [(0.0, (1.0, 0.0, 0.5, 0.0)), (5.0, (2.0, 0.0, 0.0, 0.0)),
                          (9.0, (0.0, 0.0, 0.5, 0.0))]
    assert len(py.curves()) == 4


def test_a_hand_set_handle_says_so_in_the_panel(ge):
    px = ge.px
    ge.deselect()
    px.curve(0).keyframe_points[2].select_left_handle = True
    ge.drag(0, 1)
    tick()
    log = draw(ge)
    rows = labels(log)
    assert ("20:  2  0  0  0", "ERROR") in rows
    assert any("hand-set handles (not TCB)" in t for t, _ in rows)
    assert "script_anim.track_use_tcb" in [e[1] for e in log if e[0] == "operator"]


def test_long_tracks_list_a_window_of_marks(addon):
    from script_animation.panels.graph import MAX_ROWS, mark_rows
    sess = run("track pq; real i; for (i = 0; i < 50; i++) tkinsert(pq, i, i * i);")
    pq = sess.rt.G["v_pq"]
    rows, before, after = mark_rows(pq, [25.0], 0)
    assert len(rows) == MAX_ROWS and before and after
    assert [r[0] for r in rows if r[2]] == [25.0]
    rows, before, after = mark_rows(pq, [], 0)
    assert rows[0][0] == 0.0 and not before and after
