"""The samples of the thesis's section 3.4 (samples/*.s) in the terminal
interpreter: each runs to its end, and each moves as it should.

Every motion test runs a sample as the terminal interpreter does (its folder's
``script_builtins.py`` loaded, data found from its folder) and samples the
object world after every activation cycle (the runtime option
``after_cycle``), so element ``f`` of a recording is frame ``f``. Expected
values come from the samples' own data files, read here with the track
library, and from the objects' geometry (the room's walls, the arm's links),
not from the programs.
"""

from __future__ import annotations

import importlib.util
import io
import math
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

import regis_reader as rr
from script_addon import cli
from script_addon.runtime.interp import Runtime
from script_addon.tracks import linear_value, load_trk, spline_value

ROOT = Path(__file__).resolve().parent.parent
SAMPLES = ROOT / "samples"


# ---------------------------------------------------------------- helpers
#: A bound on every play, so that a broken sample fails instead of hanging.
MAX_FRAMES = 3000


def run_sample(name, probe, replace=None, frames=MAX_FRAMES):
    """Run samples/NAME; ``probe(rt, root)`` after every cycle.

    ``replace`` maps exact source fragments to their replacements (to change a
    global's initialiser). Returns (list of probe results, runtime, root).
    """
    path = SAMPLES / name
    text = path.read_text()
    for old, new in (replace or {}).items():
        assert old in text, old
        text = text.replace(old, new)
    rec, roots = [], []

    def after(rt, root, count):
        assert count == len(rec) + 1
        roots[:] = [root]
        rec.append(probe(rt, root))

    out = []
    rt = Runtime(out=out.append, err=out.append,
                 options={"display": "none", "after_cycle": after, "frames": frames,
                          "no_signals": True})
    rt.load_builtins_file(SAMPLES / "script_builtins.py")
    rt.current_dir = str(SAMPLES)
    rt.run_source(text, str(path))
    rt.close()
    return rec, rt, (roots[0] if roots else None)


def track(name):
    return load_trk(SAMPLES / name)


def pos(rt, name):
    """World position of the origin of part ``name``."""
    return rt.world.world_matrix(name)[:3, 3].copy()


def part_verts(world, name):
    """World coordinates of the vertices of primitive ``name`` (drawn or hidden)."""
    v = np.asarray(world.lookup(name).shape.vertices, dtype=float)
    m = world.world_matrix(name)
    return (np.c_[v, np.ones(len(v))] @ m.T)[:, :3]


def link_tip(world, name):
    """The far end of a link (link.shp runs from z = 0 to z = 1 in its frame)."""
    return (world.world_matrix(name) @ np.array([0.0, 0.0, 1.0, 1.0]))[:3]


def room_box(world):
    """Inner faces of the room from its walls' geometry: (lo, hi) corners."""
    lo = np.array([part_verts(world, "room_wall_xn")[:, 0].max(),
                   part_verts(world, "room_wall_yn")[:, 1].max(),
                   part_verts(world, "room_floor")[:, 2].max()])
    hi = np.array([part_verts(world, "room_wall_xp")[:, 0].min(),
                   part_verts(world, "room_wall_yp")[:, 1].min(),
                   part_verts(world, "room_wall_xn")[:, 2].max()])
    return lo, hi


def ball_radius(world):
    v = part_verts(world, "ball_body")
    return float(np.linalg.norm(v - pos_of(world, "ball"), axis=1).max())


def pos_of(world, name):
    return world.world_matrix(name)[:3, 3]


def rot_y(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def ball_probe(rt, root):
    return pos(rt, "ball")


def assert_inside(centres, lo, hi, r, tol=1e-6):
    """Every centre at least ``r`` inside the box (``tol``: the sphere's
    vertices are written to 6 decimals, so its radius is 1 to 3e-7)."""
    c = np.asarray(centres)
    assert (c >= lo + r - tol).all(), (c.min(axis=0), lo + r)
    assert (c <= hi - r + tol).all(), (c.max(axis=0), hi - r)


def free_flight(p, g, lo, hi, r):
    """Frames f whose step f-1 -> f -> f+1 is ballistic: second difference
    (0, 0, g). Every other frame must be next to a wall (a bounce)."""
    free = []
    for f in range(1, len(p) - 1):
        d2 = p[f + 1] - 2 * p[f] + p[f - 1]
        if np.allclose(d2, [0, 0, g], atol=1e-9):
            free.append(f)
            continue
        # the chords of the two steps, and what a path bent by gravity can
        # reach beyond them (a low bounce comes back up to its height)
        reach = np.linalg.norm(p[f + 1] - p[f]) + np.linalg.norm(p[f] - p[f - 1]) \
            + abs(g)
        gap = min(np.min(p[f] - lo - r), np.min(hi - r - p[f]))
        assert gap <= reach + 1e-6, f"frame {f}: not ballistic and {gap} from any wall"
    return free


def sign_flips(v):
    s = np.sign(np.where(np.abs(v) < 1e-12, 0, v))
    s = s[s != 0]
    return int(np.count_nonzero(s[1:] != s[:-1]))


# ------------------------------------------------- every sample in the CLI
ALL = sorted(p.name for p in SAMPLES.glob("*.s"))


def test_the_samples_are_there():
    for name in ["hello.s", "ex1_bounce_rotate.s", "ex2_roll.s", "ex3_arm.s",
                 "ex4_cycle.s", "ex5_keyframe.s", "ex6_bounce.s", "ex7_arm.s", "dm.s"]:
        assert name in ALL


@pytest.mark.parametrize("name", ALL)
def test_sample_runs_to_its_end_in_the_terminal(name, monkeypatch):
    """Run from the repository root, as the README says. Every sample ends by
    itself (the frame bound only keeps a broken one from hanging the tests;
    the motion tests check that each play ended by itself). Each sample says
    where it differs from the thesis."""
    monkeypatch.chdir(ROOT)
    monkeypatch.delenv("SCRIPT_PATH", raising=False)
    monkeypatch.delenv("SCRIPT_DISPLAY", raising=False)
    out, err = io.StringIO(), io.StringIO()
    code = cli.main([f"samples/{name}", "--frames", str(MAX_FRAMES)],
                    stdin=io.StringIO(""), stdout=out, stderr=err)
    assert code == 0, err.getvalue()
    assert err.getvalue() == ""
    if name != "hello.s":
        head = (SAMPLES / name).read_text().split("*/", 1)[0]
        assert "Differences from the thesis" in head


# ----------------------------------------------------------------- example 1
def test_ex1_ball_rotates_while_it_bounces():
    height, spin = track("ex1_height.trk"), track("ex1_spin.trk")

    def probe(rt, root):
        w = rt.world
        return (w.getobj("ball", "pz"), w.getobj("ball", "ry"),
                w.world_matrix("ball_body")[:3, :3].copy(), pos(rt, "ball_body"))

    rec, rt, root = run_sample("ex1_bounce_rotate.s", probe)
    last = int(height.last_key())
    assert last == int(spin.last_key())
    assert len(rec) == last + 2 and root.dead          # ends when both movements end
    for f, (pz, ry, rot, centre) in enumerate(rec[:last + 1]):
        assert pz == linear_value(height, f)
        assert ry == linear_value(spin, f)
        assert np.allclose(rot, rot_y(ry), atol=1e-12)
        assert np.allclose(centre, [0, 0, pz], atol=1e-12)
    pz = np.array([r[0] for r in rec[:last + 1]])
    ry = np.array([r[1] for r in rec[:last + 1]])
    assert (np.diff(ry) > 0).all()                      # it turns every frame ...
    assert (np.diff(pz) != 0).all()                     # ... while it moves up or down
    assert sign_flips(np.diff(pz)) >= 4                 # bouncing: down, up, down, ...
    assert pz.min() == pytest.approx(1.0)               # touches the floor (radius 1)


# ----------------------------------------------------------------- example 2
def test_ex2_cylinder_displacement_is_radius_times_angle():
    roll = track("ex2_roll.trk")

    def probe(rt, root):
        w = rt.world
        return (w.getobj("cylinder", "px"), w.getobj("cylinder", "pz"),
                w.getobj("cylinder", "ry"), w.world_matrix("drum")[:3, :3].copy())

    rec, rt, root = run_sample("ex2_roll.s", probe)
    radius = float(rt.G["v_radius"])
    drum = np.asarray(rt.world.lookup("drum").shape.vertices)
    assert np.hypot(drum[:, 0], drum[:, 1]).max() == pytest.approx(radius)
    x0 = rec[0][0]
    assert rec[0][2] == 0.0
    assert len(rec) == int(roll.last_key()) + 1 and root.dead
    rx90 = np.array([[1, 0, 0], [0, 0, -1], [0, 1, 0]])
    for f, (px, pz, ry, rot) in enumerate(rec):
        assert ry == linear_value(roll, f)
        assert px - x0 == pytest.approx(radius * ry, abs=1e-12)
        assert pz == radius                              # on the floor
        assert np.allclose(rot, rot_y(ry) @ rx90, atol=1e-6)
    assert rec[-1][0] - x0 == pytest.approx(radius * 6 * math.pi)   # three turns


# ----------------------------------------------------------------- example 3
def lower_tip_and_angle(rt, root):
    w = rt.world
    return w.getobj("elbow", "ry"), link_tip(w, "lower"), pos(rt, "elbow")


@pytest.mark.parametrize("s", [None, 0.1, 0.0375])
def test_ex3_bend_progresses_at_speed_s(s):
    replace = None if s is None else {"real s = 0.05;": f"real s = {s!r};"}
    rec, rt, root = run_sample("ex3_arm.s", lower_tip_and_angle, replace=replace)
    speed, limit = float(rt.G["v_s"]), float(rt.G["v_limit"])
    assert speed == (0.05 if s is None else s)
    for f, (angle, tip, elbow) in enumerate(rec):
        assert angle == pytest.approx(speed * f, abs=1e-12)
        assert np.allclose(elbow, [0, 0, 5])
        assert np.allclose(tip, elbow + 5 * np.array([math.sin(angle), 0, math.cos(angle)]),
                           atol=1e-9)
    assert rec[-1][0] >= limit > rec[-2][0]             # stops once bent by limit
    assert len(rec) == math.ceil(limit / speed - 1e-9) + 1 and root.dead


# ----------------------------------------------------------------- example 4
def test_ex4_cycle_restarts_in_the_frame_after_it_stops():
    hop = track("ex4_hop.trk")
    period = int(hop.last_key()) + 1

    def probe(rt, root):
        cycle = root.children[0]
        e = dict(cycle.variables())["e"]
        return rt.world.getobj("ball", "pz"), e.serial, e.dead, e.t

    rec, rt, root = run_sample("ex4_cycle.s", probe)
    hops = 4
    assert root.dead and len(rec) == hops * period + 1
    frames = rec[:hops * period]
    for f, (pz, serial, dead, t) in enumerate(frames):
        assert pz == spline_value(hop, f % period)
        assert dead == (f % period == period - 1)       # stops itself at its last key
        assert t == f % period + (not dead)             # ran this frame with t = f % period
        if f and frames[f - 1][2]:                      # stopped in the frame before:
            assert serial != frames[f - 1][1] and t == 1  # a new instance, started now
        elif f:
            assert serial == frames[f - 1][1]
    assert len({r[1] for r in frames}) == hops


# ----------------------------------------------------------------- example 5
def test_ex5_keyframes_interpolate_with_spline():
    tracks = [track("ex5_t1.trk"), track("ex5_t2.trk"), track("ex5_t3.trk")]
    pairs = [("ball", "px"), ("ball", "pz"), ("cube", "rz")]

    def probe(rt, root):
        vals = tuple(rt.world.getobj(o, p) for o, p in pairs)
        return vals, tuple(rt.G[f"v_e{i}"] is not None for i in (1, 2, 3))

    rec, rt, root = run_sample("ex5_keyframe.s", probe)
    end = max(int(k.last_key()) for k in tracks)
    assert root.dead and len(rec) == end + 2
    for f, (vals, started) in enumerate(rec):
        for trk, v, s in zip(tracks, vals, started):
            assert s == (f >= trk.first_key())
            assert v == spline_value(trk, f)            # exactly the track's spline
    # a spline, not a polyline: between keys it differs from linear
    assert any(abs(spline_value(tracks[1], f) - linear_value(tracks[1], f)) > 0.1
               for f in range(end))
    assert tracks[2].first_key() > 0                    # one track starts later


# ----------------------------------------------------------------- example 6
def test_ex6_ball_bounces_inside_the_cube_and_never_enters_a_wall():
    rec, rt, root = run_sample("ex6_bounce.s", ball_probe)
    w = rt.world
    lo, hi = room_box(w)
    r = ball_radius(w)
    assert r == pytest.approx(1.0, abs=1e-6)
    assert np.allclose(lo, [-20, -20, -10]) and np.allclose(hi, [20, 20, 10])
    p = np.array(rec[:-1])                              # the last cycle only stops
    assert len(p) == 240 and root.dead
    assert np.allclose(p[0], [0, 0, 0])
    assert_inside(p, lo, hi, r)
    free = free_flight(p, -0.98, lo, hi, r)             # the thesis's gravity
    assert len(free) > 0.6 * len(p)
    v = np.diff(p, axis=0)
    assert sign_flips(v[:, 0]) >= 3 and sign_flips(v[:, 1]) >= 2   # off the walls
    assert sign_flips(v[:, 2]) >= 10                    # up and down, again and again
    assert p[:, 2].min() < lo[2] + r + 0.5              # down to the floor
    # elastic: the bounces stay as high as the first one
    assert p[120:, 2].max() == pytest.approx(p[:120, 2].max(), abs=0.25)


# ----------------------------------------------------------------- example 7
def hand_probe(rt, root):
    w = rt.world
    goal = np.array([rt.G["v_gx"], rt.G["v_gy"], rt.G["v_gz"]], dtype=float)
    return link_tip(w, "link2"), pos(rt, "part1"), goal


def check_hand(hand, shoulder, goal, l1, l2):
    """Which case the goal is, after checking the hand against it."""
    d = np.linalg.norm(goal - shoulder)
    if l2 - l1 <= d <= l1 + l2:
        assert np.linalg.norm(hand - goal) < 1e-6
        return "reached"
    u = (goal - shoulder) / d
    h = hand - shoulder
    assert np.linalg.norm(h / np.linalg.norm(h) - u) < 1e-6   # points at it
    assert np.linalg.norm(h) == pytest.approx(l1 + l2 if d > l1 + l2 else l2 - l1,
                                              abs=1e-6)
    return "beyond" if d > l1 + l2 else "too near"


def test_ex7_arm_reaches_reachable_goals_and_points_at_the_others():
    rec, rt, root = run_sample("ex7_arm.s", hand_probe)
    w = rt.world
    l1 = np.linalg.norm(pos(rt, "part2") - pos(rt, "part1"))
    l2 = np.linalg.norm(link_tip(w, "link2") - pos(rt, "part2"))
    assert (l1, l2) == (pytest.approx(10), pytest.approx(11))
    assert np.allclose(pos(rt, "part1"), [2, -3, 1])
    cases = [check_hand(*r, l1, l2) for r in rec]
    assert len(rec) == 120 and root.dead
    assert cases.count("reached") > 50 and cases.count("beyond") > 20
    assert cases.count("too near") >= 1
    goals = np.array([r[2] for r in rec])
    assert len(np.unique(goals.round(9), axis=0)) == len(rec)   # a new goal every frame


# ----------------------------------------------------------------- the demo
def demo_probe(rt, root):
    w = rt.world
    return (pos(rt, "ball"), link_tip(w, "link2"), rt.G["v_pz"].marks()[-1][1],
            pos(rt, "part2"))


@pytest.fixture(scope="module")
def demo():
    rec, rt, root = run_sample("dm.s", demo_probe)
    return rec, rt, root


def rest_frame(p):
    """First frame from which the ball does not move any more."""
    k = len(p) - 1
    while k > 0 and np.array_equal(p[k - 1], p[-1]):
        k -= 1
    return k


def test_dm_arm_grasps_lifts_and_throws_the_ball(demo):
    rec, rt, root = demo
    lx, ly, lz = track("lx.trk"), track("ly.trk"), track("lz.trk")
    keys = [k for k, _ in lx.marks()]
    grasp, release = int(keys[1]), int(keys[-2])
    path = np.array([[spline_value(k, f) for k in (lx, ly, lz)]
                     for f in range(int(keys[-1]) + 1)])
    ball = np.array([r[0] for r in rec])
    hand = np.array([r[1] for r in rec])
    elbow = np.array([r[3] for r in rec])
    r = ball_radius(rt.world)
    assert r == pytest.approx(1.0) and rt.G["v_radius"] == 1.0   # objattr of ball.prm
    r = rt.G["v_radius"]
    rest = np.array([0, 0, -9])
    # the hand follows the path one radius before it, along link2: it holds
    # the ball by its surface, facing the centre
    along = (hand - elbow) / np.linalg.norm(hand - elbow, axis=1)[:, None]
    held = hand + r * along
    assert np.allclose(held[:len(path)], path, atol=1e-6)
    assert np.allclose(ball[:grasp + 1], rest)                # the ball waits on the floor
    assert np.allclose(held[grasp], rest, atol=1e-6)          # the grasp
    assert np.linalg.norm(hand[grasp] - rest) == pytest.approx(r)   # on the surface
    assert np.allclose(ball[grasp + 1:release], held[grasp + 1:release], atol=1e-6)
    assert np.allclose(np.linalg.norm(ball[grasp + 1:release] - hand[grasp + 1:release],
                                      axis=1), r)
    assert ball[grasp + 1:release, 2].max() > 0               # lifted
    marks = np.array([[v[0] for _, v in k.marks()] for k in (lx, ly, lz)]).T
    v = marks[-2] - marks[-3]                                 # the throw
    g = float(rt.G["v_gravity"])
    assert np.allclose(ball[release], marks[-2])
    assert np.allclose(ball[release + 1], marks[-2] + v + [0, 0, g / 2])
    assert np.linalg.norm(hand[release + 5] - ball[release + 5]) > 2   # it left the hand


def test_dm_ball_never_enters_a_wall(demo):
    rec, rt, root = demo
    w = rt.world
    lo, hi = room_box(w)
    assert np.allclose(lo, [-20, -20, -10]) and np.allclose(hi, [20, 20, 10])
    assert_inside([r[0] for r in rec], lo, hi, ball_radius(w))


def test_dm_ball_hits_the_wall_bounces_and_comes_to_rest(demo):
    rec, rt, root = demo
    w = rt.world
    lo, hi = room_box(w)
    r = ball_radius(w)
    release = int(track("lx.trk").marks()[-2][0])
    p = np.array([x[0] for x in rec])
    k = rest_frame(p)
    g = float(rt.G["v_gravity"])
    flight = p[release:k + 1]
    free = free_flight(flight, g, lo, hi, r)                  # ballistic between bounces
    assert len(free) > 0.5 * len(flight)
    vx = np.diff(flight[:, 0])
    turn = int(np.argmax(vx > 0))                             # thrown along -x ...
    assert vx[0] < 0 and flight[turn, 0] < lo[0] + r + 1.5    # ... back off the x = -20 wall
    assert sign_flips(np.diff(flight[:, 2])) >= 8             # bounces on the floor
    # comes to rest on the floor, inside the room, and the demo then stops
    assert np.allclose(p[-1][2], lo[2] + r, atol=1e-9)
    assert np.all(p[-1][:2] > lo[:2] + r) and np.all(p[-1][:2] < hi[:2] - r)
    assert tuple(rec[-1][2]) == (p[-1][2], 0.0, 0.0)          # z track: at rest, no gravity
    restframes = int(rt.G["v_restframes"])
    assert root.dead
    assert restframes <= len(p) - 1 - k <= restframes + 2


def floor_bounce_speeds(rec):
    """Vertical speed leaving the floor at each floor bounce (from the z track)."""
    speeds = []
    for prev, cur in zip(rec, rec[1:]):
        if cur[2] != prev[2] and abs(cur[2][0] + 9) < 1e-9 and cur[2][1] > 0:
            speeds.append(cur[2][1])
    return speeds


@pytest.mark.parametrize("e,g", [(0.8, -0.17), (0.5, -0.17), (0.8, -0.3)])
def test_dm_elasticity_and_gravity_are_adjustable(e, g, demo):
    if (e, g) == (0.8, -0.17):
        rec, rt, root = demo
    else:
        rec, rt, root = run_sample("dm.s", demo_probe, replace={
            "real elasticity = 0.8;": f"real elasticity = {e!r};",
            "real gravity = -0.17;": f"real gravity = {g!r};"})
    assert (rt.G["v_elasticity"], rt.G["v_gravity"]) == (e, g)
    w = rt.world
    lo, hi = room_box(w)
    r = ball_radius(w)
    p = np.array([x[0] for x in rec])
    assert_inside(p, lo, hi, r)
    release = int(track("lx.trk").marks()[-2][0])
    free = free_flight(p[release:rest_frame(p) + 1], g, lo, hi, r)
    assert len(free) > 10
    speeds = floor_bounce_speeds(rec)
    assert len(speeds) >= 3
    ratios = np.array(speeds[1:]) / np.array(speeds[:-1])
    # the speed kept at each bounce: e from floor to floor; a wall bounce in
    # between (the whole velocity times e) takes away more, down to e * e
    exact = np.isclose(ratios, e, rtol=1e-6)
    assert exact.sum() >= 0.75 * len(ratios)
    assert np.all((ratios > e * e - 1e-9) & (ratios < e + 1e-9))
    assert min(speeds) >= float(rt.G["v_restspeed"])         # bounced while fast enough
    assert np.allclose(p[-1][2], lo[2] + r, atol=1e-9) and root.dead


def test_dm_less_elastic_ball_rests_sooner(demo):
    rec, rt, _ = demo
    soft, _, _ = run_sample("dm.s", ball_probe,
                            replace={"real elasticity = 0.8;": "real elasticity = 0.5;"})
    assert rest_frame(np.array(soft)) < rest_frame(np.array([x[0] for x in rec])) - 20


# ---------------------------------------------------------- the demo's display
def test_dm_writes_regis_frames(tmp_path, monkeypatch):
    monkeypatch.chdir(ROOT)
    out = tmp_path / "dm.rgs"
    err = io.StringIO()
    code = cli.main(["samples/dm.s", "--display", "regis", "--output", str(out),
                     "--frames", "30"], stdout=io.StringIO(), stderr=err)
    assert code == 0, err.getvalue()
    frames = rr.read_frames(out.read_text())
    assert len(frames) == 30
    for fr in frames:
        assert fr.erased and len(fr.lines) > 100
        xy = np.array(fr.lines)
        assert xy.min() >= 0 and xy[:, [0, 2]].max() <= 767 and xy[:, [1, 3]].max() <= 479
    assert frames[0].lines == frames[1].lines            # the arm starts moving at t = 1
    assert frames[29].lines != frames[0].lines           # ... and has moved


def test_dm_writes_vs100_frames(tmp_path, monkeypatch):
    monkeypatch.chdir(ROOT)
    folder = tmp_path / "vs100"
    err = io.StringIO()
    code = cli.main(["samples/dm.s", "--display", "vs100", "--output", str(folder) + "/",
                     "--frames", "4"], stdout=io.StringIO(), stderr=err)
    assert code == 0, err.getvalue()
    names = sorted(p.name for p in folder.iterdir())
    assert names == [f"frame_{i:04d}.xbm" for i in range(1, 5)]
    bits = []
    for n in names:
        im = Image.open(folder / n)
        assert im.size == (1088, 864)
        bits.append(np.asarray(im.convert("1")) == 0)
    drawn = [np.count_nonzero(b) for b in bits]
    assert all(d > 1000 for d in drawn)                  # wireframes, not blank
    assert not np.array_equal(bits[0], bits[3])


@pytest.mark.bpy      # the demo also renders the frames with bpy
def test_tools_demo_runs_dm_into_out(tmp_path):
    spec = importlib.util.spec_from_file_location("demo_tool", ROOT / "tools" / "demo.py")
    demo_tool = importlib.util.module_from_spec(spec)
    sys.modules["demo_tool"] = demo_tool            # dataclasses look their module up
    try:
        spec.loader.exec_module(demo_tool)
    finally:
        del sys.modules["demo_tool"]
    assert demo_tool.PROGRAM == "samples/dm.s"
    assert [s.name for s in demo_tool.STEPS][:2] == ["regis", "vs100"]
    assert demo_tool.main(["--out", str(tmp_path), "--frames", "3"]) == 0
    assert len(rr.read_frames((tmp_path / "dm.rgs").read_text())) == 3
    assert len(list((tmp_path / "vs100").glob("frame_*.xbm"))) == 3


# ------------------------------------------- the demo as Figure 3-1 tells it
def test_dm_runs_untrusted_without_python_builtins_and_every_wall_hit_is_in_view():
    """dm.s collides with the room through objcollision against the room
    object itself: it runs untrusted, with no script_builtins.py, and every
    wall the ball touches is a wall the camera shows (not a cut-away one)."""
    contacts, balls = [], []

    def after(rt, root, count):
        hit = rt.world.contact
        if hit is not None and (not contacts or contacts[-1][1] is not hit):
            contacts.append((count, hit))
        balls.append(pos(rt, "ball"))

    out = []
    rt = Runtime(out=out.append, err=out.append, trusted=False,
                 options={"display": "none", "after_cycle": after,
                          "frames": MAX_FRAMES, "no_signals": True})
    rt.current_dir = str(SAMPLES)
    rt.run_source((SAMPLES / "dm.s").read_text(), str(SAMPLES / "dm.s"))
    assert "".join(out) == ""
    assert not any(k.startswith("b_collision") or k.startswith("b_newtraj") for k in rt.G)
    w = rt.world
    walls = [(c, h) for c, h in contacts if abs(h.normal[2]) < 0.5]
    floors = [(c, h) for c, h in contacts if h.normal[2] > 0.5]
    assert walls and len(floors) >= 8
    for _, h in walls:                              # only the far wall x = -20
        assert np.allclose(h.normal, (1, 0, 0)) and h.point[0] == pytest.approx(-20)
    hidden = {n for n in ("room_wall_xp", "room_wall_yp") if not w.effective_visible(n)}
    assert hidden == {"room_wall_xp", "room_wall_yp"}   # the cut-away: never hit
    assert w.effective_visible("room_wall_xn")
    view = rt.view
    pts = np.array([h.point for _, h in walls] + [balls[c - 1] for c, _ in walls])
    clip = view.to_clip(pts)
    assert np.all(clip[:, 3] > 0)
    ndc = clip[:, :2] / clip[:, 3:4]
    assert np.all(np.abs(ndc) < 1.0), ndc           # inside the camera's picture
    # the demo tool finds that frame for its contact sheet
    spec = importlib.util.spec_from_file_location("demo_tool2", ROOT / "tools" / "demo.py")
    demo_tool = importlib.util.module_from_spec(spec)
    sys.modules["demo_tool2"] = demo_tool
    try:
        spec.loader.exec_module(demo_tool)
    finally:
        del sys.modules["demo_tool2"]
    run = demo_tool.terminal_run()
    assert run["wall_contact"] == walls[0][0]
    assert run["frames"] == len(balls)
    assert balls[walls[0][0] - 1][0] < -20 + 1 + 2      # the ball is at the wall then
