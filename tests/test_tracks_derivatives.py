"""dspline, ddspline, dlinear, daccmotion (SPEC §14): exact derivatives of the curves.

Checked three ways: against finite differences of the curves themselves,
against the closed forms (the Hermite cubic's derivative, the slope of a
linear segment, v0 + a*d), and as Script built-ins; the numpy versions the
Graph Editor draws give the same numbers as the per-call ones.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from script_addon.errors import ScriptRuntimeError
from script_addon.runtime.interp import Runtime
from script_addon.tracks import Track, accmotion_value, linear_value, spline_value
from script_addon.tracks.derivatives import (accmotion_derivative_array, daccmotion_value,
                                             ddspline_value, dlinear_value, dspline_value,
                                             linear_derivative_array,
                                             spline_derivative_array)

FAST = settings(max_examples=150, deadline=None)


@st.composite
def spline_tracks(draw):
    n = draw(st.integers(2, 8))
    keys = [draw(st.floats(-20, 20))]
    for _ in range(n - 1):
        keys.append(keys[-1] + draw(st.floats(0.5, 15)))
    assume(len(set(keys)) == n)
    marks = [(k, (draw(st.floats(-50, 50)), draw(st.floats(-0.9, 0.9)),
                  draw(st.floats(-0.9, 0.9)), draw(st.floats(-0.9, 0.9)))) for k in keys]
    return Track("px", marks)


def _inside(track, frac):
    keys = track.keys()
    # rounding can carry keys[0] + 1.0 * span past the last key: clamp
    return min(keys[0] + frac * (keys[-1] - keys[0]), keys[-1])


def _off_keys(track, t, margin):
    return all(abs(t - k) > margin for k in track.keys())


@FAST
@given(spline_tracks(), st.floats(0.0, 1.0))
def test_dspline_and_ddspline_match_finite_differences(track, frac):
    t = _inside(track, frac)
    h = 1e-4
    assume(_off_keys(track, t, 3 * h))
    scale = max(1.0, max(abs(m[1][0]) for m in track.marks()))
    fd1 = (spline_value(track, t + h) - spline_value(track, t - h)) / (2 * h)
    assert dspline_value(track, t) == pytest.approx(fd1, rel=1e-4, abs=1e-5 * scale)
    d1p, d1m = dspline_value(track, t + h), dspline_value(track, t - h)
    assert ddspline_value(track, t) == pytest.approx((d1p - d1m) / (2 * h), rel=1e-4,
                                                     abs=1e-5 * scale)


def test_dspline_closed_form_of_one_segment():
    # two keys, no TCB: tangents are 0.5 * chord at both ends (SPEC §8)
    tr = Track("s", [(0.0, (0.0,)), (10.0, (10.0,))])
    # the Hermite cubic p(u) = a + b u + c u^2 + d u^3 with p0=0, p1=10, m0=m1=5
    a, b, c, d = 0.0, 5.0, 3 * 10 - 2 * 5 - 5, 2 * (0 - 10) + 5 + 5
    for t in (0.0, 2.5, 5.0, 7.5, 10.0):
        u = t / 10.0
        assert dspline_value(tr, t) == pytest.approx((b + 2 * c * u + 3 * d * u * u) / 10)
        assert ddspline_value(tr, t) == pytest.approx((2 * c + 6 * d * u) / 100)
    assert dspline_value(tr, -1.0) == 0.0 and dspline_value(tr, 11.0) == 0.0
    assert ddspline_value(tr, 50.0) == 0.0


@FAST
@given(spline_tracks(), st.floats(0.0, 1.0))
def test_dlinear_is_the_slope(track, frac):
    t = _inside(track, frac)
    keys, vals = track.require_marks()
    s = min(max(i for i in range(len(keys)) if keys[i] <= t), len(keys) - 2)
    slope = (vals[s + 1][1] - vals[s][1]) / (keys[s + 1] - keys[s])
    assert dlinear_value(track, t, 1.0) == pytest.approx(slope)
    h = 1e-5
    if _off_keys(track, t, 2 * h):
        fd = (linear_value(track, t + h, 1) - linear_value(track, t - h, 1)) / (2 * h)
        assert dlinear_value(track, t, 1.0) == pytest.approx(fd, rel=1e-4, abs=1e-6)
    assert dlinear_value(track, keys[0] - 1, 1.0) == 0.0
    assert dlinear_value(track, keys[-1] + 1, 1.0) == 0.0


@FAST
@given(st.lists(st.tuples(st.floats(-50, 50), st.floats(-5, 5), st.floats(-2, 2)),
                min_size=1, max_size=5), st.floats(-80, 80))
def test_daccmotion_is_v0_plus_a_d(rows, t):
    marks = [(float(10 * i), r) for i, r in enumerate(rows)]
    tr = Track("pz", marks)
    k = max([i for i, m in enumerate(marks) if m[0] <= t] or [0])
    key, (x0, v0, a) = marks[k]
    assert daccmotion_value(tr, t) == pytest.approx(v0 + a * (t - key))
    h = 1e-4
    if all(abs(t - m[0]) > 2 * h for m in marks):
        fd = (accmotion_value(tr, t + h) - accmotion_value(tr, t - h)) / (2 * h)
        assert daccmotion_value(tr, t) == pytest.approx(fd, rel=1e-4, abs=1e-4)


@FAST
@given(spline_tracks())
def test_array_versions_agree_with_the_calls(track):
    keys = track.keys()
    times = np.linspace(keys[0] - 5, keys[-1] + 5, 97)
    for order, fn in ((1, dspline_value), (2, ddspline_value)):
        arr = spline_derivative_array(track, times, order)
        assert arr == pytest.approx([fn(track, t) for t in times.tolist()], rel=1e-9,
                                    abs=1e-9)
    assert linear_derivative_array(track, times, 2) == pytest.approx(
        [dlinear_value(track, t, 2) for t in times.tolist()], rel=1e-12, abs=1e-12)
    acc = Track("a", [(m[0], m[1][:3]) for m in track.marks()])
    assert accmotion_derivative_array(acc, times) == pytest.approx(
        [daccmotion_value(acc, t) for t in times.tolist()], rel=1e-12, abs=1e-9)


def test_derivative_builtins_in_script():
    out = []
    rt = Runtime(out=out.append)
    rt.run_source('''
track s, l, a;
tkinsert(s, 0, 0); tkinsert(s, 10, 10);
tkinsert(l, 0, 0, 5); tkinsert(l, 4, 8, 1);
tkinsert(a, 0, 1, 2, 0.5);
print("%.6g %.6g\\n", dspline(s, 5), ddspline(s, 2.5));
print("%g %g %g\\n", dlinear(l, 1), dlinear(l, 1, 1), dlinear(l, 9));
print("%g\\n", daccmotion(a, 4));
''', "d.s")
    assert "".join(out).split("\n")[:3] == [
        f"{dspline_value(rt.globals['s'], 5.0):.6g} {ddspline_value(rt.globals['s'], 2.5):.6g}",
        "2 -1 0", "4"]


def test_derivative_of_an_empty_track_names_it():
    with pytest.raises(ScriptRuntimeError, match="'e'"):
        dspline_value(Track("e", []), 1.0)
    rt = Runtime(out=lambda s: None)
    with pytest.raises(ScriptRuntimeError) as exc:
        rt.run_source("track e;\nx = dlinear(e, 1);", "d.s")
    assert exc.value.line == 2 and "'e'" in exc.value.message
