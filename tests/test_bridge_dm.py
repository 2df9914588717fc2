"""dm.s inside Blender needs no Python built-ins (issue 14, point 5): run
untrusted from its Text, the ball hits the wall and bounces exactly as in
the terminal; saved and reopened without Auto Run, the binding resumes and
gives the same frames. Under the real bpy."""

from __future__ import annotations

import shutil

import bpy
import numpy as np
import pytest

from conftest import ROOT
from script_addon.bridge import session as S
from script_addon.runtime.interp import Runtime

pytestmark = pytest.mark.bpy

DM = ROOT / "samples" / "dm.s"
FRAMES = (90, 60, 120)          # after the first wall contact (frame 84), and back


def terminal_ball(frames):
    rec = {}
    rt = Runtime(out=lambda s: None, trusted=False,
                 options={"display": "none", "no_signals": True, "frames": max(frames),
                          "after_cycle": lambda rt, root, c: rec.__setitem__(
                              c, rt.world.world_matrix("ball")[:3, 3].copy())})
    rt.current_dir = str(DM.parent)
    rt.run_source(DM.read_text(), str(DM))
    return rec


def test_dm_runs_untrusted_in_blender_and_resumes_without_auto_run(addon, tmp_path):
    want = terminal_ball(FRAMES)
    scene = bpy.context.scene
    scene.frame_start = 1
    # a downloaded project: the program, its data and the .blend in one folder
    project = tmp_path / "project"
    shutil.copytree(DM.parent, project)
    text = bpy.data.texts.load(str(project / DM.name))
    sess = S.run_text(text, scene, trusted=False)
    assert sess.error is None and not sess.rt.trusted
    got = {}
    for f in FRAMES:
        scene.frame_set(f)
        assert sess.error is None
        got[f] = np.array(bpy.data.objects["ball"].matrix_world.translation)
        assert np.allclose(got[f], want[f], atol=1e-5)
    path = project / "dm.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(path))
    bpy.ops.wm.read_homefile(use_empty=True)
    bpy.ops.wm.open_mainfile(filepath=str(path))     # Auto Run is off: untrusted
    scene = bpy.context.scene
    (resumed,) = S.sessions_of(scene)
    assert not resumed.rt.trusted and resumed.error is None
    for f in reversed(FRAMES):
        scene.frame_set(f)
        assert resumed.error is None
        ball = np.array(bpy.data.objects["ball"].matrix_world.translation)
        assert np.allclose(ball, want[f], atol=1e-5)
