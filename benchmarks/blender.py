"""Benchmark of Script inside Blender: run ``python benchmarks/blender.py`` from the repo root.

(a) Playing: 1,000 objects, each driven by its own script instance setting
    ``pxyz`` and ``rz`` every frame, against a hand-written Python
    ``frame_change_pre`` handler setting the same properties on the same
    objects (both timed through ``scene.frame_set``, so both include Blender's
    own evaluation of the frame), in CPU time per frame, the replays of the
    two sides alternating. Target: at most 1.15x the handler's time.
    The instances are started by one root script in its first cycle (a
    top-level ``play`` waits for its tree to stop: 1,000 plays in a row would
    drive one object at a time). Then one more play of each side, counted
    apart, prints where a frame's time goes: the scripts' cycles, the
    Mirror's writes (and how many properties it batched into foreach_set),
    the handler's body, and the rest (Blender's).
(b) Baking 200 objects x 500 frames with ``bridge.bake`` against a naive
    loop (``frame_set`` then ``keyframe_insert`` of location and rotation for
    every object at every frame). The scripts' own run (the 500 cycles, which
    both sides run: the bake times its ``seek(sync=False)`` calls) is printed
    apart; target: the rest at least 50x faster than the naive loop's rest.
    The bake's rest is broken down (recording the world per frame, writing
    the F-curves, the final ``frame_set``, and what is left: setting up and
    ending the evaluation, between the phases), the naive one into its
    ``frame_set`` calls (besides the scripts) and its ``keyframe_insert``.
(c) The cost of a backward seek of 10 and of 400 frames (checkpoints every
    20 cycles: a backward seek restores the nearest checkpoint and runs
    forward from it), in time and in cycles run.

Times are the best of a few repeats (time.perf_counter; (a) time.process_time).
Needs the ``bpy`` module (the PyPI package) in the Python that runs it.
"""

import math
import os
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)

import bpy  # noqa: E402

from timing import best as _best  # noqa: E402  (benchmarks/timing.py)
from script_addon import bridge  # noqa: E402
from script_addon.bridge import bake as B  # noqa: E402
from script_addon.bridge import compat  # noqa: E402
from script_addon.bridge import session as S  # noqa: E402

DATA = os.path.join(ROOT, "samples", "data")
PLAY_OBJECTS = 1000
PLAY_FRAMES = 100
BAKE_OBJECTS = 200
BAKE_FRAMES = 500
REPEATS = 3


def best(fn, repeat=REPEATS):
    return _best(fn, repeat)


def program(n):
    """n copies of the cube, each driven by its own instance of ``drive``."""
    lines = [f'ldobj("{os.path.join(DATA, "cube")}");']
    lines += [f'cpyobj("cube", "c{i}");' for i in range(n)]
    lines.append('setobj("cube", "visible", 0);')
    lines.append("""
script drive(string name; real k;)
{
    setobj(name, "pxyz", k * 0.01 + sin(t * 0.05 + k), cos(t * 0.05 + k), k * 0.001);
    setobj(name, "rz", t * 0.02 + k);
}
""")
    # one root that starts them all in its first cycle: a top-level ``play``
    # waits for its tree to stop, so n plays in a row would run one at a time
    lines.append("script all()\n{\n    on (t == 0) {")
    lines += [f'        start drive("c{i}", {i});' for i in range(n)]
    lines.append("    }\n}\nplay all();")
    return "\n".join(lines)


def fresh():
    bpy.ops.wm.read_factory_settings(use_empty=True)
    return bpy.context.scene


def run_program(scene, n, name="bench.s"):
    text = bpy.data.texts.new(name)
    text.from_string(program(n))
    sess = S.run_text(text, scene)
    if sess.error is not None:
        raise SystemExit(sess.error.format())
    return sess


def play(scene, frames):
    """CPU seconds per frame of a play of frames 2..frames+1 (from frame 1):
    the process's CPU time, which other processes' load on a shared machine
    changes much less than the wall clock (Blender's evaluation threads are
    counted too)."""
    scene.frame_set(1)
    t0 = time.process_time()
    for f in range(2, frames + 2):
        scene.frame_set(f)
    return (time.process_time() - t0) / frames


# --------------------------------------------------------------------- (a)
def bench_play():
    """((first play, best replay), (None, best handler play)) per frame. The
    replays of the two sides alternate, so that a change of the machine's
    load hits both: while the handler plays, the session is taken out of
    the sessions the frame change handler seeks (and put back after)."""
    scene = fresh()
    sess = run_program(scene, PLAY_OBJECTS)
    first = play(scene, PLAY_FRAMES)      # the first play also takes the checkpoints
    # the same objects, driven by a hand-written handler
    objects = [o for o in sess.mirror.objects.values() if o.name != "cube"]
    ks = [float(o.name[1:]) for o in objects]
    pairs = list(zip(objects, ks))
    sin, cos = math.sin, math.cos

    def handler(scene, depsgraph=None):
        t = float(scene.frame_current - 1)
        for obj, k in pairs:
            obj.location = (k * 0.01 + sin(t * 0.05 + k), cos(t * 0.05 + k), k * 0.001)
            obj.rotation_euler[2] = t * 0.02 + k

    script, python = [], []
    for _ in range(REPEATS):
        script.append(play(scene, PLAY_FRAMES))
        del S.SESSIONS[sess.key]
        bpy.app.handlers.frame_change_pre.append(handler)
        try:
            python.append(play(scene, PLAY_FRAMES))
        finally:
            bpy.app.handlers.frame_change_pre.remove(handler)
            S.SESSIONS[sess.key] = sess
    parts = play_parts(scene, sess, handler)
    sess.detach()
    return (first, min(script)), (None, min(python)), parts


def play_parts(scene, sess, handler):
    """Where a frame's CPU time goes (one more play of each side, counted
    apart from the timed ones): the scripts' cycles, the Mirror's writes
    (mirror.sync) and the properties it batched into foreach_set, against
    the handler's own body; the rest of a frame is Blender's (its evaluation
    and the frame change)."""
    clock = time.process_time
    spent = {"cycles": 0.0, "writes": 0.0, "handler": 0.0}

    def timed(key, fn):
        def wrapper(*args, **kw):
            t0 = clock()
            try:
                return fn(*args, **kw)
            finally:
                spent[key] += clock() - t0
        return wrapper

    sess._cycles = timed("cycles", sess._cycles)
    sess.mirror.sync = timed("writes", sess.mirror.sync)
    batched = sess.mirror._batch.batched
    try:
        total = play(scene, PLAY_FRAMES)
    finally:
        del sess._cycles, sess.mirror.sync          # the methods again
    batched = (sess.mirror._batch.batched - batched) / (PLAY_FRAMES + 1)
    del S.SESSIONS[sess.key]
    body = timed("handler", handler)
    bpy.app.handlers.frame_change_pre.append(body)
    try:
        h_total = play(scene, PLAY_FRAMES)
    finally:
        bpy.app.handlers.frame_change_pre.remove(body)
        S.SESSIONS[sess.key] = sess
    n = PLAY_FRAMES + 1                                # play() sets frame 1 first
    return {"total": total, "cycles": spent["cycles"] / n, "writes": spent["writes"] / n,
            "batched": batched, "h_total": h_total, "handler": spent["handler"] / n}


# --------------------------------------------------------------------- (b)
def bench_bake():
    scene = fresh()
    scene.frame_start, scene.frame_end = 1, BAKE_FRAMES
    sess = run_program(scene, BAKE_OBJECTS)
    t0 = time.perf_counter()
    result = B.bake_session(sess)
    ours = time.perf_counter() - t0
    keyed = sum(len(p) for p in result.keyed.values())
    curves = sum(len(compat.all_fcurves(o.animation_data.action))
                 for o in result.objects.values()
                 if o.animation_data is not None and o.animation_data.action is not None)

    scene = fresh()
    scene.frame_start, scene.frame_end = 1, BAKE_FRAMES
    sess = run_program(scene, BAKE_OBJECTS, "naive.s")
    objects = list(sess.mirror.objects.values())
    clock = time.perf_counter
    t_set = 0.0
    t0 = clock()
    for f in range(1, BAKE_FRAMES + 1):
        t1 = clock()
        scene.frame_set(f)
        t_set += clock() - t1
        for obj in objects:
            obj.keyframe_insert("location", frame=f)
            obj.keyframe_insert("rotation_euler", frame=f)
    naive = clock() - t0
    return ours, naive, t_set, keyed, curves, result.timings


# --------------------------------------------------------------------- (c)
def bench_seek():
    scene = fresh()
    scene.frame_end = 1000
    sess = run_program(scene, 100, "seek.s")
    scene.frame_set(1)
    for f in range(2, 602):
        scene.frame_set(f)          # play forward once: checkpoints every 20 cycles
    out = {}
    for back in (10, 400):
        start = 599                 # 599 cycles done: 19 past the checkpoint at 580
        costs = []
        cycles = 0
        for _ in range(REPEATS):
            scene.frame_set(start)
            c0 = sess.cycles_run
            t0 = time.perf_counter()
            scene.frame_set(start - back)
            costs.append(time.perf_counter() - t0)
            cycles = sess.cycles_run - c0
        out[back] = (min(costs), cycles)
    forward = best(lambda: (scene.frame_set(100), scene.frame_set(101)))
    return out, forward


def main():
    bridge.register()
    try:
        (first, script), (_, python), parts = bench_play()
        print(f"(a) play, {PLAY_OBJECTS} objects, each driven by its own script instance:")
        print(f"    Script session      {script * 1e3:8.2f} CPU ms/frame   (first play, "
              f"taking checkpoints: {first * 1e3:.2f})")
        print(f"    Python handler      {python * 1e3:8.2f} CPU ms/frame")
        print(f"    ratio               {script / python:8.2f}x   (target <= 1.15x; first "
              f"play {first / python:.2f}x)")
        p = parts
        print(f"    where it goes, ms/frame (one counted play of each): scripts' cycles "
              f"{p['cycles'] * 1e3:.2f}, the Mirror's writes {p['writes'] * 1e3:.2f} "
              f"({p['batched']:.0f} properties by foreach_set), the rest "
              f"{(p['total'] - p['cycles'] - p['writes']) * 1e3:.2f}; the handler's body "
              f"{p['handler'] * 1e3:.2f}, the rest {(p['h_total'] - p['handler']) * 1e3:.2f}")

        ours, naive, t_set, keyed, curves, tm = bench_bake()
        scripts = tm["scripts"]
        rest, naive_rest = ours - scripts, naive - scripts
        print(f"(b) bake, {BAKE_OBJECTS} objects x {BAKE_FRAMES} frames "
              f"({keyed} keyed properties, {curves} F-curves):")
        print(f"    the scripts' own run {scripts:7.3f} s   (the {BAKE_FRAMES} cycles; both "
              f"sides run them)")
        other = rest - tm["record"] - tm["write"] - tm["frame_set"]
        print(f"    bridge.bake, rest   {rest:8.3f} s   (record {tm['record']:.3f}, write "
              f"{tm['write']:.3f} of which {tm['fcurves']} F-curves {tm['keys']:.3f}, "
              f"frame_set {tm['frame_set']:.3f}, other {other:.3f})")
        print(f"    keyframe_insert, rest {naive_rest:6.2f} s   (frame_set {t_set - scripts:.2f} "
              f"besides the scripts, keyframe_insert {naive - t_set:.2f})")
        print(f"    speed-up, rest      {naive_rest / rest:8.1f}x   (target >= 50x)")
        print(f"    speed-up, in all    {naive / ours:8.1f}x   ({ours:.2f} s against "
              f"{naive:.2f} s)")

        seeks, step = bench_seek()
        print(f"(c) backward seek, 100 objects, checkpoints every {S.CHECKPOINT_EVERY} cycles:")
        for back, (cost, cycles) in seeks.items():
            print(f"    {back:3d} frames back      {cost * 1e3:8.2f} ms   ({cycles} cycles run)")
        print(f"    one frame forward   {step / 2 * 1e3:8.2f} ms")
        ratio = seeks[400][0] / seeks[10][0]
        print(f"    400-back / 10-back  {ratio:8.2f}x   (both restore a checkpoint, "
              f"then run forward to the frame)")
    finally:
        bridge.unregister()


if __name__ == "__main__":
    with tempfile.TemporaryDirectory():
        main()
