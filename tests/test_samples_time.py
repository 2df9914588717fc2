"""The samples of SPEC §15-§16 (issue 13, point 5) in the terminal
interpreter: time_modifier.s (a parent that eases its children in and out
with a spline track driving setrate) and ball_paddle.s (a ball that tells
a paddle where it will land). Expected values come from the samples' own
tracks and geometry, read with the library, not from their output."""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np

from script_addon.runtime.events import walk
from script_addon.runtime.interp import Runtime
from script_addon.tracks import spline_value

SAMPLES = Path(__file__).resolve().parent.parent / "samples"


def run(name, probe, frames=3000):
    rec, out = [], []
    rt = Runtime(out=out.append, err=out.append, trusted=False,
                 options={"display": "none", "frames": frames, "no_signals": True,
                          "after_cycle": lambda rt, root, count: rec.append(probe(rt, root))})
    rt.current_dir = str(SAMPLES)
    rt.run_source((SAMPLES / name).read_text(), str(SAMPLES / name))
    return rec, rt, "".join(out)


def at(rt, name):
    return rt.world.world_matrix(name)[:3, 3].copy()


def test_time_modifier_eases_its_children_in_and_out():
    def probe(rt, root):
        insts = {inst.script.name: inst for inst, _ in walk(root)}
        kids = [insts[n] for n in ("orbit", "bobbing") if n in insts]
        return (root.t, root.rate, [(k.t, k.eff) for k in kids], at(rt, "ball"))

    rec, rt, out = run("time_modifier.s", probe)
    speed = rt.G["v_speed"]
    assert len(rec) == 121 and out.endswith("turns\n")
    t = 0.0
    for f, (mt, rate, kids, _) in enumerate(rec[:-1]):
        # the modifier's rate in cycle f is its spline track at f, and its t
        # (and its children's, at rate 1 x its rate) advanced by it
        assert rate == spline_value(speed, f)
        t += rate
        assert mt == t
        for kt, eff in kids:
            assert eff == rate and kt == t
    rates = [r[1] for r in rec]
    assert rates[0] == 0.0 and rates[84] == 0.0 and abs(rates[120]) < 1e-12
    assert all(r == 1.0 for r in rates[24:61])
    assert all(0 < r < 1 for r in rates[1:24]) and all(0 < r < 1 for r in rates[61:84])
    assert min(rates[85:120]) == -1.0 and all(r < 0 for r in rates[85:120])
    # the orbiting ball: on its circle at the angle of its own (fractional)
    # t as it ran, so it eases in, holds its speed, stops and comes back
    steps = []
    for f in range(1, 120):
        p = rec[f][3]
        kt_before = rec[f - 1][2][0][0]
        assert np.allclose(p, [8 * math.cos(0.1 * kt_before), 8 * math.sin(0.1 * kt_before), 0])
        steps.append(np.linalg.norm(rec[f][3] - rec[f - 1][3]))
    # at rest, easing in (ever faster), at full speed: a chord of 0.1 rad on r = 8
    assert steps[0] == 0.0 and all(a < b for a, b in zip(steps[:20], steps[1:21]))
    assert all(abs(x - 16 * math.sin(0.05)) < 1e-9 for x in steps[30:55])
    kid_t = [r[2][0][0] for r in rec[:120]]
    assert 83 <= kid_t.index(max(kid_t)) <= 86          # it stops where the rate is 0
    assert rec[119][2][0][0] < rec[100][2][0][0] < rec[85][2][0][0]   # backward


def test_ball_tells_the_paddle_where_it_will_land():
    def probe(rt, root):
        return (at(rt, "ball"), at(rt, "paddle"), rt.world.getobj("paddle", "sx"),
                tuple(rt.world.lookup("paddle").color))

    rec, rt, out = run("ball_paddle.s", probe)
    assert out.endswith("8 catches, 0 misses\n")
    plans = [(int(f), float(x), float(y), int(d)) for f, x, y, d in re.findall(
        r"ball, frame (\d+): hop \d+, landing at \(([-\d.]+), ([-\d.]+)\) at frame (\d+)", out)]
    told = [(int(f), int(d), int(s)) for f, d, s in re.findall(
        r"paddle, frame (\d+): \([-\d., ]+\) at frame (\d+), sent at (\d+)", out)]
    assert len(plans) == len(told) == 8
    zland = rt.G["v_zland"]
    radius = 1.0
    for (f, x, y, due), (ft, due_t, sent) in zip(plans, told):
        # the paddle hears of the plan in the next cycle, stamped with its frame
        assert (ft, due_t, sent) == (f + 1, due, f)
        ball, pad, _, color = rec[due]
        # in the landing frame the ball rests on the paddle, centred on it
        assert abs(ball[2] - zland) < 1e-9 and np.allclose(ball[:2], pad[:2], atol=1e-9)
        assert abs(ball[0] - x) < 0.006 and abs(ball[1] - y) < 0.006
    # between landings the ball flies above the paddle's top and inside the room
    for ball, pad, sx, _ in rec:
        assert ball[2] >= zland - 1e-9 and ball[2] + radius < 10
        assert abs(ball[0]) + radius < 20 and abs(ball[1]) + radius < 20
        assert abs(pad[0]) + sx / 2 < 20 and abs(pad[1]) + sx / 2 < 20
    # it flashes in each landing frame (sendafter's impact notice), and is
    # grey again 3 frames later
    grey, flash = (0.3, 0.3, 0.35), (1.0, 0.8, 0.2)
    dues = {due for _, _, _, due in plans}
    for f, (_, _, _, color) in enumerate(rec[:-1]):
        landed = [d for d in dues if d <= f < d + 3]
        assert np.allclose(color, flash if landed else grey), f
