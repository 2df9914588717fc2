"""Errors (SPEC §7): every mistake is reported as FILE:LINE:COL: error: MESSAGE.

Each case gives a program, the line and column the error must point at and
the exact message. The same cases run through the terminal interpreter, whose
standard error must never show Python traceback text.
"""

from __future__ import annotations

import io
import subprocess
import sys
import time
from pathlib import Path

import pytest

from script_addon.cli import main
from script_addon.errors import ScriptError, ScriptRuntimeError, ScriptSyntaxError
from script_addon.runtime.interp import Runtime

REPO = Path(__file__).resolve().parent.parent

# (id, source, line, col, message)
COMPILE = [
    ("undeclared-in-function", "function f() {\n    return zz;\n}", 2, 12,
     "undeclared identifier 'zz'"),
    ("undeclared-in-script", "script s()\n{\n    x1 = 2;\n}", 3, 8,
     "undeclared identifier 'x1'"),
    ("undeclared-function", "x = 1;\ny = nosuch(2);", 2, 5, "undeclared function 'nosuch'"),
    ("global-declared-later", "function f() { return g; }\nreal g;", 1, 23,
     "undeclared identifier 'g'"),
    ("start-at-top-level", "script s() { }\nstart s();", 2, 1,
     "start is only allowed inside a script (use play at top level)"),
    ("start-in-function", "script s() { }\nfunction f() {\n  start s();\n}", 3, 3,
     "start is only allowed inside a script (use play at top level)"),
    ("stop-at-top-level", "x = 1;\nstop;", 2, 1, "stop is only allowed inside a script"),
    ("stop-event-in-function", "event e;\nfunction f() { stop e; }", 2, 16,
     "stop is only allowed inside a script"),
    ("on-at-top-level", "real x;\non (x) x = 1;", 2, 1, "on is only allowed inside a script"),
    ("play-in-script", "script s() {\n    play s();\n}", 2, 5,
     "play is only allowed at top level (use start in a script)"),
    ("play-in-function", "script s() { }\nfunction f() { play s(); }", 2, 16,
     "play is only allowed at top level (use start in a script)"),
    ("return-in-script", "script s() {\n    return 1;\n}", 2, 5,
     "return is not allowed in a script (use stop)"),
    ("return-at-top-level", "x = 1;\nreturn x;", 2, 1, "return outside a function"),
    ("script-called-as-function", "script bounce() { }\nx = bounce();", 2, 5,
     "script 'bounce' must be started with start or play"),
    ("play-a-function", "function f() { }\nplay f();", 2, 6,
     "'f' is a function, not a script; play needs a script"),
    ("play-undeclared", "play nothing();", 1, 6, "undeclared script 'nothing'"),
    ("function-arity", "function f(real a, b) { return a + b; }\nx = f(1);", 2, 5,
     "function 'f' takes 2 arguments, not 1"),
    ("script-arity", "script s(real a;) { }\nplay s(1, 2);", 2, 6,
     "script 's' takes 1 argument, not 2"),
    ("builtin-arity", "x = 1;\nx = atan2(1);", 2, 5, "built-in 'atan2' takes 2 arguments, not 1"),
    ("builtin-arity-too-many", "x = sqrt(1, 2);", 1, 5,
     "built-in 'sqrt' takes 1 argument, not 2"),
    ("builtin-variadic-minimum", "x = max(1);", 1, 5,
     "built-in 'max' takes at least 2 arguments, not 1"),
    ("track-in-procedure", "function f()\n    track k;\n{ }", 2, 11,
     "track 'k' must be declared at top level (use tkptr for a local reference)"),
    ("track-parameter", "script s(track k;) { }", 1, 16,
     "parameter 'k' cannot be a track; use tkptr to pass a track"),
    ("string-in-arithmetic", "string s;\nx = s + 1;", 2, 5, "'+' needs numbers, not a string"),
    ("string-assigned-to-real", 'real a;\na = "text";', 2, 5, "'a' needs a number, not a string"),
    ("real-assigned-to-string", "string s;\ns = 3;", 2, 5, "'s' needs a string, not a number"),
    ("builtin-argument-type", 'x = sqrt("4");', 1, 10,
     "argument 1 of 'sqrt' needs a number, not a string"),
    ("compare-different-types", "string s;\nx = s == 1;", 2, 7,
     "cannot compare a string with a number"),
    ("redeclared-type", "real a;\nstring a;", 2, 8, "'a' redeclared as string (it is a real)"),
    ("assign-constant", "PI = 3;", 1, 4, "'PI' is a constant and cannot be assigned"),
    ("redefine-builtin", "function sin(real x) { return x; }", 1, 10,
     "'sin' is a built-in function and cannot be redefined"),
    ("defined-twice", "function f() { }\nfunction f() { }", 2, 10, "function 'f' is defined twice"),
    ("break-outside-loop", "x = 1;\nbreak;", 2, 1, "break outside a loop"),
    ("continue-outside-loop", "function f() {\n  continue;\n}", 2, 3, "continue outside a loop"),
    ("t-at-top-level", "x = t;", 1, 5, "'t' (local time) exists only inside scripts"),
    ("t-as-parameter", "script s(real t;) { }", 1, 8,
     "'t' is the script's local time; it cannot be a parameter"),
    ("variable-called", "real v;\nx = v(1);", 2, 5, "'v' is a variable, not a function"),
    ("function-as-value", "function f() { }\nx = f;", 2, 5, "'f' is a function; call it with ()"),
    ("stop-needs-event", "script s() real r; {\n  stop r;\n}", 2, 8,
     "stop needs an event, not a number"),
    ("start-into-non-event", "script c() { }\nscript s() real r; {\n  r = start c();\n}", 3, 3,
     "'r' is not an event variable"),
    ("assign-track", "track k;\nk = 1;", 2, 3,
     "track 'k' cannot be assigned; use the tk* built-ins"),
    ("syntax-error", "x = 1;\ny = (2 + ;", 2, 10, "syntax error: unexpected ';'"),
    ("syntax-error-missing-semicolon", "real x;\nx = 1\nreal y;", 3, 1,
     "syntax error: unexpected 'real'"),
    ("missing-brace", "function f() {\n  return 1;\n", 3, 1, "unexpected end of input"),
    ("unexpected-character", "x = 1;\nx = 2 # 3;", 2, 7, "unexpected character '#'"),
    ("unterminated-string", 'x = 1;\nprint("abc);\n', 2, 7, "unterminated string"),
    ("unterminated-comment", "x = 1;\n/* never closed\nx = 2;", 2, 1, "unterminated comment"),
    ("unknown-escape", 'x = 1;\n\nprint("tab\\q");', 3, 11, "unknown escape sequence '\\q' in string"),
    ("number-out-of-range", "x = 1e999;", 1, 5, "number out of range"),
    ("declaration-in-block", "x = 1;\n{\n  real y;\n}", 3, 3, "syntax error: unexpected 'real'"),
    ("loops-nested-too-deeply", "x = 0;\n" + "while (x) " * 21 + "x = 1;", 2, 201,
     "loops nested too deeply (at most 20 loops inside one another)"),
    ("expression-nested-too-deeply", "x = " + "-(" * 400 + "1" + ")" * 400 + ";", 1, 603,
     "expression nested too deeply (more than 300 levels)"),
]

RUNTIME = [
    ("division-by-zero", "real a;\na = 0;\nx = 3 / a;", 3, 7, "division by zero"),
    ("modulo-by-zero", "x = 1;\ny = x % 0;", 2, 7, "division by zero in '%'"),
    ("sqrt-of-minus-one", "x = 2;\n\ny = sqrt(-1);", 3, 5, "math domain error in sqrt()"),
    ("log-of-zero", "x = log(0);", 1, 5, "math domain error in log()"),
    ("acos-domain", "x = 0;\nx = acos(2);", 2, 5, "math domain error in acos()"),
    ("exp-overflow", "x = exp(1000);", 1, 5, "number too large in exp()"),
    ("power-overflow", "x = 9^9^9^9;", 1, 8, "number too large"),
    ("int-of-infinity", "x = int(HUGE * 2);", 1, 5, "int() of an infinite or undefined number"),
    ("print-too-few-arguments", 'x = 1;\nprint("%g %g\\n", x);', 2, 1,
     "print: too few arguments for format '%g %g\\n'"),
    ("print-bad-conversion", 'print("%q\\n");', 1, 1, "bad conversion in print format at '%q\\n'"),
    ("print-number-conversion-of-string", 'print("%d\\n", "s");', 1, 1,
     "print: %d needs a number, not a string"),
    ("unset-tkptr", "tkptr k;\nx = tkkey(k);", 2, 5, "tkptr is not set"),
    ("mixed-return-type-misused", 'function f(real x) { if (x) return "s"; return 1; }\n'
     "x = f(1) + 1;", 2, 5, "expected a number, got a string"),
    ("unbounded-recursion", "function f(real n) {\n    return f(n + 1);\n}\nx = f(0);", 2, 12,
     "recursion too deep (more than 2000 nested calls)"),
]

# runtime errors inside scripts also name the instance and its time
IN_SCRIPT = [
    ("script-division", "real x;\nscript bounce()\n{\n    x = 1 / (t - 3);\n}\nplay bounce();",
     4, 11, "division by zero", "in script bounce, t=3"),
    ("child-sqrt", "real x;\nscript inner(real k;) {\n  if (t == 2)\n    x = sqrt(k - 5);\n}\n"
     "script outer() { if (t == 0) start inner(1); }\nplay outer();",
     4, 9, "math domain error in sqrt()", "in script inner, t=2"),
    ("function-called-by-script", "real x;\nfunction f(real v) {\n  return log(v);\n}\n"
     "script s() { x = f(1 - t); }\nplay s();", 3, 10, "math domain error in log()",
     "in script s, t=1"),
    ("assigned-time", "real x;\nscript s() { if (t == 0) t = 2.5; x = 1 / (t - 4.5); }\nplay s();",
     2, 41, "division by zero", "in script s, t=4.5"),
    ("builtin-error-in-script", "tkptr k; real x;\nscript s() { x = tkkey(k); }\nplay s();",
     2, 18, "tkptr is not set", "in script s, t=0"),
    ("print-in-script", 'script s() {\n  print("%d", "no");\n}\nplay s();', 2, 3,
     "print: %d needs a number, not a string", "in script s, t=0"),
]


def _params(cases):
    return [pytest.param(*c[1:], id=c[0]) for c in cases]


def _raise(src, budget=5.0):
    rt = Runtime(out=lambda s: None, budget=budget)
    with pytest.raises(ScriptError) as exc:
        rt.run_source(src, "e.s")
    return exc.value


def _check_format(err, src, line, col, message):
    text = str(err)
    head = f"e.s:{line}:{col}: error: {message}"
    assert text.startswith(head), text
    src_line = src.split("\n")[line - 1]
    parts = text.split("\n")
    if len(src_line) <= 200:
        assert parts[1] == "    " + src_line
        assert parts[2] == "    " + " " * (col - 1) + "^"
    assert "Traceback" not in text and 'File "' not in text


@pytest.mark.parametrize("src, line, col, message", _params(COMPILE))
def test_compile_errors(src, line, col, message):
    err = _raise(src)
    assert isinstance(err, ScriptSyntaxError)
    assert (err.file, err.line, err.col, err.message) == ("e.s", line, col, message)
    assert err.context is None
    _check_format(err, src, line, col, message)


@pytest.mark.parametrize("src, line, col, message", _params(RUNTIME))
def test_runtime_errors(src, line, col, message):
    err = _raise(src)
    assert isinstance(err, ScriptRuntimeError)
    assert (err.file, err.line, err.col, err.message) == ("e.s", line, col, message)
    _check_format(err, src, line, col, message)


@pytest.mark.parametrize("src, line, col, message, context", _params(IN_SCRIPT))
def test_runtime_errors_in_scripts_name_the_instance(src, line, col, message, context):
    err = _raise(src)
    assert isinstance(err, ScriptRuntimeError)
    assert (err.line, err.col, err.message, err.context) == (line, col, message, context)
    assert str(err).startswith(f"e.s:{line}:{col}: error: {message} ({context})")


def test_there_are_at_least_thirty_distinct_cases():
    msgs = {c[-1] for c in COMPILE} | {c[-1] for c in RUNTIME} | {c[4] for c in IN_SCRIPT}
    assert len(COMPILE) + len(RUNTIME) + len(IN_SCRIPT) >= 60 and len(msgs) >= 50


# ---------------------------------------------------------------- runaway

RUNAWAY_TOP = "real i;\ni = 0;\nwhile (1) {\n    i = i + 1;\n}\n"
RUNAWAY_SCRIPT = ("real i;\nscript spin()\n{\n    if (t == 2)\n        for (i = 0; 1; i++)\n"
                  "            i = i;\n}\nplay spin();\n")
RUNAWAY_FUNCTION = ("function f() real i; {\n  while (1) i++;\n}\n"
                    "script s() {\n  if (t == 3) f();\n}\nplay s();\n")


@pytest.mark.parametrize("src, lines, context", [
    pytest.param(RUNAWAY_TOP, (3, 4), None, id="top-level"),
    pytest.param(RUNAWAY_SCRIPT, (5, 6), "in script spin, t=2", id="in-script"),
    pytest.param(RUNAWAY_FUNCTION, (2,), "in script s, t=3", id="function-called-by-script"),
])
def test_runaway_loop_is_stopped_within_the_budget(src, lines, context):
    budget = 0.5
    rt = Runtime(out=lambda s: None, budget=budget)
    t0 = time.monotonic()
    with pytest.raises(ScriptRuntimeError) as exc:
        rt.run_source(src, "loop.s")
    elapsed = time.monotonic() - t0
    err = exc.value
    assert elapsed < budget + 1.0, elapsed
    assert err.message.startswith("time budget of 0.5 s exceeded")
    assert err.file == "loop.s" and err.line in lines
    assert err.context == context
    # the session is usable afterwards and the guard is not left armed
    rt.run_source("x = 1; for (i = 0; i < 1000; i++) x = x + 1;", "after.s")
    assert rt.globals["x"] == 1001.0


def test_budget_is_armed_per_top_level_statement_and_per_cycle():
    rt = Runtime(out=lambda s: None, budget=3.0)
    calls = []
    real_arm = rt.watchdog.arm
    rt.watchdog.arm = lambda b: (calls.append(b), real_arm(b))[1]
    rt.run_source("x = 1;\ny = 2;\nz = 3;\n", "a.s")
    assert calls == [3.0, 3.0, 3.0]
    calls.clear()
    rt.run_source("script s() { if (t == 4) stop; }\nplay s();", "b.s")
    # the play statement, its 5 cycles, then the statement's own time goes on
    # with what was left of its budget (cycles do not reset it) when the top
    # level resumes after the play
    assert len(calls) == 1 + 5 + 1 and calls[:6] == [3.0] * 6
    assert 0 < calls[6] <= 3.0


def test_a_runaway_top_level_loop_around_a_play_is_stopped():
    # a loop lowered around a play (lang/toplevel.py) is still guarded: the
    # budget restarts when the top level resumes, not at every jump
    rt = Runtime(out=lambda s: None, budget=0.3)
    src = ("real go; script s() { stop; }\nwhile (1) {\n if (go) play s();\n}\n")
    with pytest.raises(ScriptError) as exc:
        rt.run_source(src, "spin.s")
    assert "time budget of 0.3 s exceeded" in exc.value.message
    assert exc.value.line in (2, 3)


def test_zero_budget_disables_the_guard():
    rt = Runtime(out=lambda s: None, budget=0)
    rt.run_source("real i; for (i = 0; i < 100000; i++) ;", "a.s")
    assert rt.globals["i"] == 100000.0 and not rt.watchdog.active


def test_recursion_limit_is_configurable():
    rt = Runtime(out=lambda s: None, recursion_limit=50)
    src = "function f(real n) { if (n == 0) return 0; return f(n - 1) + 1; }\n"
    rt.run_source(src + "x = f(40);", "a.s")
    assert rt.globals["x"] == 40.0
    with pytest.raises(ScriptRuntimeError) as exc:
        rt.run_source("x = f(500);", "b.s")
    assert exc.value.message == "recursion too deep (more than 50 nested calls)"


# ------------------------------------------------------ through the CLI

ALL = COMPILE + RUNTIME


@pytest.mark.parametrize("src, line, col, message", _params(ALL))
def test_cli_reports_errors_without_traceback(tmp_path, src, line, col, message):
    path = tmp_path / "prog.s"
    path.write_text(src)
    out, err = io.StringIO(), io.StringIO()
    rc = main([str(path)], stdin=io.StringIO(""), stdout=out, stderr=err)
    text = err.getvalue()
    assert rc == 1
    assert text.startswith(f"{path}:{line}:{col}: error: {message}")
    assert "Traceback" not in text and 'File "' not in text


def test_cli_subprocess_never_prints_a_traceback(tmp_path):
    wanted = {"undeclared-in-function", "syntax-error", "unterminated-comment",
              "division-by-zero", "unbounded-recursion", "script-division"}
    progs = [c for c in COMPILE + RUNTIME + IN_SCRIPT if c[0] in wanted]
    assert len(progs) == len(wanted)
    for name, src, line, col, message, *_ in progs:
        path = tmp_path / f"{name}.s"
        path.write_text(src)
        proc = subprocess.run([sys.executable, "-m", "script_addon", str(path)],
                              capture_output=True, text=True, timeout=60, cwd=REPO)
        assert proc.returncode == 1, proc.stderr
        assert proc.stderr.startswith(f"{path}:{line}:{col}: error: {message}")
        assert "Traceback" not in proc.stderr and 'File "' not in proc.stderr


def test_cli_runaway_loop_exit_code(tmp_path):
    path = tmp_path / "loop.s"
    path.write_text(RUNAWAY_TOP)
    err = io.StringIO()
    t0 = time.monotonic()
    rc = main(["--budget", "0.5", str(path)], stdin=io.StringIO(""), stdout=io.StringIO(),
              stderr=err)
    assert rc == 1 and time.monotonic() - t0 < 2.0
    assert f"{path}:3:" in err.getvalue() and "time budget of 0.5 s exceeded" in err.getvalue()
    assert "Traceback" not in err.getvalue()
