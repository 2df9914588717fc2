"""Top-level loops on Python locals (lang/promote.py; issue 19, point 4), pure:
no bpy. A loop that can run no other code holds the globals it uses in
locals and stores them back however it ends; every other loop runs on the
globals. Either way a program gives what it gives with no promotion at all.
"""

from __future__ import annotations

import types

import pytest

from script_addon.errors import ScriptError
from script_addon.lang import promote
from script_addon.runtime.interp import Runtime


def run(src, **kw):
    out = []
    rt = Runtime(out=out.append, options={"no_signals": True}, **kw)
    rt.run_source(src, "p.s")
    return rt, "".join(out)


def unit_code(src):
    """The code object of the unit's ``_S_unit`` (the top level)."""
    rt = Runtime(out=lambda s: None, options={"no_signals": True})
    unit = rt.compile(src, "p.s")
    (code,) = [c for c in unit.code.co_consts
               if isinstance(c, types.CodeType) and c.co_name == "_S_unit"]
    return code


def without_promotion(monkeypatch, src):
    with monkeypatch.context() as m:
        m.setattr(promote, "loops", lambda stmts, pure: stmts)
        return run(src)


LOOP = "real i, s;\ns = 0;\nfor (i = 0; i < 3e4; i++) s = s + i*0.5 - s/3;\n"


def test_the_issues_loop_runs_on_locals_and_leaves_the_globals_set():
    code = unit_code(LOOP)
    assert {"_S_r_i", "_S_r_s"} <= set(code.co_varnames)
    rt, _ = run(LOOP)
    s = 0.0
    i = 0.0
    while i < 3e4:
        s = s + i * 0.5 - s / 3
        i += 1.0
    assert rt.globals["i"] == 3e4 and rt.globals["s"] == s


PROGRAMS = {
    "break and continue": """
real i, j, s, n;
for (i = 0; i < 50; i++) {
    if (i % 3 == 0) continue;
    for (j = 0; j < i; j++) { n++; if (j > 4) break; }
    s = s + i ^ 2 - n;
    if (s > 900) break;
}
print("%g %g %g %g\\n", i, j, s, n);
""",
    "vectors strings arrays": """
real i, a[8]; vector v; string str;
for (i = 0; i < 8; i++) {
    a[i] = i * 2 + sin(i);
    v = v + vec(i, 1, a[i]);
    v.z = v.z / 2;
    str = strcat(str, "ab");
}
print("%g %g %g %g %g\\n", v.x, v.y, v.z, strlen(str), a[7]);
""",
    "a loop that calls a function": """
real i, s, seen;
function peek() { seen = seen + s; return s; }
for (i = 0; i < 10; i++) { s = s + i; s = s + peek() * 0.01; }
print("%g %g\\n", s, seen);
""",
    "a loop that prints": """
real i, s;
while (i < 5) { s = s + i; print("%g ", s); i = i + 1; }
""",
    "loops around plays": """
real i, j, s, n;
script tick() { n = n + s; if (t >= 1) stop; }
for (i = 0; i < 3; i++) {
    for (j = 0; j < 100; j++) s = s + j * i;
    play tick();
    while (s > 50) s = s / 3;
}
print("%g %g %g\\n", s, n, j);
""",
}


@pytest.mark.parametrize("name", sorted(PROGRAMS))
def test_every_program_gives_what_it_gives_without_promotion(monkeypatch, name):
    src = PROGRAMS[name]
    want_rt, want = without_promotion(monkeypatch, src)
    rt, got = run(src)
    assert got == want
    assert rt.globals.keys() == want_rt.globals.keys()
    for k, v in want_rt.globals.items():
        w = rt.globals[k]
        assert (w == v) if not isinstance(v, dict) else (dict(w) == dict(v)), k


def test_only_loops_that_run_no_other_code_are_promoted():
    promoted = unit_code(PROGRAMS["vectors strings arrays"])
    assert {"_S_r_a", "_S_r_v", "_S_r_str", "_S_r_i"} <= set(promoted.co_varnames)
    for name in ("a loop that calls a function", "a loop that prints"):
        code = unit_code(PROGRAMS[name])
        assert not [n for n in code.co_varnames if n.startswith("_S_r_")], name


def test_a_function_called_after_the_loop_sees_the_values():
    rt, out = run("""
real i, s;
function get() { return s + i; }
for (i = 0; i < 100; i++) s = s + 1;
print("%g\\n", get());
""")
    assert out == "200\n"


def test_an_error_in_the_loop_leaves_the_globals_where_it_stopped():
    src = """
real i, s, a[5];
for (i = 0; i < 10; i++) { s = s + i; a[i] = s; }
"""
    rt = Runtime(out=lambda s: None, options={"no_signals": True})
    with pytest.raises(ScriptError) as info:
        rt.run_source(src, "p.s")
    assert "index 5 is outside array 'a'" in info.value.message
    assert info.value.line == 3
    assert rt.globals["i"] == 5.0 and rt.globals["s"] == 15.0
    assert dict(rt.globals["a"])[4.0] == 10.0


def test_reading_past_an_array_in_the_loop_names_the_array_and_its_size():
    src = "real i, s, a[5];\nfor (i = 0; i < 10; i++) s = s + a[i] + 1;\n"
    assert "_S_r_a" in unit_code(src).co_varnames
    rt = Runtime(out=lambda s: None, options={"no_signals": True})
    with pytest.raises(ScriptError) as info:
        rt.run_source(src, "p.s")
    assert info.value.message == "index 5 is outside array 'a' (indices 0..4)"
    assert (info.value.line, rt.globals["i"], rt.globals["s"]) == (2, 5.0, 5.0)


def test_the_runaway_guard_stops_a_promoted_loop_and_the_values_are_kept():
    src = "real i, s;\nfor (;;) { s = s + 1; i = s * 2; }\n"
    assert "_S_r_s" in unit_code(src).co_varnames
    rt = Runtime(out=lambda s: None, budget=0.2)
    with pytest.raises(ScriptError) as info:
        rt.run_source(src, "p.s")
    assert "time budget" in info.value.message and info.value.line == 2
    assert rt.globals["s"] > 1000 and rt.globals["i"] in (2 * rt.globals["s"],
                                                         2 * rt.globals["s"] - 2)
