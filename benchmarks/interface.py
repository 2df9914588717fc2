"""Benchmark the screen areas (thesis §3.3): layout, line drawing, a program's frames.

    python benchmarks/interface.py

1. The viewport overlay's work per redraw: ``layout`` of a busy screen (a menu
   hierarchy of three menus of 8 items, 6 dials, 12 output elements, a plot of
   512 points) on a 1280 x 720 region, in milliseconds, and against a
   hand-written baseline that only builds as many primitive tuples; also the
   share of a 60 fps frame (16.7 ms) it takes.
2. The same screen as line segments for the ReGIS/VS100 devices
   (``layout_lines``: segments and their colours), per frame.
3. samples/interface.s written to a ReGIS file, with its areas and with the
   area built-ins taken out (the same motion and wireframes): the ratio is
   what drawing the areas costs a program's frames.

Prints figures only as information; nothing here asserts a timing.
"""

from __future__ import annotations

import io
import os
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)

from timing import best as _best  # noqa: E402  (benchmarks/timing.py)
from script_addon.interface.board import Board, Element  # noqa: E402
from script_addon.interface.layout import layout  # noqa: E402
from script_addon.interface.strokes import layout_lines  # noqa: E402
from script_addon.runtime.interp import Runtime  # noqa: E402

N = 200


def busy_view():
    b = Board()
    items = tuple(f"item{i}" for i in range(8))
    for m in ("top", "objects", "parts"):
        b.declare(Element("selection", m, 0, 0, items))
        b.set(m, 0, 2.0)
    b.set_stack(0, ("top", "objects", "parts"))
    for i in range(6):
        b.declare(Element("dial", f"dial{i}", 0, 360))
        b.set(f"dial{i}", 0, 30.0 * i)
    kinds = ("textlabel", "vbar", "hbar", "scale", "pie", "symbol")
    for i in range(12):
        kind = kinds[i % len(kinds)].replace("textlabel", "label")
        b.declare(Element(kind, f"out{i}", 0, 10))
        value = {"label": "text", "pie": (1.0, 2.0, 3.0), "symbol": "circle"}.get(kind, 4.0)
        b.set(f"out{i}", 0, value)
    b.declare(Element("plot", "height", 0, 1))
    for k in range(512):
        b.add_point("height", 0, k, (k % 50) / 5.0)
    b.set_prompt(0, "pick an object, turn the dials")
    return b.view()


def baseline(n):
    out = []
    for i in range(n):
        out.append(("lines", "fg", (float(i), 0.0, float(i) + 1.0, 1.0), ""))
    return out


#: samples/interface.s without its screen areas: the same motion and wireframes.
PLAIN = """
real h = 0;
script ui()
        real z;
{
        setobj("ball", "rz", 0); setobj("ball", "rx", 0);
        z = 3 * fabs(sin(t * PI / 24));
        h = z;
        setobj("ball", "pz", h);
        cleardisplay();
        displayobj("ball"); displayobj("cylinder"); displayobj("arm2");
        flushdisplay();
        if (t == 96) stop;
}
ldobj("data/ball"); ldobj("data/cylinder"); ldobj("data/arm2");
setobj("ball", "px", -4); setobj("arm2", "px", 4);
initdisplay();
lookat(0, -20, 8, 0, 0, 1.5, 0);
play ui();
"""


def program_seconds(src):
    def run():
        with tempfile.TemporaryDirectory() as d:
            rt = Runtime(out=io.StringIO().write, err=io.StringIO().write,
                         options={"display": "regis", "output": os.path.join(d, "x.rgs")})
            rt.current_dir = os.path.join(ROOT, "samples")
            rt.run_source(src, os.path.join(ROOT, "samples", "interface.s"))
            rt.close()
    return _best(run, repeat=3)


def main():
    view = busy_view()
    lay = layout(view, 1280, 720)
    n = len(lay.prims)
    t_layout = _best(lambda: [layout(view, 1280, 720) for _ in range(N)]) / N
    t_base = _best(lambda: [baseline(n) for _ in range(N)]) / N
    print(f"1. layout of a busy screen ({n} primitives, {len(lay.hits)} click regions): "
          f"{t_layout * 1e3:.3f} ms, {t_layout / t_base:.1f}x a loop that only builds "
          f"{n} tuples, {t_layout / (1 / 60):.1%} of a 60 fps frame")
    t_segs = _best(lambda: [layout_lines(lay) for _ in range(N)]) / N
    segs, _ = layout_lines(lay)
    print(f"2. as device lines ({len(segs)} segments): {t_segs * 1e3:.3f} ms per frame")
    src = open(os.path.join(ROOT, "samples", "interface.s"), encoding="utf-8").read()
    t_areas = program_seconds(src)
    t_plain = program_seconds(PLAIN)
    print(f"3. samples/interface.s, 97 ReGIS frames: {t_areas * 1e3:.1f} ms with its areas, "
          f"{t_plain * 1e3:.1f} ms without: {t_areas / t_plain:.2f}x")


if __name__ == "__main__":
    main()
