"""linear, Kochanek-Bartels spline and accmotion, per call (SPEC section 8)."""

import math
from bisect import bisect_right

import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from script_addon.errors import ScriptRuntimeError
from script_addon.tracks import (Track, accmotion_value, linear_value, mkspline,
                                 spline_curve, spline_value)

FAST = settings(max_examples=200, deadline=None)

unit = st.floats(-1.0, 1.0)
value = st.floats(-100.0, 100.0)
gap = st.floats(0.1, 20.0)


@st.composite
def kb_tracks(draw, min_marks=1, max_marks=10, tcb=True, uniform=False):
    n = draw(st.integers(min_marks, max_marks))
    start = draw(st.floats(-50.0, 50.0))
    if uniform:
        h = draw(gap)
        keys = [start + i * h for i in range(n)]
    else:
        keys = [start]
        for _ in range(n - 1):
            keys.append(keys[-1] + draw(gap))
    assume(len(set(keys)) == n)
    nparams = draw(st.integers(0, 3)) if tcb is None else 3 if tcb else 0
    marks = []
    for k in keys:
        vals = [draw(value)] + [draw(unit) for _ in range(nparams)]
        marks.append((k, tuple(vals)))
    return Track("px", marks)


def tcb_of(track):
    """Per key (P, T, C, B) straight from the marks, missing = 0."""
    return [tuple(list(v) + [0.0] * (4 - len(v))) for v in (m[1] for m in track.marks())]


def reference_spline(track, t):
    """SPEC section 8 transcribed literally: tangents, spacing, Hermite basis."""
    keys = track.keys()
    rows = tcb_of(track)
    P = [r[0] for r in rows]
    n = len(keys)
    if n == 1 or t <= keys[0]:
        return P[0]
    if t >= keys[-1]:
        return P[-1]

    def tangents(i):
        T, C, B = rows[i][1:4]
        d0 = P[i] - P[i - 1] if i > 0 else 0.0
        d1 = P[i + 1] - P[i] if i < n - 1 else 0.0
        out = ((1 - T) * (1 + C) * (1 + B) * d0 + (1 - T) * (1 - C) * (1 - B) * d1) / 2
        inc = ((1 - T) * (1 - C) * (1 + B) * d0 + (1 - T) * (1 + C) * (1 - B) * d1) / 2
        if 0 < i < n - 1:
            N0, N1 = keys[i] - keys[i - 1], keys[i + 1] - keys[i]
            out *= 2 * N1 / (N0 + N1)
            inc *= 2 * N0 / (N0 + N1)
        return inc, out

    i = max(j for j in range(n - 1) if keys[j] <= t)
    u = (t - keys[i]) / (keys[i + 1] - keys[i])
    m0 = tangents(i)[1]
    m1 = tangents(i + 1)[0]
    h00, h10 = 2 * u**3 - 3 * u**2 + 1, u**3 - 2 * u**2 + u
    h01, h11 = -2 * u**3 + 3 * u**2, u**3 - u**2
    return h00 * P[i] + h10 * m0 + h01 * P[i + 1] + h11 * m1


def scale(track):
    return max(1.0, max(abs(v[0]) for _, v in track.marks()))


# ---------------------------------------------------------------- linear

def test_linear_between_and_outside():
    t = Track("px", [(0, (0.0, 10.0)), (4, (8.0, 20.0)), (6, (2.0, 0.0))])
    assert linear_value(t, 1.0) == 2.0
    assert linear_value(t, 5.0) == 5.0
    assert linear_value(t, 1.0, 1) == 12.5
    assert linear_value(t, -3.0) == 0.0 and linear_value(t, 99.0) == 2.0
    assert linear_value(t, 4.0) == 8.0
    assert math.isnan(linear_value(t, float("nan")))
    with pytest.raises(ScriptRuntimeError, match="value index 2 out of range"):
        linear_value(t, 1.0, 2)


@FAST
@given(kb_tracks(tcb=False), st.floats(-100, 300))
def test_linear_matches_two_point_formula(track, t):
    keys = track.keys()
    P = [v[0] for _, v in track.marks()]
    got = linear_value(track, t)
    if t <= keys[0]:
        assert got == P[0]
    elif t >= keys[-1]:
        assert got == P[-1]
    else:
        i = bisect_right(keys, t) - 1
        w = (t - keys[i]) / (keys[i + 1] - keys[i])
        assert got == pytest.approx((1 - w) * P[i] + w * P[i + 1], abs=1e-9 * scale(track))
        assert min(P[i], P[i + 1]) - 1e-9 <= got <= max(P[i], P[i + 1]) + 1e-9


# ---------------------------------------------------------------- spline

def test_single_mark_is_constant_and_two_marks():
    one = Track("px", [(3, (7.0, 0.5, 0.5, 0.5))])
    assert [spline_value(one, t) for t in (-10.0, 3.0, 10.0)] == [7.0, 7.0, 7.0]
    two = Track("px", [(0, (0.0,)), (2, (4.0,))])
    # first key: out = d1/2 = 2, last key: in = d0/2 = 2 (per u); a cubic through
    # 0 and 4 with both tangents 2: p(u) = 2u + 6u^2 - 4u^3
    u = 0.25
    assert spline_value(two, 2 * u) == pytest.approx(2 * u + 6 * u**2 - 4 * u**3)


def test_outside_the_key_range_holds_the_end_values():
    t = Track("px", [(0, (1.0, -0.5)), (5, (3.0, 0.2)), (9, (-2.0, 0.0))])
    assert spline_value(t, -100.0) == 1.0
    assert spline_value(t, 9.0) == -2.0
    assert spline_value(t, 1e300) == -2.0
    assert math.isnan(spline_value(t, float("nan")))


def test_spline_needs_a_value():
    t = Track("px", [(0, ()), (1, ())])
    with pytest.raises(ScriptRuntimeError, match="has no values"):
        spline_value(t, 0.5)


@FAST
@given(kb_tracks(tcb=None))
def test_spline_passes_through_every_key(track):
    for k, v in track.marks():
        assert spline_value(track, k) == v[0]


@FAST
@given(kb_tracks(min_marks=2, tcb=None), st.data())
def test_spline_matches_the_spec_formulas(track, data):
    keys = track.keys()
    t = data.draw(st.floats(keys[0] - 5, keys[-1] + 5))
    assert spline_value(track, t) == pytest.approx(reference_spline(track, t),
                                                   abs=1e-9 * scale(track), rel=1e-9)


@FAST
@given(kb_tracks(min_marks=4, tcb=False, uniform=True), st.data())
def test_zero_tcb_on_uniform_keys_is_catmull_rom(track, data):
    keys = track.keys()
    P = [v[0] for _, v in track.marks()]
    i = data.draw(st.integers(1, len(keys) - 3))       # both ends interior keys
    u = data.draw(st.floats(0.0, 1.0))
    t = keys[i] + u * (keys[i + 1] - keys[i])
    assume(keys[i] <= t < keys[i + 1])
    u = (t - keys[i]) / (keys[i + 1] - keys[i])
    p0, p1, p2, p3 = P[i - 1], P[i], P[i + 1], P[i + 2]
    cr = 0.5 * (2 * p1 + (-p0 + p2) * u + (2 * p0 - 5 * p1 + 4 * p2 - p3) * u**2
                + (-p0 + 3 * p1 - 3 * p2 + p3) * u**3)
    assert spline_value(track, t) == pytest.approx(cr, abs=1e-9 * scale(track))


@FAST
@given(kb_tracks(min_marks=2), st.data())
def test_derivative_is_the_curves_slope(track, data):
    curve = spline_curve(track)
    keys = track.keys()
    i = data.draw(st.integers(0, len(keys) - 2))
    u = data.draw(st.floats(0.1, 0.9))
    t = keys[i] + u * (keys[i + 1] - keys[i])
    e = 1e-5 * (keys[i + 1] - keys[i])
    fd = (spline_value(track, t + e) - spline_value(track, t - e)) / (2 * e)
    assert curve.derivative(t) == pytest.approx(fd, rel=1e-4, abs=1e-5 * scale(track))


@FAST
@given(kb_tracks(min_marks=3), st.data())
def test_zero_continuity_gives_equal_speed_on_both_sides(track, data):
    marks = [(k, (v[0], v[1], 0.0, v[3])) for k, v in track.marks()]
    track = Track("px", marks)
    curve = spline_curve(track)
    keys = track.keys()
    for k in keys[1:-1]:
        left, right = curve.derivative(k, -1), curve.derivative(k, +1)
        assert left == pytest.approx(right, rel=1e-9, abs=1e-9 * scale(track))


def test_nonzero_continuity_breaks_the_slope():
    t = Track("px", [(0, (0.0, 0.0, 0.0)), (1, (1.0, 0.0, 0.8)), (3, (0.0, 0.0, 0.0))])
    c = spline_curve(t)
    assert abs(c.derivative(1.0, -1) - c.derivative(1.0, +1)) > 0.1


@FAST
@given(kb_tracks(min_marks=3), st.data())
def test_tension_one_gives_zero_tangents(track, data):
    marks = track.marks()
    i = data.draw(st.integers(0, len(marks) - 1))
    k, v = marks[i]
    marks[i] = (k, (v[0], 1.0, v[2], v[3]))
    track = Track("px", marks)
    curve = spline_curve(track)
    assert curve.incoming[i] == 0.0 and curve.outgoing[i] == 0.0
    if i > 0:
        assert curve.derivative(k, -1) == pytest.approx(0.0, abs=1e-9 * scale(track))
    if i < len(marks) - 1:
        assert curve.derivative(k, +1) == pytest.approx(0.0, abs=1e-9 * scale(track))


@FAST
@given(kb_tracks(min_marks=3), st.data(), st.sampled_from([1.0, -1.0]))
def test_full_bias_takes_one_chord(track, data, b):
    """B = 1: both tangents are the incoming chord d0; B = -1: the outgoing d1
    (in frames: 2*d/(N0+N1), i.e. d/h on uniform keys)."""
    marks = track.marks()
    i = data.draw(st.integers(1, len(marks) - 2))
    k, v = marks[i]
    marks[i] = (k, (v[0], 0.0, 0.0, b))
    track = Track("px", marks)
    keys = track.keys()
    P = [m[1][0] for m in marks]
    d0, d1 = P[i] - P[i - 1], P[i + 1] - P[i]
    N0, N1 = keys[i] - keys[i - 1], keys[i + 1] - keys[i]
    chord = d0 if b > 0 else d1
    curve = spline_curve(track)
    tol = 1e-9 * scale(track)
    assert curve.outgoing[i] == pytest.approx(chord * 2 * N1 / (N0 + N1), abs=tol)
    assert curve.incoming[i] == pytest.approx(chord * 2 * N0 / (N0 + N1), abs=tol)
    for side in (-1, 1):
        assert curve.derivative(k, side) == pytest.approx(2 * chord / (N0 + N1), abs=tol)


def test_bias_overshoots_and_undershoots():
    # a rise then a plateau: B=1 keeps the rise's slope through the top key
    # (overshoot past 1), B=-1 takes the plateau's (no overshoot).
    def track(b):
        z = (0.0, 0.0, 0.0)
        return Track("px", [(0, (0.0, *z)), (1, (1.0, 0.0, 0.0, b)), (2, (1.0, *z)),
                            (3, (1.0, *z))])
    over = max(spline_value(track(1.0), 1 + j / 100) for j in range(100))
    under = max(spline_value(track(-1.0), 1 + j / 100) for j in range(100))
    assert over > 1.05
    assert under == pytest.approx(1.0, abs=1e-12)
    assert spline_curve(track(-1.0)).derivative(1.0, +1) == 0.0


def test_first_and_last_key_handling():
    t = Track("px", [(0, (0.0, 0.0, 0.0, 0.5)), (2, (4.0, 0.0, 0.0, 0.0)),
                     (6, (-4.0, 0.0, 0.0, 0.5))])
    c = spline_curve(t)
    # first key: d0 = 0, no spacing factor: out = (1-B) d1 / 2
    assert c.outgoing[0] == pytest.approx(0.5 * 4.0 / 2)
    # last key: d1 = 0: in = (1+B) d0 / 2
    assert c.incoming[2] == pytest.approx(1.5 * -8.0 / 2)


def test_spline_follows_changes_without_mkspline():
    t = Track("px", [(0, (0.0,)), (10, (10.0,))])
    first = spline_curve(t)
    assert spline_curve(t) is first               # cached while unchanged
    before = spline_value(t, 5.0)
    t.insert(5, (20.0,))
    assert spline_value(t, 5.0) == 20.0 != before
    t.insert(5, (-3.0,))
    assert spline_value(t, 5.0) == -3.0
    t.delete(5)
    assert spline_value(t, 5.0) == before


def test_mkspline_forces_a_rebuild():
    t = Track("px", [(0, (0.0,)), (10, (10.0,))])
    first = spline_curve(t)
    again = mkspline(t)
    assert again is not first and spline_curve(t) is again
    with pytest.raises(ScriptRuntimeError, match="track 'e' is empty"):
        mkspline(Track("e"))


# ---------------------------------------------------------------- accmotion

def test_accmotion_ballistic_example():
    t = Track("pz", [(0, (10.0, 2.0, -0.98))])
    assert accmotion_value(t, 0.0) == 10.0
    assert accmotion_value(t, 3.0) == pytest.approx(10.0 + 6.0 - 0.98 * 4.5)
    assert accmotion_value(t, -1.0) == pytest.approx(10.0 - 2.0 - 0.49)


def test_accmotion_groups_and_errors():
    t = Track("p", [(0, (1.0, 2.0, 0.0, 5.0, 0.0, 2.0))])
    assert accmotion_value(t, 2.0, 0) == 5.0
    assert accmotion_value(t, 2.0, 1) == 5.0 + 4.0
    with pytest.raises(ScriptRuntimeError, match="group 2 needs values 6 to 8"):
        accmotion_value(t, 1.0, 2)
    with pytest.raises(ScriptRuntimeError, match="has 2 values per mark"):
        accmotion_value(Track("q", [(0, (1.0, 2.0))]), 1.0)
    with pytest.raises(ScriptRuntimeError, match="not a whole number"):
        accmotion_value(t, 1.0, 0.5)


@st.composite
def acc_tracks(draw):
    n = draw(st.integers(1, 8))
    keys = sorted(set(draw(st.lists(st.floats(-100, 100), min_size=n, max_size=n))))
    return Track("pz", [(k, (draw(value), draw(st.floats(-10, 10)), draw(st.floats(-2, 2))))
                        for k in keys])


@FAST
@given(acc_tracks(), st.floats(-200, 200))
def test_accmotion_matches_closed_form(track, t):
    marks = track.marks()
    before = [m for m in marks if m[0] <= t]
    key, (x0, v0, a) = before[-1] if before else marks[0]
    d = t - key
    assert accmotion_value(track, t) == pytest.approx(x0 + v0 * d + 0.5 * a * d * d,
                                                      rel=1e-12, abs=1e-9)


# ---------------------------------------------------------------- storage contract

class DictTrack(Track):
    """A Track keeping its marks elsewhere (as the F-curve subclass will), with a
    version that follows an external edit counter."""

    def __init__(self, name):
        self.store = {}
        self.edits = 0
        super().__init__(name)

    @property
    def version(self):
        return self.edits

    def _read(self):
        keys = sorted(self.store)
        return keys, [self.store[k] for k in keys]

    def _write(self, key, values):
        self.store[key] = values
        self.edits += 1

    def _erase(self, key):
        del self.store[key]
        self.edits += 1

    def _write_all(self, keys, values, nvalues):
        self.store = dict(zip(keys, values))
        self._declared = nvalues
        self.edits += 1


def test_subclass_storage_and_external_edits():
    t = DictTrack("fc")
    t.insert(0, (0.0,))
    t.insert(10, (10.0,))
    t.insert(5, (2.0,))
    assert t.keys() == [0.0, 5.0, 10.0] and t.prev_key(5) == 0.0
    assert spline_value(t, 5.0) == 2.0
    t.store[5.0] = (7.0,)            # an edit made outside (the Graph Editor)
    t.edits += 1
    assert spline_value(t, 5.0) == 7.0
    assert linear_value(t, 7.5) == 8.5
    c = t.copy()
    assert type(c) is Track and c.marks() == t.marks()
