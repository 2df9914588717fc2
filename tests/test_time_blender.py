"""Time instant and rate (SPEC §15) and send/receive (SPEC §16) inside
Blender, under the real bpy module: the conformance programs of
``time_programs.py`` print exactly what they print in the terminal, forward
and after random seeks; with rates and messages in flight every frame holds
the terminal's state after that cycle (rates, effective rates, queues,
current messages), in any seek order; the Events panel shows each instance's
rate and queue length; its Program Rate buttons set the program rate from
the next frame on, as the terminal does with the same change at the same
cycle, and are undo steps."""

from __future__ import annotations

import bpy
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from script_addon.bridge import program_rate as PR
from script_addon.bridge import session as S
from script_addon.runtime.events import walk
from script_addon.runtime.interp import Runtime
from test_bridge_util import run_program
from test_panel_text import draw, text_editor
from time_programs import ALL, IN_FLIGHT

pytestmark = pytest.mark.bpy


def _log(sess):
    return "\n".join(sess.log) + ("\n" if sess.log else "")


def tree_state(rt, roots):
    rows = []
    for root in roots:
        for inst, depth in walk(root):
            box = tuple((m.due, m.tag, m.vals, m.stamp) for m in inst.inbox or ())
            cur = inst.msg and (inst.msg.tag, inst.msg.vals, inst.msg.stamp)
            rows.append((depth, inst.script.name, inst.t, inst.rate, inst.eff, box, cur))
    glob = {k: v.marks() if hasattr(v, "marks") else
            (v.script.name, v.dead, v.t) if hasattr(v, "script") else v
            for k, v in rt.globals.items()}
    return rt.clock.frame, rt.clock.rate, rows, glob


def terminal_states(source, rates=None):
    """The state after every cycle and the output of a terminal run;
    ``rates``: {cycle: program rate from that cycle on}."""
    out, states = [], []

    def after(rt, root, count):
        states.append(tree_state(rt, [root]))
        r = (rates or {}).get(rt.clock.frame)
        if r is not None:
            rt.clock.set_program_rate(r, [root])

    rt = Runtime(out=out.append, options={"after_cycle": after, "no_signals": True,
                                          "display": "none"})
    if rates and 0 in rates:
        rt.clock.rate = rates[0]
    rt.run_source(source, "prog.s")
    return states, "".join(out)


def blender_state(sess, frame):
    bpy.context.scene.frame_set(frame)
    assert sess.error is None, sess.error
    return tree_state(sess.rt, sess.rt.roots)


@pytest.mark.parametrize("name", sorted(ALL))
def test_conformance_programs_print_the_same_inside_blender(addon, name):
    src, expected = ALL[name]
    scene = bpy.context.scene
    scene.frame_start = scene.frame_current = 1
    sess = run_program(src, name=f"{name}.s")
    sess.checkpoint_every = 2
    assert sess.error is None, sess.error
    end = sess.run_ahead(200)
    assert end is not None
    for f in range(1, end + 3):                 # forward, frame by frame
        scene.frame_set(f)
    assert _log(sess) == expected
    for f in (end // 2, 1, end + 1, 2, end):    # seeks print nothing again
        scene.frame_set(max(1, f))
        assert sess.error is None
    assert _log(sess) == expected


def test_random_seeks_with_rates_and_messages_in_flight_match_a_straight_play(addon):
    states, output = terminal_states(IN_FLIGHT)
    n = len(states)
    scene = bpy.context.scene
    scene.frame_start = scene.frame_current = 1
    sess = run_program(IN_FLIGHT, name="in_flight.s")
    sess.checkpoint_every = 4
    for k in range(n):
        assert blender_state(sess, 1 + k) == states[k], k
    assert any(inst.inbox for k in sess._keys for top in sess.checkpoints[k].tops
               if top.root is not None for inst, _ in walk(top.root)), \
        "some checkpoint holds messages in flight"

    @settings(max_examples=30, deadline=None,
              suppress_health_check=[HealthCheck.function_scoped_fixture])
    @given(st.lists(st.integers(1, n), min_size=1, max_size=8))
    def seeks(frames):
        for f in frames:
            assert blender_state(sess, f) == states[f - 1], f
        blender_state(sess, n + 2)
        assert _log(sess) == output

    seeks()


PANEL = """
script kid() {
    while (receive("")) ;
    if (t == 0) setrate(self(), 0.5);
}
script boss() event k; {
    on (t == 0) k = start kid();
    if (t == 0) setrate(self(), 2);
    if (t >= 2) { send(k, "a"); send(k, "b"); }
    print("boss t=%g\\n", t);
}
play boss();
"""


def test_events_panel_shows_rates_queues_and_the_rate_control(addon):
    panels = addon.panels.text
    scene = bpy.context.scene
    scene.frame_start = scene.frame_current = 1
    sess = run_program(PANEL, name="panel.s")
    scene.frame_set(3)             # 3 cycles: boss at rate 2, kid at 0.5 x 2; the
    # two messages boss sent in cycle 2 wait (those of cycle 1 were received)
    assert panels.event_lines(sess) == [(0, "boss  t=6  rate=2  msgs=0"),
                                        (1, "kid  t=3  rate=0.5 (x1)  msgs=2")]
    text = bpy.data.texts["panel.s"]
    with bpy.context.temp_override(**text_editor(text)):
        layout = draw(panels.TEXT_PT_script_events, bpy.context)
    assert "Program rate: 1" in layout.texts()
    ops = [e for e in layout.log if e[0] == "operator" and e[1] == "script_anim.program_rate"]
    assert [(e[2], e[3].values["rate"]) for e in ops] == [
        ("Reverse", -1.0), ("Stop", 0.0), ("Slow", 0.5), ("Forward", 1.0)]
    assert all(e[3].values["text"] == "panel.s" for e in ops)


RATED = """
script s(real k) {
    print("%g f=%g t=%g dt=%g\\n", k, frame(), t, dt());
    if (t >= 6 || t <= -3) stop;
}
play s(1);
play s(2);
"""


def _press(text_name, rate):
    with bpy.context.temp_override(**text_editor(bpy.data.texts[text_name])):
        return bpy.ops.script_anim.program_rate("EXEC_DEFAULT", True, text=text_name, rate=rate)


def test_program_rate_control_matches_the_terminal_and_survives_seeks(addon):
    states, output = terminal_states(RATED, rates={3: 0.5, 7: -1.0, 9: 0.0, 10: 1.0})
    scene = bpy.context.scene
    scene.frame_start = scene.frame_current = 1
    sess = run_program(RATED, name="rated.s")
    sess.checkpoint_every = 3
    # the state after 3 cycles is frame 3: the press takes effect in cycle 3
    for frame, rate in ((3, 0.5), (7, -1.0), (9, 0.0), (10, 1.0)):
        scene.frame_set(frame)
        assert _press("rated.s", rate) == {"FINISHED"}
        assert PR.current(sess) == rate
    n = len(states)
    for f in (n, 2, 8, 1, n - 1, 5, 11, 4):
        assert blender_state(sess, f) == states[f - 1], f
    # the whole output, printed once (the press re-ran nothing already printed)
    for f in range(1, n + 3):
        scene.frame_set(f)
    assert "1 f=3 t=3 dt=0.5" in output and "dt=-1" in output and "dt=0\n" in output
    assert _log(sess) == output
    assert sess.rate_history == [(0, 1.0), (3, 0.5), (7, -1.0), (9, 0.0), (10, 1.0)]
    # Blender's playback speed is not touched: one cycle per frame
    scene.frame_set(12)
    assert scene.render.fps_base == 1.0 and sess.done == sess.cycles_for(12) == 12
    # the history is in the binding (the .blend)
    info = dict(scene[S.PROP_SESSIONS]["rated.s"])
    assert PR.decode(info[PR.KEY]) == sess.rate_history


def test_program_rate_press_is_undone_and_redone(addon):
    text = bpy.data.texts.new("undo_rate.s")
    text.from_string(RATED)
    scene = bpy.context.scene
    scene.frame_start = scene.frame_current = 1
    with bpy.context.temp_override(**text_editor(text)):
        assert bpy.ops.script_anim.run_text("EXEC_DEFAULT", True) == {"FINISHED"}
    scene.frame_set(4)
    bpy.ops.ed.undo_push(message="frame 4")
    assert _press("undo_rate.s", 0.5) == {"FINISHED"}
    sess = S.SESSIONS["undo_rate.s"]
    scene.frame_set(6)
    assert sess.rt.roots[0].t == 5.0                # 4 cycles at 1, then 0.5, 0.5
    bpy.ops.ed.undo_push(message="frame 6")
    bpy.ops.ed.undo()                               # back to the press
    bpy.ops.ed.undo()                               # and before it
    sess = S.SESSIONS["undo_rate.s"]
    assert sess.rate_history == [(0, 1.0)]
    bpy.context.scene.frame_set(6)                  # (undo replaced the scene data-block)
    assert sess.rt.roots[0].t == 6.0 and sess.rt.clock.rate == 1.0
    bpy.ops.ed.redo()
    bpy.ops.ed.redo()
    sess = S.SESSIONS["undo_rate.s"]
    assert sess.rate_history == [(0, 1.0), (4, 0.5)]
    bpy.context.scene.frame_set(6)
    assert sess.rt.roots[0].t == 5.0


def test_a_bad_rate_is_reported_not_raised(addon):
    scene = bpy.context.scene
    sess = run_program(RATED, name="bad_rate.s")
    with pytest.raises(ValueError):
        PR.set_rate(sess, float("nan"))
    assert sess.rate_history == [(0, 1.0)]
    scene.frame_set(scene.frame_current)
    assert sess.error is None


def test_a_resumed_binding_keeps_the_program_rate_history(addon):
    from script_addon.bridge import handlers

    scene = bpy.context.scene
    scene.frame_start = scene.frame_current = 1
    sess = run_program(RATED, name="resumed.s")
    scene.frame_set(3)
    PR.set_rate(sess, 0.5)
    scene.frame_set(8)
    before = tree_state(sess.rt, sess.rt.roots)
    S.clear()                                  # as on file load: the bindings stay
    (again,) = handlers.resume_bindings(trusted=True)
    assert again is not sess and again.rate_history == [(0, 1.0), (3, 0.5)]
    bpy.context.scene.frame_set(8)
    assert tree_state(again.rt, again.rt.roots) == before
    # running the program again (not resuming) starts at rate 1
    fresh = run_program(RATED, name="resumed.s")
    assert fresh.rate_history == [(0, 1.0)] and PR.KEY not in dict(
        bpy.context.scene[S.PROP_SESSIONS]["resumed.s"])
