"""The compact ReGIS encoding: polylines, short coordinates, pixel vectors, and
that it draws exactly the pixels of the plain encoding on the terminal model
(tests/regis_reader.py), for random segments and for every sample's frames."""

import numpy as np
import pytest

import regis_reader as rr
from script_addon.devices.regis import SETUP, RegisDevice
from script_addon.devices.regis_encode import (compact_commands, plain_commands,
                                               polylines, step_text, unique_segments)
from script_addon.runtime.interp import Runtime
from script_addon.view.pipeline import Viewing
from script_addon.view.wireframe import wireframe_colored
from test_samples_terminal import ALL, SAMPLES


def screen_of(text):
    """The terminal's screen after the setup and one frame of ``text``."""
    return rr.read_frames(SETUP + "\x1bP0pS(E)" + text + "\x1b\\")[0].screen


def arrays(segs):
    a = np.array(segs, dtype=np.int64).reshape(-1, 4)
    return a[:, 0], a[:, 1], a[:, 2], a[:, 3]


def test_unique_segments_drop_repeats_and_covered_points():
    segs = [(0, 0, 5, 5), (5, 5, 0, 0), (5, 5, 5, 5), (9, 9, 9, 9), (9, 9, 9, 9),
            (0, 0, 5, 5), (1, 2, 3, 4)]
    assert unique_segments(*arrays(segs)) == [((0, 0), (5, 5)), ((9, 9), (9, 9)),
                                              ((1, 2), (3, 4))]
    # far outside the address space (another packing of the keys): the same
    big = [(a * 10**6 - 7, b * 10**6, c * 10**6 - 7, d * 10**6) for a, b, c, d in segs]
    assert unique_segments(*arrays(big)) == [
        ((a * 10**6 - 7, b * 10**6), (c * 10**6 - 7, d * 10**6))
        for (a, b), (c, d) in [((0, 0), (5, 5)), ((9, 9), (9, 9)), ((1, 2), (3, 4))]]


def test_polylines_are_the_fewest_and_reverse_segments():
    square = [((0, 0), (10, 0)), ((10, 10), (10, 0)), ((0, 10), (10, 10)),
              ((0, 0), (0, 10))]               # given in no walking order
    lines = polylines(square)
    assert len(lines) == 1 and len(lines[0]) == 5 and lines[0][0] == lines[0][-1]
    star = [((5, 5), (0, 0)), ((5, 5), (10, 0)), ((5, 5), (0, 10)), ((5, 5), (10, 10))]
    assert len(polylines(star)) == 2           # 4 odd ends: 2 polylines
    # a T: 3 odd points (+ the centre, odd too): 2 polylines
    tee = [((0, 0), (5, 0)), ((5, 0), (10, 0)), ((5, 0), (5, 9))]
    assert len(polylines(tee)) == 2
    # two groups and a lone point
    lines = polylines([((0, 0), (1, 1)), ((50, 50), (60, 50)), ((7, 7), (7, 7))])
    assert sorted(map(len, lines)) == [2, 2, 2]
    # every segment exactly once, in some direction
    for segs in (square, star, tee):
        got = [tuple(sorted(p)) for line in polylines(segs) for p in zip(line, line[1:])]
        assert sorted(got) == sorted(tuple(sorted(s)) for s in segs)


@pytest.mark.parametrize("step, text", [
    ((100, 200, 100, 250), "[,250]"),         # x unchanged: omitted
    ((100, 200, 105, 200), "[+5]"),            # y unchanged: omitted
    ((300, 200, 297, 211), "[-3,211]"),       # relative x shorter, y a tie
    ((100, 200, 7, 470), "[7,470]"),           # absolute shorter
    ((300, 200, 310, 210), "[310,210]"),      # same length: absolute
    ((100, 200, 103, 200), "000"),            # pixel vector, horizontal
    ((100, 200, 100, 196), "2222"),           # up: y decreases
    ((100, 200, 96, 204), "5555"),            # down left, diagonal
    ((100, 200, 101, 199), "1"),
    ((100, 200, 104, 202), "[+4,+2]"),        # not on an axis or diagonal
    ((100, 200, 100, 200), "[100]"),          # a point: zero-length vector
])
def test_step_text_is_the_shortest_exact_form(step, text):
    cx, cy, nx, ny = step
    assert step_text(nx, ny, cx, cy) == text
    assert screen_of(f"P[{cx},{cy}]V{text}").sum() == screen_of(
        f"P[{cx},{cy}]V[{nx},{ny}]").sum() > 0


def test_position_omits_what_is_already_there():
    text, pos = compact_commands(*arrays([(10, 10, 20, 10), (20, 50, 30, 50)]))
    assert text == "P[10,10]V[20]P[,50]V[30]" and pos == (30, 50)


def random_segments(rng, n):
    """Segments that share points, repeat, reverse, have zero length, lie on
    axes and diagonals, and reach every corner of the address space."""
    pts = rng.integers(0, [768, 480], size=(max(4, n // 3), 2))
    pts = np.vstack([pts, [[0, 0], [767, 479], [767, 0], [0, 479]]])
    i = rng.integers(0, len(pts), size=(n, 2))
    segs = np.hstack([pts[i[:, 0]], pts[i[:, 1]]])
    k = rng.integers(0, len(segs), size=n // 5)
    segs = np.vstack([segs, segs[k][:, [2, 3, 0, 1]], segs[k]])      # repeats
    a = segs[: n // 4, :2]
    d = rng.integers(-6, 7, size=(len(a), 1))
    kind = rng.integers(0, 3, size=(len(a), 1))
    b = a + np.where(kind == 0, np.hstack([d, 0 * d]),
                     np.where(kind == 1, np.hstack([0 * d, d]), np.hstack([d, d])))
    short = np.hstack([a, np.clip(b, 0, [767, 479])])
    return np.vstack([segs, short, short[:3, [0, 1, 0, 1]]])       # + points


@pytest.mark.parametrize("seed", range(12))
def test_compact_draws_the_pixels_of_plain(seed):
    rng = np.random.default_rng(seed)
    segs = random_segments(rng, int(rng.integers(5, 300)))
    rng.shuffle(segs)
    compact, _ = compact_commands(*arrays(segs))
    plain, _ = plain_commands(*arrays(segs))
    a, b = screen_of(compact), screen_of(plain)
    assert np.array_equal(a, b) and a.any()
    assert len(compact) < len(plain)
    # the comparison can fail: one address moved by one unit shows
    moved = segs.copy()
    moved[0, 2] += 1 if moved[0, 2] < 767 else -1
    moved[0, 3] += 1 if moved[0, 3] < 479 else -1
    assert not np.array_equal(screen_of(compact_commands(*arrays(moved))[0]), a)


class Twin:
    """A compact and a plain regis device fed the same lines."""

    def __init__(self):
        self.out = {True: [], False: []}
        self.devs = [RegisDevice(self.out[c].append, compact=c) for c in (True, False)]

    def frame(self, segs, colors):
        for d in self.devs:
            d.clear()
            d.lines(segs, colors)
            d.flush()

    def compare(self):
        fa = rr.read_frames("".join(self.out[True]))
        fb = rr.read_frames("".join(self.out[False]))
        assert len(fa) == len(fb)
        for a, b in zip(fa, fb):
            assert np.array_equal(a.lit(), b.lit())
        return fa, sum(map(len, self.out[True])), sum(map(len, self.out[False]))


def run(name, after=None, out=None, display="none"):
    rt = Runtime(out=out or (lambda s: None), err=lambda s: None,
                 options={"display": display, "frames": 400, "no_signals": True,
                          "after_cycle": after})
    rt.load_builtins_file(SAMPLES / "script_builtins.py")
    rt.current_dir = str(SAMPLES)
    rt.run_source((SAMPLES / name).read_text(), str(SAMPLES / name))
    rt.close()


@pytest.mark.parametrize("name", [n for n in ALL if n != "hello.s"])
def test_every_sample_draws_the_same_pixels_compact_and_plain(name):
    """Each cycle of the sample, every object of its world is drawn into a
    compact and a plain device, seen from a camera that frames the whole world
    (the samples other than the demo keep the default view, which sees little);
    the terminal shows the same pixels for both, frame by frame."""
    twin = Twin()

    def after(rt, root, count):
        parts = [g for r in rt.world.roots() for g in rt.world.geometry(r.name)]
        pts = np.concatenate([np.asarray(g[0], float).reshape(-1, 3) for g in parts])
        lo, hi = pts.min(axis=0), pts.max(axis=0)
        c, r = (lo + hi) / 2, max(np.linalg.norm(hi - lo) / 2, 1e-3)
        view = Viewing()
        view.lookat(*(c + r * np.array([1.4, -1.9, 1.1])), *c, 0)
        twin.frame(*wireframe_colored(view, parts))

    run(name, after)
    frames, n_compact, n_plain = twin.compare()
    lit = [f.lit().sum() for f in frames]
    assert len(frames) > 10 and sum(n > 50 for n in lit) > len(frames) / 2
    assert n_compact < n_plain


def test_the_demo_draws_its_own_frames_the_same_compact_and_plain(monkeypatch):
    import script_addon.devices as devices
    streams = {}
    for compact in (True, False):
        monkeypatch.setattr(devices, "open_device",
                            lambda kind, output=None, write=None, check_write=None, mono=False,
                            c=compact:
                            RegisDevice(write, mono=mono, compact=c))
        out = []
        run("dm.s", out=out.append, display="regis")
        streams[compact] = "".join(out)
    a, b = (rr.read_frames(streams[c]) for c in (True, False))
    assert len(a) == len(b) > 100
    for fa, fb in zip(a, b):
        assert np.array_equal(fa.lit(), fb.lit()) and fa.lit().sum() > 1000
    assert len(streams[True]) < 0.6 * len(streams[False])
