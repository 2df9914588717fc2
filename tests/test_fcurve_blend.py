"""Edited tracks are saved in the .blend (issue 5, point 6): one process edits
keys through the data API (a key moved, a handle set by hand, a tension
changed), saves the file; a fresh process opens it and finds the same marks,
the same T, C, B, the same manual key, and the same spline() values, both by
reading the F-curves and by running the program again (the track is pinned).
"""

from __future__ import annotations

import json
import subprocess
import sys
import textwrap

import pytest

from conftest import ROOT

pytestmark = pytest.mark.bpy   # runs bpy in fresh processes

PROLOGUE = f"""
import json, sys
sys.path[:0] = [{str(ROOT)!r}, {str(ROOT / "tests")!r}]
import bpy
from conftest import _import_addon
addon = _import_addon()
from script_addon.bridge import fcurve_tracks as FT, session as S, track_tools as tools
FRAMES = [0.5, 3.0, 7.25, 11.0, 15.5, 19.0, 23.0, 28.75]
def values(track):
    return [track.manual_spline(t) for t in FRAMES]
"""

EDIT = PROLOGUE + """
bpy.ops.wm.read_factory_settings(use_empty=True)
addon.register()
from test_fcurve_util import run, tick
sess = run('''
track px;
real v;
tkinsert(px, 0, 0);  tkinsert(px, 10, 4);  tkinsert(px, 20, 2);  tkinsert(px, 30, 6);
script s() { v = spline(px, t); }
play s();
''')
px = sess.rt.G["v_px"]
fc = px.curve(0)
assert px.frame_offset == 1.0                       # key k sits at frame 1 + k
fc.keyframe_points[1].co = (13.0, 5.0)              # a key moved to 12 (frame 13)
fc.update(); tick()
tools.set_tcb(px, [20.0], tension=0.6, bias=-0.25)  # T and B of key 20
k = px.curve(0).keyframe_points[3]                  # a handle set by hand
k.handle_left = (k.handle_left[0], k.handle_left[1] + 2.0)
px.curve(0).update(); tick()
bpy.context.scene.frame_set(16)
bpy.ops.wm.save_as_mainfile(filepath=sys.argv[1])
print(json.dumps({"marks": px.marks(), "manual": px.manual_keys, "values": values(px),
                  "v": sess.rt.G["v_v"],
                  "fcurve": [fc.evaluate(px.frame_of(t)) for t in FRAMES]}))
"""

OPEN = PROLOGUE + """
bpy.ops.wm.open_mainfile(filepath=sys.argv[1])
scene = bpy.context.scene
px = FT.get_track(scene, "prog.s", "px", readonly=True)      # no program running
out = {"marks": px.marks(), "manual": px.manual_keys, "values": values(px),
       "fcurve": [px.curve(0).evaluate(px.frame_of(t)) for t in FRAMES],
       "edited": px.edited, "frame0": px.frame_offset}
addon.register()
sess = S.run_text(bpy.data.texts["prog.s"], scene)            # the program again
scene.frame_set(16)
out["v"] = sess.rt.G["v_v"]
out["run_marks"] = sess.rt.G["v_px"].marks()
print(json.dumps(out))
"""


def _python(code, *args):
    result = subprocess.run([sys.executable, "-c", textwrap.dedent(code), *args],
                            capture_output=True, text=True, cwd=str(ROOT), timeout=120)
    assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-3000:]
    return json.loads(result.stdout.strip().splitlines()[-1])


def test_edits_survive_saving_and_reopening_in_a_fresh_process(tmp_path):
    path = str(tmp_path / "tracks.blend")
    saved = _python(EDIT, path)
    assert saved["marks"] == [[0.0, [0.0, 0.0, 0.0, 0.0]], [12.0, [5.0, 0.0, 0.0, 0.0]],
                              [20.0, [2.0, 0.6, 0.0, -0.25]], [30.0, [6.0, 0.0, 0.0, 0.0]]]
    assert saved["manual"] == [30.0]
    opened = _python(OPEN, path)
    assert opened["marks"] == saved["marks"]          # bit for bit: T = 0.6 exactly
    assert opened["manual"] == [30.0] and opened["edited"]
    assert opened["frame0"] == 1.0                    # key k still at frame 1 + k
    assert opened["values"] == saved["values"]
    assert opened["fcurve"] == saved["fcurve"]
    assert opened["run_marks"] == saved["marks"]
    assert opened["v"] == saved["v"]
