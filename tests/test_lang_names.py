"""script_addon/lang/names.py owns the prefixes of the names compiled code
uses: what the compiler generates and the runtime reads agrees with it."""

from __future__ import annotations

import io

from script_addon.lang import names
from script_addon.runtime.events import ScriptDef
from script_addon.runtime.interp import Runtime

PROGRAM = """
real x;
string s;
function twice(real a) { return 2 * a; }
script bounce(real h;) { x = twice(h) + t; }
x = twice(3);
s = "hi";
"""


def _runtime():
    rt = Runtime(out=io.StringIO().write, err=io.StringIO().write, stdin=io.StringIO(""),
                 options={"no_signals": True})
    rt.run_source(PROGRAM, "names.s")
    return rt


def test_the_compiled_program_lives_under_the_owned_names():
    rt = _runtime()
    G = rt.G
    assert G[names.var("x")] == 6.0 and G[names.var("s")] == "hi"
    assert G[names.func("twice")](4.0) == 8.0
    bounce = G[names.script("bounce")]
    assert isinstance(bounce, ScriptDef)
    assert bounce.act.__name__ == names.activation("bounce")
    assert bounce.new.__name__ == names.creation("bounce")
    assert G[names.builtin("sqrt")](9.0) == 3.0
    assert names.helper("play") in G
    # nothing else of the program is visible under another spelling
    assert "x" not in G and "twice" not in G and "bounce" not in G


def test_variables_are_the_script_globals_by_script_name():
    rt = _runtime()
    got = names.variables(rt.G)
    assert got["x"] == 6.0 and got["s"] == "hi"
    assert {k: v for k, v in got.items() if k in rt.symbols.globals} == rt.globals


def test_activation_names_round_trip():
    code = names.activation("bounce")
    assert code.startswith(names.HELPER)
    assert names.script_of_activation(code) == "bounce"
    assert names.script_of_activation(names.creation("bounce")) is None
    assert names.script_of_activation(names.func("bounce")) is None
    assert names.var("t") != names.func("t") != names.script("t") != names.builtin("t")
