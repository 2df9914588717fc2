"""The fuzzing suite's cases and its one invariant (issue 15, point 4).

No tests here: ``tests/test_fuzz.py`` runs a bounded number of cases in CI,
``tools/fuzz.py`` as many as asked. Four kinds of case, each a hypothesis
strategy that draws a :class:`Case` (a program, the data files beside it,
command-line options):

* ``grammar_programs``: programs drawn from the lark grammar itself
  (``hypothesis.extra.lark.from_lark`` over ``script.lark``), names, numbers
  and strings taken from pools that reach the built-ins;
* ``structured_programs``: programs built the way the grammar nests, with
  declared variables, functions, scripts, plays and built-in calls with
  plausible arguments, so that they compile and run far more often;
* ``mutated_samples``: token-level mutations (delete, repeat, swap, replace,
  insert) of the programs in ``samples/``;
* ``mutated_data``: token-, line- and byte-level mutations of every data-file
  format (``.shp .prm .obj .trk``), loaded by a program;
* ``mutated_options``: command lines mixing every option with odd values.

:func:`run_case` runs a case in-process through ``script_addon.cli.main``
(the terminal interpreter, as a user runs it) in a scratch folder, and
:func:`check` is the invariant: the outcome is success (0), a Script error
(1) whose message reads ``FILE:LINE:COL: error:``, or a usage error (2, the
message ``script: usage error:``); never a Python traceback, warning text,
Python repr, other exit status or escaping exception. A run past its time
budget is caught by ``tools/fuzz.py`` (a wall-clock limit per case);
``tests/fuzzing_fast.py`` draws the same kinds of case without hypothesis,
for its longest runs.

``sh()`` is never run for real: a case whose program mentions ``sh`` runs
``--untrusted``. ``--render`` (Blender) is not among the fuzzed options.
"""

from __future__ import annotations

import io
import os
import re
import shutil
import warnings
from dataclasses import dataclass, field
from pathlib import Path

from hypothesis import strategies as st

ROOT = Path(__file__).resolve().parent.parent
SAMPLES = ROOT / "samples"
DATA_DIRS = (ROOT / "samples" / "data", ROOT / "tests" / "data")
#: every run is bounded: small budgets keep the cases fast
LIMITS = ["--budget", "0.25", "--frames", "12", "--memory", "64M", "--output-limit", "2M"]


@dataclass
class Case:
    program: str
    files: dict = field(default_factory=dict)     # name -> str or bytes
    argv: list = field(default_factory=list)      # options before the program file
    stdin: str = "3 4 5\n"


# ------------------------------------------------------------------ pools
#: the globals every generated program declares (loops count with i*, j*, w)
PRELUDE = ("real x, y, n, w, i0, i1, i2, i3, j0, j1, j2, j3; string s, u; track k, k2; "
           "event e;\n")
VARS = {"real": ["x", "y", "n"], "string": ["s", "u"], "track": ["k", "k2"],
        "event": ["e"]}
NUMBERS = ["0", "1", "2", "3", "0.5", "10", "100", "1e309", "1e308", "55296", "1e-320",
           "4294967296", "99999999999999999999", ".5", "7.", "360", "1e6"]
STRINGS = ['"x"', '""', '"%g\\n"', '"%c"', '"%s"', '"%d %s"', '"%5.2f|%-4x|%o"',
           '"%*d"', '"%"', '"%q"', '"%100000d"', '"a|b|c"', '"tet"', '"arm"', '"ball"',
           '"cube"', '"px"', '"rx"', '"pxyz"', '"sx"', '"visible"', '"k"', '"cursor"',
           '"nothere"', '"\\n"', '"%ld %lf"', '"|"', '"ex2_roll"', '"out"']
BUILTINS = {   # name -> argument kinds (r number, s string, k track, e event, * more numbers)
    "print": "ss*", "sin": "r", "cos": "r", "sqrt": "r", "log": "r", "exp": "r",
    "pow": "rr", "atan2": "rr", "fmod": "rr", "floor": "r", "int": "r", "abs": "r",
    "min": "rr", "max": "rr", "read": "", "interrupt": "", "intr": "",
    "tkinsert": "krr*", "tkdelete": "kr", "tkget": "krr", "tkkey": "k", "tklast": "k",
    "tkprev": "kr", "tknext": "kr", "linear": "kr", "spline": "kr", "accmotion": "kr",
    "mkspline": "k", "tkload": "ks", "tksave": "ks",
    "ldobj": "s", "delobj": "s", "cpyobj": "ss", "aliasobj": "ss", "groupobj": "ss",
    "attachobj": "ss", "detachobj": "ss", "setobj": "ssr*", "getobj": "ss",
    "stopped": "e",
    "initdisplay": "", "flushdisplay": "", "cleardisplay": "", "closedisplay": "",
    "displayline": "rrrr", "displayobj": "s", "lookat": "rrrrrrr", "perspective": "rrrr",
    "window": "rrrr", "viewport": "rrrr", "initview": "", "setbackface": "r",
    "slider": "srr", "button": "s", "menu": "ss", "textfield": "ss", "prompt": "s",
    "locator": "sr",
}
KEYWORDS = ["if", "else", "for", "while", "break", "continue", "return", "play", "start",
            "stop", "on", "real", "string", "track", "tkptr", "event", "function", "script"]
PUNCT = ["(", ")", "{", "}", ";", ",", "=", "+", "-", "*", "/", "%", "^", "!", "<", ">",
         "==", "!=", "&&", "||", "++", "--", "+=", "/*", "*/", "//", '"', "\\", "t"]


# --------------------------------------------------------- grammar (lark)
def grammar_programs():
    """Programs drawn from script.lark by hypothesis' lark extra."""
    from hypothesis.extra.lark import from_lark
    from lark import Lark
    from lark.lexer import PatternStr

    text = (ROOT / "script_addon" / "lang" / "script.lark").read_text()
    lark = Lark(text, parser="lalr", lexer="basic", start="start")
    explicit = {}
    for t in lark.terminals:               # blanks around tokens keep them apart
        if isinstance(t.pattern, PatternStr):
            explicit[t.name] = st.just(f" {t.pattern.value} ")
    names = sum(VARS.values(), []) + list(BUILTINS) + ["t", "f", "g", "sc"]
    explicit["NAME"] = st.sampled_from(names).map(lambda n: f" {n} ")
    explicit["NUMBER"] = st.sampled_from(NUMBERS).map(lambda n: f" {n} ")
    explicit["STRING"] = st.sampled_from(STRINGS).map(lambda n: f" {n} ")
    for name in ("WS", "COMMENT", "LINE_COMMENT"):
        explicit[name] = st.just(" ")
    explicit["ASSIGNOP"] = st.sampled_from([" += ", " -= ", " *= ", " /= ", " %= ", " ^= "])
    explicit["EQOP"] = st.sampled_from([" == ", " != "])
    explicit["RELOP"] = st.sampled_from([" < ", " <= ", " > ", " >= "])
    explicit["MULOP"] = st.sampled_from([" * ", " / ", " % "])
    explicit["INCOP"] = st.sampled_from([" ++ ", " -- "])
    prelude = PRELUDE
    return st.builds(lambda body: Case(prelude + body, data_files()),
                     from_lark(lark, explicit=explicit))


# ------------------------------------------------------------- structured
def _expr(kind="real", depth=0):
    leaves = {"real": st.sampled_from(NUMBERS + VARS["real"] + ["t"]),
              "string": st.sampled_from(STRINGS + VARS["string"]),
              "track": st.sampled_from(VARS["track"]),
              "event": st.sampled_from(VARS["event"])}
    if kind != "real" or depth > 3:
        return leaves[kind]
    sub = st.deferred(lambda: _expr("real", depth + 1))
    return st.one_of(
        leaves["real"], leaves["real"],
        st.tuples(sub, st.sampled_from(["+", "-", "*", "/", "%", "^", "<", "==", "&&",
                                        "||", "!="]), sub).map(lambda t: f"({t[0]} {t[1]} {t[2]})"),
        sub.map(lambda e: f"-({e})"), sub.map(lambda e: f"!({e})"),
        _call(depth + 1), st.just("f(x)"), st.just("g(1, 2)"))


def _call(depth=0):
    def build(name):
        kinds = BUILTINS[name]
        parts = []
        for i, k in enumerate(kinds):
            if k == "*":
                parts.append(st.lists(_expr("real", depth + 1), max_size=3)
                             .map(lambda xs: ", ".join(xs)))
            else:
                parts.append(_expr({"r": "real", "s": "string", "k": "track",
                                    "e": "event"}[k], depth + 1))
        return st.tuples(*parts).map(
            lambda ps: f"{name}({', '.join(p for p in ps if p != '')})")
    return st.sampled_from(sorted(BUILTINS)).flatmap(build)


def _stmt(depth=0, where="top"):
    sub = st.deferred(lambda: _stmt(depth + 1, where))
    lv = ("i" if where == "top" else "j") + str(depth)    # a loop's own counter
    simple = [
        _expr().map(lambda e: f"{e};"),
        _call(depth).map(lambda c: f"{c};"),
        st.tuples(st.sampled_from(VARS["real"]), _expr()).map(lambda t: f"{t[0]} = {t[1]};"),
        st.tuples(st.sampled_from(VARS["string"]), _expr("string"))
        .map(lambda t: f"{t[0]} = {t[1]};"),
    ]
    if where == "top":
        simple.append(st.sampled_from(["play sc(2);", "play sc(n);", "play kid();"]))
    else:
        simple += [st.sampled_from(["stop;", "stop e;", "e = start kid();", "start kid();",
                                    "stop f(1);", "t = t - 1;"])]
    if where == "func":
        simple.append(_expr().map(lambda e: f"return {e};"))
    if depth > 2:
        return st.one_of(*simple)
    compound = [
        st.tuples(_expr(), sub).map(lambda t: f"if ({t[0]}) {t[1]}"),
        st.tuples(_expr(), sub, sub).map(lambda t: f"if ({t[0]}) {t[1]} else {t[2]}"),
        st.tuples(_expr(), sub).map(lambda t: f"for ({lv} = 0; {lv} < {t[0]}; {lv}++) {t[1]}"),
        st.lists(sub, max_size=3).map(lambda ss: "{ " + " ".join(ss) + " }"),
        st.tuples(_expr(), sub).map(lambda t: f"while ({t[0]} && w < 50) {{ w++; {t[1]} }}"),
    ]
    if where == "script":
        compound.append(st.tuples(_expr(), sub).map(lambda t: f"on ({t[0]}) {t[1]}"))
    return st.one_of(*simple, *compound)


def structured_programs():
    """Programs that follow the grammar's nesting and declare what they use."""
    body = st.lists(_stmt(0, "top"), min_size=1, max_size=6)
    func = st.lists(_stmt(0, "func"), max_size=3)
    script = st.lists(_stmt(0, "script"), max_size=4)
    kid = st.lists(_stmt(1, "script"), max_size=2)

    def assemble(parts):
        fbody, sbody, kbody, top = parts
        return (PRELUDE +
                "function f(real a) { " + " ".join(fbody) + " return a; }\n"
                "function g(real a, b) { if (a > b) return \"str\"; return a - b; }\n"
                "script kid() { " + " ".join(kbody) + " if (t > 3) stop; }\n"
                "script sc(real m) { " + " ".join(sbody) + " if (t >= m) stop; }\n"
                + "\n".join(top) + "\n")
    return st.tuples(func, script, kid, body).map(
        lambda p: Case(assemble(p), data_files()))


# ---------------------------------------------------------------- mutation
_TOKEN = re.compile(r'"(?:[^"\\\n]|\\.)*"|/\*.*?\*/|//[^\n]*|\d+\.?\d*(?:[eE][-+]?\d+)?'
                    r'|\.\d+|[A-Za-z_]\w*|==|!=|<=|>=|&&|\|\||\+\+|--|[-+*/%^]=|\S',
                    re.S)


def tokens(text):
    return _TOKEN.findall(text)


def _mutate(toks, pool):
    """One mutation strategy over a token list."""
    n = len(toks)
    if n == 0:
        return st.sampled_from(pool).map(lambda t: [t])
    pos = st.integers(0, n - 1)
    return st.one_of(
        pos.map(lambda i: toks[:i] + toks[i + 1:]),                          # delete
        pos.map(lambda i: toks[:i] + [toks[i]] * 2 + toks[i:]),              # repeat
        pos.map(lambda i: toks[:i] + toks[i + 1:i + 2] + toks[i:i + 1] + toks[i + 2:]),
        st.tuples(pos, st.sampled_from(pool)).map(                          # replace
            lambda t: toks[:t[0]] + [t[1]] + toks[t[0] + 1:]),
        st.tuples(pos, st.sampled_from(pool)).map(                          # insert
            lambda t: toks[:t[0]] + [t[1]] + toks[t[0]:]),
        st.tuples(pos, pos).map(                                            # cut a span
            lambda t: toks[:min(t)] + toks[max(t):]),
    )


def _mutations(toks, pool, most=4):
    def step(ts, k):
        if k == 0:
            return st.just(ts)
        return _mutate(ts, pool).flatmap(lambda t2: step(t2, k - 1))
    return st.integers(1, most).flatmap(lambda k: step(toks, k))


def _join(toks):
    return " ".join(toks)


def mutated_samples():
    progs = sorted(SAMPLES.glob("*.s"))
    pool = KEYWORDS + PUNCT + NUMBERS + STRINGS + list(BUILTINS)[:20] + ["x", "t", "k"]

    def for_sample(path):
        toks = tokens(path.read_text())
        return _mutations(toks, pool).map(lambda ts: Case(_join(ts), data_files()))
    return st.sampled_from(progs).flatmap(for_sample)


_DATA_CACHE = {}


def data_files():
    """The data files every program may load (samples/data, tests/data, tracks)."""
    if not _DATA_CACHE:
        for folder in DATA_DIRS:
            for p in sorted(folder.iterdir()):
                if p.suffix in (".shp", ".prm", ".obj", ".trk") and p.name not in _DATA_CACHE:
                    _DATA_CACHE[p.name] = p.read_text()
        for p in sorted(SAMPLES.glob("*.trk")):
            _DATA_CACHE.setdefault(p.name, p.read_text())
    return dict(_DATA_CACHE)


DATA_POOL = NUMBERS + ["-1", "nan", "inf", "-0", "1e-400", "#", "@", "$", "[", "]", "(",
                       ")", ":", "shp", "trk", "shape", "color", "cube.shp", "ball.prm",
                       "link", "3", "4", "10000000000", "100000000000000000000", "x",
                       "\n", "arm", "tet.prm", "1.5.5", "0x10", "+", "e5"]


def _loader(name):
    stem, ext = os.path.splitext(name)
    if ext == ".trk":
        return (f'track k;\ntkload(k, "{stem}");\nprint("%g %g\\n", tkkey(k), '
                f'linear(k, 1));\nprint("%g\\n", spline(k, 0.5));\n')
    if ext == ".shp":
        return f'ldobj("fz_{stem}");\ninitdisplay();\ndisplayobj("fz_{stem}");\nflushdisplay();\n'
    return (f'ldobj("{stem}");\nsetobj("{stem}", "rx", 30);\ninitdisplay();\n'
            f'displayobj("{stem}");\nflushdisplay();\n')


def mutated_data():
    base = data_files()
    names = sorted(base)

    def byte_level(text):
        raw = text.encode()
        pos = st.integers(0, max(0, len(raw) - 1))
        return st.one_of(
            st.tuples(pos, st.sampled_from([b"\x00", b"\xff", b"\xc3", b"\r", b"\t",
                                            b"\xef\xbb\xbf", b"\n" * 3]))
            .map(lambda t: raw[:t[0]] + t[1] + raw[t[0]:]),
            pos.map(lambda i: raw[:i]))

    def line_level(text):
        lines = text.split("\n")
        pos = st.integers(0, max(0, len(lines) - 1))
        return st.one_of(
            pos.map(lambda i: "\n".join(lines[:i] + lines[i + 1:])),
            pos.map(lambda i: "\n".join(lines[:i] + [lines[i]] * 3 + lines[i:])),
            st.tuples(pos, st.sampled_from(DATA_POOL)).map(
                lambda t: "\n".join(lines[:t[0]] + [t[1]] + lines[t[0]:])))

    def token_level(text):
        toks = re.findall(r"\S+|\n", text)
        def join(ts):
            return " ".join(ts).replace(" \n ", "\n")
        return _mutations(toks, DATA_POOL).map(join)

    def for_name(name):
        text = base[name]
        mutated = st.one_of(token_level(text), token_level(text), line_level(text),
                            byte_level(text))

        def case(content):
            files = dict(base)
            files[name] = content
            if name.endswith(".shp"):
                files[f"fz_{name[:-4]}.prm"] = f"shape {name}\ncolor 1 0 0\n"
            return Case(_loader(name), files, ["--display", "vs100", "--output", "frames"])
        return mutated.map(case)
    return st.sampled_from(names).flatmap(for_name)


OPTION_VALUES = {
    "--frames": ["0", "1", "5", "-1", "1:5", "5:1", "a", "99999999999999999999", "1.5", ""],
    "--budget": ["0", "0.1", "-1", "nan", "inf", "1e300", "x", "1e6"],
    "--recursion": ["1", "5", "0", "-3", "99999999999999999999", "x", "1000000"],
    "--display": ["regis", "vs100", "none", "bad", ""],
    "--output": ["frames", "o.rgs", "-", "sub/dir/x.rgs", "f_###.xbm", "f_%d.xbm", "%s",
                 "%", ""],
    "--set": ["m=1", "m=nan", "m=inf", "m=b", "m=7", "sl=0.5", "sl=nan", "sl=1e999",
              "b=1", "tf=hello", "loc=1,2,3", "loc=1,2,3,4", "loc=nan", "=", "noeq", "m="],
    "--path": [".", "nothere", ""],
    "--memory": ["0", "1", "1K", "64M", "x", "-1", "1e3", "9999999999999T", ""],
    "--output-limit": ["0", "1", "100", "1M", "x", ""],
    "--builtins": ["nothere.py", "fz_lib.py", "fz_bad.py", "notpy.txt", "."],
}
FLAGS = ["--untrusted", "-"]
OPTION_PROGRAM = '''real a, b, c;
a = slider("sl", 0, 1, 0.5);
b = menu("m", "a|b|c");
c = button("b");
print("%g %g %g %s\\n", a, b, c, textfield("tf", "x"));
print("%g\\n", locator("loc", 0) + read());
initdisplay();
displayline(0, 0, 100, 100);
flushdisplay();
script s() { if (t > 2) stop; print("%g\\n", t); }
play s();
'''


def mutated_options():
    one = st.one_of(
        st.sampled_from(sorted(OPTION_VALUES)).flatmap(
            lambda o: st.sampled_from(OPTION_VALUES[o]).flatmap(
                lambda v: st.sampled_from([[o, v], [f"{o}={v}"]]))),
        st.sampled_from(FLAGS).map(lambda f: [f]),
        st.sampled_from(["--nope", "--frame", "-x", "--budget"]).map(lambda f: [f]))

    def case(opts):
        files = {"fz_lib.py": "def twice(x):\n    return 2 * x\n",
                 "fz_bad.py": "def broken(:\n", "notpy.txt": "hello\n"}
        return Case(OPTION_PROGRAM, files, [a for o in opts for a in o], stdin="2\n")
    return st.lists(one, max_size=5).map(case)


def all_cases():
    return st.one_of(structured_programs(), mutated_samples(), mutated_data(),
                     mutated_options(), grammar_programs())


# ---------------------------------------------------------------- running
_WRITTEN = {}           # folder -> {name: (content object, mtime) written there}


def prepare(case, folder):
    """Write the case's files into ``folder`` (emptied first); returns the argv."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    written = _WRITTEN.setdefault(str(folder), {})
    for entry in os.scandir(folder):            # what the last case made or had
        if entry.name not in case.files and entry.name != "fuzz.s":
            if entry.is_dir(follow_symlinks=False):
                shutil.rmtree(entry.path)
            else:
                os.unlink(entry.path)
            written.pop(entry.name, None)
    for name, content in case.files.items():
        p = folder / name
        last = written.get(name)
        if last is not None and last[0] is content:
            try:
                if p.stat().st_mtime_ns == last[1]:
                    continue                     # the same file as last time, untouched
            except OSError:
                pass
        if isinstance(content, bytes):
            p.write_bytes(content)
        else:
            p.write_text(content)
        written[name] = (content, p.stat().st_mtime_ns)
    prog = folder / "fuzz.s"
    prog.write_text(case.program)
    argv = list(LIMITS)
    if re.search(r"\bsh\b", case.program):
        argv.append("--untrusted")
    argv += case.argv
    if "-" not in case.argv:
        argv.append(str(prog))
    return argv


def run_case(case, folder):
    """Run ``case`` in ``folder`` through the terminal interpreter; returns
    ``(status, stdout, stderr, caught_warnings)``. An exception escaping
    ``main`` is returned as status ``"crash"`` with its text in stderr."""
    from script_addon.cli import main

    argv = prepare(case, folder)
    out, err = io.StringIO(), io.StringIO()
    stdin = io.StringIO(case.program if "-" in case.argv else case.stdin)
    cwd = os.getcwd()
    os.chdir(folder)
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            try:
                rc = main(argv, stdin=stdin, stdout=out, stderr=err)
            except SystemExit as e:                   # --help
                rc = e.code if isinstance(e.code, int) else 0
            except BaseException as e:  # noqa: BLE001 - the invariant reports it
                import traceback
                rc = "crash"
                err.write("".join(traceback.format_exception(e)))
    finally:
        os.chdir(cwd)
    caught = [str(w.message) for w in caught]
    import signal
    if hasattr(signal, "setitimer") and signal.getitimer(signal.ITIMER_REAL) != (0.0, 0.0):
        signal.setitimer(signal.ITIMER_REAL, 0)
        caught.append("the runaway guard was left armed after the program ended")
    return rc, out.getvalue(), err.getvalue(), caught


_LOCATED = re.compile(r"^.+:\d+:\d+: error: \S", re.M)
_PYTHONISH = re.compile(r"Traceback|\b[A-Z]\w*(?:Error|Exception|Warning)\b|"
                        r"object at 0x|<event |<Track |<script |\bNone\b|internal error|"
                        r"script_addon/|\.py\", line")


def check(case, result):
    """The invariant; returns None, or a sentence saying how it was broken."""
    rc, out, err, caught = result
    if caught:
        return f"warning: {caught[0]}"
    if rc == "crash":
        return "exception escaped main: " + err[-2000:]
    bad = _PYTHONISH.search(err)
    if bad:
        return f"python text {bad.group()!r} in: {err[-2000:]}"
    if rc == 0:
        return None
    if rc == 1:
        if not _LOCATED.search(err):
            return "Script error without FILE:LINE:COL: " + err[-2000:]
        return None
    if rc == 2:
        if "script: usage error: " not in err:
            return "exit 2 without a usage error: " + err[-2000:]
        return None
    return f"exit status {rc}: {err[-2000:]}"

