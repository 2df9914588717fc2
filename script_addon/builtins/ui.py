"""Interface building blocks (thesis §3.3): controls and logical input.

The thesis builds interfaces from blocks: a parameter-control area (sliders,
buttons), a menu-selection area, a prompt area, and logical input devices
(valuators, buttons, 2-D/3-D locators, text). Script programs reach them with
six built-ins:

``slider(name, min, max [, default])``   the slider's value, in [min, max]
``button(name)``                         1 in the activation after a press, else 0
``menu(name, "a|b|c")``                  0-based index of the chosen item
``textfield(name, default)``             the field's text
``prompt(fmt, ...)``                     shows a line in the prompt area, returns 0
``locator(name, i)``                     coordinate i (0, 1, 2) of an object or the 3D cursor

Calling a control *declares* it: the runtime keeps every declared control in
``rt.controls`` (name -> :class:`Control`, in declaration order), which is
what Blender's Controls panel draws. A name has one kind for the whole
session.

Where the values come from is up to the host, an object kept as ``rt.ui``.
This module's :class:`TerminalUI` serves the terminal interpreter: defaults,
or the ``--set NAME=VALUE`` values (``rt.options["set"]``). A host replaces
it by setting :data:`HOST` to a factory ``HOST(rt) -> ui or None``; the
Blender bridge does so while the extension is registered (its UI reads the
panel's values and real object positions). This module stays pure.
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass

from ..errors import ScriptRuntimeError
from ..interface.board import Board, Element
from .printf import format_c
from .registry import builtin

GROUP = "ui"
KINDS = ("slider", "button", "menu", "textfield", "locator", "dial", "selection",
         "locator2")
CURSOR = "cursor"          # locator name of the 3D cursor

#: Factory the host installs: ``HOST(rt)`` returns a UI object for ``rt`` or
#: None (then :class:`TerminalUI` is used). Set by the Blender bridge.
HOST = None


@dataclass
class Control:
    """A control declared by the running program."""

    kind: str                 # one of KINDS
    name: str
    min: float = 0.0
    max: float = 1.0
    default: object = 0.0     # float, or str for a textfield
    items: tuple = ()         # menu items

    @property
    def label(self) -> str:
        if self.kind in ("slider", "dial"):
            return f"{self.name} ({self.min:g} to {self.max:g})"
        return self.name


# ---------------------------------------------------------------- helpers
def ui_of(rt):
    """The UI host of ``rt``, created on first use."""
    ui = getattr(rt, "ui", None)
    if ui is None:
        ui = HOST(rt) if HOST is not None else None
        if ui is None:
            ui = TerminalUI(rt)
        rt.ui = ui
    return ui


def controls_of(rt) -> dict:
    """``rt.controls``: name -> :class:`Control`, created on first use."""
    controls = getattr(rt, "controls", None)
    if controls is None:
        controls = rt.controls = {}
    return controls


def declare(rt, control: Control) -> Control:
    """Record ``control`` in ``rt.controls``; a name keeps its first kind."""
    if not control.name:
        raise ScriptRuntimeError(f"{control.kind}: a control needs a name")
    controls = controls_of(rt)
    old = controls.get(control.name)
    if old is not None and old.kind != control.kind:
        raise ScriptRuntimeError(
            f"control '{control.name}' is a {old.kind}, it cannot also be a {control.kind}")
    if old != control:
        controls[control.name] = control
    return controls[control.name]


def split_items(text: str) -> tuple:
    """``"a|b|c"`` -> ``("a", "b", "c")`` (items stripped of spaces)."""
    items = tuple(part.strip() for part in text.split("|"))
    if not text.strip() or any(not item for item in items):
        raise ScriptRuntimeError(f"menu items must be words separated by '|', not {text!r}")
    return items


def clamp(x: float, lo: float, hi: float) -> float:
    """``x`` within [lo, hi]; NaN becomes ``lo`` (a slider never leaves its range)."""
    return hi if x > hi else x if x >= lo else lo


def menu_index(control: Control, value) -> int:
    """A menu choice given as an index or an item name -> a valid index."""
    if isinstance(value, str):
        text = value.strip()
        if text in control.items:
            return control.items.index(text)
        try:
            value = float(text)
        except ValueError:
            raise ScriptRuntimeError(
                f"menu '{control.name}' has no item {text!r} "
                f"(items: {', '.join(control.items)})") from None
    if not math.isfinite(value) or value != int(value) or \
            not 0 <= value < len(control.items):
        raise ScriptRuntimeError(
            f"menu '{control.name}': choice {value:g} is not an item index "
            f"0 to {len(control.items) - 1}")
    return int(value)


def _number(control, text):
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not math.isfinite(value):
        raise ScriptRuntimeError(
            f"--set {control.name}={text}: {control.kind} '{control.name}' "
            "needs a number (a finite one)")
    return value


def parse_point(name, text) -> tuple:
    """``"x,y,z"`` (commas or spaces, missing values 0) -> a 3-tuple."""
    words = text.replace(",", " ").split()
    try:
        values = [float(w) for w in words]
    except ValueError:
        values = None
    if values is None or len(values) > 3 or not all(math.isfinite(v) for v in values):
        raise ScriptRuntimeError(f"--set {name}={text}: a locator takes up to three "
                                 "numbers x,y,z")
    return tuple(values + [0.0] * (3 - len(values)))


# ------------------------------------------------ the screen areas' helpers
def board_at(rt):
    """``(board, cycle)`` for a change now (the host's cycle and token)."""
    ui = ui_of(rt)
    cycle, token = ui.board_cycle()
    ui.board.begin(cycle, token)
    return ui.board, cycle


def show(rt, kind, name, value, lo=0.0, hi=1.0, items=(), inclusive=False):
    """Put element ``name`` on the board with ``value`` at the current cycle."""
    if not name:
        raise ScriptRuntimeError(f"{kind}: an element needs a name")
    board, cycle = board_at(rt)
    try:
        board.declare(Element(kind, name, lo, hi, tuple(items), inclusive))
    except ValueError as e:
        raise ScriptRuntimeError(str(e)) from None
    board.set(name, cycle, value)
    return board, cycle


def inclusive_menu(control) -> bool:
    """Is the selection menu ``control`` inclusive? (It stores max = 1.)"""
    return control.max > 0.0


def selection_value(control, text) -> float:
    """``--set`` text of a selection menu -> its value: an item index
    (exclusive), a bitmask of item indices (inclusive: ``a,b``)."""
    if not inclusive_menu(control):
        return float(menu_index(control, text))
    mask = 0
    for word in text.replace(",", " ").split():
        mask |= 1 << menu_index(control, word)
    return float(mask)


def apply_pick(control, old, index) -> float:
    """A selection after picking item ``index``: an exclusive menu selects
    it, an inclusive one toggles it."""
    if inclusive_menu(control):
        return float(int(old) ^ (1 << int(index)))
    return float(index)


_HINTS = {"pick": None, "press": "press Enter", "value": None, "text": "a line of text",
          "point": "u,v from 0 to 1", "point3": "x,y,z"}


def ask_terminal(ui, control, how):
    """The answer of a wait, read from standard input: one line.

    ``pick``: an item or its index; ``press``: any line; ``value``: a number
    (clamped to the control's range); ``text``: the line; ``point``: ``u,v``;
    ``point3``: ``x,y,z``."""
    rt = ui.rt
    err = getattr(rt, "_err", None) or sys.stderr.write
    stream = getattr(rt, "_stdin", None) or sys.stdin
    hint = _HINTS[how] or ("|".join(control.items) if how == "pick"
                           else f"{control.min:g} to {control.max:g}")
    err(f"{control.name} ({hint})? ")
    pending = getattr(rt, "_pending_input", None)
    if pending:                     # words left over by a read()
        line = " ".join(pending)
        pending.clear()
    else:
        line = stream.readline() if stream is not None else ""
        if not line:
            raise ScriptRuntimeError(f"waiting for {control.kind} '{control.name}': "
                                     "standard input ended")
    line = line.rstrip("\r\n")
    if how == "pick":
        return float(menu_index(control, line.strip()))
    if how == "press":
        return 1.0
    if how == "value":
        try:
            return clamp(float(line), control.min, control.max)
        except ValueError:
            raise ScriptRuntimeError(f"{control.kind} '{control.name}' needs a number, "
                                     f"not {line!r}") from None
    if how == "point":
        u, v, _ = parse_point(control.name, line)
        return (clamp(u, 0.0, 1.0), clamp(v, 0.0, 1.0))
    if how == "point3":
        return parse_point(control.name, line)
    return line


# --------------------------------------------------------- terminal host
class TerminalUI:
    """Controls without a screen: defaults or ``--set NAME=VALUE`` values.

    - slider, menu, textfield: the ``--set`` value, else the default;
    - button: ``--set NAME=1`` (any non-zero number) presses it once: the
      first call of ``button(NAME)`` returns 1, later calls 0;
    - locator: ``--set NAME=x,y,z`` gives the position, else the origin;
    - prompt: the line goes to standard error, once each time it changes.
    """

    keeps_history = False     # cycles run once here (Blender's UI keeps histories)

    def __init__(self, rt):
        self.rt = rt
        self.sets = dict((getattr(rt, "options", None) or {}).get("set") or {})
        self.prompt_text = ""
        self._consumed = set()
        self.waited = {}          # (cycle, name, how) -> answer of a wait
        self.answers = {}         # name -> value a wait answered (overrides --set)
        self.board = Board(history=self.keeps_history)

    def number(self, control: Control) -> float:
        """Current value of a slider (unclamped) or a menu (an index)."""
        if control.name in self.answers:
            return float(self.answers[control.name])
        text = self.sets.get(control.name)
        if text is None:
            return float(control.default)
        if control.kind == "selection":
            return selection_value(control, text)
        if control.kind == "menu":
            return float(menu_index(control, text))
        return _number(control, text)

    def text(self, control: Control) -> str:
        if control.name in self.answers:
            return self.answers[control.name]
        text = self.sets.get(control.name)
        return control.default if text is None else text

    def pressed(self, control: Control) -> bool:
        text = self.sets.get(control.name)
        if text is None or control.name in self._consumed:
            return False
        self._consumed.add(control.name)
        return _number(control, text) != 0.0

    def prompt(self, text: str) -> None:
        if text != self.prompt_text:
            self.prompt_text = text
            err = getattr(self.rt, "_err", None) or sys.stderr.write
            err(text if text.endswith("\n") else text + "\n")

    def locator(self, name: str) -> tuple:
        if name in self.answers:                # a wait_locator's answer
            return self.answers[name]
        text = self.sets.get(name)
        return (0.0, 0.0, 0.0) if text is None else parse_point(name, text)

    # the screen areas (builtins/areas.py) -------------------------------
    def board_cycle(self):
        """``(cycle, token)`` of a change to the board: cycles run once here."""
        return getattr(self.rt, "frames_played", 0), None

    def board_view(self):
        return self.board.view()

    def point2(self, control: Control) -> tuple:
        """A 2-D locator: the last pick, ``--set NAME=u,v``, else the centre."""
        if control.name in self.answers:
            return self.answers[control.name]
        text = self.sets.get(control.name)
        return (0.5, 0.5) if text is None else parse_point(control.name, text)[:2]

    def wait(self, control: Control, how: str):
        """Read the answer of a wait from standard input (see builtins/areas.py)."""
        key = (self.board_cycle()[0], control.name, how)
        if key not in self.waited:
            self.waited[key] = ask_terminal(self, control, how)
        return self.waited[key]


# -------------------------------------------------------------- built-ins
@builtin("slider", "s r r r?", "A slider named NAME from MIN to MAX: its current value "
         "(DEFAULT, or MIN, until it is moved; --set NAME=V in the terminal).", GROUP)
def slider(rt, name, lo, hi, default=None):
    if not all(math.isfinite(v) for v in (lo, hi, lo if default is None else default)):
        raise ScriptRuntimeError(f"slider '{name}': minimum, maximum and default must be "
                                 "finite numbers")
    if lo > hi:
        raise ScriptRuntimeError(f"slider '{name}': minimum {lo:g} is above maximum {hi:g}")
    default = lo if default is None else clamp(default, lo, hi)
    c = declare(rt, Control("slider", name, lo, hi, default))
    value = clamp(float(ui_of(rt).number(c)), lo, hi)
    show(rt, "slider", name, value, lo, hi)
    return value


@builtin("button", "s", "A push button named NAME: 1 in the activation cycle after a "
         "press, else 0 (--set NAME=1 presses it once in the terminal).", GROUP)
def button(rt, name):
    c = declare(rt, Control("button", name, 0.0, 1.0, 0.0))
    value = 1.0 if ui_of(rt).pressed(c) else 0.0
    show(rt, "button", name, value)
    return value


@builtin("menu", "s s", "A menu named NAME with items \"a|b|c\": the 0-based index of "
         "the chosen item (0 until one is chosen; --set NAME=INDEX or NAME=ITEM).", GROUP)
def menu(rt, name, items):
    options = split_items(items)
    c = declare(rt, Control("menu", name, 0.0, float(len(options) - 1), 0.0, options))
    index = ui_of(rt).number(c)
    return float(menu_index(c, index))


@builtin("textfield", "s s", "A text field named NAME: its text (DEFAULT until it is "
         "edited; --set NAME=TEXT).", GROUP, returns="s")
def textfield(rt, name, default):
    c = declare(rt, Control("textfield", name, 0.0, 0.0, default))
    value = ui_of(rt).text(c)
    return value if isinstance(value, str) else str(value)


@builtin("prompt", "s a*", "Show a line in the prompt area (printf format and "
         "arguments, as print); returns 0.", GROUP)
def prompt(rt, fmt, *args):
    text = format_c(fmt, args).rstrip("\n")
    ui_of(rt).prompt(text)
    board, cycle = board_at(rt)
    board.set_prompt(cycle, text)
    return 0.0


@builtin("locator", "s r", "Coordinate I (0 x, 1 y, 2 z) of the world position of the "
         "object NAME, or of the 3D cursor for \"cursor\" (--set NAME=x,y,z).", GROUP)
def locator(rt, name, i):
    if i not in (0.0, 1.0, 2.0):
        raise ScriptRuntimeError(f"locator coordinate must be 0, 1 or 2, not {i:g}")
    if not name:
        raise ScriptRuntimeError("locator: a locator needs an object name or \"cursor\"")
    declare(rt, Control("locator", name, 0.0, 0.0, 0.0))
    return float(ui_of(rt).locator(name)[int(i)])
