"""Benchmark of track evaluation: run ``python benchmarks/tracks.py`` from the repo root.

(a) the per-call cost of ``spline()`` called from Script code, against a
    hand-written Python cubic Hermite evaluation of the same track (target: at
    most 2x). Loop overhead is measured and subtracted on both sides.
(b) the vectorised numpy evaluator against a per-sample Python loop over
    10^6 samples (target: at least 50x faster).

Times are the best of a few repeats (time.perf_counter).
"""

import math
import os
import sys
from bisect import bisect_right

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)

from timing import best as _best  # noqa: E402  (benchmarks/timing.py)
from script_addon.tracks import Track, spline_array, spline_curve, spline_value  # noqa: E402

NMARKS = 50
NCALLS = 200_000
NSAMPLES = 1_000_000
REPEATS = 5


def best(fn, repeat=REPEATS):
    return _best(fn, repeat)


def mark(i):
    """The i-th mark of the benchmark track (uneven keys, varied T, C, B)."""
    return (i * 2.0 + (i % 3) * 0.7, 10.0 * math.sin(i), 0.3 * math.cos(i),
            0.2 * math.sin(2 * i), -0.1 * math.cos(3 * i))


def make_track():
    t = Track("px")
    for i in range(NMARKS):
        k, *vals = mark(i)
        t.insert(k, vals)
    return t


def hand_written(track):
    """A hand-written Hermite evaluator: precomputed tangents, bisect, basis."""
    c = spline_curve(track)
    K, P, M0, M1 = c.keys, c.values, c.outgoing, c.incoming

    def hermite(t):
        if t <= K[0]:
            return P[0]
        if t >= K[-1]:
            return P[-1]
        i = bisect_right(K, t) - 1
        u = (t - K[i]) / (K[i + 1] - K[i])
        u2 = u * u
        u3 = u2 * u
        return ((2 * u3 - 3 * u2 + 1) * P[i] + (u3 - 2 * u2 + u) * M0[i]
                + (-2 * u3 + 3 * u2) * P[i + 1] + (u3 - u2) * M1[i + 1])

    return hermite


def python_costs(track):
    hermite = hand_written(track)
    step = (track.last_key() + 5.0) / NCALLS

    def empty():
        for i in range(NCALLS):
            x = i * step  # noqa: F841

    def hand():
        for i in range(NCALLS):
            x = hermite(i * step)  # noqa: F841

    def ours():
        for i in range(NCALLS):
            x = spline_value(track, i * step)  # noqa: F841

    base = best(empty)
    return (best(hand) - base) / NCALLS, (best(ours) - base) / NCALLS, step


SCRIPT = """
track px;
real i;
for (i = 0; i < {n}; i = i + 1)
    tkinsert(px, i * 2 + fmod(i, 3) * 0.7, 10 * sin(i), 0.3 * cos(i),
             0.2 * sin(2 * i), -0.1 * cos(3 * i));
function withspline(real n, step) real i, x; {{
    for (i = 0; i < n; i = i + 1) x = spline(px, i * step);
    return x;
}}
function without(real n, step) real i, x; {{
    for (i = 0; i < n; i = i + 1) x = i * step;
    return x;
}}
"""


def script_cost(step):
    """Per-call cost of spline() from Script, or None if the runtime is missing."""
    try:
        from script_addon.runtime.interp import Runtime
    except ImportError:
        return None, None
    rt = Runtime(out=lambda s: None)
    rt.run_source(SCRIPT.format(n=NMARKS), "bench.s")
    track = rt.globals["px"]
    assert track.marks() == make_track().marks(), "Script built a different track"
    with_s = best(lambda: rt.run_source(f"r = withspline({NCALLS}, {step!r});", "b.s"))
    without = best(lambda: rt.run_source(f"r = without({NCALLS}, {step!r});", "b.s"))
    return (with_s - without) / NCALLS, track


def part_a():
    track = make_track()
    hand, ours, step = python_costs(track)
    print(f"(a) spline() per call, track of {NMARKS} marks, {NCALLS} calls, "
          f"best of {REPEATS}")
    print(f"    hand-written Python Hermite:        {hand * 1e9:8.1f} ns/call")
    print(f"    spline_value() called from Python:  {ours * 1e9:8.1f} ns/call"
          f"   ratio {ours / hand:5.2f}x")
    sc, _ = script_cost(step)
    if sc is None:
        print("    Script runtime not available (ImportError): measured the built-in "
              "from Python only")
        ratio = ours / hand
    else:
        print(f"    spline() called from Script code:   {sc * 1e9:8.1f} ns/call"
              f"   ratio {sc / hand:5.2f}x")
        ratio = sc / hand
    print(f"    target <= 2x: {'met' if ratio <= 2.0 else 'NOT met'} ({ratio:.2f}x)")


def part_b():
    import numpy as np
    track = make_track()
    lo, hi = track.first_key() - 5.0, track.last_key() + 5.0
    step = (hi - lo) / NSAMPLES
    frames = lo + np.arange(NSAMPLES) * step                 # a timeline, ascending
    shuffled = np.random.default_rng(1985).permutation(frames)
    print(f"(b) {NSAMPLES} samples of the same track, best of 3")
    for label, ts in (("ascending times (timeline sampling)", frames),
                      ("the same times shuffled", shuffled)):
        tl = ts.tolist()

        def loop():
            return [spline_value(track, t) for t in tl]

        def vect():
            return spline_array(track, ts)

        a = np.array(loop())
        assert np.array_equal(a, vect()), "vectorised and per-call values differ"
        t_loop = best(loop, 3)
        t_vect = best(vect, 3)
        r = t_loop / t_vect
        print(f"    {label}:")
        print(f"      per-sample Python loop (spline_value): {t_loop:7.3f} s")
        print(f"      vectorised spline_array:               {t_vect:7.4f} s"
              f"   speed-up {r:6.1f}x"
              + (f"; target >= 50x: {'met' if r >= 50 else 'NOT met'}"
                 if ts is frames else ""))


if __name__ == "__main__":
    part_a()
    part_b()
