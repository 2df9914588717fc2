"""The runtime's small public contracts (issue 17): the :class:`Snapshot` type
a host patches through methods, ``Runtime.wrap_builtin``, and the one
``setobj`` path (``World.setobj``, which also records for a bake). Pure: no
bpy."""

from __future__ import annotations

from script_addon.runtime import events, timeline
from script_addon.runtime.interp import Runtime
from script_addon.runtime.snapshot import Snapshot, deep_size
from script_addon.scene.model import World
from script_addon.tracks import Track

from conftest import ROOT

CUBE = (ROOT / "samples" / "data" / "cube").as_posix()

PROGRAM = """
track px, tr[2];
real n;
script s() { n = n + 1; tkinsert(px, t, t * 2); tkinsert(tr[1], t, t); }
play s();
"""


def stepped(src):
    rt = Runtime(out=lambda s: None, options={"no_signals": True})
    rt.suspend_plays = True
    rt.run_source(src, "p.s")
    return rt


def cycles(rt, n):
    for _ in range(n):
        timeline.cycle(rt.tops, events.activate)


def test_a_snapshot_is_a_type_with_its_parts_by_name():
    rt = stepped(PROGRAM)
    cycles(rt, 3)
    snap = rt.snapshot()
    assert isinstance(snap, Snapshot)
    assert snap.tops[0].root is not rt.tops[0].root          # the tree is copied whole
    assert snap.tops[0].root.t == rt.tops[0].root.t
    # the tracks by their Script names, as copies
    assert snap.track("px").marks() == rt.globals["px"].marks()
    assert snap.track("px") is not rt.globals["px"]
    assert snap.track("tr[1]").marks() == [(0.0, (0.0,)), (1.0, (1.0,)), (2.0, (2.0,))]
    assert snap.track("n") is None and snap.track("nothing") is None
    assert snap.track("tr[7]") is None


def test_edit_track_patches_the_copy_and_restore_brings_it_back():
    rt = stepped(PROGRAM)
    cycles(rt, 3)
    snap = rt.snapshot()
    live = rt.globals["px"]
    assert not snap.edit_track("px", lambda t: t.replace_all([], 1), live=snap.track("px"))
    assert snap.edit_track("px", lambda t: t.replace_all([(0.0, (9.0,))], 1), live=live)
    cycles(rt, 4)
    rt.restore(snap)
    assert rt.globals["px"] is live                    # a track keeps its identity
    assert live.marks() == [(0.0, (9.0,))]             # and takes the patched marks
    assert rt.globals["n"] == 3.0


def test_a_snapshot_weighs_what_it_holds_not_the_code():
    rt = stepped(PROGRAM)
    cycles(rt, 2)
    small = rt.snapshot().nbytes
    cycles(rt, 200)
    big = rt.snapshot()
    assert big.nbytes > small > 0
    # 200 more marks in two tracks: at least a float key and a value tuple each
    assert big.nbytes - small > 400 * 2 * 24
    # code and definitions are shared, not counted
    assert deep_size(rt.G["s_s"]) == 0 and deep_size(len) == 0
    assert deep_size([1.5, 1.5]) < deep_size([1.5, 2.5])   # one object counted once


def test_wrap_builtin_replaces_a_builtin_for_the_session_only():
    seen = []
    rt = Runtime(out=seen.append, options={"no_signals": True})

    def wrap(fn):
        def sqrt(x):
            seen.append(("sqrt", x))
            return fn(x)
        return sqrt

    assert rt.wrap_builtin("sqrt", wrap)
    assert not rt.wrap_builtin("no_such_builtin", wrap)
    rt.run_source('print("%g\\n", sqrt(16));', "w.s")
    assert seen == [("sqrt", 16.0), "4\n"]
    other = []
    Runtime(out=other.append).run_source('print("%g\\n", sqrt(16));', "w.s")
    assert other == ["4\n"]


def test_setobj_has_one_path_that_records_for_a_bake():
    rt = Runtime(out=lambda s: None, options={"no_signals": True})
    world = World()
    rt.world = world
    rt.run_source(f'ldobj("{CUBE}"); cpyobj("cube", "a");', "o.s")
    touched = world.record(True)
    rt.run_source('setobj("a", "pxyz", 1, 2, 3); setobj("a", "visible", 0);', "o.s")
    assert world.get("a").loc == (1.0, 2.0, 3.0)
    assert touched == {("a", "loc"), ("a", "visible")}
    assert world.record(False) is touched
    world.setobj("a", "px", 5.0)                       # not recording: nothing kept
    assert touched == {("a", "loc"), ("a", "visible")} and world.touched is None
    assert world.get("a").loc == (5.0, 2.0, 3.0)


def test_a_plain_track_copy_is_what_a_snapshot_holds():
    t = Track("px")
    t.insert(1.0, (2.0,))
    rt = Runtime(out=lambda s: None)
    rt.run_source("track px;", "t.s")
    rt.G["v_px"].insert(1.0, (2.0,))
    snap = rt.snapshot()
    assert snap.track("px").marks() == t.marks()


def test_a_big_container_is_weighed_by_a_sample(monkeypatch):
    from script_addon.runtime import snapshot
    rows = {float(i): (float(i), float(i) * 2.0, "x" * (i % 7)) for i in range(3000)}
    estimate = deep_size(rows)
    monkeypatch.setattr(snapshot, "SAMPLE", 10 ** 9)        # weigh every item
    exact = deep_size(rows)
    assert exact > 3000 * (64 + 3 * 24)
    assert abs(estimate - exact) < 0.2 * exact
