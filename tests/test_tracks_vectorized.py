"""The numpy evaluator gives the per-call numbers; tangents and Bezier handles."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from script_addon.errors import ScriptRuntimeError
from script_addon.tracks import (Track, accmotion_array, accmotion_value, bezier_handles,
                                 linear_array, linear_value, spline_array, spline_curve,
                                 spline_value, track_tangents)
from script_addon.tracks import vectorized
from script_addon.tracks.vectorized import kb_tangents

FAST = settings(max_examples=200, deadline=None)


@st.composite
def tracks(draw, nvalues):
    n = draw(st.integers(1, 12))
    keys = [draw(st.floats(-100, 100))]
    for _ in range(n - 1):
        keys.append(keys[-1] + draw(st.floats(0.01, 30)))
    if len(set(keys)) != n:
        keys = [float(i) for i in range(n)]
    marks = []
    for k in keys:
        vals = [draw(st.floats(-1e3, 1e3))]
        vals += [draw(st.floats(-1, 1)) for _ in range(nvalues - 1)]
        marks.append((k, tuple(vals)))
    return Track("px", marks)


def times_for(track, data):
    """Random times, the keys and times outside the range; either in random
    order (the gather path) or ascending with the slice path forced on."""
    keys = track.keys()
    lo, hi = keys[0] - 10, keys[-1] + 10
    ts = data.draw(st.lists(st.floats(lo, hi), min_size=1, max_size=40))
    ts = ts + keys + [lo, hi, -math.inf, math.inf]
    if data.draw(st.booleans(), label="ascending"):
        vectorized.SLICE_PATH_MIN = 0
        ts.sort()
    else:
        vectorized.SLICE_PATH_MIN = 8
        ts = data.draw(st.permutations(ts))
        ts.insert(0, math.nan)           # NaN anywhere means not ascending
    return [float(x) for x in ts]


@pytest.fixture(autouse=True)
def _restore_slice_threshold():
    yield
    vectorized.SLICE_PATH_MIN = 8


def close(a, b, track):
    scale = max(1.0, max(abs(v) for _, vs in track.marks() for v in vs))
    np.testing.assert_allclose(a, b, rtol=1e-12, atol=1e-12 * scale)


@FAST
@given(tracks(4), st.data())
def test_spline_array_equals_per_call(track, data):
    ts = times_for(track, data)
    close(spline_array(track, ts), [spline_value(track, t) for t in ts], track)


@FAST
@given(st.integers(1, 4).flatmap(tracks), st.data())
def test_linear_array_equals_per_call(track, data):
    ts = times_for(track, data)
    i = data.draw(st.integers(0, track.nvalues - 1))
    close(linear_array(track, ts, i), [linear_value(track, t, i) for t in ts], track)


@FAST
@given(tracks(3), st.data())
def test_accmotion_array_equals_per_call(track, data):
    ts = times_for(track, data)
    close(accmotion_array(track, ts), [accmotion_value(track, t) for t in ts], track)


@FAST
@given(tracks(4))
def test_tangents_equal_the_per_call_ones(track):
    inc, out = track_tangents(track)
    curve = spline_curve(track)
    close(inc, curve.incoming, track)
    close(out, curve.outgoing, track)


def test_nan_and_infinite_times():
    t = Track("px", [(0, (0.0,)), (1, (1.0,)), (3, (-1.0,))])
    ts = np.array([np.nan, -np.inf, np.inf])
    for arr, one in ((spline_array(t, ts), spline_value),
                     (linear_array(t, ts), linear_value)):
        assert math.isnan(arr[0]) and math.isnan(one(t, float("nan")))
        assert arr[1] == one(t, -math.inf) == 0.0
        assert arr[2] == one(t, math.inf) == -1.0
    single = Track("q", [(2, (5.0,))])
    assert list(spline_array(single, [0.0, 2.0, 9.0])) == [5.0, 5.0, 5.0]
    assert list(linear_array(single, [0.0, 9.0])) == [5.0, 5.0]


@pytest.mark.parametrize("fn,nvalues", [(spline_array, 4), (linear_array, 1),
                                         (accmotion_array, 3)])
def test_long_sorted_and_shuffled_arrays_take_both_paths(fn, nvalues):
    one = {spline_array: spline_value, linear_array: linear_value,
           accmotion_array: accmotion_value}[fn]
    marks = [(k * 1.5 + (k % 3) * 0.2, tuple(math.sin(k + j) for j in range(nvalues)))
             for k in range(20)]
    t = Track("px", marks)
    ts = np.linspace(-10.0, 50.0, 5001)                  # ascending: slice path
    ts = np.concatenate([ts, t.keys()]); ts.sort()
    want = np.array([one(t, x) for x in ts])
    assert np.array_equal(fn(t, ts), want)              # bit for bit
    rng = np.random.default_rng(7)
    shuffled = rng.permutation(ts)                       # gather path
    assert np.array_equal(fn(t, shuffled), np.array([one(t, x) for x in shuffled]))


def test_shape_is_kept():
    t = Track("px", [(0, (0.0,)), (4, (8.0,))])
    out = linear_array(t, np.arange(6.0).reshape(2, 3))
    assert out.shape == (2, 3) and out[1, 2] == 8.0 and out[0, 1] == 2.0


def test_errors_match_per_call():
    with pytest.raises(ScriptRuntimeError, match="track 'e' is empty"):
        spline_array(Track("e"), [0.0])
    t = Track("px", [(0, (1.0, 2.0))])
    with pytest.raises(ScriptRuntimeError, match="value index 2 out of range"):
        linear_array(t, [0.0], 2)
    with pytest.raises(ScriptRuntimeError, match="has 2 values per mark"):
        accmotion_array(t, [0.0])


def test_kb_tangents_defaults_are_catmull_rom_like():
    # interior: (P[i+1] - P[i-1]) / 2; ends: the one chord there is, halved
    inc, out = kb_tangents([0, 1, 2, 3], [0, 1, 4, 9])
    assert list(out) == [0.5, 2.0, 4.0, 2.5]
    assert list(inc) == [0.5, 2.0, 4.0, 2.5]
    # uneven spacing: out scaled by 2*N1/(N0+N1), in by 2*N0/(N0+N1)
    inc, out = kb_tangents([0, 1, 4], [0, 1, 4])
    assert out[1] == 2.0 * (2 * 3 / 4) and inc[1] == 2.0 * (2 * 1 / 4)


def bezier(p0, p1, p2, p3, s):
    return ((1 - s)**3 * p0 + 3 * (1 - s)**2 * s * p1 + 3 * (1 - s) * s**2 * p2
            + s**3 * p3)


@FAST
@given(tracks(4), st.data())
def test_bezier_handles_reproduce_the_spline(track, data):
    left, right = bezier_handles(track)
    keys = track.keys()
    P = [v[0] for _, v in track.marks()]
    for i in range(len(keys)):
        assert left[i, 0] < keys[i] < right[i, 0]
    if len(keys) == 1:
        assert left[0, 1] == right[0, 1] == P[0]
        return
    assert left[0, 1] == P[0] and right[-1, 1] == P[-1]       # flat outer handles
    i = data.draw(st.integers(0, len(keys) - 2))
    s = data.draw(st.floats(0, 1))
    # the handles sit at thirds, so frame(s) is linear and s is the segment's u
    frame = bezier(keys[i], right[i, 0], left[i + 1, 0], keys[i + 1], s)
    assert frame == pytest.approx(keys[i] + s * (keys[i + 1] - keys[i]), abs=1e-9)
    want = spline_value(track, keys[i] + s * (keys[i + 1] - keys[i]))
    got = bezier(P[i], right[i, 1], left[i + 1, 1], P[i + 1], s)
    assert got == pytest.approx(want, abs=1e-9 * max(1.0, max(map(abs, P))))
