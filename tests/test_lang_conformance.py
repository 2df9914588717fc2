"""Conformance of the language core to SPEC §2-§6: one program per rule, exact output.

Every test runs a small Script program in a fresh :class:`Runtime` and compares
what it prints with the output the rule prescribes.
"""

from __future__ import annotations

import textwrap

import pytest

from script_addon.errors import ScriptError, ScriptRuntimeError, ScriptSyntaxError
from script_addon.runtime.interp import Runtime


def session(**kw):
    out = []
    kw.setdefault("budget", 5.0)
    rt = Runtime(out=out.append, **kw)
    return rt, out


def run(src, frames=None, **kw):
    options = {"frames": frames} if frames is not None else None
    rt, out = session(options=options, **kw)
    rt.run_source(textwrap.dedent(src), "t.s")
    return "".join(out)


def lines(text):
    return textwrap.dedent(text).lstrip("\n")


# ---------------------------------------------------------------- §6 events

def test_activation_order_body_then_children_depth_first():
    out = run('''
        script leaf(string n;) { print("    %s t=%g\\n", n, t); }
        script mid(string n;) {
            print("  %s t=%g\\n", n, t);
            if (t == 0) { start leaf("1"); start leaf("2"); }
        }
        script top() {
            print("top t=%g\\n", t);
            if (t == 0) { start mid("a"); start mid("b"); }
            if (t == 2) stop;
        }
        play top();
    ''')
    assert out == lines('''
        top t=0
          a t=0
            1 t=0
            2 t=0
          b t=0
            1 t=0
            2 t=0
        top t=1
          a t=1
            1 t=1
            2 t=1
          b t=1
            1 t=1
            2 t=1
        top t=2
    ''')


def test_child_first_activation_same_cycle_after_parent_body():
    out = run('''
        script child() { print("child t=%g\\n", t); if (t == 1) stop; }
        script parent() {
            print("parent t=%g before\\n", t);
            if (t == 1) start child();
            print("parent t=%g after\\n", t);
            if (t == 3) stop;
        }
        play parent();
    ''')
    assert out == lines('''
        parent t=0 before
        parent t=0 after
        parent t=1 before
        parent t=1 after
        child t=0
        parent t=2 before
        parent t=2 after
        child t=1
        parent t=3 before
        parent t=3 after
    ''')


def test_child_started_by_a_child_runs_in_the_same_cycle():
    out = run('''
        script c3() { print("c3 %g\\n", t); }
        script c2() { print("c2 %g\\n", t); if (t == 0) start c3(); }
        script c1() { print("c1 %g\\n", t); if (t == 0) start c2(); }
        script r() { print("r %g\\n", t); if (t == 0) start c1(); if (t == 2) stop; }
        play r();
    ''')
    assert out == "r 0\nc1 0\nc2 0\nc3 0\nr 1\nc1 1\nc2 1\nc3 1\nr 2\n"


def test_t_increments_by_one_after_every_activation():
    out = run('''
        script s() real n; { n = n + 1; print("%g:%g ", t, n); if (t == 4) stop; }
        play s();
        print("\\n");
    ''')
    assert out == "0:1 1:2 2:3 3:4 4:5 \n"


def test_t_is_assignable_and_continues_from_the_assigned_value():
    out = run('''
        real cp;
        script bounce() {
            print("%g ", t);
            if (t == 3) { cp = 0.25; t = 1 - cp; }
            if (t >= 6) stop;
        }
        play bounce();
        print("\\n");
    ''')
    assert out == "0 1 2 3 1.75 2.75 3.75 4.75 5.75 6.75 \n"


def test_assigning_t_only_affects_that_instance():
    out = run('''
        script s(string n; real jump;) {
            print("%s%g ", n, t);
            if (t == 1) t = jump;
        }
        script r() { if (t == 0) { start s("a", 10); start s("b", 20); } if (t == 4) stop; }
        play r();
        print("\\n");
    ''')
    assert out == "a0 b0 a1 b1 a11 b21 a12 b22 \n"


def test_stop_ends_the_activation_at_once_and_removes_descendants():
    out = run('''
        event c, g;
        script grand() { print("grand %g\\n", t); }
        script child() { if (t == 0) g = start grand(); print("child %g\\n", t); }
        script p() {
            if (t == 0) c = start child();
            print("p %g\\n", t);
            if (t == 1) { stop; print("never\\n"); }
        }
        play p();
        print("%g %g\\n", stopped(c), stopped(g));
    ''')
    assert out == "p 0\nchild 0\ngrand 0\np 1\n1 1\n"


def test_stop_self_inside_a_loop_ends_the_activation():
    out = run('''
        real i;
        script s() {
            for (i = 0; i < 10; i++) { print("%g ", i); if (i == 2) stop; }
            print("never\\n");
        }
        play s();
        print("i=%g\\n", i);
    ''')
    assert out == "0 1 2 i=2\n"


def test_stop_sibling_continues_the_running_activation():
    out = run('''
        event a, b;
        script w(string n;) {
            print("%s%g ", n, t);
            if (n == "a" && t == 1) { stop b; print("(a goes on) "); }
        }
        script p() {
            if (t == 0) { a = start w("a"); b = start w("b"); }
            if (t == 3) { print("\\n%g %g\\n", stopped(a), stopped(b)); stop; }
        }
        play p();
    ''')
    # b is stopped in cycle 1 before its activation: it never runs again
    assert out == "a0 b0 a1 (a goes on) a2 \n0 1\n"


def test_stop_a_child_then_children_are_not_activated():
    out = run('''
        event c;
        script ch() { print("ch%g ", t); }
        script p() {
            if (t == 0) c = start ch();
            print("p%g ", t);
            if (t == 2) { stop c; print("(p goes on %g) ", stopped(c)); }
            if (t == 3) stop;
        }
        play p();
        print("\\n");
    ''')
    assert out == "p0 ch0 p1 ch1 p2 (p goes on 1) p3 \n"


def test_stop_an_ancestor_ends_the_running_activation_right_after_the_statement():
    out = run('''
        event pe;
        script c() {
            print("c%g ", t);
            if (t == 1) { stop pe; print("never "); }
        }
        script c2() { print("c2_%g ", t); }
        script p() { print("p%g ", t); if (t == 0) { start c(); start c2(); } }
        script root() {
            print("root%g ", t);
            if (t == 0) pe = start p();
            if (t == 3) stop;
        }
        play root();
        print("\\n%g\\n", stopped(pe));
    ''')
    # c2, a later sibling of c under the stopped p, does not run in cycle 1
    assert out == "root0 p0 c0 c2_0 root1 p1 c1 root2 root3 \n1\n"


def test_stop_own_event_variable_ends_the_activation():
    out = run('''
        event me;
        script s() { print("s%g ", t); if (t == 1) { stop me; print("never "); } }
        script r() { if (t == 0) me = start s(); print("r%g ", t); if (t == 3) stop; }
        play r();
        print("\\n");
    ''')
    assert out == "r0 s0 r1 s1 r2 r3 \n"


def test_stopping_an_already_stopped_instance_does_nothing():
    out = run('''
        event c, d;
        script ch() { print("ch%g ", t); if (t == 0) stop; }
        script other() { print("o%g ", t); }
        script p() {
            if (t == 0) { c = start ch(); d = start other(); }
            if (t >= 1) { stop c; stop c; print("p%g ", t); }
            if (t == 2) stop;
        }
        play p();
        print("\\n%g %g\\n", stopped(c), stopped(d));
    ''')
    assert out == "ch0 o0 p1 o1 p2 \n1 1\n"


def test_stop_of_an_unset_event_does_nothing():
    out = run('''
        event never;
        script s() { stop never; print("s%g ", t); if (t == 1) stop; }
        play s();
        print("\\n");
    ''')
    assert out == "s0 s1 \n"


def test_stopped_for_unset_running_stopped_and_ancestor_stopped():
    out = run('''
        event unset, c, g;
        script grand() { }
        script child() { if (t == 0) g = start grand(); }
        script p() {
            if (t == 0) c = start child();
            if (t == 1) print("running: %g %g\\n", stopped(c), stopped(g));
            if (t == 2) { stop c; print("stopped: %g %g\\n", stopped(c), stopped(g)); }
            if (t == 3) stop;
        }
        print("unset: %g\\n", stopped(unset));
        play p();
    ''')
    assert out == "unset: 1\nrunning: 0 0\nstopped: 1 1\n"


def test_stopped_is_one_for_a_descendant_when_its_ancestor_stops_itself():
    out = run('''
        event mid, leaf;
        script l() { }
        script m() { if (t == 0) leaf = start l(); if (t == 1) stop; }
        script r() {
            if (t == 0) mid = start m();
            print("%g %g %g\\n", t, stopped(mid), stopped(leaf));
            if (t == 2) stop;
        }
        play r();
    ''')
    # leaf is a child of mid, not started yet when r prints at t=0; mid stops
    # itself in cycle 1, after r's body
    assert out == "0 0 1\n1 0 0\n2 1 1\n"


def test_globals_are_shared_and_the_order_is_deterministic():
    src = '''
        real counter; string trace;
        script w(string n;) { counter = counter + 1; print("%s:%g ", n, counter); }
        script boss() {
            if (t == 0) { start w("x"); start w("y"); start w("z"); }
            counter = counter * 10;
            if (t == 2) stop;
        }
        play boss();
        print("\\n%g\\n", counter);
    '''
    first = run(src)
    assert first == "x:1 y:2 z:3 x:31 y:32 z:33 \n330\n"
    assert all(run(src) == first for _ in range(3))


def test_play_runs_until_the_tree_stops_then_reads_on():
    out = run('''
        script c(real n;) { print("c%g ", t); if (t == n) stop; }
        print("before\\n");
        play c(2);
        print("\\nbetween\\n");
        play c(0);
        print("\\nafter\\n");
    ''')
    assert out == "before\nc0 c1 c2 \nbetween\nc0 \nafter\n"


def test_play_ends_when_root_stops_even_if_children_live():
    out = run('''
        script forever() { print("f%g ", t); }
        script r() { if (t == 0) start forever(); if (t == 2) stop; }
        play r();
        print("done\\n");
    ''')
    assert out == "f0 f1 done\n"


def test_frames_bounds_every_play():
    out = run('''
        script forever(string n;) { print("%s%g ", n, t); }
        play forever("a");
        print("| ");
        play forever("b");
        print("\\n");
    ''', frames=3)
    assert out == "a0 a1 a2 | b0 b1 b2 \n"


def test_frames_does_not_lengthen_a_play_that_stops_earlier():
    out = run('script s() { print("%g ", t); if (t == 1) stop; } play s(); print("\\n");',
              frames=10)
    assert out == "0 1 \n"


def test_frames_zero_runs_no_cycle():
    assert run('script s() { print("x"); } play s(); print("end\\n");', frames=0) == "end\n"


def test_on_is_edge_triggered():
    out = run('''
        real x;
        script p() {
            on (x > 0) print("[on at %g] ", t);
            print("t%g ", t);
            if (t == 1) x = 1;
            if (t == 3) x = 0;
            if (t == 4) x = 1;
            if (t == 6) stop;
        }
        play p();
        print("\\n");
    ''')
    assert out == "t0 t1 [on at 2] t2 t3 t4 [on at 5] t5 t6 \n"


def test_on_t_equals_zero_runs_once():
    out = run('''
        script p() { on (t == 0) print("once "); print("%g ", t); if (t == 3) stop; }
        play p();
        print("\\n");
    ''')
    assert out == "once 0 1 2 3 \n"


def test_on_true_from_the_start_fires_at_the_first_activation():
    out = run('''
        script p() { on (1) print("fire%g ", t); if (t == 2) stop; }
        play p();
        print("\\n");
    ''')
    assert out == "fire0 \n"


def test_on_sites_have_separate_memory():
    out = run('''
        real x;
        script p() {
            on (x > 0) print("A%g ", t);
            on (x > 0) print("B%g ", t);
            on (t >= 1) print("C%g ", t);
            if (t == 1) x = 1;
            if (t == 3) stop;
        }
        play p();
        print("\\n");
    ''')
    assert out == "C1 A2 B2 \n"


def test_on_memory_is_per_instance():
    out = run('''
        real x;
        script p(string n;) { on (x > 0) print("%s@%g ", n, t); if (t == 3) stop; }
        script r() {
            if (t == 0) start p("a");
            if (t == 1) { x = 1; start p("b"); }
            if (t == 4) stop;
        }
        play r();
        print("\\n");
    ''')
    # a saw x false at t=0 and true at t=1; b saw it true at its first activation
    assert out == "a@1 b@0 \n"


def test_on_body_can_start_and_stop():
    out = run('''
        event e;
        script c() { print("c%g ", t); }
        script p() {
            on (t == 1) e = start c();
            on (t == 3) stop e;
            if (t == 4) stop;
        }
        play p();
        print("\\n");
    ''')
    assert out == "c0 c1 \n"


def test_cycle_example_restarts_the_child_in_the_frame_after_it_stops():
    # thesis example 4: a one-line cycle that restarts its script when it stopped
    out = run('''
        event e;
        script hop() { print("  hop t=%g\\n", t); if (t == 1) stop; }
        script cycle() { if (stopped(e)) e = start hop(); }
        script show() {
            on (t == 0) start cycle();
            print("frame %g\\n", t);
            if (t == 4) stop;
        }
        play show();
    ''')
    assert out == lines('''
        frame 0
          hop t=0
        frame 1
          hop t=1
        frame 2
          hop t=0
        frame 3
          hop t=1
        frame 4
    ''')


def test_an_instance_remembers_its_parameters_and_locals():
    out = run('''
        script s(real step;) real acc; { acc = acc + step; print("%g ", acc); if (t == 2) stop; }
        script r() { if (t == 0) { start s(1); start s(10); } if (t == 2) stop; }
        play r();
        print("\\n");
    ''')
    assert out == "1 10 2 20 \n"


def test_same_script_started_twice_gets_separate_memory_and_time():
    out = run('''
        script s(string n;) { print("%s%g ", n, t); if (t == 1) stop; }
        script r() { if (t == 0) start s("a"); if (t == 1) start s("b"); if (t == 3) stop; }
        play r();
        print("\\n");
    ''')
    assert out == "a0 a1 b0 b1 \n"


def test_event_values_compare_by_identity():
    out = run('''
        event a, b, c;
        script s() { }
        script r() {
            if (t == 0) { a = start s(); b = start s(); c = a; }
            print("%g %g %g\\n", a == b, a == c, b != c);
            stop;
        }
        play r();
    ''')
    assert out == "0 1 1\n"


def test_event_passed_to_a_script_can_be_stopped_there():
    out = run('''
        event victim;
        script v() { print("v%g ", t); }
        script killer(event e;) { if (t == 1) stop e; }
        script r() {
            if (t == 0) { victim = start v(); start killer(victim); }
            if (t == 3) stop;
        }
        play r();
        print("\\n%g\\n", stopped(victim));
    ''')
    # in cycle 1 victim runs before killer (start order), then is stopped
    assert out == "v0 v1 \n1\n"


def test_interrupt_is_zero_without_a_signal():
    assert run('script s() { print("%g %g", interrupt(), intr()); stop; } play s();') == "0 0"


# ---------------------------------------------------------- §4 expressions

def test_power_is_right_associative_and_binds_tighter_than_sign():
    out = run('print("%g %g %g %g %g\\n", -2^2, 2^-1, 2^3^2, (-2)^2, 2^-2^2);')
    assert out == "-4 0.5 512 4 0.0625\n"


def test_logical_operators_do_not_short_circuit():
    out = run('''
        real calls;
        function f(real v) { calls = calls + 1; print("f(%g) ", v); return v; }
        x = f(0) && f(1);
        y = f(1) || f(0);
        if (f(0) && f(2)) print("no");
        print("\\n%g %g %g\\n", x, y, calls);
    ''')
    assert out == "f(0) f(1) f(1) f(0) f(0) f(2) \n0 1 6\n"


def test_truth_values_are_one_and_zero():
    out = run('print("%g %g %g %g %g %g\\n", 3 > 2, 2 > 3, !5, !0, -0.5 && 2, 0 || 0);')
    assert out == "1 0 0 1 1 0\n"


def test_percent_is_c_fmod():
    out = run('print("%g %g %g %g %g\\n", 7 % 3, -7 % 3, 7 % -3, -7 % -3, 5.5 % 2);')
    assert out == "1 -1 1 -1 1.5\n"


def test_compound_assignments():
    out = run('''
        real a;
        a = 10; a += 2; print("%g ", a);
        a -= 3; print("%g ", a);
        a *= 2; print("%g ", a);
        a /= 4; print("%g ", a);
        a %= 3; print("%g ", a);
        a ^= 3; print("%g ", a);
        print("%g\\n", (a += 1) * 2);
    ''')
    assert out == "12 9 18 4.5 1.5 3.375 8.75\n"


def test_increment_and_decrement_values():
    out = run('''
        real i;
        i = 5;
        print("%g ", i++); print("%g ", i);
        print("%g ", ++i); print("%g ", i--);
        print("%g ", --i); print("%g\\n", i);
        i++; ++i; i--; print("%g\\n", i);
    ''')
    assert out == "5 6 7 7 5 5\n6\n"


def test_assignment_is_right_associative_and_has_a_value():
    out = run('real a, b, c; a = b = c = 4; print("%g %g %g %g\\n", a, b, c, (a = 2) + 1);')
    assert out == "4 4 4 3\n"


def test_string_assignment_and_comparison():
    out = run('''
        string s, u;
        s = "abc"; u = s;
        print("%s %g %g %g\\n", u, s == "abc", s != u, "x" == "y");
    ''')
    assert out == "abc 1 0 0\n"


# ------------------------------------------------------------ §5 statements

def test_continue_in_for_runs_the_step():
    out = run('''
        real i, s;
        for (i = 0; i < 6; i++) { if (i % 2) continue; s = s + i; print("%g ", i); }
        print("| %g %g\\n", i, s);
    ''')
    assert out == "0 2 4 | 6 6\n"


def test_break_leaves_the_innermost_loop():
    out = run('''
        real i, j;
        for (i = 0; i < 3; i++)
            for (j = 0; ; j++) { if (j == i) break; print("%g%g ", i, j); }
        print("\\n");
    ''')
    assert out == "10 20 21 \n"


def test_while_with_break_and_continue():
    out = run('''
        real n;
        while (1) {
            n++;
            if (n == 2) continue;
            if (n > 4) break;
            print("%g ", n);
        }
        print("| %g\\n", n);
    ''')
    assert out == "1 3 4 | 5\n"


def test_for_with_empty_parts():
    out = run('real i; for (;;) { if (++i >= 3) break; } for (; i < 5;) i++; print("%g\\n", i);')
    assert out == "5\n"


def test_if_else_and_dangling_else():
    out = run('''
        x = 1;
        if (x) if (0) print("a"); else print("b");
        if (0) print("c"); else if (x) print("d"); else print("e");
        print("\\n");
    ''')
    assert out == "bd\n"


def test_blocks_and_empty_statements():
    assert run('{ ; { print("in "); } ; } ;; print("out\\n");') == "in out\n"


def test_statements_run_in_the_order_they_are_read():
    out = run('''
        print("1 ");
        function f() { return 2; }
        print("%g ", f());
        real x = 3;
        print("%g\\n", x);
    ''')
    assert out == "1 2 3\n"


# ------------------------------------------------------------- §2 data

def test_variables_start_as_zero_empty_string_and_unset_event():
    out = run('''
        real r; string s; event e;
        function f() real lr; string ls; { print("[%g|%s] ", lr, ls); return 0; }
        script sc() real pr; string ps; event pe; {
            print("[%g|%s|%g] ", pr, ps, stopped(pe)); stop;
        }
        print("[%g|%s|%g] ", r, s, stopped(e));
        f();
        play sc();
        print("\\n");
    ''')
    assert out == "[0||1] [0|] [0||1] \n"


def test_initialisers_global_local_and_script():
    out = run('''
        real g = -0.98, h = g * 2;
        string name = "ball";
        function f(real k;) real a = k + 1; { a = a * 2; return a; }
        script s(real k;) real acc = k * 10; { acc = acc + 1; print("%g ", acc); if (t == 1) stop; }
        print("%g %g %s %g %g ", g, h, name, f(1), f(1));
        play s(2);
        print("\\n");
    ''')
    assert out == "-0.98 -1.96 ball 4 4 21 22 \n"


def test_function_locals_are_fresh_at_every_call():
    out = run('''
        function f() real a; string s; { a = a + 1; s = "set"; return a; }
        print("%g %g %g\\n", f(), f(), f());
    ''')
    assert out == "1 1 1\n"


def test_script_private_memory_persists_between_activations():
    out = run('''
        script s() real a; string trail; {
            a = a + 1;
            if (t == 0) trail = "x";
            print("%g%s ", a, trail);
            if (t == 2) stop;
        }
        play s();
        print("\\n");
    ''')
    assert out == "1x 2x 3x \n"


def test_top_level_undeclared_assignment_creates_a_global_real():
    rt, out = session()
    rt.run_source('speed = 2.5; function double() { return speed * 2; } '
                  'print("%g\\n", double());', "t.s")
    assert "".join(out) == "5\n"
    assert rt.globals["speed"] == 2.5
    assert rt.symbols.globals["speed"] == "real"


def test_undeclared_name_inside_a_procedure_is_an_error():
    rt, _ = session()
    with pytest.raises(ScriptSyntaxError) as exc:
        rt.run_source("function f() { zz = 1; return 0; }", "t.s")
    assert "undeclared identifier 'zz'" in str(exc.value)


def test_parameters_pass_by_value():
    out = run('''
        real g = 1;
        function f(real x) { x = x + 100; return x; }
        script s(real x;) { x = 5; stop; }
        print("%g ", f(g));
        play s(g);
        print("%g\\n", g);
    ''')
    assert out == "101 1\n"


def test_pascal_parameter_groups_and_optional_trailing_semicolon():
    out = run('''
        function f(real x, y; string s; real z) { print("%s ", s); return x + y + z; }
        function g(real a;) { return a; }
        function h() { return 7; }
        print("%g %g %g\\n", f(1, 2, "ok", 3), g(4), h());
    ''')
    assert out == "ok 6 4 7\n"


def test_recursion():
    out = run('''
        function fact(real n) { if (n <= 1) return 1; return n * fact(n - 1); }
        function fib(real n) { if (n < 2) return n; return fib(n - 1) + fib(n - 2); }
        print("%g %g\\n", fact(10), fib(20));
    ''')
    assert out == "3.6288e+06 6765\n"


def test_falling_off_a_function_returns_zero():
    out = run('''
        function nothing() { }
        function early(real x) { if (x) return 5; }
        function bare() { return; }
        print("%g %g %g %g\\n", nothing(), early(1), early(0), bare());
    ''')
    assert out == "0 5 0 0\n"


def test_functions_can_return_strings_and_events():
    out = run('''
        function name(real i) { if (i) return "one"; return "zero"; }
        event last;
        script s() { }
        function ev() { return last; }
        script r() { last = start s(); print("%g ", ev() == last); stop; }
        play r();
        print("%s %s\\n", name(1), name(0));
    ''')
    assert out == "1 one zero\n"


def test_functions_are_hoisted_within_a_unit():
    assert run('print("%g\\n", a()); function a() { return b() + 1; } '
               'function b() { return 41; }') == "42\n"


def test_mutual_recursion():
    out = run('''
        function even(real n) { if (n == 0) return 1; return odd(n - 1); }
        function odd(real n) { if (n == 0) return 0; return even(n - 1); }
        print("%g %g\\n", even(10), odd(7));
    ''')
    assert out == "1 1\n"


def test_tkptr_parameter_passes_a_track():
    out = run('''
        track px;
        function first(tkptr k;) { return tkkey(k); }
        tkinsert(px, 3, 1);
        tkinsert(px, 7, 2);
        print("%g\\n", first(px));
    ''')
    assert out == "3\n"


def test_constants():
    out = run('print("%.5f %.5f %g %g\\n", PI, E, HUGE, HUGE > 1e308);')
    assert out == "3.14159 2.71828 1.79769e+308 1\n"


# ------------------------------------------------------------- §1 lexical

def test_comments_and_numbers():
    out = run('''
        /* a block comment
           over two lines */ x = 1; // a line comment
        print("%g %g %g %g %g %g\\n", 1, 1.5, .5, 1e5, 2.5E-3, 7.); /* end */
    ''')
    assert out == "1 1.5 0.5 100000 0.0025 7\n"


def test_string_escapes():
    assert run(r'print("a\tb\\c\"d\n");') == 'a\tb\\c"d\n'


def test_reserved_words_are_not_identifiers():
    rt, _ = session()
    for word in ("real", "string", "track", "tkptr", "event", "function", "script", "if",
                 "else", "for", "while", "break", "continue", "return", "play", "start",
                 "stop", "on"):
        with pytest.raises(ScriptSyntaxError):
            rt.run_source(f"{word} = 1;", "t.s")


# ------------------------------------------------------------- sessions

def test_units_share_one_session():
    rt, out = session()
    rt.run_source("real total; function add(real x) { total = total + x; return total; }",
                  "a.s")
    rt.run_source("add(2); add(3);", "b.s")
    rt.run_source('print("%g\\n", add(0));', "c.s")
    assert "".join(out) == "5\n"


def test_a_unit_with_a_compile_error_declares_nothing():
    rt, _ = session()
    with pytest.raises(ScriptError):
        rt.run_source("real a; function f() { return 1; } x = undefined_thing;", "a.s")
    assert "a" not in rt.symbols.globals and "f" not in rt.symbols.procs
    rt.run_source("real a; a = 3;", "b.s")
    assert rt.globals["a"] == 3.0


def test_redeclaring_a_global_with_the_same_type_keeps_its_value():
    rt, out = session()
    rt.run_source("real a; a = 5;", "a.s")
    rt.run_source('real a; print("%g\\n", a);', "b.s")
    assert "".join(out) == "5\n"


def test_redefining_a_function_replaces_it_for_earlier_callers():
    rt, out = session()
    rt.run_source("function f() { return 1; } function g() { return f() * 10; }", "a.s")
    rt.run_source('function f() { return 2; } print("%g\\n", g());', "b.s")
    assert "".join(out) == "20\n"


def test_runtime_error_keeps_earlier_effects():
    rt, out = session()
    with pytest.raises(ScriptRuntimeError):
        rt.run_source('real a; a = 1; print("x"); a = 1 / 0; a = 3;', "a.s")
    assert rt.globals["a"] == 1.0 and "".join(out) == "x"


def test_globals_mapping_gives_script_values():
    rt, _ = session()
    rt.run_source('real r = 2; string s = "txt"; event e;', "a.s")
    g = rt.globals
    assert g["r"] == 2.0 and g["s"] == "txt" and g["e"] is None
