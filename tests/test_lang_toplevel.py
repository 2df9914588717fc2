"""The top level as a resumable state machine (issue 11, point 1; SPEC §6),
pure: no bpy. Driving a program cycle by cycle with runtime/timeline.py (as
Blender does) gives the terminal's output; a snapshot taken anywhere, inside
top-level loops too, resumes exactly where the original stands.
"""

from __future__ import annotations

import pytest

from script_addon.errors import ScriptError
from script_addon.runtime import events, timeline
from script_addon.runtime.interp import Runtime

PROGRAM = """
real i, j, n;
script s(real k, last) { n = n + 1; print("s%g t=%g n=%g\\n", k, t, n); if (t >= last) stop; }
print("begin\\n");
play s(100, 1);
for (i = 0; i < 3; i++) {
    if (i == 1) { print("skip\\n"); continue; }
    j = 0;
    while (j < 2) { play s(i * 10 + j, i); j++; }
    if (n > 9) break;
}
print("done i=%g n=%g\\n", i, n);
"""


def terminal(src):
    out = []
    rt = Runtime(out=out.append, options={"no_signals": True})
    rt.run_source(src, "p.s")
    return "".join(out), rt


def stepped(src):
    """A Runtime that runs the top level up to its first play (Blender's way)."""
    out = []
    rt = Runtime(out=out.append, options={"no_signals": True})
    rt.suspend_plays = True
    rt.run_source(src, "p.s")
    return rt, out


def cycles(rt, n):
    done = 0
    while done < n and not timeline.finished(rt.tops):
        timeline.cycle(rt.tops, events.activate)
        done += 1
    return done


def test_cycle_by_cycle_is_the_terminal_run():
    want, ref = terminal(PROGRAM)
    rt, out = stepped(PROGRAM)
    assert "".join(out) == "begin\n"                 # the top level up to the first play
    steps = cycles(rt, 10_000)
    assert "".join(out) == want
    assert rt.globals == ref.globals
    # every cycle is one step, plus the step that runs the statements after
    # the last play
    assert steps == want.count(" t=") + 1


def test_a_snapshot_inside_a_top_level_loop_resumes_exactly():
    want, _ = terminal(PROGRAM)
    for cut in range(1, 16):
        rt, out = stepped(PROGRAM)
        cycles(rt, cut)
        snap = rt.snapshot()
        mark = len("".join(out))
        cycles(rt, 10_000)
        first = "".join(out)[mark:]
        rt.restore(snap)
        before = len(out)
        cycles(rt, 10_000)
        assert "".join(out[before:]) == first, cut       # the same continuation
        assert "".join(out)[:mark] + first == want
        assert timeline.finished(rt.tops)


def test_the_continuation_is_a_small_record():
    rt, _ = stepped(PROGRAM)
    cycles(rt, 7)
    top = rt.tops[0]
    assert isinstance(top.pc, int) and top.pc > 0 and not top.finished
    assert top.root is rt.roots[0]
    tops = rt.snapshot().tops
    assert tops[0].pc == top.pc and tops[0].step is top.step    # code shared, not copied
    assert tops[0].root is not top.root and tops[0].root.t == top.root.t


def test_a_top_level_without_play_is_one_straight_function():
    rt = Runtime(out=lambda s: None)
    unit = rt.compile("real i, s; for (i = 0; i < 10; i++) s = s + i;", "a.s")
    g = {"__builtins__": {}}
    exec(unit.code, g)
    code = g["_S_unit"].__code__
    assert "_S_pc" in code.co_varnames[:2]          # the signature is the same
    assert not any(isinstance(c, int) and not isinstance(c, bool) and c > 0
                   for c in code.co_consts)        # but no block numbers: no dispatch


@pytest.mark.parametrize("src, message", [
    ("script s() { stop; }\nbreak;\nplay s();", "break outside a loop"),
    ("script s() { stop; }\nif (1) { play s(); continue; }", "continue outside a loop"),
])
def test_jumps_outside_loops_are_still_errors(src, message):
    with pytest.raises(ScriptError) as exc:
        Runtime(out=lambda s: None).run_source(src, "e.s")
    assert exc.value.message == message
