"""Display built-ins (group "display"): open, clear, flush and close the display
device, draw lines and object wireframes.

The device (regis, vs100 or none) is chosen when ``initdisplay()`` opens it and
held as ``rt.display``. Drawing, clearing or flushing with no display open is an
error that says to call ``initdisplay()``; ``closedisplay()`` with none open does
nothing. See docs/display.md.

While ``rt.options["mute_display"]`` is true (a bool, or a callable asked at
each call), every display built-in does nothing and cannot fail: Blender
sessions set it while they re-run cycles whose frames were already written
(seeking backward), as they mute ``print`` then.

``flushdisplay`` draws the program's screen areas (builtins/areas.py) over
the frame before sending it, laid out on the 640 x 480 display.
"""

from __future__ import annotations

import math

from ..devices import close_display, open_display
from ..devices.base import DISPLAY_HEIGHT, DISPLAY_WIDTH
from ..errors import ScriptRuntimeError
from ..interface.layout import layout
from ..interface.strokes import layout_lines
from ..memory import SEGMENT_BYTES
from ..view.pipeline import view_of
from ..view.wireframe import wireframe_colored
from .registry import builtin

G = "display"


def _muted(rt) -> bool:
    """Is the display muted (re-run cycles inside Blender)?"""
    mute = (getattr(rt, "options", None) or {}).get("mute_display")
    return bool(mute() if callable(mute) else mute)


def _hold(rt, dev):
    """Tell the memory budget how many lines the display holds now."""
    memory = getattr(rt, "memory", None)
    if memory is not None:
        memory.hold("display", dev.segments * SEGMENT_BYTES, "the lines on the display")


def _device(rt, name):
    dev = getattr(rt, "display", None)
    if dev is None or dev.closed:
        raise ScriptRuntimeError(
            f"{name}: no display is open; call initdisplay() first")
    return dev


@builtin("initdisplay", "", "Open the display chosen by --display or "
         "SCRIPT_DISPLAY (regis, vs100, none; default none); if one is open, "
         "clear it.", G)
def initdisplay(rt):
    if _muted(rt):
        return 0.0
    dev = getattr(rt, "display", None)
    if dev is not None and not dev.closed:
        dev.clear()
    else:
        dev = open_display(rt)
        dev.output_budget = getattr(rt, "output_budget", None)
    _hold(rt, dev)
    return 0.0


@builtin("cleardisplay", "", "Erase the screen.", G)
def cleardisplay(rt):
    if _muted(rt):
        return 0.0
    dev = _device(rt, "cleardisplay")
    dev.clear()
    _hold(rt, dev)
    return 0.0


@builtin("flushdisplay", "", "Send out the screen as one frame.", G)
def flushdisplay(rt):
    if _muted(rt):
        return 0.0
    dev = _device(rt, "flushdisplay")
    _draw_areas(rt, dev)
    dev.flush()
    _hold(rt, dev)
    return 0.0


def _draw_areas(rt, dev):
    """Draw the program's screen areas (menus, dials, bars, plots, the prompt:
    builtins/areas.py) over the frame, as the thesis's terminals showed them:
    in white, unless an area has a colour of its own."""
    ui = getattr(rt, "ui", None)
    board = getattr(ui, "board", None)
    if board:
        view = ui.board_view()
        segs, colors = layout_lines(layout(view, DISPLAY_WIDTH, DISPLAY_HEIGHT))
        dev.lines(segs, colors)


@builtin("closedisplay", "", "Write any frame not yet flushed and close the "
         "display.", G)
def closedisplay(rt):
    if _muted(rt):
        return 0.0
    close_display(rt)
    return 0.0


@builtin("displayline", "r r r r", "Draw a line from (x0,y0) to (x1,y1) in display "
         "coordinates (0..640 x 0..480, origin bottom left).", G)
def displayline(rt, x0, y0, x1, y1):
    if _muted(rt):
        return 0.0
    dev = _device(rt, "displayline")
    if not all(math.isfinite(v) for v in (x0, y0, x1, y1)):
        raise ScriptRuntimeError("displayline: coordinates must be finite numbers")
    dev.line(x0, y0, x1, y1)
    _hold(rt, dev)
    return 0.0


@builtin("displayobj", "s", "Draw the wireframe of an object and everything under "
         "it through the current view (backface culled if setbackface is on).", G)
def displayobj(rt, name):
    if _muted(rt):
        return 0.0
    dev = _device(rt, "displayobj")
    world = getattr(rt, "world", None)
    if world is None:
        raise ScriptRuntimeError(f"displayobj: no object named {name!r}")
    segs, colors = wireframe_colored(view_of(rt), world.geometry(name))
    dev.lines(segs, colors)
    _hold(rt, dev)
    return 0.0
