"""Every generated Python node has its Script position before a batch is
compiled (issue 19, point 3), pure: no bpy.

The compiler's batches fall back to a whole-tree ``fix_locations`` walk and
a second compile() when CPython finds a node without a position; the vector
and array code (lang/data.py) places its small trees itself, so no unit
here needs that fallback. The positions are those the fallback gave: a
runtime error in such code still points at its Script column.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from script_addon.errors import ScriptError
from script_addon.lang import compiler
from script_addon.runtime.interp import Runtime

ROOT = Path(__file__).resolve().parents[1]

DATA = """
real a[4], k, s; vector v, w, vs[3]; event es[2];
script sc() { stop; }
function f(vector p; real q[];) vector r; {
    r = p * 2 + vec(1, 2, 3) / 4 - -p;
    r += p; r -= vec(0, 0, 1) * q[0]; r *= 2; r /= 3;
    r.x = q[1]; r.y += 1; r.z++; --r.x;
    return r;
}
script user() {
    es[0] = start sc();
    es[1] = start sc();
    stop;
}
v = vec(1, 2, 3); w = 2 * v + v * 3;
vs[1] = v; vs[k + 1].y = 5; vs[2].z += vs[1].x;
a[k] = 1; a[k + 1] += 2; a[2]++; --a[3];
s = a[k] + vs[1].y + (v + w).z + dot(v, w) + f(v, a).x;
k = (a[1] = 7) + (v.x = 2) + a[0]++;
print("%g %g %v\\n", s, k, v);
"""


@pytest.fixture
def no_fallback(monkeypatch):
    def fail(module):
        raise AssertionError("a batch needed fix_locations: a node without a position")
    monkeypatch.setattr(compiler, "fix_locations", fail)


def test_vector_and_array_code_needs_no_fallback(no_fallback):
    out = []
    rt = Runtime(out=out.append, options={"no_signals": True})
    rt.run_source(DATA, "data.s")
    assert out == ["95 10 (2, 2, 3)\n"]        # (as before the data code placed itself)


@pytest.mark.parametrize("path", sorted((ROOT / "samples").glob("*.s")), ids=lambda p: p.name)
def test_samples_need_no_fallback(no_fallback, path):
    rt = Runtime(out=lambda s: None, options={"no_signals": True})
    try:
        rt.compile(path.read_text(encoding="utf-8"), path.name)
    except ScriptError as e:       # a sample that needs its Python built-ins
        assert "undeclared function" in e.message, e


def test_an_error_in_vector_code_points_at_its_column(no_fallback):
    rt = Runtime(out=lambda s: None, options={"no_signals": True})
    src = "real a[2], k; vector v;\nk = 5;\nv = vec(1, 2, 3) + vec(a[k], 0, 0) * 2;\n"
    with pytest.raises(ScriptError) as e:
        rt.run_source(src, "bad.s")
    assert (e.value.line, e.value.col) == (3, 25), str(e.value)
    assert "index 5 is outside array 'a'" in e.value.message
