"""One timeline everywhere (issue 11, SPEC §6), under the real bpy module.

A corpus of multi-play programs (sequential plays, plays in a top-level
loop and ``if``, statements between plays that move objects, read globals
the scripts changed, print, open and close the display) runs in the
terminal interpreter, which records the whole state after every cycle
(objects, globals, tracks, the current play's instances with their ``t``
and memory, the printed output so far). The same program runs inside
Blender; at frame ``frame_start + n`` the state must be the terminal's
after cycle ``n``, reached forward, then in random seek orders; past the
program's end it is the terminal's final state (the statements after the
last play have run, once). With the ReGIS display the .rgs file written
inside Blender equals the terminal's byte for byte.
"""

from __future__ import annotations

import bpy
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from script_addon import options
from script_addon.runtime.events import Instance, walk
from script_addon.runtime.interp import Runtime
from conftest import ROOT
from script_addon.bridge import session as S
from test_bridge_util import DATA, run_program

SAMPLES = ROOT / "samples"

pytestmark = pytest.mark.bpy

COMMON = """
real count, phase, seen, i;
track trk;
event last;
ldobj("arm");
script mover(real k, n) real acc; {
    acc = acc + k;
    count = count + 1;
    setobj("arm", "px", acc + t);
    setobj("part0", "rz", t * 0.25 * k);
    if (t % 2 == 0) tkinsert(trk, count, acc);
    print("mover %g t=%g acc=%g\\n", k, t, acc);
    if (t >= n) stop;
}
script pair(real n) {
    on (t == 0) start mover(10, n);
    count = count + 0.5;
    if (t >= n + 1) stop;
}
"""

CORPUS = {
    "sequential": COMMON + """
print("before %g\\n", count);
play mover(1, 2);
setobj("arm", "py", count);          /* moves an object between plays */
phase = count * 2;                   /* reads what the scripts changed */
print("between %g %g\\n", count, phase);
play mover(2, 3);
play pair(2);
setobj("arm", "pz", 7);
print("after %g\\n", count);
""",
    "loop": COMMON + """
for (i = 0; i < 4; i++) {
    if (i == 1) { print("skip %g\\n", i); continue; }
    seen = seen + i;
    play mover(i, i);
    setobj("arm", "py", i);
    if (count > 8) break;
}
print("loop over i=%g seen=%g count=%g\\n", i, seen, count);
while (phase < 2) { phase = phase + 1; play mover(phase, 1); }
if (count > 5) play pair(1); else play mover(9, 9);
""",
    "nested": COMMON + """
real j;
for (i = 0; i < 2; i++)
    for (j = 0; j < 2; j++) {
        phase = i * 10 + j;
        if ((i + j) % 2 == 0) play mover(phase, 2);
        else { print("no play %g\\n", phase); }
    }
print("end %g\\n", count);
""",
    "registers": COMMON + """
real j, acc2, tab[6];
vector v;
for (i = 0; i < 6; i++) { tab[i] = i * i; v = v + vec(i, 1, 0); }   /* on locals */
for (i = 0; i < 2; i++) {
    for (j = 0; j < 1000; j++) acc2 = acc2 + j * 0.5 - acc2 / 3;   /* on locals */
    play mover(i + 1, 3);
    for (j = 0; j < 6; j++) { phase = phase + tab[j] + count; if (phase > 150) break; }
    setobj("arm", "py", acc2 / 1000 + v.x);
}
print("registers i=%g j=%g acc2=%.6f phase=%g v=%g\\n", i, j, acc2, phase, v.x);
""",
}

DISPLAY = COMMON + """
initdisplay();
script draw(real n) {
    cleardisplay();
    setobj("arm", "rz", t * 0.3);
    displayobj("arm");
    flushdisplay();
    if (t >= n) stop;
}
play draw(2);
setobj("arm", "px", 1);
play draw(1);
print("closing\\n");
closedisplay();
"""


def plain(v):
    """A comparable copy of a Script value: numbers, strings, vectors,
    events by script, t and dead, tracks as marks, arrays element by element."""
    if v is None or isinstance(v, (float, str)):
        return v
    if isinstance(v, Instance):
        return ("event", v.script.name, v.dead, v.t)
    if isinstance(v, tuple):
        return ("vector", tuple(plain(x) for x in v))
    if isinstance(v, dict):
        return ("array", tuple(sorted((repr(k), plain(x)) for k, x in v.items())))
    if hasattr(v, "marks"):
        return ("track", tuple((k, tuple(vals)) for k, vals in v.marks()))
    return ("other", repr(v))


def pure_state(rt, roots, output):
    """Objects, globals (tracks as marks, events by script, t, dead, arrays
    and vectors by value), the instances of ``roots`` with their t and
    memory, the output so far."""
    nodes = sorted((n.name, n.kind, n.parent.name if n.parent is not None else None,
                    n.loc, n.rot, n.scale, n.visible, n.color)
                   for n in rt.world.nodes())
    glob = {name: plain(v) for name, v in rt.globals.items()}
    insts = []
    for root in roots:
        insts.append(("root", root.script.name, root.dead, root.t))
        for inst, depth in walk(root):
            mem = tuple(plain(v) for _, v in inst.variables()
                        if not isinstance(v, Instance) and not hasattr(v, "marks"))
            insts.append((depth, inst.script.name, inst.t, mem))
    return nodes, glob, insts, output


def terminal(source, options=None):
    """The terminal run: the state after every cycle, and the final one
    (after the statements that follow the last play)."""
    out = []
    states = []

    def after(rt, root, count):
        assert rt.frames_played == len(states) + 1
        states.append(pure_state(rt, [root], "".join(out)))

    opts = {"display": "none", "no_signals": True, "after_cycle": after,
            "path": [str(DATA)]}
    opts.update(options or {})
    rt = Runtime(out=out.append, options=opts)
    rt.run_source(source, "prog.s")
    final = pure_state(rt, [], "".join(out))
    rt.close()
    return states, final


def blender(sess, frame):
    scene = bpy.context.scene
    scene.frame_set(frame)
    assert sess.error is None, sess.error
    text = "\n".join(sess.log) + ("\n" if sess.log else "")
    return pure_state(sess.rt, sess.rt.roots, text)


def _check_program(name, source):
    states, final_ref = terminal(source)
    output = final_ref[3]
    n = len(states)
    assert n >= 5, name
    scene = bpy.context.scene
    scene.frame_start = scene.frame_current = 3
    sess = run_program(source, name=f"{name}.s")
    assert sess.error is None, sess.error
    sess.checkpoint_every = 3
    f0 = scene.frame_start
    # forward, frame by frame: the state and the output so far
    for k in range(n):
        assert blender(sess, f0 + k) == states[k], (name, k)
    # the checkpoints hold where the top level stands (past its first play)
    assert any(top.pc > 0 for k in sess._keys for top in sess.checkpoints[k].tops)
    # so a backward seek into a later play restores one and runs at most
    # checkpoint_every - 1 cycles
    for k in (n - 2, n // 2, 1):
        before = sess.cycles_run
        assert blender(sess, f0 + k)[:3] == states[k][:3], (name, k)
        assert sess.cycles_run - before <= sess.checkpoint_every - 1, (name, k)
    # past the end: the statements after the last play ran, once
    final = blender(sess, f0 + n + 4)
    assert (final[0], final[1], final[3]) == (final_ref[0], final_ref[1], output), name
    assert sess.length == n
    # random seek orders give the same states; nothing is printed again

    @settings(max_examples=25, deadline=None,
              suppress_health_check=[HealthCheck.function_scoped_fixture])
    @given(st.lists(st.integers(f0 - 1, f0 + n + 2), min_size=1, max_size=6))
    def seeks(frames):
        for f in frames:
            got = blender(sess, f)
            k = f - f0
            if k < 0:
                assert sess.done == 0
            elif k < n:
                assert got[:3] == states[k][:3], (name, f)
            else:
                assert (got[0], got[1]) == (final_ref[0], final_ref[1]), (name, f)
            assert got[3] == output              # printed once, in order

    seeks()
    return states, sess


def test_sequential_plays_are_one_timeline(addon):
    states, sess = _check_program("sequential", CORPUS["sequential"])
    scene = bpy.context.scene
    f0 = scene.frame_start
    # mover(1, 2) runs cycles 0..2; the statements between it and the next
    # play are part of cycle 3, before that play's first activation
    assert states[2][2][0][:3] == ("root", "mover", True)
    assert states[2][1]["phase"] == 0.0 and states[3][1]["phase"] == 6.0
    assert states[3][2][0][:3] == ("root", "mover", False)
    blender(sess, f0 + 2)
    assert sess.rt.globals["phase"] == 0.0 and sess.world.get("arm").loc[1] == 0.0
    blender(sess, f0 + 3)
    assert sess.rt.globals["phase"] == 6.0 and sess.world.get("arm").loc[1] == 3.0
    assert "between 3 6" in "\n".join(sess.log)
    # the statements after the last play ran once, past the last cycle
    assert sess.world.get("arm").loc[2] == 0.0
    blender(sess, f0 + len(states))
    assert sess.world.get("arm").loc[2] == 7.0
    assert "\n".join(sess.log).count("after ") == 1


def test_plays_in_top_level_loops_and_ifs(addon):
    states, _ = _check_program("loop", CORPUS["loop"])
    assert "skip 1" in states[-1][3]


def test_nested_top_level_loops(addon):
    _check_program("nested", CORPUS["nested"])


def test_top_level_loops_on_locals_are_one_timeline(addon):
    """Loops held in Python locals (lang/promote.py) between plays: the same
    states, frame for cycle, as the terminal; the values the loops leave are
    the globals the scripts and the statements after them see."""
    states, sess = _check_program("registers", CORPUS["registers"])
    g = states[-1][1]
    acc2 = 0.0
    for _ in range(2):
        for j in range(1000):
            acc2 = acc2 + j * 0.5 - acc2 / 3
    assert g["acc2"] == acc2 and g["v"] == ("vector", (15.0, 6.0, 0.0))
    blender(sess, bpy.context.scene.frame_start + len(states) + 1)
    assert sess.rt.globals["acc2"] == acc2
    assert f"registers i=2 j=5 acc2={acc2:.6f} phase=182 v=15" in "\n".join(sess.log)


def test_display_file_inside_blender_equals_the_terminals(addon, tmp_path):
    ref = tmp_path / "terminal.rgs"
    states, final = terminal(DISPLAY, {"display": "regis", "output": str(ref)})
    output = final[3]
    assert ref.stat().st_size > 0 and "closing" in output
    got = tmp_path / "blender.rgs"
    scene = bpy.context.scene
    sess = run_program(DISPLAY, name="display.s",
                       options={"path": [str(DATA)], "display": "regis",
                                "output": str(got)})
    assert sess.error is None, sess.error
    f0 = scene.frame_start
    for f in (f0 + 2, f0, f0 + 1, f0 + 3):      # backward seeks draw nothing again
        blender(sess, f)
    blender(sess, f0 + len(states))             # past the end: closedisplay() ran
    assert sess.error is None
    assert got.read_bytes() == ref.read_bytes()
    blender(sess, f0 + 1)
    blender(sess, f0 + 40)
    assert got.read_bytes() == ref.read_bytes()
    assert "\n".join(sess.log).count("closing") == 1


@pytest.mark.parametrize("name", sorted(p.name for p in SAMPLES.glob("*.s")))
def test_every_sample_is_one_timeline(addon, name):
    """Every sample: the terminal's state after each cycle is the Blender
    session's at the matching frame (pure state, seeking without drawing),
    the final state past the end, and the printed output, in order."""
    out = []
    states = []
    path = SAMPLES / name

    def after(rt, root, count):
        states.append(pure_state(rt, [root], "".join(out)))
        assert len(states) < 3000, name

    rt = Runtime(out=out.append, options={"display": "none", "no_signals": True,
                                          "after_cycle": after})
    rt.load_user_builtins_from([SAMPLES])
    rt.run_file(path)
    final_ref = pure_state(rt, [], "".join(out))
    rt.close()
    n = len(states)
    scene = bpy.context.scene
    sess = S.run_file(str(path), scene)
    assert sess.error is None, sess.error
    f0 = scene.frame_start

    def at(frame):
        assert sess.seek(frame, sync=False), sess.error
        text = "\n".join(sess.log) + ("\n" if sess.log else "")
        return pure_state(sess.rt, sess.rt.roots, text)

    for k in range(n):
        assert at(f0 + k) == states[k], (name, k)
    got = at(f0 + n + 2)
    assert (got[0], got[1], got[3]) == (final_ref[0], final_ref[1], final_ref[3]), name
    for f in (f0 + n // 2, f0, f0 + n - 1, f0 + n // 3):
        assert at(f)[:3] == states[f - f0][:3], (name, f)
    assert at(f0 + n + 5)[3] == final_ref[3]


def test_the_render_range_is_the_programs_frames_or_the_scene_range(addon, monkeypatch):
    """--render without --frames (bridge/headless.frame_range): the program's
    own frames when it ends, the scene range when it is still playing after
    the look-ahead, and 1..1 for a program without a play."""
    import argparse

    from script_addon.bridge import headless

    args = argparse.Namespace(frames=None)
    scene = bpy.context.scene
    scene.frame_start, scene.frame_end = 1, 250
    monkeypatch.setattr(options, "RENDER_LOOKAHEAD", 60)
    states, _ = terminal(CORPUS["loop"])
    sess = run_program(CORPUS["loop"], name="loop.s")
    assert headless.frame_range(args, scene, sess) == (1, len(states))
    forever = run_program('script s() { }\nplay s();\nprint("never\\n");\n', name="f.s")
    assert headless.frame_range(args, scene, forever) == (1, 250)
    assert forever.done == 61 and "never" not in forever.log
    still = run_program('ldobj("arm");\nsetobj("arm", "px", 2);\n', name="still.s")
    assert headless.frame_range(args, scene, still) == (1, 1)
