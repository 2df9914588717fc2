"""The scheduler's hot path (issue 19, point 2), pure: no bpy.

An activation stores back, in place, only the memory slots its body assigns
and ``t`` (lang/activation.py); the children loop looks at its parent's state
only when a child has stopped (runtime/events.py). These tests pin what must
not change with that: every instance's memory across cycles, stops from any
depth of the tree, siblings stopped before and after their turn, errors and
stops that end an activation early, and snapshots that later cycles must not
touch.
"""

from __future__ import annotations

import textwrap

import pytest

from script_addon.errors import ScriptError
from script_addon.runtime import events, timeline
from script_addon.runtime.interp import Runtime


def run(src, frames=None):
    out = []
    options = {"frames": frames} if frames is not None else None
    rt = Runtime(out=out.append, budget=5.0, options=options)
    rt.run_source(textwrap.dedent(src), "h.s")
    return "".join(out), rt


def stepped(src):
    out = []
    rt = Runtime(out=out.append, options={"no_signals": True})
    rt.suspend_plays = True
    rt.run_source(textwrap.dedent(src), "h.s")
    return rt, out


def test_memory_keeps_unassigned_parameters_assigned_locals_and_on_flags():
    out, _ = run('''
        script w(real k, j) real x, y; {
            x = x + k;
            if (t == 1) j = j + 100;
            on (t >= 2) print("on%g ", t);
            print("k%g j%g x%g y%g t%g\\n", k, j, x, y, t);
            if (t == 3) stop;
        }
        play w(2, 5);
    ''')
    assert out == ("k2 j5 x2 y0 t0\n"
                   "k2 j105 x4 y0 t1\n"
                   "on2 k2 j105 x6 y0 t2\n"
                   "k2 j105 x8 y0 t3\n")        # the on fired once: its flag is kept


def test_an_instance_keeps_one_memory_list_of_its_own():
    rt, _ = stepped('''
        script w(real k) real x; { x = x + k; }
        script boss() { if (t == 0) { start w(1); start w(10); } }
        play boss();
    ''')
    timeline.cycle(rt.tops, events.activate)
    a, b = rt.roots[0].children
    ma, mb = a.m, b.m
    assert ma is not mb
    for _ in range(4):
        timeline.cycle(rt.tops, events.activate)
    assert a.m is ma and b.m is mb                   # stored in place
    assert dict(a.variables()) == {"k": 1.0, "x": 5.0, "t": 5.0}
    assert dict(b.variables()) == {"k": 10.0, "x": 50.0, "t": 5.0}


def test_a_snapshot_is_not_touched_by_the_cycles_after_it():
    rt, out = stepped('''
        real total;
        script w(real k) real x; { x = x + k; total = total + x; print("%g ", x); }
        script boss() { if (t == 0) { start w(1); start w(3); } if (t == 6) stop; }
        play boss();
    ''')
    for _ in range(3):
        timeline.cycle(rt.tops, events.activate)
    snap = rt.snapshot()
    mark = len(out)
    for _ in range(10):
        timeline.cycle(rt.tops, events.activate)
    first, total = "".join(out[mark:]), rt.globals["total"]
    assert first == "4 12 5 15 6 18 "             # boss stops at its t == 6
    rt.restore(snap)
    mark = len(out)
    for _ in range(10):
        timeline.cycle(rt.tops, events.activate)
    assert "".join(out[mark:]) == first and rt.globals["total"] == total


def test_a_stop_or_an_error_stores_nothing_of_the_cut_activation():
    _, rt = run('''
        event e;
        script w() real x; { x = x + 1; if (t == 2) { x = 100; stop; } }
        script boss() { if (t == 0) e = start w(); if (t == 4) stop; }
        play boss();
    ''')
    assert dict(rt.G["v_e"].variables()) == {"x": 2.0, "t": 2.0}
    rt2 = Runtime(out=lambda s: None, budget=5.0, options={"frames": 5})
    rt2.run_source("real n; event e;\n"
                   "script w() real x; { x = x + 1; n = 5 / (2 - t); }\n"
                   "script boss() { if (t == 0) e = start w(); }\n", "h.s")
    with pytest.raises(ScriptError, match="division by zero"):
        rt2.run_source("play boss();", "p.s")
    assert dict(rt2.G["v_e"].variables()) == {"x": 2.0, "t": 2.0}


def test_a_grandchild_stopping_the_root_ends_the_cycle_at_once():
    out, _ = run('''
        event r;
        script g() { print("g%g ", t); if (t == 1) { stop r; print("never"); } }
        script a() { print("a%g ", t); if (t == 0) start g(); }
        script b() { print("b%g ", t); }
        script root() { print("r%g ", t); if (t == 0) { start a(); start b(); } }
        script top() { if (t == 0) r = start root(); print("top%g\\n", t); if (t == 3) stop; }
        play top();
    ''')
    # b, after a in root's children, does not run once g stopped root
    assert out == "top0\nr0 a0 g0 b0 top1\nr1 a1 g1 top2\ntop3\n"


def test_siblings_stopped_before_and_after_their_turn():
    out, _ = run('''
        event e1, e3;
        script s(real k) { print("s%g.%g ", k, t); }
        script killer() {
            print("k%g ", t);
            if (t == 1) { stop e1; stop e3; }
        }
        script boss() {
            if (t == 0) { e1 = start s(1); start killer(); e3 = start s(3); start s(4); }
            print("|");
            if (t == 3) { print("\\n"); stop; }
        }
        play boss();
    ''')
    # s1 ran before its stop in cycle 1, s3 after it did not
    assert out == ("|s1.0 k0 s3.0 s4.0 |s1.1 k1 s4.1 |k2 s4.2 |\n")


def test_children_started_during_the_loop_run_in_the_same_cycle_in_order():
    out, _ = run('''
        script leaf(real k) { print("l%g.%g ", k, t); if (t == 1) stop; }
        script mid(real k) { print("m%g ", k); if (t == 0) start leaf(k * 10); }
        script boss() real i; {
            if (t == 0) for (i = 1; i <= 3; i++) start mid(i);
            if (t == 1) start mid(4);
            print("|");
            if (t == 3) { print("\\n"); stop; }
        }
        play boss();
    ''')
    assert out == ("|m1 l10.0 m2 l20.0 m3 l30.0 "
                   "|m1 l10.1 m2 l20.1 m3 l30.1 m4 l40.0 "
                   "|m1 m2 m3 m4 l40.1 |\n")


def test_stopped_children_are_pruned_from_the_tree():
    rt, _ = stepped('''
        script w(real k) { if (t == k) stop; }
        script boss() real i; { if (t == 0) for (i = 0; i < 6; i++) start w(i); }
        play boss();
    ''')
    root = rt.roots[0]
    seen = []
    for _ in range(7):
        timeline.cycle(rt.tops, events.activate)
        seen.append(len(root.children))
    assert seen == [5, 4, 3, 2, 1, 0, 0]
    assert all(not c.dead for c in root.children)


def test_stops_free_what_the_instances_held_and_prune_once():
    """A leaf stopping itself, a subtree stopped from outside, an instance
    with messages waiting, and a stop of an already stopped event: the memory
    budget gets back exactly what they held, and each parent prunes its
    stopped children in the cycle they stopped (``stale``), no later."""
    rt, out = stepped('''
        event sub, mail;
        script leaf(real k) { if (t == k) stop; }
        script mid() { if (t == 0) { start leaf(9); start leaf(9); } }
        script box() { }
        script boss() real i; {
            if (t == 0) {
                for (i = 1; i <= 3; i++) start leaf(i);
                sub = start mid();
                mail = start box();
                send(mail, "a", 1, 2, 3); send(mail, "b", 4);
            }
            if (t == 2) { stop sub; stop sub; }
            if (t == 4) stop mail;
        }
        play boss();
    ''')
    memory = rt.memory
    root = rt.roots[0]
    counts, held = [], []
    for _ in range(6):
        timeline.cycle(rt.tops, events.activate)
        counts.append(len(root.children))
        held.append(memory.events)
        assert memory.events == events.held_bytes(root)    # nothing lost, nothing twice
        assert not root.stale and all(not c.dead for c in root.children)
    # cycle 0: 3 leaves + mid + box; leaves stop at t = 1, 2, 3, mid at t = 2, box at 4
    assert counts == [5, 4, 2, 1, 0, 0]
    assert held[0] > held[1] > held[2] > held[3] > held[4] == held[5]
    assert rt.G["v_sub"].dead and all(c.dead for c in rt.G["v_sub"].children)
