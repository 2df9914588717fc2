"""pscollision: a sphere moving from centre 0 to centre 1 against a plane."""

import math
import sys

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from script_addon.builtins.collision import pscollision
from script_addon.builtins.registry import BUILTINS
from script_addon.errors import ScriptRuntimeError

HUGE = sys.float_info.max
FAST = settings(max_examples=200, deadline=None)
FLOOR = (0.0, 0.0, 1.0, 0.0)              # the plane z = 0


def hit(plane, p0, p1, r):
    return pscollision(*plane, *p0, *p1, r)


def test_registered():
    b = BUILTINS.get("pscollision")
    assert b.group == "collision" and b.min_args == b.max_args == 11 and not b.rt


def test_approaching():
    assert hit(FLOOR, (0, 0, 5), (0, 0, -5), 1.0) == pytest.approx(0.4)
    # gap 2.5 at the start, closing by 3 over the step (sideways motion is free)
    assert hit(FLOOR, (1, 2, 3), (4, 5, 0), 0.5) == pytest.approx(2.5 / 3.0)


def test_touching_exactly_at_the_end():
    assert hit(FLOOR, (0, 0, 3), (0, 0, 1), 1.0) == 1.0


def test_stopping_short():
    assert hit(FLOOR, (0, 0, 5), (0, 0, 1.5), 1.0) == HUGE


def test_receding():
    assert hit(FLOOR, (0, 0, 2), (0, 0, 9), 1.0) == HUGE
    assert hit(FLOOR, (0, 0, -2), (0, 0, -9), 1.0) == HUGE


def test_parallel():
    assert hit(FLOOR, (0, 0, 2), (50, -7, 2), 1.0) == HUGE
    assert hit(FLOOR, (0, 0, 1), (50, -7, 1), 1.0) == 0.0      # sliding in contact


def test_already_touching_or_penetrating():
    assert hit(FLOOR, (0, 0, 1), (0, 0, -3), 1.0) == 0.0       # touching, approaching
    assert hit(FLOOR, (0, 0, 0.5), (0, 0, -3), 1.0) == 0.0     # penetrating
    assert hit(FLOOR, (0, 0, 0), (0, 0, 3), 1.0) == 0.0        # centre on the plane
    assert hit(FLOOR, (3, 3, 1), (3, 3, 1), 1.0) == 0.0        # touching, at rest


def test_separating_contact_is_not_a_new_collision():
    # right after a bounce the ball touches the floor and moves up: no collision
    assert hit(FLOOR, (0, 0, 1), (0, 0, 2), 1.0) == HUGE
    assert hit(FLOOR, (0, 0, 0.5), (0, 0, 0.7), 1.0) == HUGE
    assert hit(FLOOR, (0, 0, -1), (0, 0, -1.5), 1.0) == HUGE


def test_passing_through_within_one_step():
    # from z=10 to z=-10 with r=2: first touch when the centre is at z=2
    assert hit(FLOOR, (0, 0, 10), (0, 0, -10), 2.0) == pytest.approx(0.4)


def test_either_side_of_the_plane():
    assert hit(FLOOR, (0, 0, -10), (0, 0, 10), 2.0) == pytest.approx(0.4)
    wall = (-1.0, 0.0, 0.0, 4.0)                 # x = 4, normal towards -x
    assert hit(wall, (0, 0, 0), (8, 0, 0), 1.0) == pytest.approx(3 / 8)
    assert hit(wall, (8, 0, 0), (0, 0, 0), 1.0) == pytest.approx(3 / 8)


def test_zero_radius():
    assert hit(FLOOR, (0, 0, 4), (0, 0, -4), 0.0) == 0.5
    assert hit(FLOOR, (0, 0, 0), (0, 0, -4), 0.0) == 0.0
    assert hit(FLOOR, (0, 0, 4), (0, 0, 1), 0.0) == HUGE


def test_normal_is_normalised():
    assert hit((0, 0, 10.0, -20.0), (0, 0, 10), (0, 0, 0), 1.0) == pytest.approx(7 / 10)
    tilted = (1.0, 1.0, 0.0, 0.0)                # x + y = 0
    d0 = 10 / math.sqrt(2)                       # distance of (5, 5, 0)
    assert hit(tilted, (5, 5, 0), (-5, -5, 0), 1.0) == pytest.approx((d0 - 1) / (2 * d0))


def test_bad_arguments():
    with pytest.raises(ScriptRuntimeError, match="normal .* is zero"):
        hit((0.0, 0.0, 0.0, 1.0), (0, 0, 0), (1, 1, 1), 1.0)
    with pytest.raises(ScriptRuntimeError, match="negative"):
        hit(FLOOR, (0, 0, 5), (0, 0, -5), -1.0)
    with pytest.raises(ScriptRuntimeError, match="finite"):
        hit(FLOOR, (0, 0, math.nan), (0, 0, -5), 1.0)


coord = st.floats(-100, 100)


@FAST
@given(st.tuples(coord, coord, coord).filter(lambda n: math.hypot(*n) > 1e-3), coord,
       st.tuples(coord, coord, coord), st.tuples(coord, coord, coord), st.floats(0, 20))
def test_result_is_the_first_touch(normal, d, p0, p1, r):
    plane = (*normal, d)
    f = hit(plane, p0, p1, r)
    norm = math.hypot(*normal)

    def dist(s):
        c = [a + s * (b - a) for a, b in zip(p0, p1)]
        return abs(sum(n * x for n, x in zip(normal, c)) + d) / norm

    assert type(f) is float
    if f == HUGE:
        # never within r during the step (beyond rounding) unless separating
        start_contact = dist(0.0) <= r
        if not start_contact:
            assert all(dist(j / 64) > r - 1e-6 * (1 + r + dist(0.0))
                       for j in range(65))
        return
    assert 0.0 <= f <= 1.0
    scale = 1e-6 * (1 + abs(d) / norm + r + max(map(abs, p0 + p1)))
    if f > 0.0:
        assert dist(f) == pytest.approx(r, abs=scale)        # touching at f
        assert all(dist(f * j / 32) >= r - scale for j in range(32))   # not before
    else:
        assert dist(0.0) <= r + scale
