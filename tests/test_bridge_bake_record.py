"""The bake's recording of the world (issue 19, point 1), against a reference.

``bridge/bake_samples.py`` gathers every node's tuples per frame and turns
them into arrays a block of frames at a time, writing what held still with
one broadcast. Whatever it skips, the arrays must hold exactly, bit for bit,
what the world held at every frame: here they are compared with arrays read
from the nodes frame by frame, over segments (runs of one structure) longer than a block, with nodes that
hold still, change in one attribute only, change in one block only, are set
to the same value every frame, alternate ``0.0`` and ``-0.0``, hold a NaN,
toggle visibility under a hidden joint, appear and disappear mid-block, and
(most of them) change every frame or start to move well into a block.
The module imports no bpy itself; the bridge package it lives in does.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from script_addon.bridge import bake_samples as R
from script_addon.errors import ScriptRuntimeError
from script_addon.scene import World

pytestmark = pytest.mark.bpy

DATA = Path(__file__).resolve().parent.parent / "samples" / "data"
BORN = R.BLOCK + 10                    # the copy "extra" exists in frames BORN..GONE-1:
GONE = BORN + 30                       # the segments before and after it are longer
N = GONE + R.BLOCK + 20                # than a block
COPIES = 6                             # of the ball, which move together


def find(name, ext):
    for cand in (DATA / name, DATA / (name + ext)):
        if cand.is_file():
            return str(cand)
    raise ScriptRuntimeError(f"cannot find the data file '{name}'")


def step(w, i):
    """What the 'scripts' do at frame index ``i``."""
    w.setobj("arm", "pxyz", *((float(i), 1.0, 2.0) if R.BLOCK - 10 <= i < R.BLOCK + 5
                              else (7.0, 1.0, 2.0)))   # changes across a block's end
    w.setobj("part0", "rz", 0.5)                  # the same value, a new tuple each time
    w.setobj("link1", "color", i / N, 0.5, 0.25)  # changes every frame
    w.setobj("ball", "visible", float(i % 7 != 0))
    w.setobj("base", "sz", (0 - i) * 0.0)         # 0.0 at i == 0, -0.0 after
    w.setobj("base", "sx", -0.0 if i % 2 else 0.0)
    w.setobj("arm", "visible", float(not 100 <= i < 110))  # hides all of its parts
    if i == BORN:
        w.cpyobj("link2", "extra")
    if BORN <= i < GONE:
        w.setobj("extra", "ry", i * 0.01)
    if i == GONE:
        w.delobj("extra")
    ball = w.get("ball")
    ball.rot = (math.nan, 0.0, 0.0) if i < 20 else (float(i), 0.0, -0.0)
    for j in range(COPIES):
        if i == 0:
            w.cpyobj("ball", f"b{j}")
        w.setobj(f"b{j}", "rz", i * 0.1 + j)      # most rotations move: converted as they come
        if i % R.BLOCK >= 40:                      # move from 40 frames into a block
            w.setobj(f"b{j}", "px", float(i))


def bits(a):
    return np.ascontiguousarray(a, dtype=np.float64).view(np.uint64)


@pytest.mark.parametrize("spare", [None, 0])
def test_recorded_arrays_are_what_the_world_held_bit_for_bit(spare, monkeypatch):
    if spare is not None:      # segments give their unused frames back (a copy)
        monkeypatch.setattr(R, "_SPARE", spare)
    w = World(find)
    w.ldobj("arm")
    w.ldobj("ball")
    rec = R.Recorder(w, N)
    want = {}                                    # name -> {frame: (12 floats, visible)}
    for i in range(N):
        step(w, i)
        rec.frame(i)
        for node in w.nodes():
            want.setdefault(node.name, {})[i] = (
                (*node.loc, *node.rot, *node.scale, *node.color),
                w.effective_visible(node))
    if spare == 0:             # an ended segment keeps no more than it used
        assert [s.capacity for s in rec.segments[:-1]] == [len(s.idx) for s in rec.segments[:-1]]
    samples = rec.samples()
    assert set(samples) == set(want)
    assert len(samples["arm"].chunks) == 3       # one per structure: before, with, after extra
    for name, frames in want.items():
        got_idx, got_values, got_vis = [], [], []
        for idx, values, vis, _parent, changes in samples[name].chunks:
            got_idx += idx.tolist()
            values = R._joined(values)               # location, rotation, scale, colour
            got_values.append(values)
            got_vis.append(vis)
            assert changes.tolist() == (values != values[0]).any(axis=0).tolist(), name
        assert got_idx == sorted(frames), name
        values = np.concatenate(got_values)
        ref = np.array([frames[i][0] for i in got_idx], dtype=np.float64)
        assert values.shape == (len(got_idx), 12)
        assert (bits(values) == bits(ref)).all(), name
        assert np.concatenate(got_vis).tolist() == [frames[i][1] for i in got_idx], name
    # the cases the test means to cover are in the data
    base = np.concatenate([R._joined(c[1]) for c in samples["base"].chunks])
    assert np.signbit(base[1::2, 6]).all() and not np.signbit(base[0::2, 6]).any()  # sx
    assert np.signbit(base[1:, 8]).all() and not np.signbit(base[0, 8])             # sz
    ball = np.concatenate([R._joined(c[1]) for c in samples["ball"].chunks])
    assert np.isnan(ball[:20, 3]).all() and np.signbit(ball[20:, 5]).all()
    (extra,) = samples["extra"].chunks
    assert extra[0].tolist() == list(range(BORN, GONE))


def test_series_spreads_a_sample_over_the_range():
    w = World(find)
    w.ldobj("ball")
    rec = R.Recorder(w, N)
    for i in range(N):
        if i == 10:
            w.cpyobj("ball", "late")
        if i >= 10:
            w.setobj("late", "px", float(i))
        rec.frame(i)
    series = R.Series(rec.samples()["late"], N)
    assert series.present.tolist() == [i >= 10 for i in range(N)]
    assert series.loc[:, 0].tolist() == [float(max(i, 10)) for i in range(N)]  # absent: nearest
    assert series.hidden[:10].all() and not series.hidden[10:].any()
    assert series.changes.tolist() == [True] + [False] * 11


def test_one_segment_over_the_whole_range_is_taken_as_it_is():
    w = World(find)
    w.ldobj("ball")
    rec = R.Recorder(w, N)
    want = []
    for i in range(N):
        w.setobj("ball", "pxyz", float(i), -0.0, 2.0)
        w.setobj("ball", "visible", float(i % 3 != 0))
        rec.frame(i)
        want.append((*w.get("ball").loc, *w.get("ball").rot))
    samples = rec.samples()
    (chunk,) = samples["ball"].chunks
    assert isinstance(chunk[1], tuple)           # the segment's own columns, no copy
    series = R.Series(samples["ball"], N)
    got = np.concatenate([series.loc, series.rot], axis=1)
    assert (bits(got) == bits(np.array(want))).all()
    assert series.changes.tolist() == [True] + [False] * 11
    assert series.hidden.tolist() == [i % 3 == 0 for i in range(N)]
    assert series.present.all()


@pytest.mark.parametrize("frames", [1, 2, 3, R.BLOCK + 1])
def test_an_empty_world_records_nothing(frames):
    w = World(find)
    rec = R.Recorder(w, frames)
    for i in range(frames):
        if i == frames - 1 and frames > 2:   # and an object that comes at the last frame
            w.ldobj("ball")
        rec.frame(i)
    samples = rec.samples()
    assert set(samples) == ({"ball", "ball_body"} if frames > 2 else set())
    for s in samples.values():
        assert [c[0].tolist() for c in s.chunks] == [[frames - 1]]
