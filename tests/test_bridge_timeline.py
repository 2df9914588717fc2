"""The timeline drives the event tree (issue 4, point 3), under the real bpy.

play binds to the timeline with cycle 0 at frame_start; the @persistent
frame handler advances the tree; any sequence of frames gives exactly the
state a straight play gives (objects, globals, tracks, the t of every
instance, and what Blender shows); a backward seek restores the nearest
checkpoint; a Script error in the handler is reported once and pauses.
"""

from __future__ import annotations

import re

import bpy
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from test_bridge_util import blender_state, run_program, script_state

pytestmark = pytest.mark.bpy

#: Exercises every kind of state: objects loaded, grouped, detached and
#: deleted on the way, visibility and colour, child instances that start
#: and stop, a global counter, a track filled as it plays, print output.
PROGRAM = """
real count;
track trk;
ldobj("arm");

script kid(real k;)
{
    count = count + k;
    setobj("ball", "pz", t * k);
    if (t >= 3) stop;
}

script main()
    real i;
{
    setobj("part0", "rz", t * 0.1);
    setobj("arm", "pxyz", sin(t * 0.2), cos(t * 0.2), t * 0.01);
    on (t == 4) ldobj("ball");
    if (t % 7 == 6) start kid(t);
    on (t == 15) groupobj("grp", "ball");
    on (t == 25) detachobj("grp", "ball");
    on (t == 30) delobj("grp");
    on (t == 12) setobj("link1", "color", 0.2, 0.4, 0.6);
    on (t == 33) setobj("arm", "visible", 0);
    on (t == 40) setobj("arm", "visible", 1);
    if (t % 5 == 0) tkinsert(trk, t, count);
    if (t % 10 == 0) print("t=%g count=%g\\n", t, count);
    i = i + 2;
    count = count + 1;
}
play main();
"""
FRAMES = 60


def _reference(scene, sess):
    ref = {}
    for f in range(scene.frame_start, scene.frame_start + FRAMES):
        scene.frame_set(f)
        ref[f] = (script_state(sess), blender_state(sess))
    return ref


def test_play_binds_cycle_0_at_frame_start(addon):
    scene = bpy.context.scene
    scene.frame_start, scene.frame_current = 5, 5
    sess = run_program("script s() { setobj(\"arm\", \"px\", t); }\nldobj(\"arm\");\nplay s();")
    assert sess.error is None and sess.bound and sess.frame0 == 5
    assert scene.render.use_lock_interface       # set when the session bound
    arm = sess.mirror.objects[sess.world.get("arm").id]
    assert sess.done == 1 and arm.location.x == 0.0      # frame 5: cycle 0 ran, t == 0
    scene.frame_set(9)
    assert arm.location.x == 4.0 and sess.done == 5
    scene.frame_set(2)                                   # before frame_start: no cycle
    assert sess.done == 0 and arm.location.x == 0.0
    # the handler is the persistent frame_change_pre of the add-on, added once
    from script_addon.bridge import handlers
    assert list(bpy.app.handlers.frame_change_pre).count(handlers.on_frame_change) == 1
    assert hasattr(handlers.on_frame_change, "_bpy_persistent")


def test_random_seeks_give_the_state_of_a_straight_play(addon):
    scene = bpy.context.scene
    sess = run_program(PROGRAM)
    assert sess.error is None, sess.error
    sess.checkpoint_every = 7               # many checkpoints within the 60 frames
    ref = _reference(scene, sess)
    assert len({repr(v[0][0]) for v in ref.values()}) > 10     # the objects really change
    assert any("grp" in repr(v[0][0]) for v in ref.values())
    log = list(sess.log)
    assert log[:3] == ["t=0 count=0", "t=10 count=34", "t=20 count=96"]

    @settings(max_examples=40, deadline=None,
              suppress_health_check=[HealthCheck.function_scoped_fixture])
    @given(st.lists(st.integers(scene.frame_start - 2, scene.frame_start + FRAMES - 1),
                    min_size=1, max_size=8))
    def check(frames):
        for f in frames:
            scene.frame_set(f)
            want = ref.get(f)
            if want is None:                # before frame_start: the top level's state
                assert sess.done == 0
                continue
            assert script_state(sess) == want[0], f
            assert blender_state(sess) == want[1], f

    check()
    assert list(sess.log) == log            # cycles run again print nothing again
    # one Blender object per Script object, no .001 copies made on the way
    names = sorted(o.name for o in bpy.data.objects)
    assert not any(re.search(r"\.\d{3}$", n) for n in names), names


def test_backward_seek_cost_grows_with_distance_to_nearest_checkpoint(addon):
    scene = bpy.context.scene
    sess = run_program("real n;\nscript s() { n = n + 1; }\nplay s();")
    every = sess.checkpoint_every
    assert every == 20
    for f in range(1, 202):
        scene.frame_set(f)
    assert sess.done == 201
    assert set(sess.checkpoints) >= {0, 20, 40, 180, 200}

    def cost(start, target):
        scene.frame_set(start)
        before = sess.cycles_run
        scene.frame_set(target)
        assert sess.rt.globals["n"] == target       # the right state
        return sess.cycles_run - before

    # cycles run = target - nearest checkpoint at or before it, whatever the start
    for start, target in ((201, 181), (201, 199), (201, 41), (150, 5), (201, 20)):
        assert cost(start, target) == target - (target // every) * every, (start, target)
    assert cost(201, 200) == 0                      # exactly on a checkpoint
    # far and near cost the same when equally far from their checkpoints
    assert cost(200, 190) == cost(200, 10) == 10
    # forward seeks run only the cycles in between
    assert cost(100, 103) == 3


def test_script_error_in_the_handler_is_reported_once_and_pauses(addon, capsys):
    scene = bpy.context.scene
    sess = run_program("ldobj(\"arm\");\nscript s() { setobj(\"arm\", \"px\", t);\n"
                       "    if (t == 5) setobj(\"arm\", \"px\", 1 / (t - 5)); }\nplay s();",
                       name="bad.s")
    assert sess.error is None
    arm = sess.mirror.objects[sess.world.get("arm").id]
    scene.frame_set(4)
    assert arm.location.x == 3.0
    scene.frame_set(10)                  # t == 5 runs at frame 6: the error
    assert sess.paused and sess.error is not None
    text = sess.error.format()
    assert text.startswith("bad.s:3:") and "division by zero" in text and "in script s" in text
    scene.frame_set(12)                  # paused: not run, not reported again
    scene.frame_set(2)
    out = capsys.readouterr().out
    assert out.count("division by zero") == 1
    assert [line for line in sess.log if "division by zero" in line] == [text.split("\n")[0]]
    # the state where the error stopped cycle t == 5 (px was set before 1 / 0)
    assert arm.location.x == 5.0 and sess.done == 5


def test_internal_failure_in_the_handler_is_not_raised_into_blender(addon, capsys):
    scene = bpy.context.scene
    sess = run_program("script s() { }\nplay s();", name="boom.s")

    def boom(*args, **kw):
        raise RuntimeError("boom")

    sess.seek = boom                      # not a Script error: a bug or a broken state
    scene.frame_set(3)                    # must not raise
    scene.frame_set(4)
    out = capsys.readouterr().out
    assert out.count("internal error while seeking") == 1
    assert sess.paused


def test_a_runaway_cycle_is_stopped_and_the_guard_still_works_afterwards(addon):
    import threading

    scene = bpy.context.scene
    threads = threading.active_count()
    sess = run_program("real n;\nscript s() { n = n + 1; if (t == 2) while (1) { n = n + 1; } }"
                       "\nplay s();", name="loop.s", budget=0.2)
    scene.frame_set(5)
    assert sess.paused and "time budget of 0.2 s exceeded" in sess.error.format()
    assert sess.error.format().startswith("loop.s:2:")
    # the guard is shared by the sessions: running more adds no thread
    for i in range(3):
        again = run_program("script s() { }\nplay s();", name=f"more{i}.s", budget=0.2)
        scene.frame_set(6 + i)
        assert again.error is None
    assert threading.active_count() <= threads + 1
    other = run_program("script s() { while (1) { } }\nplay s();", name="loop2.s", budget=0.2)
    scene.frame_set(12)
    assert other.paused and "time budget" in other.error.format()
