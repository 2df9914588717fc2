"""Benchmark the viewing pipeline and the display devices.

    python benchmarks/devices.py [--frames N]

1. Frames per second exporting N (default 300) frames of an orbit around a
   scene of a few thousand edges (UV spheres and cubes) through ``displayobj``'s
   pipeline (cull off, clip, viewport) to each device: none, regis (a temporary
   .rgs file), vs100 (a temporary folder of XBM files).
2. The vectorised projection (``Viewing.project``) against a per-vertex Python
   loop doing the same arithmetic; prints the speed-up (target >= 10x).
3. The ReGIS stream of the thesis's demo, ``samples/dm.s`` (its own
   ``displayobj`` frames, as ``--display regis`` writes them): bytes, ``P``
   and ``V`` commands per frame in the compact encoding and in the plain one
   the device used before (the same lines, measured in the same run), and the
   seconds a frame takes on a serial line at 9,600 and 19,200 baud (10 bits a
   character). Target: at most 1,500 bytes per frame on average.

Prints ratios only as information; nothing here asserts a timing.
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)

import numpy as np  # noqa: E402

from timing import best as _best  # noqa: E402  (benchmarks/timing.py)
import script_addon.devices as devices  # noqa: E402
from script_addon.devices import open_device  # noqa: E402
from script_addon.devices.regis import RegisDevice  # noqa: E402
from script_addon.devices.replay import split_stream  # noqa: E402
from script_addon.runtime.interp import Runtime  # noqa: E402
from script_addon.view.pipeline import Viewing  # noqa: E402
from script_addon.view.wireframe import unique_edges, wireframe_segments  # noqa: E402


def uv_sphere(center, radius, nu=48, nv=32):
    u = np.linspace(0, 2 * math.pi, nu, endpoint=False)
    v = np.linspace(-math.pi / 2, math.pi / 2, nv + 1)
    verts = np.array([[math.cos(b) * math.cos(a), math.cos(b) * math.sin(a),
                       math.sin(b)] for b in v for a in u]) * radius + center
    polys = []
    for j in range(nv):
        for i in range(nu):
            a, b = j * nu + i, j * nu + (i + 1) % nu
            polys.append((a, b, b + nu, a + nu))
    return verts, polys, (1.0, 1.0, 1.0)


def cube(center, size):
    v = np.array([[x, y, z] for z in (-1, 1) for y in (-1, 1) for x in (-1, 1)],
                 float) * size + center
    return v, [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2),
               (1, 3, 7, 5)], (1.0, 1.0, 1.0)


def scene():
    parts = [uv_sphere((0, 0, 0), 2.0), uv_sphere((4, 1, 0), 1.0, 24, 16)]
    parts += [cube((x, y, -2.5), 0.4) for x in range(-4, 5, 2) for y in range(-4, 5, 2)]
    return parts


class World:
    def __init__(self, parts):
        self.parts = parts

    def geometry(self, name):
        return iter(self.parts)


def views(n):
    for i in range(n):
        v = Viewing()
        a = 2 * math.pi * i / n
        v.lookat(12 * math.cos(a), 12 * math.sin(a), 5, 0, 0, 0, 0)
        yield v


def export(kind, output, n, parts):
    dev = open_device(kind, output)
    t = time.perf_counter()
    for v in views(n):
        dev.clear()
        dev.lines(wireframe_segments(v, parts))
        dev.flush()
    dev.close()
    return n / (time.perf_counter() - t)


def python_project(view, pts):
    m = view.matrix().tolist()
    l, r, b, t = view.effective_viewport()
    out = []
    for x, y, z in pts.tolist():
        cx = m[0][0] * x + m[0][1] * y + m[0][2] * z + m[0][3]
        cy = m[1][0] * x + m[1][1] * y + m[1][2] * z + m[1][3]
        cw = m[3][0] * x + m[3][1] * y + m[3][2] * z + m[3][3]
        out.append((l + (cx / cw + 1) * 0.5 * (r - l), b + (cy / cw + 1) * 0.5 * (t - b)))
    return out


best = _best


class TwinRegis(RegisDevice):
    """The compact device; every call is repeated on a plain one."""

    def __init__(self, write, mono=False):
        self.plain_out = []
        self.plain = RegisDevice(self.plain_out.append, mono=mono, compact=False)
        super().__init__(write, mono=mono)

    def clear(self):
        self.plain.clear()
        super().clear()

    def lines(self, segs, colors=None):
        self.plain.lines(segs, colors)
        super().lines(segs, colors)

    def flush(self):
        self.plain.flush()
        super().flush()


def demo_streams():
    """The compact and the plain ReGIS streams of samples/dm.s."""
    samples = os.path.join(ROOT, "samples")
    twins, out = [], []
    real = devices.open_device

    def open_twin(kind, output=None, write=None, mono=False):
        twins.append(TwinRegis(write, mono))
        return twins[-1]

    devices.open_device = open_twin
    try:
        rt = Runtime(out=out.append, err=lambda s: None,
                     options={"display": "regis", "no_signals": True})
        rt.load_builtins_file(os.path.join(samples, "script_builtins.py"))
        rt.current_dir = samples
        path = os.path.join(samples, "dm.s")
        with open(path, encoding="utf-8") as fh:
            rt.run_source(fh.read(), path)
        rt.close()
    finally:
        devices.open_device = real
    return "".join(out), "".join(twins[0].plain_out)


def stream_stats(text):
    setup, frames = split_stream(text)
    n = len(frames)
    size = sum(map(len, frames)) / n
    p = sum(f.count("P[") for f in frames) / n          # not the P of ESC P
    v = sum(f.count("V") for f in frames) / n
    return n, size, p, v, len(setup)


def demo_report():
    compact, plain = demo_streams()
    (n, c, cp, cv, setup), (_, p, pp, pv, _) = stream_stats(compact), stream_stats(plain)
    print(f"dm.s ReGIS stream: {n} frames (+ a {setup}-byte setup)")
    for name, size, ps, vs in (("plain", p, pp, pv), ("compact", c, cp, cv)):
        print(f"  {name:8s} {size:7.0f} bytes/frame  {ps:5.1f} P  {vs:5.1f} V   "
              f"{size * 10 / 9600:5.2f} s/frame at 9600 baud, "
              f"{size * 10 / 19200:5.2f} s at 19200")
    print(f"  compact is {100 * (1 - c / p):.0f}% smaller "
          f"(target <= 1500 bytes/frame: {'met' if c <= 1500 else 'NOT met'})")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--frames", type=int, default=300)
    args = ap.parse_args()
    parts = scene()
    edges = sum(len(unique_edges(p)) for _, p, _ in parts)
    print(f"scene: {len(parts)} primitives, {edges} edges; {args.frames} frames")
    with tempfile.TemporaryDirectory() as tmp:
        fps = {"none": export("none", None, args.frames, parts),
               "regis": export("regis", os.path.join(tmp, "bench.rgs"), args.frames,
                               parts)}
        size = os.path.getsize(os.path.join(tmp, "bench.rgs"))
        fps["vs100"] = export("vs100", os.path.join(tmp, "xbm"), args.frames, parts)
        nfiles = len(os.listdir(os.path.join(tmp, "xbm")))
    for k, f in fps.items():
        print(f"  {k:6s} {f:8.1f} frames/s   ({f / fps['none']:.2f} x the pipeline alone)")
    print(f"  regis file: {size / 1e6:.1f} MB; vs100: {nfiles} XBM files")

    pts = np.random.default_rng(0).uniform(-3, 3, (20000, 3))
    v = next(views(7))
    assert np.allclose(np.array(python_project(v, pts)), v.project(pts))
    t_py = best(lambda: python_project(v, pts), 3)
    t_np = best(lambda: v.project(pts))
    print(f"projection of {len(pts)} points: numpy {t_np * 1e3:.2f} ms, "
          f"Python loop {t_py * 1e3:.1f} ms, speed-up {t_py / t_np:.0f}x (target >= 10x)")
    demo_report()


if __name__ == "__main__":
    main()
