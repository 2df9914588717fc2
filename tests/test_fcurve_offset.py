"""A track's keys in the Graph Editor sit where the program reads them (issue
11, point 5): a key at track time k is a keyframe at frame ``frame_start + k``
(cycle k of a program started at the first frame reads ``t == k``), so
scrubbing to a key's frame shows the object at that key's value; editing a
key there moves it in track time accordingly; ``.trk`` files keep track times.
"""

from __future__ import annotations

import bpy
import numpy as np
import pytest

from script_addon.bridge import track_tools as tools
from script_addon.tracks.trkfile import load_trk
from test_bridge_util import DATA
from test_fcurve_util import keyframes, tick
from test_fcurve_util import run as _run

pytestmark = pytest.mark.bpy


def run(source):
    return _run(source, options={"path": [str(DATA)]})

PROGRAM = """
track px;
ldobj("arm");
tkinsert(px, 0, 0);
tkinsert(px, 5, 10);
tkinsert(px, 10, -4);
linear(px, 0);
script s() { setobj("arm", "px", linear(px, t)); }
play s();
"""


@pytest.mark.parametrize("start", [1, 5])
def test_a_key_at_track_time_k_sits_at_frame_start_plus_k(addon, start):
    scene = bpy.context.scene
    scene.frame_start = scene.frame_current = start
    sess = run(PROGRAM)
    assert sess.error is None, sess.error
    px = sess.rt.G["v_px"]
    assert px.keys() == [0.0, 5.0, 10.0]               # marks keep track times
    assert px.frame_offset == start
    assert keyframes(px.curve(0))[0][:, 0].tolist() == [start, start + 5, start + 10]
    arm = sess.mirror.objects[sess.world.get("arm").id]
    for key, value in ((0.0, 0.0), (5.0, 10.0), (10.0, -4.0)):
        scene.frame_set(start + int(key))              # scrub to the key's frame
        assert arm.location.x == pytest.approx(value)  # the key's value, not the one before
        assert px.curve(0).evaluate(start + key) == pytest.approx(value)
    # between keys too, the F-curve at a frame is what the program reads there
    scene.frame_set(start + 7)
    assert arm.location.x == pytest.approx(px.curve(0).evaluate(start + 7))
    assert px.frame_of(5.0) == start + 5 and px.frame_of(0.0) == start
    assert px.key_of(start + 5) == 5.0 and px.key_of(start) == 0.0


def test_editing_a_key_moves_it_in_track_time(addon, tmp_path):
    scene = bpy.context.scene
    scene.frame_start = scene.frame_current = 3
    sess = run(PROGRAM)
    px = sess.rt.G["v_px"]
    fc = px.curve(0)
    fc.keyframe_points[1].co = (3 + 7, 6.0)            # the key of 5 dragged to frame 10
    fc.update()
    tick()
    assert px.marks() == [(0.0, (0.0,)), (7.0, (6.0,)), (10.0, (-4.0,))]
    arm = sess.mirror.objects[sess.world.get("arm").id]
    scene.frame_set(10)                                # cycle 7 reads the moved key
    assert arm.location.x == pytest.approx(6.0)
    # a mark inserted at the current frame is at its track time
    scene.frame_set(5)
    assert tools.insert_at(px, scene.frame_current) == 2.0
    tick()
    assert 2.0 in px.keys()
    assert np.float32(3 + 2) in keyframes(px.curve(0))[0][:, 0]
    # .trk files keep track times
    path = tmp_path / "px.trk"
    tools.export_trk(px, str(path))
    assert [k for k, _ in load_trk(str(path)).marks()] == [0.0, 2.0, 7.0, 10.0]


def test_a_program_run_again_from_another_start_moves_its_keyframes(addon):
    scene = bpy.context.scene
    scene.frame_start = 1
    sess = run(PROGRAM)
    assert keyframes(sess.rt.G["v_px"].curve(0))[0][:, 0].tolist() == [1, 6, 11]
    scene.frame_start = 20
    sess = run(PROGRAM)
    px = sess.rt.G["v_px"]
    assert px.keys() == [0.0, 5.0, 10.0]
    assert keyframes(px.curve(0))[0][:, 0].tolist() == [20, 25, 30]
    scene.frame_set(25)
    assert sess.mirror.objects[sess.world.get("arm").id].location.x == pytest.approx(10.0)
