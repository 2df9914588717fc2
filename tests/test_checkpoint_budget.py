"""Seeks and checkpoints (issue 19, point 6), under the real bpy: after one
play through a 2,000-frame program every random seek costs at most the
cycles from the nearest checkpoint at or before its frame (counted in
``Session.cycles_run``, never timed), and past their memory budget the
checkpoints are spaced further apart (doubling) so that they stay under it."""

from __future__ import annotations

import random

import bpy
import pytest

from test_bridge_util import run_program

pytestmark = pytest.mark.bpy

FRAMES = 2000
PROGRAM = """
real n;
ldobj("cube");
cpyobj("cube", "c0"); cpyobj("cube", "c1"); cpyobj("cube", "c2");
script s() {
    n = n + 1;
    setobj("c0", "px", t);
    setobj("c1", "pxyz", sin(t * 0.1), cos(t * 0.1), t * 0.01);
    setobj("c2", "rz", t * 0.5);
}
play s();
"""


def seek_costs(sess, count, seed):
    """``count`` random seeks: for each, the cycles it ran and the cycles it
    should run: forward from the state it was in (when no checkpoint is
    nearer, or it is fewer than ``checkpoint_every`` cycles away), else from
    the nearest checkpoint at or before the frame."""
    rng = random.Random(seed)
    out = []
    for _ in range(count):
        frame = sess.frame0 + rng.randrange(FRAMES)
        target = sess.cycles_for(frame)
        every = sess.checkpoint_every
        start = sess.done
        nearest = max(k for k in sess.checkpoints if k <= target)
        forward = start <= target and (start >= nearest or target - start < every)
        least = target - (start if forward else nearest)
        assert least <= sess.checkpoint_every - 1
        before = sess.cycles_run
        assert sess.seek(frame, sync=False)
        assert sess.done == target and sess.rt.globals["n"] == target     # the right state
        assert sess.world.get("c0").loc[0] == target - 1
        out.append((sess.cycles_run - before, least))
    return out


def played(budget=None):
    scene = bpy.context.scene
    scene.frame_start, scene.frame_end = 1, FRAMES
    sess = run_program(PROGRAM, checkpoint_memory=budget)
    assert sess.error is None
    assert sess.seek(sess.frame0 + FRAMES - 1, sync=False)      # one play through
    assert sess.done == FRAMES
    return sess


def test_every_random_seek_runs_only_from_the_nearest_checkpoint(addon):
    sess = played()
    assert sess.checkpoint_every == 20                  # the default budget is not reached
    assert sorted(sess.checkpoints) == list(range(0, FRAMES + 1, 20))
    assert 0 < sess.checkpoint_bytes <= sess.checkpoint_memory == 256 * 2 ** 20
    costs = seek_costs(sess, 150, seed=3)
    assert all(ran == least for ran, least in costs), costs
    assert max(ran for ran, _ in costs) <= sess.checkpoint_every - 1
    assert any(ran > 0 for ran, _ in costs)


def test_checkpoints_are_spaced_out_to_stay_under_their_budget(addon):
    one = played().checkpoints[0].nbytes
    budget = 12 * one                                   # room for about a dozen
    sess = played(budget)
    every = sess.checkpoint_every
    assert every in (320, 640)                          # 20 doubled until 101 fit in 12
    assert sess.checkpoint_bytes <= budget
    assert sorted(sess.checkpoints) == list(range(0, FRAMES + 1, every))
    costs = seek_costs(sess, 60, seed=5)
    assert all(ran == least for ran, least in costs), costs
    assert max(ran for ran, _ in costs) <= every - 1
    assert max(ran for ran, _ in costs) > 20            # the price of the budget


def test_a_budget_smaller_than_one_checkpoint_keeps_the_first(addon):
    sess = played(budget=1)
    assert sorted(sess.checkpoints) == [0]             # the run's start always stays
    before = sess.cycles_run
    assert sess.seek(sess.frame0 + 10, sync=False)
    assert sess.cycles_run - before == 11 and sess.rt.globals["n"] == 11
