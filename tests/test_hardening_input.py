"""Issue 15, bad input: odd values, options and built-in arguments end as Script
errors (or usage errors), never as Python's words or reprs."""

import io
import textwrap

import pytest

from script_addon.cli import main
from script_addon.errors import ScriptError
from script_addon.runtime.interp import Runtime


def cli(argv, stdin=""):
    out, err = io.StringIO(), io.StringIO()
    rc = main(list(argv), stdin=io.StringIO(stdin), stdout=out, stderr=err)
    return rc, out.getvalue(), err.getvalue()


def run(src, **kw):
    out = []
    rt = Runtime(out=out.append, **kw)
    rt.run_source(textwrap.dedent(src), "t.s")
    return "".join(out)


def error_of(src, **kw):
    with pytest.raises(ScriptError) as info:
        run(src, **kw)
    return info.value


@pytest.mark.parametrize("code", ["55296", "57343", "0/0 + 1e308*10 - 1e308*10"])
def test_percent_c_of_a_non_character_is_a_script_error(code):
    src = f'x = {code};\nprint("%c", x);' if "/" not in code else \
        'x = 1e308 * 10 - 1e308 * 10;\nprint("%c", x);'
    err = error_of(src)
    assert err.line == 2 and "%c" in err.message
    assert "domain" not in err.message


def test_percent_c_of_a_character_code_still_prints_it():
    assert run('print("%c%c", 72, 105);') == "Hi"


@pytest.mark.parametrize("decl,value", [("event e;", "e"), ("track k;", "k"),
                                        ("event e;\nscript s() { stop; }", "e")])
def test_percent_s_of_an_event_or_track_is_a_script_error(decl, value):
    err = error_of(f'{decl}\nprint("%s", {value});')
    assert "print: %s needs a string or a number" in err.message
    assert "None" not in err.message and "<" not in err.message


def test_percent_s_of_a_started_event_never_shows_a_python_repr():
    for _ in range(2):       # the same program says the same thing twice in a session
        err = error_of('''
            event e;
            script kid() { }
            script s() { e = start kid(); print("%s", e); stop; }
            play s();
        ''')
        assert "not an event" in err.message and "#" not in err.message


def test_stop_of_a_string_result_is_a_script_error():
    err = error_of('''
        function f(real x) { if (x) return "no"; return 0; }
        script s() { stop f(1); }
        play s();
    ''')
    assert err.line == 3 and "expected an event, got a string" in err.message


@pytest.mark.parametrize("value", ["nan", "inf", "-inf", "1e999"])
def test_set_of_a_non_finite_menu_choice_is_a_script_error(tmp_path, value):
    prog = tmp_path / "m.s"
    prog.write_text('x = menu("m", "a|b|c");\nprint("%g\\n", x);\n')
    rc, out, err = cli([f"--set=m={value}", str(prog)])
    assert rc == 1 and "m.s:1:" in err and "menu 'm'" in err
    assert "domain" not in err and "too large" not in err


@pytest.mark.parametrize("value", ["nan", "inf", "-inf"])
def test_a_slider_never_returns_a_value_outside_its_range(tmp_path, value):
    prog = tmp_path / "s.s"
    prog.write_text('x = slider("s", 2, 5);\nprint("%g\\n", x);\n')
    rc, out, err = cli([f"--set=s={value}", str(prog)])
    assert rc == 1 and "s.s:1:" in err and "finite" in err and "nan" not in out


def test_a_slider_with_a_nan_range_is_a_script_error():
    err = error_of('x = 1e308 * 10 - 1e308 * 10;\ny = slider("s", x, 5);')
    assert err.line == 2 and "finite" in err.message


@pytest.mark.parametrize("args", [
    ["--recursion", "99999999999999999999"], ["--recursion", "0"], ["--recursion", "-5"],
    ["--budget", "nan"], ["--budget", "inf"], ["--budget", "-1"], ["--budget", "1e300"],
    ["--frames", "x"],
])
def test_impossible_limits_are_usage_errors(tmp_path, args):
    prog = tmp_path / "a.s"
    prog.write_text("x = 1;\n")
    rc, out, err = cli(args + [str(prog)])
    assert rc == 2 and err.startswith("script: usage error: "), err
    assert "Traceback" not in err


@pytest.mark.parametrize("pattern", ["%", "f%q.xbm", "f%d%s.xbm"])
def test_a_vs100_output_pattern_that_names_no_frame_is_a_usage_error(tmp_path, pattern):
    """(Found by the long fuzz run: the error had no FILE:LINE:COL.)"""
    prog = tmp_path / "v.s"
    prog.write_text("initdisplay();\nflushdisplay();\n")
    for args in (["--display", "vs100", f"--output={pattern}", str(prog)],
                 ["--display", "vs100", f"--output={pattern}", "-"]):
        rc, _, err = cli(args, stdin=prog.read_text())
        assert rc == 2, err
        assert err.startswith("script: usage error: --output: vs100: bad frame file "
                              f"pattern {pattern!r}"), err
    rc, _, err = cli(["--display", "vs100", f"--output={tmp_path}/f%03d.xbm", str(prog)])
    assert rc == 0 and (tmp_path / "f001.xbm").is_file(), err


@pytest.mark.parametrize("name,text", [("b.txt", "def f(): return 1\n"),
                                       ("folder", None), ("missing.py", None)])
def test_builtins_that_are_not_a_python_module_are_usage_errors(tmp_path, name, text):
    f = tmp_path / name
    if text is not None:
        f.write_text(text)
    elif name == "folder":
        f.mkdir()
    prog = tmp_path / "a.s"
    prog.write_text("x = 1;\n")
    rc, out, err = cli(["--builtins", str(f), str(prog)])
    assert rc == 2 and "--builtins" in err and "Traceback" not in err


@pytest.mark.parametrize("body", ["SCRIPT_BUILTINS = ['nothere']\n",
                                  "SCRIPT_BUILTINS = 'f'\ndef f(): return 1\n",
                                  "SCRIPT_BUILTINS = 7\n",
                                  "x = 3\nSCRIPT_BUILTINS = ['x']\n"])
def test_bad_script_builtins_lists_are_script_errors(tmp_path, body):
    f = tmp_path / "lib.py"
    f.write_text(body)
    prog = tmp_path / "a.s"
    prog.write_text("x = 1;\n")
    rc, out, err = cli(["--builtins", str(f), str(prog)])
    assert rc == 1 and err.startswith(f"{f}: error: SCRIPT_BUILTINS"), err


def test_a_large_recursion_limit_works():
    src = "function f(real n) { if (n == 0) return 0; return 1 + f(n - 1); }\n" \
          'print("%g", f(20000));'
    assert run(src, recursion_limit=30000) == "20000"
