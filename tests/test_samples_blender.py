"""The samples of the thesis's section 3.4 (samples/*.s) inside Blender
(issue 8, points 2 and 3), under the real ``bpy`` module, no mocks.

For each sample:

(a) it runs from the Text Editor as a user runs it: the file is opened as a
    Text data-block (``bpy.data.texts.load``, so ``text.filepath`` points at
    the sample and its data files and ``script_builtins.py`` are found next
    to it), and the real ``script_anim.run_text`` operator is invoked in a
    Text Editor showing it. The program binds with no error, and seeking the
    timeline to a few frames, backward and forward, gives Blender objects
    whose ``matrix_world`` is the terminal interpreter's world matrix of the
    same frame;
(b) it bakes (the real ``script_anim.bake`` operator): the program is
    detached from the timeline and the baked F-curves alone give the same
    matrices at those frames;
(c) it renders headless (``python -m script_addon samples/NAME.s --render DIR
    --frames 1:2`` in a subprocess; all samples render at once, started when
    the module starts): exit 0, a readable, non-uniform ``frame_0001.png``,
    and a ``motion.json`` whose matrices are the terminal run's.

The reference is the terminal interpreter (``cli.make_runtime`` with
``--frames``, the sample's ``script_builtins.py`` loaded as ``script`` does)
sampling every object's world matrix after every activation cycle (the
``after_cycle`` option): cycle count ``F`` is Blender frame ``F`` (cycle 0
runs at ``frame_start`` = 1). It is computed once per sample (module cache).

Blender does not evaluate objects hidden in the viewport, so their
``matrix_world`` is not kept up to date (docs/blender.md, motion.json). For a
hidden object the test composes the matrix Blender would give from the
parent chain (``parent.matrix_world @ matrix_parent_inverse @ matrix_basis``)
and checks that it is hidden exactly when the Script world says so.
"""

from __future__ import annotations

import io
import json
import os
import subprocess
import sys

import bpy
import numpy as np
import pytest
from mathutils import Matrix
from PIL import Image

from conftest import ROOT
from script_addon import cli
from script_addon.bridge import session as S

pytestmark = pytest.mark.bpy

SAMPLES = ROOT / "samples"
NAMES = ["ex1_bounce_rotate.s", "ex2_roll.s", "ex3_arm.s", "ex4_cycle.s", "flock.s",
         "ex5_keyframe.s", "ex6_bounce.s", "ex7_arm.s", "dm.s", "ik_reach.s", "balls.s",
         "interface.s", "time_modifier.s", "ball_paddle.s"]

#: A bound on the reference play, so that a broken sample fails instead of hanging.
MAX_FRAMES = 3000
#: Blender's matrices are single precision.
TOL = 1e-5
#: Headless renders: these frames.
RENDER_FRAMES = (1, 2)


def test_every_sample_with_objects_is_covered():
    assert sorted(p.name for p in SAMPLES.glob("*.s")) == sorted(NAMES + ["hello.s"])


# ------------------------------------------------------------- reference
class Reference:
    """The terminal run of a sample: per cycle count, every object's world
    matrix (by Script name) and effective visibility."""

    def __init__(self, name):
        args = cli.build_parser().parse_args([str(SAMPLES / name),
                                              "--frames", str(MAX_FRAMES)])
        self.frames = {}

        def after(rt, root, count):
            w = rt.world
            self.frames[count] = {node.name: (w.world_matrix(node).copy(),
                                              w.effective_visible(node))
                                  for node in w.nodes()}

        out, err = io.StringIO(), io.StringIO()
        rt = cli.make_runtime(args, out=out.write, err=err.write, stdin=io.StringIO(""))
        rt.options["after_cycle"] = after
        rt.options["no_signals"] = True
        rt.load_builtins_file(SAMPLES / cli.USER_BUILTINS)
        rt.run_file(SAMPLES / name)
        rt.close()
        assert err.getvalue() == ""
        #: cycles the play ran before it stopped by itself
        self.length = max(self.frames)
        assert 3 <= self.length < MAX_FRAMES, name

    def at(self, frame):
        """The state at Blender frame ``frame`` (a stopped play holds its last)."""
        return self.frames[min(frame, self.length)]

    def probe_frames(self):
        """Frames to seek to, in this order: past the end (the play has
        stopped), back to the start, forward, back, the last cycle."""
        n = self.length
        return [n + 3, 1, max(3, n // 3), 2, n]


@pytest.fixture(scope="module")
def reference():
    cache = {}

    def get(name):
        if name not in cache:
            cache[name] = Reference(name)
        return cache[name]
    return get


# -------------------------------------------------------- headless renders
@pytest.fixture(scope="module", autouse=True)
def renders(tmp_path_factory):
    """Every sample's headless render, started at once when the module starts
    (they run while the in-process tests do); ``renders[name]()`` waits for
    one and returns (exit status, stdout, stderr, output folder)."""
    base = tmp_path_factory.mktemp("renders")
    env = dict(os.environ)
    for var in ("SCRIPT_PATH", "SCRIPT_DISPLAY"):
        env.pop(var, None)
    a, b = RENDER_FRAMES
    procs = {}
    for name in NAMES:
        out = base / name.removesuffix(".s")
        procs[name] = (subprocess.Popen(
            [sys.executable, "-m", "script_addon", f"samples/{name}", "--render", str(out),
             "--frames", f"{a}:{b}"],
            cwd=str(ROOT), env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
            text=True), out)
    results = {}

    def waiter(name):
        def wait():
            if name not in results:
                proc, out = procs[name]
                stdout, stderr = proc.communicate(timeout=300)
                results[name] = (proc.returncode, stdout, stderr, out)
            return results[name]
        return wait

    try:
        yield {name: waiter(name) for name in NAMES}
    finally:
        for proc, _ in procs.values():
            if proc.poll() is None:
                proc.kill()
                proc.communicate()


# --------------------------------------------------------------- helpers
def text_editor(text):
    """A Text Editor area of the window showing ``text``: temp_override kwargs."""
    window = bpy.context.window_manager.windows[0]
    area = window.screen.areas[0]
    area.type = "TEXT_EDITOR"
    space = area.spaces.active
    space.text = text
    region = next(r for r in area.regions if r.type == "WINDOW")
    return {"window": window, "area": area, "region": region, "space_data": space}


def run_from_text_editor(name):
    """Open samples/NAME in the Text Editor and press Run Script; the Session."""
    text = bpy.data.texts.load(str(SAMPLES / name))
    assert bpy.path.abspath(text.filepath) == str(SAMPLES / name)
    with bpy.context.temp_override(**text_editor(text)):
        assert bpy.ops.script_anim.run_text() == {"FINISHED"}
    sess = S.SESSIONS[text.name]
    assert sess.error is None and not sess.paused
    assert not [line for line in sess.log if "error" in line], list(sess.log)
    assert len(sess.roots) == 1 and sess.bound
    assert sess.frame0 == bpy.context.scene.frame_start == 1
    return text, sess


def program_objects(key):
    """Script name -> Blender object, for the objects of program ``key``."""
    objs = {}
    for o in bpy.data.objects:
        if o.get("script_program") == key and "script_name" in o:
            assert o["script_name"] not in objs, o["script_name"]
            objs[o["script_name"]] = o
    return objs


def blender_world(obj):
    """What Blender says is the world matrix of ``obj``: ``matrix_world`` for
    an object it evaluates, else composed from its parent chain."""
    if not obj.hide_viewport:
        return np.array(obj.matrix_world)
    parent = blender_world(obj.parent) if obj.parent is not None else np.eye(4)
    return parent @ np.array(obj.matrix_parent_inverse) @ np.array(obj.matrix_basis)


def check_frame(key, expected, frame):
    """Blender's objects of program ``key`` are the reference's at ``frame``."""
    objs = program_objects(key)
    assert set(objs) == set(expected), (frame, set(objs) ^ set(expected))
    for name, (matrix, visible) in expected.items():
        obj = objs[name]
        assert obj.hide_viewport == obj.hide_render == (not visible), (frame, name)
        got = blender_world(obj)
        err = float(np.abs(got - matrix).max())
        assert err < TOL, f"frame {frame}: {name} is off by {err}\n{got}\n{matrix}"


def moves(ref):
    """Script names of the objects whose world matrix changes over the play."""
    first = ref.frames[1]
    return {n for state in ref.frames.values() for n, (m, _) in state.items()
            if n in first and not np.allclose(first[n][0], m, atol=1e-9)}


# ----------------------------------------------------------------- tests
@pytest.mark.parametrize("name", NAMES)
def test_sample_runs_from_the_text_editor_and_seeks_like_the_terminal(name, addon,
                                                                      reference):
    ref = reference(name)
    assert moves(ref), "the sample moves something"
    scene = bpy.context.scene
    text, sess = run_from_text_editor(name)
    for frame in ref.probe_frames():
        scene.frame_set(frame)
        assert sess.error is None, sess.error.format()
        assert scene.frame_current == frame
        check_frame(sess.key, ref.at(frame), frame)
    # the play ended by itself where the terminal's did
    scene.frame_set(ref.length)
    assert sess.roots[0].dead
    scene.frame_set(ref.length - 1)
    assert not sess.roots[0].dead


@pytest.mark.parametrize("name", NAMES)
def test_sample_bakes_to_fcurves_that_move_the_same(name, addon, reference):
    ref = reference(name)
    scene = bpy.context.scene
    text, sess = run_from_text_editor(name)
    frames = ref.probe_frames()
    scene.frame_set(1)
    assert bpy.ops.script_anim.bake(use_scene_range=False, frame_start=1,
                                    frame_end=max(frames)) == {"FINISHED"}
    # detached: no session drives the timeline any more
    assert text.name not in S.SESSIONS and not sess.bound
    assert text.name not in scene.get(S.PROP_SESSIONS, {})
    objs = program_objects(sess.key)
    for moving in moves(ref):                 # what moves moves by its F-curves
        chain = [objs[moving]]
        while chain[-1].parent is not None:
            chain.append(chain[-1].parent)
        assert any(o.animation_data is not None and o.animation_data.action is not None
                   for o in chain), moving
    for frame in frames:
        scene.frame_set(frame)
        check_frame(sess.key, ref.at(frame), frame)


@pytest.mark.parametrize("name", NAMES)
def test_sample_renders_headless(name, renders, reference):
    code, out, err, folder = renders[name]()
    assert code == 0, (out[-2000:], err[-2000:])
    assert "error:" not in err
    a, b = RENDER_FRAMES
    for f in range(a, b + 1):
        with Image.open(folder / f"frame_{f:04d}.png") as img:
            img.load()
            px = np.asarray(img.convert("RGB"), dtype=np.int16)
        assert px.shape[0] > 0 and px.shape[1] > 0
        assert len(np.unique(px.reshape(-1, 3), axis=0)) > 16, "an image, not a blank"
        assert px.std() > 2.0
    assert not (folder / f"frame_{b + 1:04d}.png").exists()
    with open(folder / "motion.json", encoding="utf-8") as f:
        motion = json.load(f)
    assert motion["format"] == "script-motion" and motion["version"] == 1
    assert motion["program"] == str(SAMPLES / name)
    assert (motion["frame_start"], motion["frame_end"]) == (a, b)
    assert [fr["frame"] for fr in motion["frames"]] == list(range(a, b + 1))
    ref = reference(name)
    for fr in motion["frames"]:
        expected = ref.at(fr["frame"])
        assert set(fr["objects"]) == set(expected)
        assert sorted(fr["hidden"]) == sorted(n for n, (_, vis) in expected.items()
                                              if not vis)
        for obj, m in fr["objects"].items():
            err = float(np.abs(np.array(m) - expected[obj][0]).max())
            assert err < 1e-9, (fr["frame"], obj, err)
        assert fr["camera"] is not None
