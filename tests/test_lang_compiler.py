"""The compiler's stages (issue 17, point 4; issue 19, point 3), pure: no bpy.

The checking pass gives every expression's type and a function's return
type without compiling anything; the code generator is dispatched by node
type; a unit bigger than one batch is still one code object that defines
every function; a top level without play runs in parts; compiling costs at
most 1 KB per statement besides the syntax tree; a unit may hold 8 MiB.
"""

from __future__ import annotations

import ast
import tracemalloc
import types

import pytest

from script_addon.errors import ScriptError, ScriptSyntaxError
from script_addon.lang import checker, codegen, compiler, exprgen, nodes as N, parser
from script_addon.lang.symbols import Symbols
from script_addon.lang.toplevel import TOP_CHUNK
from script_addon.runtime.interp import Runtime


def runtime():
    out = []
    rt = Runtime(out=out.append, options={"no_signals": True})
    return rt, out


# ---------------------------------------------------------------- the checking pass
RETURNS = """
function num() { return 1 + 2; }
function str() { return "a"; }
function vecf() vector v; { v = vec(1, 2, 3); return v * 2; }
function none() { }
function mixed(real x) { if (x) return 1; return "s"; }
function rec(real n) { if (n < 1) return 1; return rec(n - 1); }
function later() { return after(); }
function after() { return "z"; }
function uses() { return num() + 1; }
function nested(real x) real i; { for (i = 0; i < 3; i++) { if (i == x) return "found"; } return "no"; }
"""


def test_the_checker_infers_return_types_without_compiling():
    items = parser.parse(RETURNS, "r.s")
    unit = compiler.Unit(None, "r.s")
    check = checker.Checker(Symbols(), Runtime(out=lambda s: None).builtins, unit, "r.s",
                            RETURNS.split("\n"))
    check.declare_procs(items)
    got = {}
    for p in items:
        scope = check.proc_scope(p)
        got[p.name] = check.symbols.procs[p.name].ret = check.infer_return(p, scope)
    assert got == {"num": "real", "str": "string", "vecf": "vector", "none": "real",
                   "mixed": "any", "rec": "any", "later": "any", "after": "string",
                   "uses": "real", "nested": "string"}
    assert unit.code is None and not unit.functions      # nothing was generated


def test_the_compiled_unit_records_the_inferred_return_types():
    rt, out = runtime()
    rt.run_source(RETURNS + 'print("%g %s %g\\n", num(), str(), rec(3));', "r.s")
    assert out == ["3 a 1\n"]
    procs = rt.symbols.procs
    assert (procs["str"].ret, procs["rec"].ret, procs["vecf"].ret) == ("string", "any", "vector")


def test_errors_of_a_function_body_come_in_text_order():
    rt, _ = runtime()
    # the first error of the body is reported, though the inferred return type
    # (a number) is only known once the whole body has been read
    src = 'function f() string s; {\n  s = f();\n  s = 1;\n  return 2;\n}\n'
    with pytest.raises(ScriptSyntaxError) as e:
        rt.run_source(src, "o.s")
    assert str(e.value).startswith("o.s:2:7: error: 's' needs a string, not a number")
    assert "f" not in rt.symbols.procs                  # the unit declared nothing


def test_the_generator_has_a_method_for_every_node_type():
    statements = {N.ExprStmt, N.Empty, N.Block, N.If, N.For, N.While, N.Break, N.Continue,
                  N.Return, N.Play, N.Start, N.Stop, N.On, N.Decl, N.ProcDef}
    assert set(codegen.STATEMENTS) == statements
    assert set(exprgen.EXPRESSIONS) == set(N.EXPRESSIONS)


def test_one_depth_guard_for_statements_and_expressions():
    rt, _ = runtime()
    deep = "real x; x = " + "-(" * 400 + "1" + ")" * 400 + ";"
    with pytest.raises(ScriptSyntaxError, match="expression nested too deeply"):
        rt.run_source(deep, "d.s")
    blocks = "real x; " + "{" * 400 + "x = 1;" + "}" * 400
    with pytest.raises(ScriptSyntaxError, match="statements nested too deeply"):
        rt.run_source(blocks, "b.s")
    # the guard resets: the next unit compiles
    rt.run_source("x = 2;", "ok.s")
    assert rt.globals["x"] == 2.0


# ---------------------------------------------------------------- batches and parts
def big_program(functions, top):
    out = ["real a, s;"]
    for k in range(functions):
        out.append(f"function f{k}(real x) real u; {{ u = x * 2 + {k}; return u; }}")
    for k in range(top):
        out.append(f"s = s * 0.5 + f{k % functions}({k});")
    out.append("a = 1;")
    return "\n".join(out) + "\n"


def reference(functions, top):
    s = 0.0
    for k in range(top):
        s = s * 0.5 + (k * 2 + k % functions)
    return s


def _codes(code):
    yield code
    for c in code.co_consts:
        if isinstance(c, types.CodeType):
            yield from _codes(c)


def test_a_unit_of_many_batches_is_one_code_object_defining_everything():
    n = compiler.BATCH_STATEMENTS          # well over one batch of function bodies
    rt, _ = runtime()
    src = big_program(n, 3 * TOP_CHUNK + 5)
    unit = rt.compile(src, "big.s")
    assert isinstance(unit.code, types.CodeType)
    names = [c.co_name for c in _codes(unit.code)]
    assert all(f"f_f{k}" in names for k in range(n))
    # no stub is left: every function is the real one
    g = {"__builtins__": {}}
    exec(unit.code, g)
    assert sorted(k for k in g if k.startswith("f_")) == sorted(f"f_f{k}" for k in range(n))
    assert all(len(g[f"f_f{k}"].__code__.co_code) > 4 for k in range(n))
    rt._install(unit)
    rt._exec_unit()
    assert rt.globals["s"] == reference(n, 3 * TOP_CHUNK + 5)
    assert rt.globals["a"] == 1.0
    assert rt.G["f_f7"](1.0) == 9.0
    # the parts live inside _S_unit, not in the program's namespace
    assert not [k for k in rt.G if k.startswith("_S_top")]


def test_a_straight_top_level_runs_in_parts_in_order():
    rt, _ = runtime()
    src = big_program(3, 2 * TOP_CHUNK + 1)
    unit = rt.compile(src, "p.s")
    g = {"__builtins__": {}}
    exec(unit.code, g)
    parts = [c.co_name for c in g["_S_unit"].__code__.co_consts
             if isinstance(c, types.CodeType)]
    assert parts == ["_S_top0", "_S_top1"]
    rt._install(unit)
    rt._exec_unit()
    assert rt.globals["s"] == reference(3, 2 * TOP_CHUNK + 1)


def test_a_run_time_error_in_a_part_points_at_its_statement():
    rt, _ = runtime()
    lines = ["real a, b;"] + ["a = a + 1;"] * (TOP_CHUNK * 2 + 10) + ["b = sqrt(-a);"]
    with pytest.raises(ScriptError) as e:
        rt.run_source("\n".join(lines) + "\n", "e.s")
    assert str(e.value).startswith(f"e.s:{len(lines)}:5: error:"), str(e.value)
    assert rt.globals["a"] == TOP_CHUNK * 2 + 10        # the statements before it ran


def test_a_script_error_anywhere_in_a_big_unit_defines_nothing():
    rt, _ = runtime()
    src = big_program(compiler.BATCH_STATEMENTS, 10) + "s = undeclared;\n"
    with pytest.raises(ScriptSyntaxError, match="undeclared identifier 'undeclared'"):
        rt.run_source(src, "x.s")
    assert "f0" not in rt.symbols.procs and "s" not in rt.symbols.globals


def test_generated_nodes_carry_positions_without_the_fixing_walk(monkeypatch):
    # the generator positions what it builds: the walk that gives a node its
    # parent's position is not needed for ordinary code (it stays for the
    # rest, vector code for one)
    calls = []
    real = compiler.fix_locations
    monkeypatch.setattr(compiler, "fix_locations", lambda m: calls.append(m) or real(m))
    rt, out = runtime()
    rt.run_source(big_program(5, TOP_CHUNK + 3) +
                  'script sc(real k) { on (t == 1) print("%g\\n", k); if (t > 1) stop; }\n'
                  'play sc(4);\nif (a) { play sc(5); }\n', "pos.s")
    assert calls == [] and out == ["4\n", "5\n"]
    rt.run_source("vector v; v = vec(1, 2, 3) * 2 + vec(1, 1, 1);", "v.s")
    assert rt.globals["v"] == (3.0, 5.0, 7.0)


# ---------------------------------------------------------------- memory and size
PLAYS = 'script sc() { s = s + 1; if (t >= 1) stop; }\nplay sc();\n'


@pytest.mark.parametrize("plays", ["", "a play at the end", "plays between"])
def test_compiling_costs_at_most_a_kilobyte_per_statement(plays):
    src = big_program(300, 3000)
    if plays == "a play at the end":
        src += PLAYS
    elif plays == "plays between":      # the top level as blocks, each run in parts
        head, rest = src.split("\n", 1)
        src = head + "\n" + PLAYS.split("\n")[0] + "\n" + "\n".join(
            line + ("\nplay sc();" if k % 700 == 699 else "")
            for k, line in enumerate(rest.split("\n")))
    items = parser.parse(src, "m.s")
    statements = N.count_statements(items)
    assert statements > 3000
    rt, _ = runtime()
    tracemalloc.start()
    try:
        base = tracemalloc.get_traced_memory()[0]
        rt.compiler.compile_unit(items, "m.s", src.split("\n"))
        peak = tracemalloc.get_traced_memory()[1] - base
    finally:
        tracemalloc.stop()
    assert peak <= 1024 * statements, peak / statements


def test_a_top_level_with_plays_runs_its_statements_in_parts_in_order():
    lines = ["real a, s, n;", "script sc() { n = n + s; if (t >= 1) stop; }"]
    want, total = 0.0, 0.0
    for k in range(3 * TOP_CHUNK + 5):
        lines.append(f"s = s * 0.5 + {k};")
        want = want * 0.5 + k
        if k % 50 == 49:
            lines.append("play sc();")
            total += 2 * want              # two cycles of sc see this s
    lines.append("if (s > 0) { play sc(); }")
    total += 2 * want
    rt, _ = runtime()
    unit = rt.compile("\n".join(lines) + "\n", "parts.s")
    names = {c.co_name for c in _codes(unit.code)}
    assert {"_S_top0", "_S_top1"} <= names        # parts, though the top level plays
    rt._install(unit)
    rt._exec_unit()
    assert rt.globals["s"] == want and rt.globals["n"] == total


def test_a_unit_of_8_mib_compiles_and_one_character_more_is_an_error():
    assert parser.MAX_SOURCE == 8 * 1024 * 1024
    rt, _ = runtime()
    head = "real x; x = 7;"
    rt.run_source(head + " " * (parser.MAX_SOURCE - len(head)), "fits.s")
    assert rt.globals["x"] == 7.0
    over = head + "/*" + " " * (parser.MAX_SOURCE - len(head) - 3) + "*/"
    with pytest.raises(ScriptSyntaxError) as e:
        rt.run_source(over, "over.s")
    msg = str(e.value)
    assert msg.startswith(f"over.s:1:1: error: program too large ({parser.MAX_SOURCE + 1} "
                          f"characters; the limit is {parser.MAX_SOURCE})"), msg[:200]
    assert "real x; x = 7;" in msg and "^" in msg
    assert "Traceback" not in msg
