"""Layout of a program's screen (a :class:`board.View`) on a rectangle, and hit tests.

:func:`layout` places the four areas of thesis §3.3 on a ``width`` x
``height`` rectangle (origin bottom left, y up: Blender's region pixels and
the display devices' 640 x 480 coordinates alike) and returns a
:class:`Layout`: a display list of primitives (:class:`Prim`) and the
clickable regions (:class:`Hit`). Blender's viewport overlay draws the
primitives with ``gpu``/``blf``; the ReGIS and VS100 devices draw them as
lines (:mod:`.strokes`). :func:`hit_test` turns a click into an input.

The screen::

    +--------------+------------------------------+---------------+
    | menu area    |                              | data viewing  |
    | (hierarchy   |                              | area: labels, |
    |  path, items)|   parameter-control area:    | symbols, bars,|
    |              |   dials, sliders, buttons,   | scales, pies, |
    |              |   2-D locators (bottom row)  | 2-D plots     |
    +--------------+------------------------------+---------------+
    | prompt area                                                 |
    +-------------------------------------------------------------+

A menu item written ``@circle`` (``@`` and a symbol's name) is drawn as
that graphical symbol. Roles name colours: ``fg`` ``dim`` ``bg`` ``accent`` ``inverse`` (text on an
``fg`` fill: a selected menu item) and ``blink`` (a picked item's flash).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from .board import SYMBOLS

M = 8            # margin
ROW = 20         # menu row, label height
TEXT = 12        # text size (pixels)
MENU_W = 150
VIEW_W = 220
PROMPT_H = 24
CELL_W = 110
CELL_H = 100
DIAL_R = 28
DIAL_FROM = math.radians(225.0)     # angle of the minimum
DIAL_SWEEP = math.radians(270.0)    # clockwise to the maximum
BLINK_SECONDS = 0.6
BLINK_PERIOD = 0.15


@dataclass(frozen=True)
class Prim:
    """A drawing primitive: ``rect`` (filled) / ``frame`` / ``backdrop`` (a
    translucent ground, drawn by the overlay only) x0 y0 x1 y1;
    ``lines`` x0 y0 x1 y1 ...; ``poly`` (filled, convex) x y x y ...;
    ``text`` x y (baseline start) with ``text``. ``color``: an RGB triple
    in 0..1 for the line devices, None for white (the terminals drew the
    areas in white; the overlay colours them by ``role``)."""

    kind: str
    role: str
    pts: tuple
    text: str = ""
    color: tuple | None = None


@dataclass(frozen=True)
class Hit:
    """A clickable rectangle of element ``name``."""

    rect: tuple            # x0 y0 x1 y1
    name: str
    kind: str              # pick, dial, slider, press, point
    data: tuple = ()       # pick: (index,); dial/slider: geometry and range


@dataclass
class Layout:
    width: float
    height: float
    prims: list = field(default_factory=list)
    hits: list = field(default_factory=list)
    areas: dict = field(default_factory=dict)   # area -> rect drawn
    hidden: list = field(default_factory=list)  # names that did not fit

    def add(self, kind, role, pts, text="", color=None):
        self.prims.append(Prim(kind, role, tuple(float(p) for p in pts), text,
                               None if color is None else tuple(float(c) for c in color)))

    def texts(self):
        return [p.text for p in self.prims if p.kind == "text"]


def text_width(text, size=TEXT):
    return 0.6 * size * len(text)


def fit(text, width, size=TEXT):
    """``text`` cut to ``width`` pixels (with ``~`` at the cut)."""
    n = int(width // (0.6 * size))
    return text if len(text) <= n else text[:max(0, n - 1)] + "~"


def fraction(value, lo, hi):
    if hi <= lo:
        return 0.0
    return min(1.0, max(0.0, (float(value) - lo) / (hi - lo)))


def fmt(value):
    return f"{value:.4g}" if isinstance(value, float) else str(value)


def blinking(picked_at, now):
    """Is an item picked at time ``picked_at`` (seconds) lit at ``now``?"""
    if picked_at is None or not 0.0 <= now - picked_at < BLINK_SECONDS:
        return False
    return int((now - picked_at) / BLINK_PERIOD) % 2 == 0


def selected_set(element, value):
    """Indices selected in a menu whose value is ``value`` (index or bitmask)."""
    if value is None:
        return set()
    v = int(value)
    if element.inclusive:
        return {i for i in range(len(element.items)) if v >> i & 1}
    return {v} if v >= 0 else set()


# ------------------------------------------------------------------ areas
def _menu_area(lay, view, x0, top, blink):
    menus = [e for e in view.elements if e.kind == "selection"]
    if not menus:
        return None
    by_name = {e.name: e for e in menus}
    stack = [n for n in view.stack if n in by_name]
    shown = [by_name[stack[-1]]] if stack else menus
    y = top
    for name in stack[:-1]:                      # the hierarchy above the current menu
        y -= ROW
        lay.add("text", "dim", (x0 + 4, y + 6), fit(f"{name} >", MENU_W - 8))
    bottom = y
    for menu in shown:
        if y - ROW * (len(menu.items) + 1) < M + PROMPT_H + M:
            lay.hidden.append(menu.name)
            continue
        y -= ROW
        mark = "[+]" if menu.inclusive else "[1]"
        lay.add("text", "accent", (x0 + 4, y + 6), fit(f"{menu.name} {mark}", MENU_W - 8))
        chosen = selected_set(menu, view.value(menu.name, None))
        for i, item in enumerate(menu.items):
            y -= ROW
            rect = (x0, y + 1, x0 + MENU_W, y + ROW - 1)
            role = "fg"
            if (menu.name, i) in blink:
                lay.add("rect", "blink", rect)
                role = "inverse"
            elif i in chosen:
                lay.add("rect", "fg", rect)
                role = "inverse"
            else:
                lay.add("frame", "dim", rect)
            if item.startswith("@") and item[1:] in SYMBOLS:     # an item as a symbol
                _symbol(lay, item[1:], x0 + 8, y + 3, ROW - 6, role)
            else:
                lay.add("text", role, (x0 + 8, y + 6), fit(item, MENU_W - 12))
            lay.hits.append(Hit(rect, menu.name, "pick", (i,)))
        bottom = y
    return (x0, bottom, x0 + MENU_W, top)


def _dial(lay, e, value, x, y):
    cx, cy = x + CELL_W / 2, y + CELL_H / 2 + 8
    n = 32
    ring = []
    for k in range(n):
        a0, a1 = 2 * math.pi * k / n, 2 * math.pi * (k + 1) / n
        ring += [cx + DIAL_R * math.cos(a0), cy + DIAL_R * math.sin(a0),
                 cx + DIAL_R * math.cos(a1), cy + DIAL_R * math.sin(a1)]
    lay.add("lines", "fg", ring)
    for f in (0.0, 1.0):                         # ticks at the ends of the range
        a = DIAL_FROM - DIAL_SWEEP * f
        lay.add("lines", "dim", (cx + DIAL_R * math.cos(a), cy + DIAL_R * math.sin(a),
                                 cx + (DIAL_R + 6) * math.cos(a),
                                 cy + (DIAL_R + 6) * math.sin(a)))
    a = DIAL_FROM - DIAL_SWEEP * fraction(value, e.min, e.max)
    lay.add("lines", "accent", (cx, cy, cx + (DIAL_R - 4) * math.cos(a),
                                cy + (DIAL_R - 4) * math.sin(a)))
    lay.hits.append(Hit((cx - DIAL_R - 6, cy - DIAL_R - 6, cx + DIAL_R + 6, cy + DIAL_R + 6),
                        e.name, "dial", (cx, cy, e.min, e.max)))


def _slider(lay, e, value, x, y):
    x0, x1, ym = x + 10, x + CELL_W - 10, y + CELL_H / 2 + 8
    lay.add("lines", "dim", (x0, ym, x1, ym))
    k = x0 + (x1 - x0) * fraction(value, e.min, e.max)
    lay.add("rect", "accent", (k - 4, ym - 8, k + 4, ym + 8))
    lay.hits.append(Hit((x0 - 4, ym - 12, x1 + 4, ym + 12), e.name, "slider",
                        (x0, x1, e.min, e.max)))


def _button(lay, e, value, x, y):
    rect = (x + 10, y + 30, x + CELL_W - 10, y + CELL_H - 20)
    lay.add("rect" if value else "frame", "fg", rect)
    lay.add("text", "inverse" if value else "fg", (x + 16, y + CELL_H / 2 + 2),
            fit(e.name, CELL_W - 32))
    lay.hits.append(Hit(rect, e.name, "press", ()))


def _pad(lay, e, value, x, y):
    s = 60.0
    x0, y0 = x + (CELL_W - s) / 2, y + 26
    lay.add("frame", "fg", (x0, y0, x0 + s, y0 + s))
    u, v = value if isinstance(value, tuple) else (0.5, 0.5)
    px, py = x0 + s * u, y0 + s * v
    lay.add("lines", "accent", (px - 5, py, px + 5, py, px, py - 5, px, py + 5))
    lay.hits.append(Hit((x0, y0, x0 + s, y0 + s), e.name, "point", (x0, y0, s)))


_CELLS = {"dial": _dial, "slider": _slider, "button": _button, "locator2": _pad}


def _control_area(lay, view, x0, x1, y0, top):
    cells = [e for e in view.elements if e.kind in _CELLS]
    if not cells:
        return None
    per_row = max(1, int((x1 - x0) // CELL_W))
    rows = max(1, int((top - y0) // CELL_H))
    for i, e in enumerate(cells):
        r, c = divmod(i, per_row)
        if r >= rows:
            lay.hidden.append(e.name)
            continue
        x, y = x0 + c * CELL_W, y0 + r * CELL_H
        value = view.value(e.name, None)
        _CELLS[e.kind](lay, e, value if value is not None else e.min, x, y)
        shown = "" if e.kind in ("button", "locator2") else f" {fmt(float(value or 0.0))}"
        if e.kind == "locator2" and isinstance(value, tuple):
            shown = f" {value[0]:.2f},{value[1]:.2f}"
        caption = fit(e.name + shown, CELL_W - 12)
        lay.add("text", "fg", (x + (CELL_W - text_width(caption)) / 2, y + 6), caption)
    n = min(len(cells), per_row * rows)
    used_rows = (n + per_row - 1) // per_row
    return (x0, y0, x0 + min(n, per_row) * CELL_W, y0 + used_rows * CELL_H)


def _symbol(lay, shape, x, y, s, role="accent"):
    cx, cy, h = x + s / 2, y + s / 2, s / 2
    if shape == "circle":
        pts = []
        for k in range(24):
            a0, a1 = 2 * math.pi * k / 24, 2 * math.pi * (k + 1) / 24
            pts += [cx + h * math.cos(a0), cy + h * math.sin(a0),
                    cx + h * math.cos(a1), cy + h * math.sin(a1)]
        lay.add("lines", role, pts)
    elif shape == "square":
        lay.add("frame", role, (x, y, x + s, y + s))
    elif shape == "triangle":
        lay.add("poly", role, (x, y, x + s, y, cx, y + s))
    elif shape == "diamond":
        lay.add("poly", role, (cx, y, x + s, cy, cx, y + s, x, cy))
    elif shape == "cross":
        lay.add("lines", role, (x, y, x + s, y + s, x, y + s, x + s, y))
    else:                                          # arrow, pointing right
        lay.add("lines", role, (x, cy, x + s, cy, x + s, cy, x + s - h, cy + h / 2,
                                    x + s, cy, x + s - h, cy - h / 2))


def _pie(lay, values, x, y, r):
    total = sum(v for v in values if v > 0)
    cx, cy = x + r, y + r
    if total <= 0:
        lay.add("frame", "dim", (x, y, x + 2 * r, y + 2 * r))
        return
    a = math.pi / 2
    for k, v in enumerate(values):
        if v <= 0:
            continue
        sweep = 2 * math.pi * v / total
        n = max(2, int(sweep / 0.2) + 1)
        role = ("accent", "fg", "dim")[k % 3]
        pts = [cx, cy]
        for j in range(n + 1):
            b = a - sweep * j / n
            pts += [cx + r * math.cos(b), cy + r * math.sin(b)]
        lay.add("poly", role, pts)
        a -= sweep


def _plot(lay, points, x, y, w, h):
    lay.add("frame", "dim", (x, y, x + w, y + h))
    if len(points) < 1:
        return
    xs, ys = [p[0] for p in points], [p[1] for p in points]
    lox, hix, loy, hiy = min(xs), max(xs), min(ys), max(ys)
    sx = (w - 8) / (hix - lox) if hix > lox else 0.0
    sy = (h - 8) / (hiy - loy) if hiy > loy else 0.0
    pts = [(x + 4 + (px - lox) * sx, y + 4 + (py - loy) * sy) for px, py in points]
    if len(pts) == 1:
        (px, py), = pts
        lay.add("lines", "accent", (px - 2, py, px + 2, py))
        return
    segs = []
    for (ax, ay), (bx, by) in zip(pts, pts[1:]):
        segs += [ax, ay, bx, by]
    lay.add("lines", "accent", segs)
    lay.add("text", "dim", (x + 2, y + h - 12), f"{hiy:.3g}")
    lay.add("text", "dim", (x + 2, y + 2), f"{loy:.3g}")


_HEIGHTS = {"label": ROW, "symbol": 40, "vbar": 72, "hbar": 28, "scale": 38,
            "pie": 84, "plot": 112}


def _view_area(lay, view, x0, top, bottom):
    outs = [e for e in view.elements if e.area == "view"]
    if not outs:
        return None
    y = top
    w = VIEW_W
    for e in outs:
        h = _HEIGHTS[e.kind]
        if y - h < bottom:
            lay.hidden.append(e.name)
            continue
        y -= h
        value = view.value(e.name, None)
        if e.kind == "label":
            lay.add("text", "fg", (x0, y + 6), fit(f"{e.name}: {value or ''}", w))
        elif e.kind == "symbol":
            _symbol(lay, value or "circle", x0, y + 4, 32)
            lay.add("text", "fg", (x0 + 44, y + 14), fit(e.name, w - 44))
        elif e.kind == "vbar":
            f = fraction(value or 0.0, e.min, e.max)
            lay.add("frame", "fg", (x0, y + 4, x0 + 20, y + h - 4))
            if f > 0:
                lay.add("rect", "accent", (x0 + 2, y + 6, x0 + 18, y + 6 + (h - 12) * f))
            lay.add("text", "fg", (x0 + 28, y + h / 2), fit(f"{e.name} {fmt(value or 0.0)}",
                                                           w - 28))
        elif e.kind == "hbar":
            f = fraction(value or 0.0, e.min, e.max)
            lay.add("frame", "fg", (x0, y + 2, x0 + w, y + 12))
            if f > 0:
                lay.add("rect", "accent", (x0 + 2, y + 4, x0 + 2 + (w - 4) * f, y + 10))
            lay.add("text", "fg", (x0, y + 15), fit(f"{e.name} {fmt(value or 0.0)}", w))
        elif e.kind == "scale":
            ys = y + 14
            segs = [x0, ys, x0 + w, ys]
            for k in range(11):
                tx = x0 + w * k / 10
                segs += [tx, ys, tx, ys + (6 if k % 5 == 0 else 3)]
            lay.add("lines", "fg", segs)
            px = x0 + w * fraction(value or 0.0, e.min, e.max)
            lay.add("poly", "accent", (px, ys, px - 5, ys - 8, px + 5, ys - 8))
            lay.add("text", "fg", (x0, y + 24), fit(f"{e.name} {fmt(value or 0.0)} "
                                                   f"({e.min:g} to {e.max:g})", w))
        elif e.kind == "pie":
            vals = value if isinstance(value, tuple) else ()
            _pie(lay, vals, x0, y + 4, 36)
            lay.add("text", "fg", (x0 + 80, y + h / 2), fit(e.name, w - 80))
        elif e.kind == "plot":
            lay.add("text", "fg", (x0, y + h - 12), fit(e.name, w))
            _plot(lay, view.plots.get(e.name, []), x0, y, w, h - 16)
    return (x0, y, x0 + w, top)


# ------------------------------------------------------------------ main
def layout(view, width, height, blink=frozenset(), inset=(0, 0, 0, 0)):
    """Place ``view`` on a ``width`` x ``height`` rectangle (see the module doc).

    ``blink`` holds ``(menu name, item index)`` pairs lit by a pick's flash.
    ``inset`` (left, bottom, right, top) keeps the screen off the edges (the
    viewport's toolbar, sidebar and header drawn over it)."""
    left_in, bottom_in, right_in, top_in = (max(0.0, float(v)) for v in inset)
    if any((left_in, bottom_in, right_in, top_in)):
        inner = layout(view, max(1.0, width - left_in - right_in),
                       max(1.0, height - bottom_in - top_in), blink)
        return _shifted(inner, left_in, bottom_in, width, height)
    lay = Layout(float(width), float(height))
    on = view.enabled
    top = height - M
    left = M
    if on.get("prompt", True) and view.prompt:
        rect = (M, M, width - M, M + PROMPT_H)
        lay.add("frame", "dim", rect)
        lay.add("text", "fg", (M + 6, M + 7), fit(view.prompt, width - 2 * M - 12))
        lay.areas["prompt"] = rect
    bottom = M + PROMPT_H + M
    if on.get("menu", True):
        rect = _menu_area(lay, view, M, top, blink)
        if rect is not None:
            lay.areas["menu"] = rect
            left = M + MENU_W + M
    right = width - M
    if on.get("view", True):
        rect = _view_area(lay, view, width - M - VIEW_W, top, bottom)
        if rect is not None:
            lay.areas["view"] = rect
            right = width - M - VIEW_W - M
    if on.get("control", True):
        rect = _control_area(lay, view, left, right, bottom, top)
        if rect is not None:
            lay.areas["control"] = rect
    # a translucent backdrop under each area (the overlay; line devices skip it)
    lay.prims[:0] = [Prim("backdrop", "bg", (r[0] - 4, r[1] - 4, r[2] + 4, r[3] + 4))
                     for r in lay.areas.values()]
    return lay


def _shifted(lay, dx, dy, width, height):
    """``lay`` moved by ``(dx, dy)`` onto a ``width`` x ``height`` rectangle."""
    def move(pts):
        return tuple(v + (dx if i % 2 == 0 else dy) for i, v in enumerate(pts))
    out = Layout(float(width), float(height), hidden=list(lay.hidden))
    for p in lay.prims:
        out.prims.append(Prim(p.kind, p.role, move(p.pts), p.text))
    for h in lay.hits:
        data = h.data
        if h.kind in ("dial", "slider", "point"):
            n = {"dial": 2, "slider": 0, "point": 2}[h.kind]
            if h.kind == "slider":              # x0, x1 are both x
                data = (data[0] + dx, data[1] + dx) + data[2:]
            else:
                data = move(data[:n]) + data[n:]
        out.hits.append(Hit(move(h.rect), h.name, h.kind, data))
    out.areas = {k: move(r) for k, r in lay.areas.items()}
    return out


def hit_test(lay, x, y):
    """The input a click at ``(x, y)`` makes: ``(name, kind, value)`` or None.

    ``pick``: the item index; ``dial``/``slider``: the value under the
    pointer; ``press``: 1; ``point``: ``(u, v)`` in [0, 1] x [0, 1]."""
    for h in reversed(lay.hits):
        x0, y0, x1, y1 = h.rect
        if not (x0 <= x <= x1 and y0 <= y <= y1):
            continue
        if h.kind == "pick":
            return h.name, "pick", h.data[0]
        if h.kind == "press":
            return h.name, "press", 1.0
        if h.kind == "point":
            px, py, s = h.data
            return h.name, "point", (min(1.0, max(0.0, (x - px) / s)),
                                     min(1.0, max(0.0, (y - py) / s)))
        if h.kind == "slider":
            a, b, lo, hi = h.data
            f = min(1.0, max(0.0, (x - a) / (b - a)))
            return h.name, "slider", lo + (hi - lo) * f
        if h.kind == "dial":
            cx, cy, lo, hi = h.data
            if x == cx and y == cy:
                return None
            a = math.atan2(y - cy, x - cx)
            f = ((DIAL_FROM - a) % (2 * math.pi)) / DIAL_SWEEP
            if f > 1.0:                          # the gap below the dial: nearest end
                f = 0.0 if f > (1.0 + 2 * math.pi / DIAL_SWEEP) / 2 else 1.0
            return h.name, "dial", lo + (hi - lo) * f
    return None
