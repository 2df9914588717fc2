"""The samples of SPEC §17 (issue 14, point 6) in the terminal interpreter,
untrusted, without user Python built-ins: ik_reach.s (a rig with bounds
driven by ikchain reaching for a moving target) and balls.s (balls
colliding with each other through sscollision and with an irregular object
through objcollision)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from script_addon.runtime.interp import Runtime
from script_addon.scene.meshcollision import object_mesh
from test_meshcollision import distance

SAMPLES = Path(__file__).resolve().parent.parent / "samples"


def run(name, probe, frames=3000):
    rec = []
    out = []
    rt = Runtime(out=out.append, err=out.append, trusted=False,
                 options={"display": "none", "frames": frames, "no_signals": True,
                          "after_cycle": lambda rt, root, count: rec.append(probe(rt))})
    rt.current_dir = str(SAMPLES)
    rt.run_source((SAMPLES / name).read_text(), str(SAMPLES / name))
    assert "".join(out) == ""
    return rec, rt


def at(rt, name):
    return rt.world.world_matrix(name)[:3, 3].copy()


def test_ik_reach_follows_the_target_within_the_bounds():
    rec, rt = run("ik_reach.s", lambda rt: (
        at(rt, "hand"), at(rt, "ball"), at(rt, "part1"), rt.G["v_miss"],
        [rt.world.get(n).rot for n in ("part0", "part1", "part2")]))
    assert len(rec) == 481
    reached = pointed = 0
    for hand, goal, shoulder, miss, rots in rec[1:]:
        d = np.linalg.norm(goal - shoulder)
        if d < 21 - 1e-3:
            assert np.linalg.norm(hand - goal) < 1e-6 and miss < 1e-6
            reached += 1
        elif d > 21 + 1e-3:
            u = (goal - shoulder) / d
            h = (hand - shoulder) / np.linalg.norm(hand - shoulder)
            assert np.linalg.norm(h - u) < 1e-5
            assert miss == pytest.approx(d - 21, abs=1e-5)
            pointed += 1
        (p0, p1, p2) = rots
        assert p0[:2] == (0.0, 0.0) and p1[0] == p1[2] == 0.0 and p2[0] == p2[2] == 0.0
        assert -math.pi <= p1[1] <= math.pi / 2 and 0.0 <= p2[1] <= math.pi
    assert reached > 300 and pointed > 10
    targets = np.array([r[1] for r in rec])
    assert len(np.unique(targets.round(9), axis=0)) > 400       # a moving target
    assert rt.G["v_worst"] < 1e-6


def test_balls_collide_with_each_other_the_room_and_the_rock():
    rec, rt = run("balls.s", lambda rt: (at(rt, "ball"), at(rt, "ball2")))
    assert len(rec) == 601
    r = rt.G["v_r"]
    assert r == 1.0
    a = np.array([x[0] for x in rec])
    b = np.array([x[1] for x in rec])
    assert np.all(np.linalg.norm(a - b, axis=1) >= 2 * r - 1e-9)   # never overlap
    for p in (a, b):                                   # inside the room
        assert np.all(p[:, :2] >= -20 + r - 1e-9) and np.all(p[:, :2] <= 20 - r + 1e-9)
        assert np.all(p[:, 2] >= -10 + r - 1e-9)
    rock = object_mesh(rt.world, "rock")
    near = [p for p in np.concatenate([a, b]) if np.linalg.norm(p - rock.verts.mean(0)) < 8]
    assert near and all(distance(rock, p) >= r - 1e-9 for p in near)   # never in the rock
    assert rt.G["v_ballhits"] >= 1 and rt.G["v_rockhits"] >= 1 and rt.G["v_hits"] >= 10
    # at the balls' meeting the velocities were exchanged along the centre
    # line: the momentum (equal masses) is the same before and after
    va, vb = np.diff(a, axis=0), np.diff(b, axis=0)
    d = np.linalg.norm(a - b, axis=1)
    k = int(np.argmin(d))
    assert d[k] < 2 * r + 1.0
    before, after = va[k - 2] + vb[k - 2], va[k + 1] + vb[k + 1]
    assert np.allclose(before[:2], after[:2], atol=1e-9)       # x, y: no wall involved
