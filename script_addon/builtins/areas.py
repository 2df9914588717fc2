"""Screen-area built-ins (thesis §3.3): menus, dials, 2-D locators, waits, output formats.

The menu-selection area: ``selection`` declares a menu (exclusive or
inclusive), ``selected`` asks about one item, ``push_selection`` /
``pop_selection`` walk a hierarchy of menus, ``wait_selection`` waits for a
pick. The parameter-control area: ``dial`` (a valuator), ``locator2`` (a 2-D
locator), besides ``slider`` and ``button`` of builtins/ui.py. Waits:
``wait_button``, ``wait_value``, ``wait_text``, ``wait_point``,
``wait_locator`` (the 3-D locator). The data
viewing area: ``textlabel``, ``symbol``, ``vbar``, ``hbar``, ``scale``, ``pie``,
``plot`` / ``clearplot``. ``enable_area`` / ``disable_area`` switch an area on
and off.

Everything a program puts on the screen goes into the host UI's
:class:`~script_addon.interface.board.Board` (``ui.board``), with the cycle
the host names (``ui.board_cycle()``). Inputs come from the host: the
terminal's are ``--set`` values and, for waits, lines of standard input
(:func:`ask_terminal`); Blender's come from the viewport overlay and the
panel (script_addon/bridge/ui_waits.py).
"""

from __future__ import annotations

import math

from ..errors import ScriptRuntimeError
from ..interface.board import AREAS, SYMBOLS
from .printf import format_c
from .registry import builtin
from .ui import (Control, apply_pick, board_at, clamp, declare, inclusive_menu, menu_index,
                 show, split_items, ui_of)

GROUP = "interface"


def _range(kind, name, lo, hi):
    if lo > hi:
        raise ScriptRuntimeError(f"{kind} '{name}': minimum {lo:g} is above maximum {hi:g}")


def _finite(kind, *values):
    if not all(math.isfinite(v) for v in values):
        raise ScriptRuntimeError(f"{kind}: values must be finite numbers")


def _menu_control(rt, name):
    """The declared selection menu ``name`` (its Control)."""
    c = getattr(rt, "controls", {}).get(name)
    if c is None or c.kind != "selection":
        raise ScriptRuntimeError(f"no selection menu named '{name}' (declare it with "
                                 "selection(name, \"a|b|c\") first)")
    return c


_inclusive = inclusive_menu


def _check_area(rt, area, what):
    ui = ui_of(rt)
    cycle = ui.board_cycle()[0]
    if not ui.board.enabled_at(area, cycle):
        raise ScriptRuntimeError(f"{what}: the {area} area is disabled "
                                 f"(enable_area(\"{area}\") enables it)")





# ---------------------------------------------------------- menu selection
@builtin("selection", "s s r?", "A menu NAME of items \"a|b|c\" in the menu area: the "
         "index of the selected item (-1 for none); with INCLUSIVE 1, several items may "
         "be selected and it returns how many are (--set NAME=ITEM or NAME=a,b).", GROUP, reserved=False)
def selection(rt, name, items, inclusive=0.0):
    options = split_items(items)
    if len(options) > 52:
        raise ScriptRuntimeError(f"selection '{name}': at most 52 items")
    incl = inclusive != 0.0
    c = declare(rt, Control("selection", name, 0.0, 1.0 if incl else 0.0,
                            0.0 if incl else -1.0, options))
    value = float(ui_of(rt).number(c))
    if incl:
        value = float(int(value) & ((1 << len(options)) - 1))
    elif not -1 <= value < len(options):
        value = -1.0
    show(rt, "selection", name, value, items=options, inclusive=incl)
    if incl:
        return float(bin(int(value)).count("1"))
    return value


@builtin("selected", "s a", "1 if ITEM (an index or an item's word) is selected in the "
         "menu NAME, else 0.", GROUP, reserved=False)
def selected(rt, name, item):
    c = _menu_control(rt, name)
    index = menu_index(c, item)
    value = int(ui_of(rt).number(c))
    if _inclusive(c):
        return 1.0 if value >> index & 1 else 0.0
    return 1.0 if value == index else 0.0


@builtin("push_selection", "s", "Make the menu NAME the current menu of the menu area, "
         "above the menus before it (a hierarchy); pushing the current menu again does "
         "nothing. Returns the depth.", GROUP, reserved=False)
def push_selection(rt, name):
    _menu_control(rt, name)
    board, cycle = board_at(rt)
    stack = board.stack_at(cycle)
    if not stack or stack[-1] != name:
        stack = stack + (name,)
        board.set_stack(cycle, stack)
    return float(len(stack))


@builtin("pop_selection", "", "Go back to the menu below the current one in the "
         "hierarchy; returns the depth left.", GROUP, reserved=False)
def pop_selection(rt):
    board, cycle = board_at(rt)
    stack = board.stack_at(cycle)
    if not stack:
        raise ScriptRuntimeError("pop_selection: no menu was pushed")
    board.set_stack(cycle, stack[:-1])
    return float(len(stack) - 1)


@builtin("wait_selection", "s", "Wait until the user picks an item of the menu NAME "
         "(a line of standard input in the terminal: the item or its index); returns "
         "the item's index.", GROUP, reserved=False)
def wait_selection(rt, name):
    c = _menu_control(rt, name)
    _check_area(rt, "menu", "wait_selection")
    ui = ui_of(rt)
    index = float(ui.wait(c, "pick"))
    if not getattr(ui, "applies_picks", False):     # the terminal: the pick selects
        ui.answers[name] = apply_pick(c, max(float(ui.number(c)), 0.0), index)
    show(rt, "selection", name, float(ui.number(c)), items=c.items,
         inclusive=_inclusive(c))
    return index


# ---------------------------------------------------------- parameter control
@builtin("dial", "s r r r?", "A dial NAME from MIN to MAX in the parameter-control area: "
         "its value (DEFAULT, or MIN, until it is turned; --set NAME=V).", GROUP, reserved=False)
def dial(rt, name, lo, hi, default=None):
    _range("dial", name, lo, hi)
    default = lo if default is None else clamp(default, lo, hi)
    c = declare(rt, Control("dial", name, lo, hi, default))
    value = clamp(float(ui_of(rt).number(c)), lo, hi)
    show(rt, "dial", name, value, lo, hi)
    return value


@builtin("locator2", "s r", "Coordinate I (0 u, 1 v, each 0 to 1) of the last point "
         "picked in the 2-D locator NAME (the centre until one is; --set NAME=u,v).", GROUP, reserved=False)
def locator2(rt, name, i):
    if i not in (0.0, 1.0):
        raise ScriptRuntimeError(f"locator2 coordinate must be 0 or 1, not {i:g}")
    c = declare(rt, Control("locator2", name, 0.0, 1.0, 0.0))
    point = tuple(float(v) for v in ui_of(rt).point2(c))
    show(rt, "locator2", name, point)
    return point[int(i)]


def _input_control(rt, name, kinds, what):
    c = getattr(rt, "controls", {}).get(name)
    if c is None or c.kind not in kinds:
        raise ScriptRuntimeError(f"{what}: no {' or '.join(kinds)} named '{name}' "
                                 "(declare it first)")
    return c


@builtin("wait_button", "s", "Wait until the button NAME is pressed (a line of standard "
         "input in the terminal); returns 1.", GROUP, reserved=False)
def wait_button(rt, name):
    c = declare(rt, Control("button", name, 0.0, 1.0, 0.0))
    _check_area(rt, "control", "wait_button")
    ui_of(rt).wait(c, "press")
    show(rt, "button", name, 1.0)
    return 1.0


@builtin("wait_value", "s", "Wait until the slider or dial NAME gets a new value (a "
         "number on standard input in the terminal); returns it.", GROUP, reserved=False)
def wait_value(rt, name):
    c = _input_control(rt, name, ("slider", "dial"), "wait_value")
    _check_area(rt, "control", "wait_value")
    ui = ui_of(rt)
    value = clamp(float(ui.wait(c, "value")), c.min, c.max)
    ui.answers[name] = value
    show(rt, c.kind, name, value, c.min, c.max)
    return value


@builtin("wait_text", "s", "Wait until the text field NAME is edited (a line of standard "
         "input in the terminal); returns the text.", GROUP, returns="s", reserved=False)
def wait_text(rt, name):
    c = _input_control(rt, name, ("textfield",), "wait_text")
    ui = ui_of(rt)
    text = str(ui.wait(c, "text"))
    ui.answers[name] = text
    return text


@builtin("wait_point", "s", "Wait until a point is picked in the 2-D locator NAME "
         "(\"u,v\" on standard input in the terminal); returns its u, locator2(NAME, 1) "
         "gives its v.", GROUP, reserved=False)
def wait_point(rt, name):
    c = _input_control(rt, name, ("locator2",), "wait_point")
    _check_area(rt, "control", "wait_point")
    ui = ui_of(rt)
    point = tuple(float(v) for v in ui.wait(c, "point"))
    ui.answers[name] = point
    show(rt, "locator2", name, point)
    return point[0]


@builtin("wait_locator", "s", "Wait until the 3-D locator NAME (an object, or \"cursor\") "
         "moves (\"x,y,z\" on standard input in the terminal); returns its x, "
         "locator(NAME, 1) and locator(NAME, 2) give y and z.", GROUP, reserved=False)
def wait_locator(rt, name):
    if not name:
        raise ScriptRuntimeError("wait_locator: a locator needs an object name or \"cursor\"")
    c = declare(rt, Control("locator", name, 0.0, 0.0, 0.0))
    ui = ui_of(rt)
    ui.locator(name)                     # sampled first: a move is measured from here
    point = tuple(float(v) for v in ui.wait(c, "point3"))
    ui.answers[name] = point
    return point[0]


# ---------------------------------------------------------------- output
@builtin("textlabel", "s s a*", "Show the text label NAME in the data-viewing area (printf "
         "format and arguments, as print); returns 0.", GROUP, reserved=False)
def textlabel(rt, name, fmt, *args):
    show(rt, "label", name, format_c(fmt, args).rstrip("\n"))
    return 0.0


@builtin("symbol", "s s", "Show the graphical symbol SHAPE (circle, square, triangle, "
         "diamond, cross, arrow) named NAME in the data-viewing area; returns 0.", GROUP, reserved=False)
def symbol(rt, name, shape):
    if shape not in SYMBOLS:
        raise ScriptRuntimeError(f"symbol '{name}': no shape {shape!r} "
                                 f"(shapes: {', '.join(SYMBOLS)})")
    show(rt, "symbol", name, shape)
    return 0.0


def _bar(kind):
    def fn(rt, name, value, lo, hi):
        _finite(kind, value, lo, hi)
        _range(kind, name, lo, hi)
        show(rt, kind, name, float(value), lo, hi)
        return float(value)
    fn.__name__ = kind
    return fn


builtin("vbar", "s r r r", "Show VALUE as a vertical bar NAME from MIN to MAX in the "
        "data-viewing area; returns VALUE.", GROUP, reserved=False)(_bar("vbar"))
builtin("hbar", "s r r r", "Show VALUE as a horizontal bar NAME from MIN to MAX; "
        "returns VALUE.", GROUP, reserved=False)(_bar("hbar"))
builtin("scale", "s r r r", "Show VALUE as a pointer on a scale NAME from MIN to MAX "
        "(ten divisions); returns VALUE.", GROUP, reserved=False)(_bar("scale"))


@builtin("pie", "s r+", "Show a pie chart NAME of the VALUES (each slice in proportion; "
         "negative values count as 0); returns their sum.", GROUP, reserved=False)
def pie(rt, name, *values):
    _finite("pie", *values)
    vals = tuple(max(0.0, float(v)) for v in values)
    show(rt, "pie", name, vals)
    return float(sum(vals))


@builtin("plot", "s r r", "Add the point (X, Y) to the 2-D plot NAME in the data-viewing "
         "area (it keeps the last 512 points, scaled to fit); returns Y.", GROUP, reserved=False)
def plot(rt, name, x, y):
    _finite("plot", x, y)
    board, cycle = show(rt, "plot", name, 0.0)
    board.add_point(name, cycle, float(x), float(y))
    return float(y)


@builtin("clearplot", "s", "Remove every point of the 2-D plot NAME; returns 0.", GROUP, reserved=False)
def clearplot(rt, name):
    board, cycle = show(rt, "plot", name, 0.0)
    board.clear_plot(name, cycle)
    return 0.0


def _set_area(rt, name, on, what):
    if name not in AREAS:
        raise ScriptRuntimeError(f"{what}: no area {name!r} (areas: {', '.join(AREAS)})")
    board, cycle = board_at(rt)
    was = board.enabled_at(name, cycle)
    board.set_enabled(name, cycle, on)
    return 1.0 if was else 0.0


@builtin("enable_area", "s", "Enable the screen area NAME (menu, control, prompt or view): "
         "it is shown and takes input again. Returns 1 if it was enabled.", GROUP, reserved=False)
def enable_area(rt, name):
    return _set_area(rt, name, True, "enable_area")


@builtin("disable_area", "s", "Disable the screen area NAME (menu, control, prompt or "
         "view): it is not shown and takes no input. Returns 1 if it was enabled.", GROUP, reserved=False)
def disable_area(rt, name):
    return _set_area(rt, name, False, "disable_area")
