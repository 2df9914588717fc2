"""Rendering what the scripts do (issue 4, point 4), under the real bpy.

bpy.ops.render.render(animation=True) renders the scripts' state frame by
frame (checked with a frame_change_post probe reading the render's own
depsgraph, and by the PNGs); a session sets use_lock_interface when it binds;
``blender -b file.blend -a`` is emulated by opening the saved .blend in a
fresh Python with the add-on registered (load_post resumes the binding) and
rendering the animation there.
"""

from __future__ import annotations

import os

import numpy as np
from PIL import Image

import bpy
import pytest
from test_bridge_util import DATA, run_blender, run_program

pytestmark = pytest.mark.bpy

PROGRAM = """
ldobj("ball");
script s() { setobj("ball", "pxyz", t * 1.5 - 1.5, 0, 0); }
play s();
"""


def _setup(scene, out):
    scene.render.engine = "BLENDER_WORKBENCH"
    scene.display.shading.color_type = "OBJECT"
    scene.render.resolution_x, scene.render.resolution_y = 64, 48
    scene.render.resolution_percentage = 100
    scene.render.image_settings.file_format = "PNG"
    scene.render.filepath = str(out / "frame_")
    scene.frame_start, scene.frame_end = 1, 3
    cam = bpy.data.objects.new("Cam", bpy.data.cameras.new("Cam"))
    scene.collection.objects.link(cam)
    cam.location = (0, -12, 0)
    cam.rotation_euler = (np.pi / 2, 0, 0)
    scene.camera = cam


def _pngs(out):
    imgs = [np.asarray(Image.open(out / f"frame_{f:04d}.png")).astype(int) for f in (1, 2, 3)]
    return imgs


def test_render_animation_renders_the_scripts_frame_by_frame(addon, tmp_path):
    scene = bpy.context.scene
    _setup(scene, tmp_path)
    sess = run_program(PROGRAM)
    assert scene.render.use_lock_interface
    seen = []

    def probe(scene, depsgraph):
        ball = bpy.data.objects["ball"].evaluated_get(depsgraph)
        seen.append((scene.frame_current, tuple(round(v, 6) for v in ball.matrix_world.translation)))

    bpy.app.handlers.frame_change_post.append(probe)
    try:
        bpy.ops.render.render(animation=True)
    finally:
        bpy.app.handlers.frame_change_post.remove(probe)
    rendered = [s for s in seen if s[0] in (1, 2, 3)][:3]
    assert rendered == [(1, (-1.5, 0.0, 0.0)), (2, (0.0, 0.0, 0.0)), (3, (1.5, 0.0, 0.0))]
    a, b, c = _pngs(tmp_path)
    assert np.abs(a - b).sum() > 0 and np.abs(b - c).sum() > 0 and np.abs(a - c).sum() > 0
    # the ball is red: its pixels move right from frame to frame
    def red_x(img):
        mask = (img[..., 0] > 120) & (img[..., 1] < 90)
        return np.nonzero(mask)[1].mean()
    assert red_x(a) < red_x(b) < red_x(c)
    assert sess.error is None


def test_saved_blend_renders_in_a_fresh_process(addon, tmp_path):
    scene = bpy.context.scene
    out = tmp_path / "farm"
    _setup(scene, out)
    run_program(PROGRAM)
    scene.frame_set(2)
    path = tmp_path / "scene.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(path))
    (got,) = run_blender(f"""
        from script_addon.bridge import session as S
        seen = []
        def probe(scene, depsgraph):
            ball = bpy.data.objects["ball"].evaluated_get(depsgraph)
            seen.append((scene.frame_current, [round(v, 6) for v in ball.matrix_world.translation]))
        bpy.ops.wm.open_mainfile(filepath={str(path)!r})   # load_post resumes the binding
        bound = [s.key for s in S.SESSIONS.values() if s.bound]
        bpy.app.handlers.frame_change_post.append(probe)
        bpy.ops.render.render(animation=True)               # what blender -b FILE -a does
        print("RESULT " + json.dumps({{"bound": bound, "seen": seen,
                                       "lock": bpy.context.scene.render.use_lock_interface}}))
    """, env={**os.environ, "SCRIPT_PATH": str(DATA)})
    # (Auto Run is off there: the file is untrusted, and its saved data folder,
    # outside the file's folder, is not searched; the farm's SCRIPT_PATH is)
    assert got["bound"] == ["prog.s"] and got["lock"]
    frames = [s for s in got["seen"] if s[0] in (1, 2, 3)][:3]
    assert frames == [[1, [-1.5, 0.0, 0.0]], [2, [0.0, 0.0, 0.0]], [3, [1.5, 0.0, 0.0]]]
    a, b, c = _pngs(out)
    assert np.abs(a - b).sum() > 0 and np.abs(b - c).sum() > 0
