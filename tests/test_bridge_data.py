"""Vectors and arrays inside Blender (issue 12), under the real bpy.

Arrays and vectors in globals and in script memory (an array parameter that
refers to the caller's array, a track array filled as it plays) survive the
session's checkpoints: any sequence of seeks gives the state a straight play
gives, and the terminal prints the same as Blender. The Graph Editor's
velocity and acceleration views agree with dspline/ddspline, dlinear and
daccmotion as a Script program computes them.
"""

from __future__ import annotations

import bpy
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from script_addon.bridge import compat
from script_addon.bridge import fcurve_tracks as FT
from script_addon.bridge import track_tools as tools
from script_addon.runtime.interp import Runtime
from test_bridge_util import run_program

pytestmark = pytest.mark.bpy

PROGRAM = """
real hist[8], m[3][3];
vector pos[4], vel[4];
string tag[2];
track tr[2];
function spread(real a[]; real k) real i; { for (i = 0; i < len(a); i++) a[i] += k * i; }
script ball(vector p[], v[]; real i;)
    real seen[3];
{
    p[i] += v[i];
    v[i] -= vec(0, 0, 0.1);
    if (p[i].z < 0) { p[i].z = -p[i].z; v[i].z = -v[i].z * 0.8; }
    seen[t % 3] = p[i].z;
    if (t % 4 == 0) tkinsert(tr[i % 2], t, p[i].z);
}
script main()
    real i;
{
    on (t == 0) for (i = 0; i < 4; i++) { pos[i] = vec(i, 0, 2 + i); vel[i] = vec(0.1, 0, 0); start ball(pos, vel, i); }
    hist[t % 8] = pos[0].z;
    m[t % 3][(t + 1) % 3] = norm(pos[1]);
    spread(hist, 0.001);
    tag[t % 2] = sprintf("%.3v", pos[2]);
    if (t % 10 == 0) print("t=%g %.4v %s\\n", t, pos[3], tag[0]);
}
play main();
"""
FRAMES = 40


def state(sess):
    rt = sess.rt

    def value(v):
        if isinstance(v, dict):
            return tuple(value(x) for x in v.values())
        if hasattr(v, "marks"):
            return ("track", tuple(v.marks()))
        if hasattr(v, "script"):
            return ("event", v.script.name, v.dead)
        return v

    glob = {n: value(v) for n, v in rt.globals.items()}
    from script_addon.runtime.events import walk
    insts = [(inst.script.name, inst.t, tuple(value(v) for _, v in inst.variables()))
             for root in rt.roots for inst, _ in walk(root)]
    return glob, insts


def test_arrays_and_vectors_survive_random_seeks(addon):
    scene = bpy.context.scene
    sess = run_program(PROGRAM)
    assert sess.error is None, sess.error
    sess.checkpoint_every = 6
    ref = {}
    for f in range(scene.frame_start, scene.frame_start + FRAMES):
        scene.frame_set(f)
        ref[f] = state(sess)
    assert len({repr(v) for v in ref.values()}) == FRAMES     # every frame differs
    assert ref[scene.frame_start + 20][0]["tr"][0][1]        # the track array filled
    log = list(sess.log)

    @settings(max_examples=30, deadline=None,
              suppress_health_check=[HealthCheck.function_scoped_fixture])
    @given(st.lists(st.integers(scene.frame_start, scene.frame_start + FRAMES - 1),
                    min_size=1, max_size=6))
    def check(frames):
        for f in frames:
            scene.frame_set(f)
            assert state(sess) == ref[f], f

    check()
    assert list(sess.log) == log
    # the terminal prints what Blender printed, cycle for frame
    out = []
    rt = Runtime(out=out.append, options={"frames": FRAMES})
    rt.run_source(PROGRAM, "prog.s")
    assert "".join(out).splitlines() == log


DERIVED = """
track px, py, pz;
real x, y, z;
real v[31], a[31], lv[31], av[31];
tkinsert(px, 0, 0, 0.3, 0, 0);  tkinsert(px, 10, 4, 0, 0.5, 0);
tkinsert(px, 20, 2, 0, 0, -0.4);  tkinsert(px, 30, 6, 0, 0, 0);
tkinsert(py, 0, 1);  tkinsert(py, 15, 3);  tkinsert(py, 30, -1);
tkinsert(pz, 0, 10, 2, -0.5);  tkinsert(pz, 12, 4, -1, 0.25);
script s() { x = spline(px, t); y = linear(py, t); z = accmotion(pz, t); if (t >= 30) stop; }
for (i = 0; i <= 30; i++) { v[i] = dspline(px, i + 0.5); a[i] = ddspline(px, i + 0.5);
                            lv[i] = dlinear(py, i + 0.5); av[i] = daccmotion(pz, i + 0.5); }
play s();
"""


def test_graph_editor_derivative_views_agree_with_the_builtins(addon):
    scene = bpy.context.scene
    sess = run_program(DERIVED)
    assert sess.error is None, sess.error
    scene.frame_set(scene.frame_start + 3)          # the kinds are known once played
    G = sess.rt.globals
    for name, arrays in (("px", ("v", "a")), ("py", ("lv", None)), ("pz", ("av", None))):
        track = FT.get_track(scene, "prog.s", name)
        tools.show_derivatives(track)
        vel = compat.find_fcurve(scene, FT.derived_path("prog.s", name, "velocity"), 0)
        acc = compat.find_fcurve(scene, FT.derived_path("prog.s", name, "acceleration"), 0)
        assert vel is not None and acc is not None
        first, last = track.keys()[0], track.keys()[-1]
        for i in range(31):
            t = i + 0.5
            if not first <= t <= last:
                continue
            want = G[arrays[0]][float(i)]
            assert vel.evaluate(track.frame_of(t)) == pytest.approx(want, rel=2e-3, abs=2e-3), (name, t)
            if arrays[1]:
                assert acc.evaluate(track.frame_of(t)) == pytest.approx(G[arrays[1]][float(i)], rel=2e-3,
                                                        abs=2e-3), (name, t)
        # and at the samples themselves, the exact numbers (to float32)
        pts = [tuple(k.co) for k in vel.keyframe_points]
        assert len(pts) > 40
        from script_addon.tracks.derivatives import (daccmotion_value, dlinear_value,
                                                     dspline_value)
        fn = {"px": dspline_value, "py": dlinear_value, "pz": daccmotion_value}[name]
        for x, y in pts[1:-1:7]:
            assert y == pytest.approx(fn(track, track.key_of(x)), rel=1e-5, abs=1e-5), (name, x)


ARRAY_TRACKS = """
track tr[2];
real acc, k;
for (k = 0; k <= 100; k = k + 10) { tkinsert(tr[0], k, cos(k)); tkinsert(tr[1], k, sin(k)); }
script s() { acc = acc + spline(tr[1], t) + dspline(tr[0], t); }
play s();
"""


def test_a_graph_editor_edit_of_an_array_track_is_kept_by_every_checkpoint(addon):
    from script_addon.tracks import Track, spline_value
    from script_addon.tracks.derivatives import dspline_value
    from test_fcurve_util import tick

    scene = bpy.context.scene
    sess = run_program(ARRAY_TRACKS)
    assert sess.error is None, sess.error
    tr1 = sess.rt.G["v_tr"][1.0]
    assert tr1.name == "tr[1]" and tr1.curve(0) is not None      # an F-curve track
    scene.frame_set(scene.frame_start + 100)
    assert sorted(sess.checkpoints) == [0, 20, 40, 60, 80, 100]
    fc = tr1.curve(0)
    fc.keyframe_points[7].co = (tr1.frame_of(70.0), 3.0)  # key 70 of tr[1]
    fc.update()
    tick()
    edited = tr1.marks()
    assert dict(edited)[70.0][0] == 3.0
    # seeking back restores checkpoints: they carry the edit, the track keeps it
    for f in (5, 45, 100, 0, 100):
        scene.frame_set(scene.frame_start + f)
        assert sess.rt.G["v_tr"][1.0] is tr1 and tr1.marks() == edited, f
    t0 = Track("a", sess.rt.G["v_tr"][0.0].marks())
    want = sum(spline_value(Track("b", edited), float(t)) + dspline_value(t0, float(t))
               for t in range(101))
    assert sess.rt.G["v_acc"] == pytest.approx(want, rel=1e-12)
