"""Arrays (SPEC §14, issue 12 point 2): every type, any dimensions, constant sizes,
index checks, by-reference parameters, len, script memory and snapshots."""

from __future__ import annotations

import pytest

from script_addon.errors import ScriptRuntimeError, ScriptSyntaxError
from script_addon.runtime.interp import Runtime


def run(src, rt=None, **kw):
    out = []
    rt = rt or Runtime(out=out.append, **kw)
    rt._out = out.append
    rt.run_source(src, "a.s")
    return "".join(out), rt


def printed(src):
    return run(src)[0]


def error(src, cls=ScriptSyntaxError):
    with pytest.raises(cls) as exc:
        run(src)
    return exc.value


def test_every_type_starts_like_its_variables():
    out, rt = run('''
real a[3]; string s[2]; vector p[2]; event e[2]; track tr[2]; real m[2][3];
print("%g %g [%s] %v %g %g %g\\n", a[2], m[1][2], s[1], p[1], stopped(e[0]), len(tr), len(m[1]));
tkinsert(tr[1], 0, 5);
print("%g %g\\n", tkkey(tr[1]), spline(tr[1], 3));
''')
    assert out == "0 0 [] (0, 0, 0) 1 2 3\n0 5\n"
    tr = rt.globals["tr"]
    assert tr[0.0] is not tr[1.0] and tr[1.0].name == "tr[1]"


def test_elements_assign_compound_and_increment():
    out = printed('''
real a[4], m[3][3];
string names[2];
for (i = 0; i < 4; i++) a[i] = i * 10;
a[1] += 5; a[2] *= 2; a[3]++; --a[0];
m[2][1] = 7; m[2][1] ^= 2;
names[1] = "b";
x = a[1]++ + (a[2] = 1);
print("%g %g %g %g %g %g %s %g\\n", a[0], a[1], a[2], a[3], m[2][1], m[0][0], names[1], x);
''')
    assert out == "-1 16 1 31 49 0 b 16\n"


def test_an_index_expression_is_evaluated_once():
    out = printed('''
real a[5], i;
a[i++] = 5; a[i++] += 2; a[i++]++;
print("%g %g %g %g\\n", a[0], a[1], a[2], i);
''')
    assert out == "5 2 1 3\n"


def test_sizes_are_constant_expressions():
    _, rt = run("real a[2 * 4 + 2], b[(-3) ^ 2 % 5];\nreal c[1000000];\n"
                "real d[10][100000];")
    assert len(rt.globals["b"]) == 4
    assert len(rt.globals["a"]) == 10 and len(rt.globals["c"]) == 1000000
    assert len(rt.globals["d"]) == 10 and len(rt.globals["d"][9.0]) == 100000


@pytest.mark.parametrize("src, message", [
    ("real a[0];", "an array size must be a whole number of at least 1, not 0"),
    ("real a[2.5];", "an array size must be a whole number of at least 1, not 2.5"),
    ("real a[-1];", "at least 1, not -1"),
    ("real n; real a[n];", "an array size must be a constant expression"),
    ("real a[1000001];", "array of 1000001 elements is too large (at most 1000000"),
    ("real a[1000][1001];", "array of 1001000 elements is too large"),
    ("real a[3] = 1;", "an array cannot have an initial value"),
    ("real a[3], b[3]; a = b;", "'a' is an array: whole arrays cannot be assigned"),
    ("real a[3]; if (a == a) x = 1;", "whole arrays cannot be compared"),
    ("real a[3]; x = a + 1;", "'+' needs numbers, not an array real[3]"),
    ("real a[3]; print(\"%g\", a);", "argument 2 of 'print' cannot be an array"),
    ("real a[3]; function f() { return a; }", "a function cannot return an array"),
    ("real m[2][2]; m[1] = 3;", "whole arrays cannot be assigned (give every index)"),
    ("track tr[2]; tr[0] = tr[1];", "a track cannot be assigned"),
    ("real a[3]; string s; x = a[s];", "an array index needs a number, not a string"),
    ("real r; x = r[0];", "'[]' needs an array, not a number"),
    ("real a[3]; x = len(a[0]);", "argument 1 of 'len' needs an array, not a number"),
    ("function f() track t[2]; { }", "must be declared at top level"),
    ("real a[3]; function f(string s[]) { } f(a);",
     "argument 1 of 'f' needs an array string[] (1-dimensional, of strings), not an array "
     "real[3]"),
    ("real m[3][5]; function f(real q[][4]) { } f(m);", "needs an array real[][4]"),
    ("real a[3]; function f(real q[][4]) { } f(a);", "needs an array real[][4]"),
    ("function f(real q[4][]) { }", "only the first dimension of an array parameter"),
    ("real a[];", "syntax error: unexpected ']'"),
])
def test_compile_errors(src, message):
    err = error(src)
    assert message in err.message, err.message


@pytest.mark.parametrize("src, message, col", [
    ("real a[5];\nx = a[5];", "index 5 is outside array 'a' (indices 0..4)", 6),
    ("real a[5];\nx = a[-1];", "index -1 is outside array 'a' (indices 0..4)", 6),
    ("real a[5];\nx = a[1.5];", "index 1.5 of array 'a' is not a whole number (indices 0..4)", 6),
    ("real a[5];\nx = a[sqrt(2)];",
     "index 1.4142135623730951 of array 'a' is not a whole number", 6),
    ("real a[5];\na[5] = 1;", "index 5 is outside array 'a' (indices 0..4)", 2),
    ("real a[5];\na[7] += 1;", "index 7 is outside array 'a' (indices 0..4)", 2),
    ("real a[5];\nx = (a[9] = 1);", "index 9 is outside array 'a'", 7),
    ("real m[2][3];\nm[1][3] = 1;", "index 3 is outside dimension 2 of array 'm' (indices 0..2)", 5),
    ("real m[2][3];\nx = m[2][0];", "index 2 is outside array 'm' (indices 0..1)", 6),
    ("vector p[2];\np[2].x = 1;", "index 2 is outside array 'p' (indices 0..1)", 2),
    ("real a[3];\nfunction f(real b[]) { return b[3]; }\nx = f(a);",
     "index 3 is outside array 'b' (indices 0..2)", 1),
])
def test_index_errors_name_the_array_the_index_and_the_range(src, message, col):
    err = error(src, ScriptRuntimeError)
    assert err.message == message or err.message.startswith(message), err.message
    assert err.line == src.count("\n") + 1 - (1 if "function f" in src else 0)
    if "function f" not in src:
        assert err.col == col


def test_array_parameters_pass_by_reference():
    out = printed('''
real a[4], m[3][4];
vector p[2];
function fill(real x[]; real v) real i; { for (i = 0; i < len(x); i++) x[i] = v + i; }
function trace(real q[][4]) { return q[0][0] + q[1][1] + q[2][2]; }
function diag(real q[][4]) real i; { for (i = 0; i < len(q); i++) q[i][i] = 1; }
function push(vector ps[]) { ps[1] += vec(1, 2, 3); }
function rows(real q[3][4]) { return len(q) * 10 + len(q[0]); }
fill(a, 10);
diag(m);
push(p); push(p);
print("%g %g %g %v %g\\n", a[0], a[3], trace(m), p[1], rows(m));
''')
    assert out == "10 13 3 (2, 4, 6) 34\n"


def test_script_array_parameters_refer_to_the_callers_array_for_the_instance_life():
    out = printed('''
real hist[4];
script rec(real h[];)
    real mine[2];
{
    h[t % 4] = t;
    mine[t % 2] += 1;
    if (t == 5) { print("%g %g %g %g | %g %g\\n", hist[0], hist[1], hist[2], hist[3],
                        mine[0], mine[1]); stop; }
}
play rec(hist);
''')
    assert out == "4 5 2 3 | 3 3\n"


def test_event_arrays_hold_started_instances():
    out = printed('''
event e[3];
real n;
script kid(real k;) { n += k; if (t == 1) stop; }
script main() real i; {
    on (t == 0) for (i = 0; i < 3; i++) e[i] = start kid(i + 1);
    if (t == 3) { print("%g %g %g\\n", n, stopped(e[0]), stopped(e[2])); stop; }
}
play main();
''')
    assert out == "12 1 1\n"


def bound(*roots):
    """Top levels bound to the timeline, each waiting for one of ``roots``
    (as Blender keeps them, runtime/timeline.py)."""
    from script_addon.runtime.timeline import TopLevel
    tops = []
    for root in roots:
        top = TopLevel(None)
        top.root = root
        tops.append(top)
    return tops


def test_snapshots_copy_arrays_and_restore_them_exactly():
    _, rt = run('''
real a[3];
vector p[2];
track tr[2];
script s(real b[];) { b[t % 3] = t; p[0].x = t; tkinsert(tr[1], t, t * 2); }
''')
    from script_addon.runtime import events
    root = events.start(None, rt.G["s_s"], rt.G["v_a"])
    rt.tops = bound(root)
    for _ in range(4):
        events.activate(root)
    snap = rt.snapshot()
    want = (dict(rt.G["v_a"]), dict(rt.G["v_p"]), rt.G["v_tr"][1.0].marks())
    live_track = rt.G["v_tr"][1.0]
    for _ in range(5):
        events.activate(rt.roots[0])
    assert dict(rt.G["v_a"]) != want[0]
    rt.restore(snap)
    assert (dict(rt.G["v_a"]), dict(rt.G["v_p"]), rt.G["v_tr"][1.0].marks()) == want
    assert rt.G["v_tr"][1.0] is live_track          # tracks keep their identity
    # the restored instance still refers to the restored global array
    events.activate(rt.roots[0])
    assert rt.G["v_a"][1.0] == 4.0


def test_a_local_hides_a_builtin_only_in_its_procedure():
    out = printed('''
real a[4];
function f() real len; { len = 2; return len * 10; }
function g(real dist) { return dist + len(a); }
print("%g %g %g\\n", f(), g(1), len(a));
''')
    assert out == "20 5 4\n"


def test_snapshots_keep_references_to_rows_and_copy_every_element_type():
    _, rt = run('''
real m[3][4];
vector p[2];
string s[2];
event e[2];
script row(real r[];) { r[t % 4] = t; }
script kid() { }
script boss() { on (t == 0) e[1] = start kid(); p[1].y = t; s[0] = sprintf("%g", t); }
''')
    from script_addon.runtime import events
    G = rt.G
    roots = [events.start(None, G["s_row"], G["v_m"][1.0]), events.start(None, G["s_boss"])]
    rt.tops = bound(*roots)
    for _ in range(3):
        for r in rt.roots:
            events.activate(r)
    snap = rt.snapshot()
    want = repr((G["v_m"], G["v_p"], G["v_s"]))
    for _ in range(3):
        for r in rt.roots:
            events.activate(r)
    assert repr((G["v_m"], G["v_p"], G["v_s"])) != want       # the snapshot is a copy
    rt.restore(snap)
    assert repr((G["v_m"], G["v_p"], G["v_s"])) == want
    # the restored instance writes into the restored global's row, not a copy
    assert rt.roots[0].m[0] is G["v_m"][1.0]
    events.activate(rt.roots[0])
    assert G["v_m"][1.0][3.0] == 3.0
    # the event array refers to the restored child instance
    child = rt.roots[1].children[0]
    assert G["v_e"][1.0] is child
