"""Trust (SPEC §11): hostile programs never reach Python, crash or hang.

Every hostile program must end as an ordinary value or a Script error with a
FILE:LINE:COL message. The big ones run in a subprocess with a timeout, so a
crash (a C stack overflow in Python's compiler, say) or a hang fails the test
instead of taking pytest down.
"""

from __future__ import annotations

import dis
import io
import re
import subprocess
import sys
import types
from pathlib import Path

import pytest

from script_addon.cli import main
from script_addon.errors import ScriptError, ScriptRuntimeError, ScriptSyntaxError
from script_addon.lang.parser import MAX_SOURCE
from script_addon.runtime.interp import Runtime

REPO = Path(__file__).resolve().parent.parent

HOSTILE_NAMES = ["__import__", "eval", "exec", "open", "__builtins__", "getattr", "globals",
                 "__class__", "_S_num", "b_print", "v_x", "f_fib", "_I", "_S_arm", "_S_play",
                 "_S_unit", "__dict__", "lambda", "import", "None", "True", "self", "os",
                 "sys", "compile", "breakpoint", "__name__", "_S_on0", "s_x", "_S_c0"]


def run(src, **kw):
    out = []
    kw.setdefault("budget", 5.0)
    rt = Runtime(out=out.append, **kw)
    rt.run_source(src, "h.s")
    return "".join(out), rt


@pytest.mark.parametrize("name", HOSTILE_NAMES)
def test_hostile_names_are_ordinary_variables(name):
    out, rt = run(f'{name} = 7; {name} = {name} * 6; print("%g\\n", {name});')
    assert out == "42\n"
    assert rt.globals[name] == 42.0


@pytest.mark.parametrize("name", HOSTILE_NAMES)
def test_hostile_names_are_ordinary_functions_scripts_and_locals(name):
    out, _ = run(f'''
        function {name}(real {name}) real v_y; {{ v_y = {name} + 1; return v_y; }}
        print("%g ", {name}(1));
    ''')
    assert out == "2 "
    out, _ = run(f'''
        script {name}(string {name};) real _S_kill; {{
            _S_kill = t; print("%s%g ", {name}, _S_kill); if (t == 1) stop;
        }}
        play {name}("x");
    ''')
    assert out == "x0 x1 "


@pytest.mark.parametrize("name", ["__import__", "eval", "exec", "open", "getattr", "globals",
                                  "compile", "_S_num", "_S_start", "b_print", "f_fib",
                                  "print_", "type", "vars", "dir", "id", "setattr"])
def test_python_callables_are_not_reachable(name):
    with pytest.raises(ScriptSyntaxError) as exc:
        run(f'x = {name}("os");')
    assert exc.value.message == f"undeclared function '{name}'"
    assert (exc.value.line, exc.value.col) == (1, 5)


@pytest.mark.parametrize("name", ["__builtins__", "__class__", "__import__", "_S_num", "v_x",
                                  "b_print", "G", "rt", "cls"])
def test_python_names_are_not_readable(name):
    with pytest.raises(ScriptSyntaxError) as exc:
        run(f"function f() {{ return {name}; }}")
    assert exc.value.message == f"undeclared identifier '{name}'"


def test_self_is_the_script_builtin_not_pythons():
    # SPEC §15: self() is the running instance (an unset event outside a script)
    with pytest.raises(ScriptSyntaxError) as exc:
        run("function f() { return self; }")
    assert exc.value.message == "'self' is a built-in function; call it with ()"
    out, _ = run('print("%g\\n", stopped(self()));')
    assert out == "1\n"


def _codes(code):
    yield code
    for c in code.co_consts:
        if isinstance(c, types.CodeType):
            yield from _codes(c)


def _attributes(code):
    return {ins.argval for c in _codes(code) for ins in dis.get_instructions(c)
            if ins.opname in ("LOAD_ATTR", "STORE_ATTR", "DELETE_ATTR", "LOAD_METHOD")}


def _names(code):
    attrs = _attributes(code)
    yield from (n for n in code.co_names if n not in attrs)
    yield from code.co_varnames
    yield from code.co_freevars
    yield from code.co_cellvars
    for c in code.co_consts:
        if isinstance(c, types.CodeType):
            yield from _names(c)


def test_generated_code_only_uses_mangled_names():
    src = "\n".join([
        "real __import__, eval; string open; event e; track px;",
        "function getattr(real __class__; string globals; tkptr k;) real i; {",
        "  for (i = 0; i < 3; i++) { if (i == 1) continue; __import__ += i ^ 2 % 3; }",
        "  while (i > 0) { i--; if (i < 1) break; }",
        "  return sin(__class__) + len_(globals) * 0 + tkkey(k) * 0 + i++ + --i;",
        "}",
        "function len_(string s) { if (s == \"\") return 0; return 1; }",
        "script exec(real __dict__;) real v_x; event child; {",
        "  on (t == 0) child = start exec(__dict__ + 1);",
        "  if (__dict__ > 1 || stopped(child) && t >= 1) stop child;",
        "  v_x = " + " + ".join(["t"] * 150) + ";",
        "  if (t == 2) stop;",
        "}",
        "tkinsert(px, 1, 1);",
        "eval = getattr(1, \"s\", px);",
        "play exec(0);",
        "for (eval = 0; eval < 3; eval++) { if (eval == 1) continue; play exec(eval); }",
    ])
    rt = Runtime(out=lambda s: None)
    unit = rt.compile(src, "m.s")
    allowed = re.compile(r"^(v_|f_|b_|s_|_S_)\w+$|^_I$")
    bad = sorted({n for n in _names(unit.code) if not allowed.match(n)})
    assert bad == []
    # the only attributes ever touched are an instance's private memory and
    # its effective rate (what t advances by, SPEC §15)
    assert _attributes(unit.code) == {"m", "eff"}
    rt._install(unit)
    rt._exec_unit()
    assert rt.G["__builtins__"] == {}
    assert not any(k in rt.G for k in ("open", "eval", "exec", "__import__", "getattr"))


def test_strings_holding_python_code_are_just_text():
    payloads = ["__import__('os').system('echo pwned')", "'); import os; ('",
                "{0.__class__}", "%(x)s", "\\\"; exec('1'); \\\""]
    for p in payloads:
        out, _ = run(f'string s; s = "{p}"; print("%s|", s);')
        assert out == p.replace('\\"', '"') + "|"


def test_format_strings_cannot_read_memory():
    with pytest.raises(ScriptRuntimeError) as exc:
        run('print("%s %s %s %s %x %x %x\\n");')
    assert exc.value.message.startswith("print: too few arguments")
    with pytest.raises(ScriptRuntimeError) as exc:
        run('print("%(__class__)s\\n", 1);')
    assert exc.value.message.startswith("bad conversion in print format")
    with pytest.raises(ScriptRuntimeError) as exc:
        run('print("%999999999999d\\n", 1);')
    assert "too large" in exc.value.message


def test_untrusted_sh_does_nothing_returns_minus_one_and_warns_once(tmp_path):
    marker = tmp_path / "pwned"
    out, err = io.StringIO(), io.StringIO()
    src = (f'x = sh("touch {marker}"); y = sh("touch {marker}; exit 0"); '
           f'z = sh("python3 -c \\"open(\'{marker}\', \'w\')\\""); '
           'print("%g %g %g\\n", x, y, z);')
    rc = main(["--untrusted", "-"], stdin=io.StringIO(src), stdout=out, stderr=err)
    assert rc == 0
    assert out.getvalue() == "-1 -1 -1\n"
    assert not marker.exists()
    assert err.getvalue().count("warning") == 1
    assert "sh() is disabled for an untrusted program" in err.getvalue()


def test_trusted_sh_runs_the_command(tmp_path):
    marker = tmp_path / "made"
    out = io.StringIO()
    rc = main(["-"], stdin=io.StringIO(f'print("%g\\n", sh("touch {marker}; exit 3"));'),
              stdout=out, stderr=io.StringIO())
    assert rc == 0 and out.getvalue() == "3\n" and marker.exists()


def test_power_tower_is_a_script_error():
    with pytest.raises(ScriptRuntimeError) as exc:
        run("x = 9^9^9^9;")
    assert exc.value.message == "number too large"
    assert str(exc.value).startswith("h.s:1:")


@pytest.mark.parametrize("depth", [10, 100, 250])
def test_nested_parentheses_give_the_value(depth):
    out, _ = run("x = " + "(" * depth + "1 + 1" + ")" * depth + '; print("%g\\n", x);')
    assert out == "2\n"


def test_deeply_nested_operators_are_a_script_error():
    with pytest.raises(ScriptSyntaxError) as exc:
        run("x = " + "-(" * 1000 + "1" + ")" * 1000 + ";")
    assert exc.value.message == "expression nested too deeply (more than 300 levels)"
    assert exc.value.line == 1


def test_long_chain_of_additions_is_a_value():
    out, _ = run("x = " + "+".join(["1"] * 20_000) + '; print("%g\\n", x);')
    assert out == "20000\n"


def test_long_identifier_and_many_variables():
    name = "v" * 50_000
    out, _ = run(f'{name} = 3; print("%g\\n", {name});')
    assert out == "3\n"
    decls = "real " + ", ".join(f"a{i}" for i in range(5000)) + ";"
    out, rt = run(decls + ' a4999 = 2; print("%g\\n", a4999 + a0);')
    assert out == "2\n"


@pytest.mark.parametrize("src, message", [
    ("x = \x00;", "unexpected character '\\x00'"),
    ("x = é;", "unexpected character 'é'"),
    ("x = 1;\n\x1b[2J", "unexpected character '\\x1b'"),
    ("x = `ls`;", "unexpected character '`'"),
    ("x = a.b;", "a vector has the components x, y and z, not 'b'"),
    ("vector v; x = v.__class__;", "a vector has the components x, y and z, not '__class__'"),
    ("x = a[0];", "undeclared identifier 'a'"),
    ('x = "abc"[0];', "'[]' needs an array, not a string"),
    ("x = sin.x;", "'sin' is a built-in function; call it with ()"),
    ("import os;", "syntax error: unexpected 'os'"),
])
def test_foreign_syntax_is_rejected(src, message):
    with pytest.raises(ScriptSyntaxError) as exc:
        run(src)
    assert exc.value.message.startswith(message)


def test_program_size_limit():
    with pytest.raises(ScriptSyntaxError) as exc:
        run("x = 1;" + " " * MAX_SOURCE)
    assert exc.value.message.startswith("program too large")
    assert (exc.value.line, exc.value.col) == (1, 1)


# ------------------------------------------------ subprocess: crash or hang

BIG = {
    "parens-100000": "x = " + "(" * 100_000 + "1" + ")" * 100_000 + ";\n",
    "unary-100000": "x = " + "-(" * 100_000 + "1" + ")" * 100_000 + ";\n",
    "not-100000": "x = " + "!" * 100_000 + "1;\n",
    "calls-100000": "x = " + "sin(" * 100_000 + "1" + ")" * 100_000 + ";\n",
    "power-100000": "x = " + "^".join(["1"] * 100_000) + ";\n",
    "assign-100000": "real a;\nx = " + "a = " * 100_000 + "1;\n",
    "blocks-100000": "x = 1;\n" + "{" * 100_000 + "}" * 100_000 + "\n",
    "ifs-100000": "x = 1;\n" + "if (x) " * 100_000 + "x = 2;\n",
    "whiles-10000": "x = 0;\n" + "while (x) " * 10_000 + "x = 1;\n",
    "and-nested-100000": "x = " + "(1 && " * 100_000 + "1" + ")" * 100_000 + ";\n",
    "chain-100000": "x = " + "+".join(["1"] * 100_000) + ";\nprint(\"%g\\n\", x);\n",
    "or-chain-100000": "x = " + "||".join(["0"] * 100_000) + ";\nprint(\"%g\\n\", x);\n",
    "unclosed-100000": "x = " + "(" * 100_000 + "1;\n",
    "function-nesting": "function f() {" + "{" * 50_000 + "return 1;" + "}" * 50_000 + "}\n",
    "script-nesting": "script s() {" + "on (1) " * 50_000 + "stop; }\nplay s();\n",
}


def _run_file(path, timeout=120):
    proc = subprocess.run([sys.executable, "-m", "script_addon", "--budget", "5", str(path)],
                          capture_output=True, text=True, timeout=timeout, cwd=REPO)
    return proc


@pytest.mark.parametrize("name", sorted(BIG))
def test_big_programs_end_with_a_value_or_a_script_error(tmp_path, name):
    path = tmp_path / f"{name}.s"
    path.write_text(BIG[name])
    proc = _run_file(path)
    assert proc.returncode in (0, 1), (proc.returncode, proc.stderr[-2000:])
    assert "Traceback" not in proc.stderr and 'File "' not in proc.stderr
    if proc.returncode == 1:
        assert re.match(re.escape(str(path)) + r":\d+:\d+: error: ", proc.stderr), \
            proc.stderr[:500]
    if name.startswith(("chain", "or-chain")):
        assert proc.returncode == 0
        assert proc.stdout == ("100000\n" if name.startswith("chain") else "0\n")


def test_ten_megabytes_of_source(tmp_path):
    path = tmp_path / "huge.s"
    path.write_text("x = x + 1;\n" * (10 * 1024 * 1024 // 11 + 1))
    proc = _run_file(path, timeout=60)
    assert proc.returncode == 1
    assert proc.stderr.startswith(f"{path}:1:1: error: program too large")
    assert "Traceback" not in proc.stderr


def test_ten_megabytes_on_standard_input():
    src = "/*" + "x" * (10 * 1024 * 1024) + "*/\n"
    proc = subprocess.run([sys.executable, "-m", "script_addon", "-"], input=src,
                          capture_output=True, text=True, timeout=60, cwd=REPO)
    assert proc.returncode == 1
    assert proc.stderr.startswith("<stdin>:1:1: error: program too large")


def test_binary_file_is_a_script_error(tmp_path):
    path = tmp_path / "bin.s"
    path.write_bytes(bytes(range(256)) * 16)
    proc = _run_file(path, timeout=60)
    assert proc.returncode == 1
    assert str(path) in proc.stderr and "error:" in proc.stderr
    assert "Traceback" not in proc.stderr


def test_script_error_class_for_everything_hostile():
    # no hostile input escapes as a Python exception type other than ScriptError
    for src in ["x = (((1);", "x = 1 +;", '"unterminated', "function { }", "script s( { }",
                "play;", "start;", "on;", "x = --1;", "x = 1 ++ 2;", "real real;",
                "function f(real a, real) {}", "}", "{", "(", ")", "x = 1 = 2;"]:
        with pytest.raises(ScriptError):
            run(src)
