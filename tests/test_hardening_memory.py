"""Issue 15, memory and disk: what a program holds and what its display writes
are budgeted; past a budget the program stops with a Script error at the line
that asked for more, and the session goes on."""

import io
import os
import sys
import textwrap

import pytest

from script_addon.builtins.registry import Builtin, parse_sig
from script_addon.cli import main
from script_addon.errors import ScriptError
from script_addon.memory import Budget, parse_size
from script_addon.runtime.interp import Runtime

MiB = 1 << 20


def cli(argv):
    out, err = io.StringIO(), io.StringIO()
    rc = main(list(argv), stdin=io.StringIO(""), stdout=out, stderr=err)
    return rc, out.getvalue(), err.getvalue()


def runtime(memory=MiB, **options):
    out = []
    return Runtime(out=out.append, options=dict(memory=memory, **options)), out


def error_of(rt, src):
    with pytest.raises(ScriptError) as info:
        rt.run_source(textwrap.dedent(src).lstrip("\n"), "m.s")
    return info.value


def test_global_arrays_are_counted_at_their_declaration():
    rt, _ = runtime(memory=100 * MiB)
    err = error_of(rt, '''
        real a[1000000];
        real b[1000000];
    ''')
    assert "memory budget of 100 MiB exceeded by array 'b'" in err.message
    assert (err.file, err.line, err.col) == ("m.s", 2, 6)
    rt.run_source("real b[10];\nb[3] = 1;\n", "again.s")    # the session goes on
    assert rt.globals["b"][3] == 1.0


def test_a_track_that_grows_without_end_stops_at_the_budget():
    rt, _ = runtime()
    err = error_of(rt, '''
        track k;
        for (i = 0; ; i++) tkinsert(k, i, 1, 2, 3);
    ''')
    assert err.line == 2 and "memory budget of 1 MiB exceeded by track 'k'" in err.message
    assert "--memory" in err.message
    assert rt.memory.used <= MiB
    rt.run_source('tkdelete(k, 0);\nprint("%g", tkkey(k));', "after.s")   # goes on


def test_marks_given_back_are_budget_again():
    rt, out = runtime()
    rt.run_source(textwrap.dedent('''
        track k;
        for (i = 0; i < 50000; i++) { tkinsert(k, i, 1); tkdelete(k, i); }
        print("%g", i);
    '''), "m.s")
    assert out == ["50000"] and rt.memory.used == 0


def test_an_event_tree_that_doubles_every_cycle_stops_at_the_budget():
    rt, _ = runtime()
    err = error_of(rt, '''
        script s() { if (t == 1) { start s(); start s(); } }
        play s();
    ''')
    assert err.line == 1 and "exceeded by starting script s" in err.message
    assert err.context.startswith("in script s")


def test_stopped_instances_are_budget_again():
    rt, out = runtime()
    rt.run_source(textwrap.dedent('''
        script kid() { stop; }
        script s() real j; { for (j = 0; j < 20; j++) start kid(); if (t == 3) stop; }
        for (i = 0; i < 300; i++) play s();
        print("done");
    '''), "m.s")
    assert out == ["done"] and rt.memory.used == 0


def test_plays_cut_short_by_frames_hold_nothing_afterwards():
    rt, out = runtime(frames=2)
    rt.run_source("script s() { if (t == 1) start s(); }\nscript r() { if (t == 0) start s(); }\n"
                  "for (i = 0; i < 3000; i++) play r();\nprint(\"ok\");", "m.s")
    assert out == ["ok"] and rt.memory.used == 0


def test_lines_drawn_without_end_stop_at_the_budget():
    rt, _ = runtime(display="none")
    err = error_of(rt, '''
        initdisplay();
        for (;;) displayline(0, 0, 100, 100);
    ''')
    assert err.line == 2 and "exceeded by the lines on the display" in err.message


def test_a_cleared_screen_is_budget_again():
    rt, out = runtime(display="regis", output=os.devnull, output_limit=0)
    rt.run_source(textwrap.dedent('''
        initdisplay();
        for (i = 0; i < 40000; i++) { displayline(0, 0, i % 600, 100); cleardisplay(); }
        print("%g", i);
    '''), "m.s")
    assert out == ["40000"]
    rt.close()


@pytest.mark.parametrize("display,output", [("vs100", "frames"), ("regis", "o.rgs")])
def test_display_output_stops_at_the_output_limit(tmp_path, display, output):
    prog = tmp_path / "f.s"
    prog.write_text("initdisplay();\ndisplayline(0, 0, 100, 100);\nfor (;;) flushdisplay();\n")
    target = tmp_path / output
    rc, out, err = cli(["--display", display, "--output", str(target), "--budget", "300",
                        "--output-limit", "2M", str(prog)])   # not the time budget, under load
    assert rc == 1 and f"{prog}:3:10: error: display output limit of 2 MiB" in err
    assert "--output-limit" in err and "Traceback" not in err
    size = sum(f.stat().st_size for f in tmp_path.rglob("*") if f.is_file() and f != prog)
    assert MiB < size <= 2 * MiB                # a VS100 frame is 734505 bytes


def test_the_memory_option(tmp_path):
    prog = tmp_path / "t.s"
    prog.write_text("track k;\nfor (i = 0; i < 20000; i++) tkinsert(k, i, 1);\n"
                    'print("%g\\n", i);\n')
    assert cli(["--memory", "1M", str(prog)])[0] == 1
    assert cli(["--memory", "0", str(prog)])[:2] == (0, "20000\n")
    assert cli(["--memory", "64M", str(prog)])[:2] == (0, "20000\n")
    for bad in ("lots", "-1", "1X", "nan", "99999999999T"):
        rc, _, err = cli(["--memory", bad, str(prog)])
        assert rc == 2 and "--memory takes a size" in err
    rc, _, err = cli(["--output-limit", "x", str(prog)])
    assert rc == 2 and "--output-limit takes a size" in err


def test_sizes():
    assert parse_size("0") == 0 and parse_size("1G") == 1 << 30
    assert parse_size("512M") == 512 * MiB and parse_size("2KiB") == 2048
    assert parse_size("1.5k") == 1536 and parse_size("100") == 100
    b = Budget(100)
    b.hold("a", 60, "a")
    with pytest.raises(ScriptError):
        b.hold("b", 50, "b")
    b.hold("a", 10, "a")                      # fewer is always allowed
    b.hold("b", 50, "b")
    assert b.used == 60


def test_python_running_out_of_memory_is_a_script_error_at_the_call():
    rt, _ = runtime()

    def greedy():
        raise MemoryError()
    rt.add_builtin(Builtin("greedy", "", "", greedy, "user", "r", False, parse_sig("")))
    err = error_of(rt, "x = 1;\nx = greedy();")
    assert err.line == 2 and err.message.startswith("out of memory")


def test_a_string_grown_by_a_python_builtin_stops_at_its_bound(tmp_path):
    lib = tmp_path / "grow.py"
    lib.write_text("def twice(s: str) -> str:\n    return s + s\n")
    prog = tmp_path / "g.s"
    prog.write_text('string s;\ns = "ab";\nfor (;;) s = twice(s);\n')
    rc, out, err = cli(["--builtins", str(lib), str(prog)])
    assert rc == 1 and f"{prog}:3:14: error: Python built-in 'twice' returned a string" in err


def test_a_string_that_doubles_stops_at_the_budget_on_its_line():
    rt, _ = runtime(memory=16 * MiB)
    err = error_of(rt, '''
        string s;
        s = "ab";
        for (;;) s = strcat(s, s);
    ''')
    assert (err.line, err.col) == (3, 14)
    assert "memory budget of 16 MiB exceeded by the string strcat() made" in err.message
    rt.run_source('s = "ok";\nprint("%s", s);', "again.s")     # the session goes on
    assert rt.memory.used < 16 * MiB


def test_strings_kept_in_an_array_count_until_the_budget():
    rt, _ = runtime(memory=16 * MiB)
    err = error_of(rt, '''
        string a[100000];
        for (i = 0; ; i++) a[i] = sprintf("%400s%g", "x", i);
    ''')
    assert err.line == 2 and "exceeded by the string sprintf() made" in err.message
    assert rt.globals["i"] > 10000                    # about 16 MiB of 450-byte strings


def test_strings_given_back_are_budget_again():
    rt, out = runtime()
    rt.run_source(textwrap.dedent('''
        string s;
        for (i = 0; i < 50000; i++) s = strcat(sprintf("%1000s", "y"), "z");
        print("%g", strlen(s));
    '''), "m.s")
    assert out == ["1001"]
    rt.memory.sweep()
    assert rt.memory.kept == rt.memory.used == sys.getsizeof(rt.globals["s"])


def test_short_strings_cost_nothing_of_their_own():
    rt, out = runtime()
    rt.run_source('string s;\nfor (i = 0; i < 1000; i++) s = strcat("a", substr("bcd", 1, 1));\n'
                  'print("%s", s);', "m.s")
    assert out == ["ac"] and rt.memory.used == rt.memory.kept == 0


def test_a_function_local_array_in_a_recursion_stops_at_its_declaration():
    rt, _ = runtime(memory=16 * MiB)
    err = error_of(rt, '''
        function f(real n)
        real a[100000];
        {
            a[0] = n;
            return f(n + 1);
        }
        f(0);
    ''')
    assert (err.line, err.col) == (2, 6)
    assert "exceeded by a local array of 100000 elements" in err.message
    rt.run_source('print("%g", 1);', "again.s")


def test_local_arrays_given_back_are_budget_again():
    rt, out = runtime(memory=16 * MiB)
    rt.run_source(textwrap.dedent('''
        function g(real n)
        real a[10000];
        {
            a[1] = n;
            return a[1];
        }
        for (i = 0; i < 3000; i++) g(i);              /* 2.4 GB made, one at a time */
        print("%g", g(i));
    '''), "m.s")
    assert out == ["3000"]
    rt.memory.sweep()
    assert rt.memory.used == 0


def test_a_script_local_array_counts_in_each_instance():
    rt, _ = runtime(memory=16 * MiB)
    err = error_of(rt, '''
        script s()
        real a[100000];
        {
            if (t == 0) start s();
        }
        play s();
    ''')
    assert (err.line, err.col) == (2, 6) and err.context.startswith("in script s")
    assert "exceeded by a local array of 100000 elements" in err.message


def test_a_long_string_from_a_python_builtin_is_counted(tmp_path):
    lib = tmp_path / "grow.py"
    lib.write_text("def twice(s: str) -> str:\n    return s + s\n")
    prog = tmp_path / "g.s"
    prog.write_text('string s;\ns = "ab";\nfor (;;) s = twice(s);\n')
    rc, out, err = cli(["--memory", "4M", "--builtins", str(lib), str(prog)])
    assert rc == 1 and f"{prog}:3:14: error: memory budget of 4 MiB exceeded by the " \
                       "string twice() made" in err


def test_kept_objects_are_swept_by_their_references():
    b = Budget(1000)
    kept = [b.keep(dict.fromkeys(range(3)), 300, "x") for _ in range(3)]
    with pytest.raises(ScriptError, match="exceeded by y"):
        b.keep({}, 300, "y")
    kept.pop()                                # one given back: swept on demand
    b.keep({}, 300, "y")
    assert b.used == b.kept == 900
    b.keep(kept[0], 300, "again")             # kept once however often it is made
    assert b.used == 900


def test_growing_strings_and_local_arrays_in_the_terminal(tmp_path):
    prog = tmp_path / "grow.s"
    prog.write_text('string s;\ns = "ab";\nfor (;;) s = strcat(s, s);\n')
    rc, _, err = cli(["--memory", "8M", str(prog)])
    assert rc == 1 and err.startswith(f"{prog}:3:14: error: memory budget of 8 MiB exceeded "
                                      "by the string strcat() made (raise it with --memory)")
    assert "Traceback" not in err
    prog.write_text("function f(real n)\nreal a[50000];\n{ a[1] = n; return f(n + 1); }\n"
                    "f(0);\n")
    rc, _, err = cli(["--memory", "8M", str(prog)])
    assert rc == 1 and err.startswith(f"{prog}:2:6: error: memory budget of 8 MiB exceeded "
                                      "by a local array of 50000 elements")
