"""Benchmark of seeks and checkpoints inside Blender: ``python benchmarks/checkpoints.py``.

(a) Bytes per checkpoint (``Snapshot.nbytes``, an upper bound: what a
    snapshot reaches, code and script definitions left out) for the thesis's
    demo ``samples/dm.s`` and for a program of 1,000 objects, each driven by
    its own script instance (all started by one play, so all run in every
    cycle).
(b) Random seeks over a 2,000-frame program (the 1,000 objects): after one
    play forward, every seek costs at most the cycles from the nearest
    checkpoint at or before its frame (``checkpoint_every - 1``); printed are
    the largest and mean cycles run per seek, the bound, and the time per
    seek.
    Also the time to take one checkpoint and to weigh it (the budget's
    cost, paid once per checkpoint).
(c) Adaptive spacing: the same program under a 16 MiB checkpoint memory
    budget (instead of the default 256 MiB): the spacing doubles until the
    checkpoints fit, and random seeks stay within the new spacing.

Costs are counted in cycles (``Session.cycles_run``); times are wall clock,
printed for information. Needs the ``bpy`` module.
"""

import os
import random
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import bpy  # noqa: E402

from script_addon import bridge  # noqa: E402
from script_addon.runtime.snapshot import deep_size  # noqa: E402
from timing import best  # noqa: E402  (benchmarks/timing.py)
from script_addon.bridge import session as S  # noqa: E402

OBJECTS = 1000
FRAMES = 2000
SEEKS = 200
SMALL_BUDGET = 16 * 2 ** 20
MIB = 2 ** 20


def program(n):
    """n copies of the cube, each driven by its own instance of ``drive``,
    all started by one play (so all of them run in every cycle)."""
    lines = [f'ldobj("{os.path.join(ROOT, "samples", "data", "cube")}");']
    lines += [f'cpyobj("cube", "c{i}");' for i in range(n)]
    lines.append('setobj("cube", "visible", 0);')
    lines.append(f"""
script drive(string name; real k;)
{{
    setobj(name, "pxyz", k * 0.01 + sin(t * 0.05 + k), cos(t * 0.05 + k), k * 0.001);
    setobj(name, "rz", t * 0.02 + k);
}}
script all()
    real i;
{{
    if (t == 0) for (i = 0; i < {n}; i++) start drive(sprintf("c%g", i), i);
}}
play all();
""")
    return "\n".join(lines)


def fresh():
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    scene.frame_start, scene.frame_end = 1, FRAMES
    return scene


def per_checkpoint(sess):
    return sess.checkpoint_bytes / max(1, len(sess.checkpoints))


def objects_session(scene, budget=None):
    text = bpy.data.texts.new("objects.s")
    text.from_string(program(OBJECTS))
    sess = S.run_text(text, scene, checkpoint_memory=budget)
    if sess.error is not None:
        raise SystemExit(sess.error.format())
    return sess


def play_through(sess, frames):
    t0 = time.perf_counter()
    sess.seek(sess.frame0 + frames - 1, sync=False)
    return time.perf_counter() - t0


def random_seeks(sess, frames, count, seed=17):
    rng = random.Random(seed)
    costs, worst_gap, t0 = [], 0, time.perf_counter()
    for _ in range(count):
        frame = sess.frame0 + rng.randrange(frames)
        target = sess.cycles_for(frame)
        every = sess.checkpoint_every
        start = sess.done
        before = sess.cycles_run
        sess.seek(frame, sync=False)
        cost = sess.cycles_run - before
        nearest = max(k for k in sess.checkpoints if k <= target)
        forward = start <= target and (start >= nearest or target - start < every)
        allowed = target - (start if forward else nearest)
        worst_gap = max(worst_gap, cost - allowed)
        costs.append(cost)
    return costs, worst_gap, (time.perf_counter() - t0) / count


def main():
    bridge.register()
    try:
        scene = fresh()
        dm = S.run_file(os.path.join(ROOT, "samples", "dm.s"), scene)
        length = dm.run_ahead(5000)
        print(f"(a) bytes per checkpoint (every {dm.checkpoint_every} cycles):")
        print(f"    samples/dm.s        {per_checkpoint(dm) / 1024:10.1f} KiB   "
              f"({len(dm.checkpoints)} checkpoints over {length} cycles, "
              f"{dm.checkpoint_bytes / MIB:.2f} MiB)")
        dm.reset()

        scene = fresh()
        sess = objects_session(scene)
        first = play_through(sess, FRAMES)
        print(f"    {OBJECTS} objects        {per_checkpoint(sess) / 1024:10.1f} KiB   "
              f"({len(sess.checkpoints)} checkpoints over {FRAMES} cycles, "
              f"{sess.checkpoint_bytes / MIB:.1f} MiB of the {S.CHECKPOINT_MEMORY // MIB} MiB "
              f"budget; first play {first / FRAMES * 1e3:.2f} ms/frame)")

        snap = sess.rt.snapshot()
        took = best(sess.rt.snapshot, 3)
        weigh = best(lambda: deep_size((snap.variables, snap.tops, snap.view, snap.world)), 3)
        print(f"    taking one          {took * 1e3:8.2f} ms, weighing it {weigh * 1e3:.2f} ms "
              f"(once per checkpoint: {weigh / took:.2f}x of taking it)")

        costs, gap, per_seek = random_seeks(sess, FRAMES, SEEKS)
        print(f"(b) {SEEKS} random seeks over {FRAMES} frames, {OBJECTS} objects:")
        print(f"    cycles per seek     max {max(costs)}, mean {sum(costs) / len(costs):.1f}"
              f"   (bound: checkpoint_every - 1 = {sess.checkpoint_every - 1})")
        print(f"    beyond the nearest checkpoint: {gap} cycles   (0: every seek ran only "
              f"from the nearest checkpoint or the state it was in)")
        print(f"    time per seek       {per_seek * 1e3:8.2f} ms")
        sess.reset()

        scene = fresh()
        sess = objects_session(scene, budget=SMALL_BUDGET)
        play_through(sess, FRAMES)
        print(f"(c) the same under a {SMALL_BUDGET // MIB} MiB checkpoint budget:")
        print(f"    spacing             {S.CHECKPOINT_EVERY} -> {sess.checkpoint_every} cycles"
              f"   ({len(sess.checkpoints)} checkpoints, "
              f"{sess.checkpoint_bytes / MIB:.1f} MiB <= {SMALL_BUDGET // MIB} MiB)")
        costs, gap, per_seek = random_seeks(sess, FRAMES, SEEKS)
        print(f"    cycles per seek     max {max(costs)}, mean {sum(costs) / len(costs):.1f}"
              f"   (bound {sess.checkpoint_every - 1}; beyond the nearest checkpoint: {gap})")
        print(f"    time per seek       {per_seek * 1e3:8.2f} ms")
        sess.reset()
    finally:
        bridge.unregister()


if __name__ == "__main__":
    with tempfile.TemporaryDirectory():
        main()
