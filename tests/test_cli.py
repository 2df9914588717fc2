"""The terminal interpreter ``script`` (python -m script_addon): files, options, signals."""

from __future__ import annotations

import io
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

from script_addon.cli import main

REPO = Path(__file__).resolve().parent.parent


def cli(argv, stdin=""):
    out, err = io.StringIO(), io.StringIO()
    rc = main(list(argv), stdin=io.StringIO(stdin), stdout=out, stderr=err)
    return rc, out.getvalue(), err.getvalue()


def write(path, text):
    path.write_text(textwrap.dedent(text))
    return str(path)


# ------------------------------------------------------------ files, stdin

def test_files_run_in_order_in_one_session(tmp_path):
    a = write(tmp_path / "a.s", 'real n = 1; function twice(real x) { return 2 * x; } print("a ");')
    b = write(tmp_path / "b.s", 'n = twice(n + 1); print("b%g ", n);')
    c = write(tmp_path / "c.s", 'print("c%g\\n", twice(n));')
    rc, out, err = cli([a, b, c])
    assert (rc, out, err) == (0, "a b4 c8\n", "")


def test_dash_reads_standard_input_between_files(tmp_path):
    a = write(tmp_path / "a.s", 'real k = 5; print("file ");')
    b = write(tmp_path / "b.s", 'print("then %g\\n", k);')
    rc, out, _ = cli([a, "-", b], stdin='k = k * 3; print("stdin ");')
    assert (rc, out) == (0, "file stdin then 15\n")


def test_no_file_reads_standard_input():
    rc, out, err = cli([], stdin='function sq(real x) { return x * x; }\nprint("%g\\n", sq(7));\n')
    assert (rc, out, err) == (0, "49\n", "")


def test_errors_in_stdin_are_named_stdin():
    rc, _, err = cli(["-"], stdin="x = 1;\ny = 1 / 0;\n")
    assert rc == 1
    assert err.startswith("<stdin>:2:7: error: division by zero")


def test_read_takes_numbers_from_standard_input(tmp_path):
    prog = write(tmp_path / "r.s", '''
        real a, b, c, d;
        a = read(); b = read(); c = read(); d = read();
        print("%g %g %g %g\\n", a, b, c, d);
    ''')
    rc, out, _ = cli([prog], stdin="1.5 2\n  -3e2\n")
    assert (rc, out) == (0, "1.5 2 -300 0\n")


def test_an_error_stops_the_run_and_later_files_do_not_run(tmp_path):
    a = write(tmp_path / "a.s", 'print("one\\n");')
    bad = write(tmp_path / "bad.s", "x = 1;\nx = sqrt(-1);\n")
    c = write(tmp_path / "c.s", 'print("never\\n");')
    rc, out, err = cli([a, bad, c])
    assert rc == 1 and out == "one\n"
    assert err.startswith(f"{bad}:2:5: error: math domain error in sqrt()")


def test_compile_error_in_a_file_runs_nothing_of_it(tmp_path):
    bad = write(tmp_path / "bad.s", 'print("first\\n");\nx = ;\n')
    rc, out, err = cli([bad])
    assert rc == 1 and out == ""
    assert err.startswith(f"{bad}:2:5: error: syntax error: unexpected ';'")


# -------------------------------------------------------------- exit codes

@pytest.mark.parametrize("argv, message", [
    (["--no-such-option"], "unrecognized arguments"),
    (["--frames", "ten", "-"], "--frames takes N or A:B"),
    (["--frames", "-3", "-"], "--frames takes N or A:B"),
    (["--frames", "1:5", "-"], "--frames A:B needs --render"),
    (["--budget", "soon", "-"], "invalid float value"),
    (["--set", "novalue", "-"], "--set takes NAME=VALUE"),
    (["/no/such/file.s"], "no such file: /no/such/file.s"),
    (["--display", "tektronix", "-"], "invalid choice"),
])
def test_usage_errors_exit_2(argv, message):
    rc, out, err = cli(argv)
    assert rc == 2
    assert err.startswith("script: usage error:") and message in err


def test_success_exits_0_and_script_error_exits_1(tmp_path):
    assert cli([write(tmp_path / "ok.s", "x = 1;")])[0] == 0
    assert cli([write(tmp_path / "bad.s", "x = y;")])[0] == 1


def test_help_exits_0():
    proc = subprocess.run([sys.executable, "-m", "script_addon", "--help"], cwd=REPO,
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0 and "--untrusted" in proc.stdout and "--frames" in proc.stdout


def test_exit_codes_of_the_real_process(tmp_path):
    ok = write(tmp_path / "ok.s", 'print("fine\\n");')
    bad = write(tmp_path / "bad.s", "x = 1/0;")
    for argv, code in [([ok], 0), ([bad], 1), (["--frames", "x", ok], 2)]:
        proc = subprocess.run([sys.executable, "-m", "script_addon", *argv], cwd=REPO,
                              capture_output=True, text=True, timeout=60)
        assert proc.returncode == code, proc.stderr
    proc = subprocess.run([sys.executable, "-m", "script_addon", ok], cwd=REPO,
                          capture_output=True, text=True, timeout=60)
    assert proc.stdout == "fine\n"


# ------------------------------------------------------------------ options

def test_frames_bounds_every_play(tmp_path):
    prog = write(tmp_path / "f.s", '''
        script forever(string n;) { print("%s%g ", n, t); }
        play forever("a"); play forever("b"); print("\\n");
    ''')
    rc, out, _ = cli(["--frames", "2", prog])
    assert (rc, out) == (0, "a0 a1 b0 b1 \n")


def test_budget_option(tmp_path):
    prog = write(tmp_path / "loop.s", "x = 0;\nwhile (1) x++;\n")
    t0 = time.monotonic()
    rc, _, err = cli(["--budget", "0.3", prog])
    assert rc == 1 and time.monotonic() - t0 < 1.8
    assert err.startswith(f"{prog}:2:") and "time budget of 0.3 s exceeded" in err


def test_recursion_option(tmp_path):
    prog = write(tmp_path / "rec.s", "function f(real n) { return f(n + 1); }\nx = f(0);\n")
    rc, _, err = cli(["--recursion", "100", prog])
    assert rc == 1 and "recursion too deep (more than 100 nested calls)" in err


def test_untrusted_sh(tmp_path):
    marker = tmp_path / "marker"
    prog = write(tmp_path / "sh.s", f'x = sh("touch {marker}"); x = x + sh("true"); '
                                    'print("%g\\n", x);')
    rc, out, err = cli(["--untrusted", prog])
    assert (rc, out) == (0, "-2\n") and not marker.exists()
    assert err.count("script: warning: sh() is disabled") == 1
    rc, out, err = cli([prog])
    assert (rc, out, err) == (0, "0\n", "") and marker.exists()


def test_sh_output_is_program_output(tmp_path):
    rc, out, _ = cli(["-"], stdin='print("a\\n"); sh("echo from-shell"); print("b\\n");')
    assert (rc, out) == (0, "a\nfrom-shell\nb\n")


# ------------------------------------------------------- user built-ins

USER_MODULE = '''
"""Extra built-ins for a test."""

SCRIPT_BUILTINS = ["triple", "greet", "total", "scaled", "who"]


def triple(x):
    """Three times x."""
    return 3 * x


def greet(name: str) -> str:
    return "hello " + name


def total(*xs):
    return sum(xs)


def scaled(x, k=10):
    return x * k


def who(rt):
    return "trusted" if rt.trusted else "untrusted"


def not_exported(x):
    return x
'''


def test_builtins_option_loads_a_python_module(tmp_path):
    mod = write(tmp_path / "mine.py", USER_MODULE)
    prog = write(tmp_path / "u.s", '''
        print("%g %s %g %g %g %s\\n", triple(2), greet("bob"), total(1, 2, 3), scaled(2),
              scaled(2, 3), who());
    ''')
    rc, out, err = cli(["--builtins", mod, prog])
    assert (rc, out, err) == (0, "6 hello bob 6 20 6 trusted\n", "")


def test_builtins_only_exports_the_listed_names(tmp_path):
    mod = write(tmp_path / "mine.py", USER_MODULE)
    rc, _, err = cli(["--builtins", mod, "-"], stdin="x = not_exported(1);")
    assert rc == 1 and "undeclared function 'not_exported'" in err


def test_builtins_arity_is_checked(tmp_path):
    mod = write(tmp_path / "mine.py", USER_MODULE)
    rc, _, err = cli(["--builtins", mod, "-"], stdin="x = triple(1, 2);")
    assert rc == 1 and err.startswith("<stdin>:1:5: error: built-in 'triple' takes 1 argument")


def test_builtins_are_not_loaded_when_untrusted(tmp_path):
    mod = write(tmp_path / "mine.py", USER_MODULE + "\nopen(%r, 'w').close()\n"
                % str(tmp_path / "imported"))
    prog = write(tmp_path / "u.s", 'print("%g\\n", triple(2));')
    rc, out, err = cli(["--untrusted", "--builtins", mod, prog])
    assert rc == 1 and out == ""
    assert "not loading Python built-ins" in err and "undeclared function 'triple'" in err
    assert not (tmp_path / "imported").exists()     # the module was never executed


def test_failing_user_builtin_is_a_script_error(tmp_path):
    mod = write(tmp_path / "bad.py", "def boom(x):\n    return 1 / 0\n")
    rc, _, err = cli(["--builtins", mod, "-"], stdin="x = 1;\ny = boom(2);\n")
    assert rc == 1
    assert err.startswith("<stdin>:2:5: error: Python built-in 'boom' failed: ZeroDivisionError")
    assert "Traceback" not in err


def test_broken_user_module_is_reported(tmp_path):
    mod = write(tmp_path / "broken.py", "def f(:\n")
    rc, _, err = cli(["--builtins", mod, "-"], stdin="x = 1;")
    assert rc == 1 and "Python syntax error in built-ins" in err and str(mod) in err


def test_script_path_auto_loads_script_builtins(tmp_path, monkeypatch):
    lib = tmp_path / "lib"
    lib.mkdir()
    write(lib / "script_builtins.py", "def plus100(x):\n    return x + 100\n")
    prog = write(tmp_path / "p.s", 'print("%g\\n", plus100(1));')
    monkeypatch.setenv("SCRIPT_PATH", str(lib))
    assert cli([prog])[:2] == (0, "101\n")
    rc, out, err = cli(["--untrusted", prog])
    assert rc == 1 and "not loading Python built-ins" in err


def test_program_folder_script_builtins_is_loaded(tmp_path, monkeypatch):
    monkeypatch.delenv("SCRIPT_PATH", raising=False)
    prog_dir = tmp_path / "prog"
    prog_dir.mkdir()
    write(prog_dir / "script_builtins.py", "def seven():\n    return 7\n")
    prog = write(prog_dir / "p.s", 'print("%g\\n", seven());')
    other = write(tmp_path / "q.s", 'print("%g\\n", seven() * 2);')
    # loaded once for the folder, then known to the rest of the session
    assert cli([prog, other])[:2] == (0, "7\n14\n")
    rc, _, err = cli(["--untrusted", prog])
    assert rc == 1 and "undeclared function 'seven'" in err


# ------------------------------------------------------------------ signals

def _start(src, tmp_path):
    prog = tmp_path / "sig.s"
    prog.write_text(textwrap.dedent(src))
    env = dict(os.environ, PYTHONUNBUFFERED="1")
    proc = subprocess.Popen([sys.executable, "-m", "script_addon", str(prog)], cwd=REPO,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    line = proc.stdout.readline()
    assert line == "ready\n", (line, proc.stderr.read() if proc.poll() is not None else "")
    return proc


def _finish(proc):
    try:
        out, err = proc.communicate(timeout=30)
    except subprocess.TimeoutExpired:
        proc.kill()
        raise
    return proc.returncode, out, err


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_a_signal_makes_interrupt_true_during_a_play(tmp_path, sig):
    proc = _start('''
        script wait() {
            on (t == 0) print("ready\\n");
            if (interrupt()) { print("interrupted %g %g\\n", interrupt(), intr()); stop; }
        }
        play wait();
        print("after the play\\n");
    ''', tmp_path)
    os.kill(proc.pid, sig)
    rc, out, err = _finish(proc)
    assert (rc, out, err) == (0, "interrupted 1 1\nafter the play\n", "")


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_a_second_signal_ends_the_program(tmp_path, sig):
    proc = _start('''
        script stubborn() {
            on (t == 0) print("ready\\n");
            on (intr()) print("seen\\n");
        }
        play stubborn();
        print("after the play\\n");
    ''', tmp_path)
    os.kill(proc.pid, sig)
    deadline = time.monotonic() + 20
    line = proc.stdout.readline()
    assert line == "seen\n" and time.monotonic() < deadline
    os.kill(proc.pid, sig)
    rc, out, err = _finish(proc)
    assert (rc, out) == (128 + sig, ""), err
    assert err == "script: interrupted\n"


def test_a_second_sigint_ends_the_program_even_in_a_runaway_cycle(tmp_path):
    proc = _start('''
        script spin() { print("ready\\n"); while (1) ; }
        play spin();
        print("after the play\\n");
    ''', tmp_path)
    os.kill(proc.pid, signal.SIGINT)
    time.sleep(0.3)
    os.kill(proc.pid, signal.SIGINT)
    rc, out, err = _finish(proc)
    assert (rc, out) == (130, ""), err
    assert "Traceback" not in err


def test_interrupt_resets_at_the_next_play(tmp_path):
    proc = _start('''
        script first() { on (t == 0) print("ready\\n"); if (intr()) stop; }
        script second() { print("second sees %g\\n", intr()); stop; }
        play first();
        play second();
    ''', tmp_path)
    os.kill(proc.pid, signal.SIGINT)
    rc, out, _ = _finish(proc)
    assert (rc, out) == (0, "second sees 0\n")


def test_render_without_bpy_is_a_usage_error(tmp_path):
    # a Python without Blender's bpy module (as .venv-pure is): --render says
    # what it needs instead of a traceback; the terminal still runs
    prog = tmp_path / "p.s"
    prog.write_text('print("ran\\n");\n')
    code = textwrap.dedent(f"""
        import sys
        sys.modules["bpy"] = None            # as if bpy were not installed
        from script_addon.cli import main
        print("render", main([{str(prog)!r}, "--render", {str(tmp_path / "out")!r}]))
        print("plain", main([{str(prog)!r}]))
    """)
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                            cwd=Path(__file__).resolve().parent.parent, timeout=60)
    assert "render 2" in result.stdout and "plain 0" in result.stdout, result.stderr
    assert "ran" in result.stdout
    assert "script: usage error: --render needs Blender's bpy module" in result.stderr
    assert "Traceback" not in result.stderr
    assert not (tmp_path / "out").exists()
