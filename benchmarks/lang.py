"""Language benchmark: Script against equivalent hand-written Python.

Run from the repository root:  python benchmarks/lang.py

Prints, measured in this run, the time of each workload (this process's CPU
time, best of 5) in Script (compiled, runaway guard on) and in hand-written
Python, and their ratio:
  * a numeric loop of 10^6 iterations (target <= 1.5x)
  * issue 19's loop at top level, over globals,
    ``for (i = 0; i < 3e6; i++) s = s + i*0.5 - s/3;``, alone and in a
    program that plays after it (the top level lowered to a resumable state
    machine, SPEC §6), against the same loop written in a Python function
    (target <= 1.2x, issue 19; the loop holds the globals in Python locals
    while it runs, lang/promote.py); the ratios to the loop over Python
    module globals and to a ``for i in range(...)`` loop are printed too
  * recursive fib(25) (target <= 1.5x)
  * 10,000 concurrent script instances for 100 cycles, against hand-written
    Python objects with the same per-instance t bookkeeping and body
    (target <= 1.3x, issue 19)
  * vector arithmetic in a loop of 10^5 iterations, against the same in Python
    with tuples written out per component (target <= 1.5x)
  * array element reads and writes in a loop of 10^5 iterations, against the
    same loop on a Python list; Script's numbers are doubles, so Python indexes
    with int(j) (target <= 1.5x; the ratio to an int counter is printed too)
  * string built-ins (strcat, substr, sprintf) in a loop of 10^5, short and
    long (kept by the memory budget) results, and 10^4 calls of a function
    with a local array of 100 elements, against the same in Python (no
    target: the memory budget's cost, compared before and after a change)
and the parse + compile rate of a generated 10,000-line program (target at
least 20,000 lines per second of this process's CPU time; the wall time is
printed too), the CPU time of its stages (lexing, parsing, checking +
generating, CPython's compile(): no target, the last is a floor) and the
memory compiling it costs, the peak
over its syntax tree per statement, measured with tracemalloc (target at most
1 KB per statement; the syntax tree's own bytes per statement are printed too).
"""

from __future__ import annotations

import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from timing import best as _best  # noqa: E402  (benchmarks/timing.py)
from script_addon.runtime.interp import Runtime  # noqa: E402

REPEAT = 5


def best(fn, repeat=REPEAT):
    """The best of ``repeat`` runs in this process's CPU time: every workload
    is one thread's work, and on a shared machine the wall clock also counts
    the other processes' turns (one of them in a best of three made the
    10,000 instances print 1.6x once, against 1.17-1.19x run after run)."""
    return _best(fn, repeat, clock=time.process_time)


# ---------------------------------------------------------------- workloads
LOOP_S = """
function loop(real n) real i, s; {
    s = 0;
    for (i = 0; i < n; i++) s = s + i * 0.5;
    return s;
}
"""


def loop_py(n):
    s = 0.0
    i = 0.0
    while i < n:
        s = s + i * 0.5
        i += 1.0
    return s


FIB_S = """
function fib(real n) {
    if (n < 2) return n;
    return fib(n - 1) + fib(n - 2);
}
"""


def fib_py(n):
    if n < 2.0:
        return n
    return fib_py(n - 1.0) + fib_py(n - 2.0)


TOP_S = "real i, s;\ns = 0;\nfor (i = 0; i < 3e6; i++) s = s + i*0.5 - s/3;\n"
TOP_PLAY_S = TOP_S + "script once() { stop; }\nplay once();\ns = s + 1;\n"
TOP_PY = """
def top():
    s = 0.0
    i = 0.0
    while i < 3e6:
        s = s + i*0.5 - s/3
        i += 1.0
    return s


def top_range():
    s = 0.0
    for i in range(3000000):
        s = s + i*0.5 - s/3
    return s


def top_globals():
    global i, s
    s = 0.0
    i = 0.0
    while i < 3e6:
        s = s + i*0.5 - s/3
        i += 1.0
"""


EVENTS_S = """
real total;
script worker(real k) real x; {
    x = x + k * t;
    total = total + 1;
    if (t == 99) stop;
}
script boss() real i; {
    on (t == 0) for (i = 0; i < 10000; i++) start worker(i);
    if (t == 100) stop;
}
"""


class Worker:
    __slots__ = ("k", "x", "t", "dead")

    def __init__(self, k):
        self.k, self.x, self.t, self.dead = k, 0.0, 0.0, False

    def step(self, g):
        self.x = self.x + self.k * self.t
        g["total"] = g["total"] + 1.0
        if self.t == 99.0:
            self.dead = True
        self.t += 1.0


def events_py():
    g = {"total": 0.0}
    workers = []
    for t in range(101):
        if t == 0:
            workers = [Worker(float(i)) for i in range(10000)]
        for w in workers:
            if not w.dead:
                w.step(g)
        workers = [w for w in workers if not w.dead]
    return g["total"]


VECTOR_S = """
function vecloop(real n) real i; vector p, v, g; {
    p = vec(0, 0, 10); v = vec(0.5, 0.25, 1); g = vec(0, 0, -0.01);
    for (i = 0; i < n; i++) {
        v += g;
        p = p + v * 0.04;
        if (p.z < 0) v.z = -v.z;
    }
    return p.x + p.y + p.z;
}
"""


def vecloop_py(n):
    p = (0.0, 0.0, 10.0)
    v = (0.5, 0.25, 1.0)
    g = (0.0, 0.0, -0.01)
    i = 0.0
    while i < n:
        v = (v[0] + g[0], v[1] + g[1], v[2] + g[2])
        p = (p[0] + v[0] * 0.04, p[1] + v[1] * 0.04, p[2] + v[2] * 0.04)
        if p[2] < 0:
            v = (v[0], v[1], -v[2])
        i += 1.0
    return p[0] + p[1] + p[2]


ARRAY_S = """
real buf[1000];
function arrloop(real n) real k, j, s; {
    s = 0;
    for (k = 0; k < n; k++)
        for (j = 0; j < 1000; j++) {
            buf[j] = buf[j] * 0.5 + j;
            s = s + buf[j];
        }
    return s;
}
"""


def arrloop_py(n, buf):
    """The same loop in Python on a list: numbers are doubles, as in Script
    (and in loop_py), so the list is indexed with int(j)."""
    s = 0.0
    k = 0.0
    while k < n:
        j = 0.0
        while j < 1000.0:
            x = int(j)
            buf[x] = buf[x] * 0.5 + j
            s = s + buf[x]
            j = j + 1.0
        k += 1.0
    return s


def arrloop_int_py(n, buf):
    """Idiomatic Python: an int counter (for information, no target)."""
    s = 0.0
    k = 0.0
    while k < n:
        j = 0
        while j < 1000:
            buf[j] = buf[j] * 0.5 + j
            s = s + buf[j]
            j += 1
        k += 1.0
    return s


STRLOCAL_S = """
function strloop(real n) real k; string s; {
    for (k = 0; k < n; k++)
        s = strcat(substr("abcdef", 1, 3), sprintf("%g", k));
    return strlen(s);
}
function longloop(real n) real k; string s; {
    for (k = 0; k < n; k++)
        s = sprintf("%300s%g", "x", k);
    return strlen(s);
}
function cell(real n) real a[100]; {
    a[5] = n;
    return a[5];
}
function localloop(real n) real k, s; {
    s = 0;
    for (k = 0; k < n; k++) s = s + cell(k);
    return s;
}
"""


def strloop_py(n):
    k = 0.0
    while k < n:
        s = "".join(("abcdef"[1:4], "%g" % k))
        k += 1.0
    return float(len(s))


def longloop_py(n):
    k = 0.0
    while k < n:
        s = "%300s%g" % ("x", k)
        k += 1.0
    return float(len(s))


def localloop_py(n):
    def cell(x):
        a = dict.fromkeys([float(i) for i in range(100)], 0.0)
        a[5.0] = x
        return a[5.0]
    s = k = 0.0
    while k < n:
        s = s + cell(k)
        k += 1.0
    return s


def generated_program(lines=10000):
    out = ["real a, b, c; track px;"]
    n = 1
    fn = 0
    while n < lines:
        out.append(f"function f{fn}(real x, y; string s;) real u, v; {{")
        out.append("    u = x * 2 + y / 3 - 1;")
        out.append("    if (u > 10 && v <= 3) v = sin(u) ^ 2; else v = -u;")
        out.append("    for (u = 0; u < 3; u++) { v += u; }")
        out.append("    return v;")
        out.append("}")
        out.append(f"a = f{fn}(b, c, \"name\") + {fn};")
        out.append("b = a * (c + 1) % 7;")
        out.append("print(\"%g\\n\", a);")
        n += 9
        fn += 1
    return "\n".join(out) + "\n"


def main():
    rt = Runtime(out=lambda s: None)
    rt.run_source(LOOP_S + FIB_S, "bench.s")
    loop_s = rt.G["f_loop"]
    fib_s = rt.G["f_fib"]

    def guarded(fn, *args):
        return lambda: rt.call_guarded(fn, *args)

    assert loop_s(10.0) == loop_py(10.0) and fib_s(15.0) == fib_py(15.0)
    rows = []
    t_s = best(guarded(loop_s, 1e6))
    t_p = best(lambda: loop_py(1e6))
    rows.append(("numeric loop 10^6", t_s, t_p, 1.5))
    t_s = best(guarded(fib_s, 25.0))
    t_p = best(lambda: fib_py(25.0))
    rows.append(("recursive fib(25)", t_s, t_p, 1.5))

    def top_level(src):
        top_rt = Runtime(out=lambda s: None)
        top_rt.compile(src, "top.s")      # the symbols, once
        unit = top_rt.compile(src, "top.s")
        run = lambda: (top_rt._install(unit), top_rt._exec_unit())  # noqa: E731
        run()
        assert top_rt.G["v_s"] - ("play" in src) == g["top"](), "not the same loop"
        return run

    g = {}
    exec(compile(TOP_PY, "top.py", "exec"), g)
    t_p = best(g["top"])
    t_top = best(top_level(TOP_S))
    rows.append(("top-level loop 3e6 (globals)", t_top, t_p, 1.2))
    rows.append(("  same, a play after it", best(top_level(TOP_PLAY_S)), t_p, 1.2))
    rows.append(("  (Python over module globals)", t_top, best(g["top_globals"]), None))
    rows.append(("  (Python, for i in range)", t_top, best(g["top_range"]), None))

    ev = Runtime(out=lambda s: None)
    ev.run_source(EVENTS_S, "events.s")

    def events_script():
        ev.G["v_total"] = 0.0
        ev.run_source("play boss();", "play.s")
        assert ev.G["v_total"] == 1e6, ev.G["v_total"]

    t_s = best(events_script)
    t_p = best(events_py)
    assert events_py() == 1e6
    rows.append(("10,000 instances x 100 cycles", t_s, t_p, 1.3))

    vr = Runtime(out=lambda s: None)
    vr.run_source(VECTOR_S + ARRAY_S, "data.s")
    vec_s, arr_s = vr.G["f_vecloop"], vr.G["f_arrloop"]
    assert vec_s(1000.0) == vecloop_py(1000.0)
    t_s = best(lambda: vr.call_guarded(vec_s, 1e5))
    t_p = best(lambda: vecloop_py(1e5))
    rows.append(("vector arithmetic loop 10^5", t_s, t_p, 1.5))

    def arr_script():
        vr.G["v_buf"].update(dict.fromkeys(vr.G["v_buf"], 0.0))
        return vr.call_guarded(arr_s, 100.0)

    assert arr_script() == arrloop_py(100.0, [0.0] * 1000)
    t_s = best(arr_script)
    t_p = best(lambda: arrloop_py(100.0, [0.0] * 1000))
    rows.append(("array element loop 10^5", t_s, t_p, 1.5))
    t_i = best(lambda: arrloop_int_py(100.0, [0.0] * 1000))
    rows.append(("  (same, Python with an int counter)", t_s, t_i, None))

    sr = Runtime(out=lambda s: None)
    sr.run_source(STRLOCAL_S, "strings.s")
    for name, fn, py, n in (("string built-ins loop 10^5", "strloop", strloop_py, 1e5),
                            ("  long strings (counted) 10^5", "longloop", longloop_py, 1e5),
                            ("local array calls 10^4", "localloop", localloop_py, 1e4)):
        f = sr.G["f_" + fn]
        assert f(100.0) == py(100.0)
        rows.append((name, best(lambda: sr.call_guarded(f, n)), best(lambda: py(n)), None))

    print(f"{'workload':34s} {'Script':>9s} {'Python':>9s} {'ratio':>7s} {'target':>7s}")
    for name, ts, tp, target in rows:
        ratio = ts / tp
        if target is None:
            print(f"{name:34s} {ts * 1e3:8.1f}ms {tp * 1e3:8.1f}ms {ratio:6.2f}x      -")
            continue
        flag = "ok" if ratio <= target else "OVER"
        print(f"{name:34s} {ts * 1e3:8.1f}ms {tp * 1e3:8.1f}ms {ratio:6.2f}x {target:5.1f}x  {flag}")

    src = generated_program()
    nlines = src.count("\n")

    def parse_compile():
        Runtime(out=lambda s: None).compile(src, "gen.s")

    t = _best(parse_compile, 3)                  # wall clock
    cpu = best(parse_compile, 3)
    rate = nlines / cpu
    flag = "ok" if rate >= 20000 else "OVER"
    print(f"parse + compile of {nlines} lines: {cpu * 1e3:.0f} ms CPU ({t * 1e3:.0f} ms wall), "
          f"{rate:,.0f} lines/s of CPU time (target >= 20,000 lines/s)  {flag}")
    lex, parsing, generating, cpython = compile_stages(src)
    print(f"  its stages, CPU: lexing {lex * 1e3:.0f} ms, parsing {parsing * 1e3:.0f} ms more, "
          f"checking + generating {generating * 1e3:.0f} ms, CPython's compile() "
          f"{cpython * 1e3:.0f} ms ({cpython / cpu:.0%} of the whole: the floor)")
    tree, peak, statements = compile_memory(src)
    flag = "ok" if peak / statements <= 1024 else "OVER"
    print(f"compile memory: {peak / statements:.0f} bytes/stmt peak over the syntax tree "
          f"(target <= 1024)  {flag}; the syntax tree {tree / statements:.0f} bytes/stmt "
          f"({statements} statements)")




def compile_stages(src):
    """The CPU time of parse + compile's stages (best of 3 each): lexing,
    the rest of parsing, checking + generating Python AST, and CPython's own
    compile() of the batches (timed through the compiler module's name)."""
    import gc
    import time
    from script_addon.lang import compiler, lexer
    from script_addon.lang.parser import _tables, parse
    tables = _tables()
    lines = src.split("\n")

    def lex():
        for _ in lexer.lines(src, tables.keywords, tables.ops, None):
            pass

    spent = []

    def timed(*args, **kw):
        t0 = time.process_time()
        try:
            return compile(*args, **kw)
        finally:
            spent[-1] += time.process_time() - t0

    def compile_only(items=parse(src, "gen.s")):
        spent.append(0.0)
        Runtime(out=lambda s: None).compiler.compile_unit(items, "gen.s", lines)

    collect = gc.isenabled()
    gc.disable()                       # (as Runtime.compile runs them)
    compiler.compile = timed           # (a module global before the built-in)
    try:
        t_lex = best(lex, 3)
        t_parse = best(lambda: parse(src, "gen.s"), 3)
        t_comp = best(compile_only, 3)
    finally:
        del compiler.compile
        if collect:
            gc.enable()
    t_cpython = min(spent)
    return t_lex, t_parse - t_lex, t_comp - t_cpython, t_cpython


def compile_memory(src):
    """(syntax tree bytes, compile peak bytes over it, statements), by tracemalloc."""
    import gc
    import tracemalloc
    from script_addon.lang import nodes as N
    from script_addon.lang.parser import parse
    rt = Runtime(out=lambda s: None)
    gc.collect()
    tracemalloc.start()
    try:
        base = tracemalloc.get_traced_memory()[0]
        items = parse(src, "gen.s")
        tree = tracemalloc.get_traced_memory()[0] - base
        tracemalloc.reset_peak()
        start = tracemalloc.get_traced_memory()[0]
        rt.compiler.compile_unit(items, "gen.s", src.split("\n"))
        peak = tracemalloc.get_traced_memory()[1] - start
    finally:
        tracemalloc.stop()
    return tree, peak, N.count_statements(items)


if __name__ == "__main__":
    main()
