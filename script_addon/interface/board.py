"""The screen of a program's interface (thesis §3.3): areas, elements, histories.

The thesis divides the screen into logical areas: a *menu-selection* area
(menus of words, hierarchical through a stack of menus), a *parameter-control*
area (dials, sliders, buttons, 2-D locators), a *prompt* area and a
*data-viewing* area (the logical output formats: labels, symbols, bars,
scales, pie charts, 2-D plots). A :class:`Board` holds what the program put
on that screen. It is pure data; :mod:`.layout` places it on a rectangle.

Inside Blender a frame decides the state (SPEC §6), and cycles are computed
again after a seek. So every change is kept with the cycle that made it
(``-1`` for the top level) and :meth:`Board.view` gives the screen as of a
cycle. A host passes a *token* with each change that names one execution of
one cycle; a change under a new token drops what earlier executions recorded
at that cycle and later (they are being computed again). The terminal passes
no token: its cycles run once, and its board keeps no history
(``Board(history=False)``: only the latest state, so a long run stays cheap).
"""

from __future__ import annotations

import bisect
from dataclasses import dataclass, field

AREAS = ("menu", "control", "prompt", "view")
#: Element kind -> the area it is drawn in.
AREA_OF = {"selection": "menu", "dial": "control", "slider": "control",
           "button": "control", "locator2": "control", "label": "view",
           "symbol": "view", "vbar": "view", "hbar": "view", "scale": "view",
           "pie": "view", "plot": "view"}
SYMBOLS = ("circle", "square", "triangle", "diamond", "cross", "arrow")
PLOT_POINTS = 512          # points a plot keeps (the oldest are dropped)


@dataclass
class Element:
    """One element of the screen: a menu, a dial, a bar, a plot..."""

    kind: str
    name: str
    min: float = 0.0
    max: float = 1.0
    items: tuple = ()           # menu items, pie labels
    inclusive: bool = False     # menus: several items may be selected

    @property
    def area(self) -> str:
        return AREA_OF[self.kind]


@dataclass
class View:
    """The screen at one cycle: what :func:`layout.layout` places."""

    elements: list = field(default_factory=list)   # Element, in declaration order
    values: dict = field(default_factory=dict)     # name -> value (float, str, tuple)
    plots: dict = field(default_factory=dict)      # name -> [(x, y), ...]
    stack: tuple = ()                              # menu names, bottom first
    enabled: dict = field(default_factory=dict)    # area -> bool
    prompt: str = ""

    def value(self, name, default=0.0):
        return self.values.get(name, default)


def _cycle(entry):
    return entry[0]


def _at(history, cycle, default=None):
    """Value of a ``[(cycle, value), ...]`` history (sorted by cycle) at ``cycle``."""
    i = bisect.bisect_right(history, cycle, key=_cycle)
    return history[i - 1][1] if i else default


class Board:
    """Elements and their histories (see the module docstring)."""

    def __init__(self, history=True):
        self.history = history      # False: keep only the latest state (the terminal)
        self.elements = {}          # name -> Element (declaration order)
        self.values = {}            # name -> [(cycle, value)]
        self.plots = {}             # name -> [(cycle, x, y)]
        self.stack = []             # [(cycle, tuple of menu names)]
        self.enabled = {a: [] for a in AREAS}
        self.prompts = []           # [(cycle, text)]
        self._token = None

    # ------------------------------------------------------------ changes
    def begin(self, cycle, token):
        """A change at ``cycle`` under ``token``: a new token drops what was
        recorded at ``cycle`` and after."""
        if token is not None and token != self._token:
            self._token = token
            self.truncate(cycle)

    def truncate(self, cycle):
        """Forget every change recorded at ``cycle`` or later."""
        for hist in list(self.values.values()) + [self.stack, self.prompts] + \
                list(self.enabled.values()):
            hist[:] = [e for e in hist if e[0] < cycle]
        for pts in self.plots.values():
            pts[:] = [e for e in pts if e[0] < cycle]

    def declare(self, element):
        """Add ``element`` (a name keeps its first kind); returns the stored one."""
        old = self.elements.get(element.name)
        if old is None or old != element:
            if old is not None and old.kind != element.kind:
                raise ValueError(f"'{element.name}' is a {old.kind}, it cannot also be "
                                 f"a {element.kind}")
            self.elements[element.name] = element
        return self.elements[element.name]

    def _record(self, history, cycle, value):
        if not self.history:
            history[:] = [(cycle, value)]
        elif history and history[-1][0] == cycle:
            history[-1] = (cycle, value)
        elif not history or history[-1][1] != value:
            history.append((cycle, value))

    def set(self, name, cycle, value):
        self._record(self.values.setdefault(name, []), cycle, value)

    def add_point(self, name, cycle, x, y):
        pts = self.plots.setdefault(name, [])
        pts.append((cycle, x, y))
        if len(pts) > PLOT_POINTS:
            del pts[0]

    def clear_plot(self, name, cycle):
        pts = self.plots.setdefault(name, [])
        if not self.history:
            pts.clear()
        pts.append((cycle, None, None))   # a clear mark: points before it are gone

    def set_stack(self, cycle, names):
        self._record(self.stack, cycle, tuple(names))

    def set_enabled(self, area, cycle, on):
        self._record(self.enabled[area], cycle, bool(on))

    def set_prompt(self, cycle, text):
        self._record(self.prompts, cycle, text)

    # ------------------------------------------------------------ reading
    def stack_at(self, cycle):
        return _at(self.stack, cycle, ())

    def enabled_at(self, area, cycle):
        return _at(self.enabled[area], cycle, True)

    def value_at(self, name, cycle, default=None):
        return _at(self.values.get(name, ()), cycle, default)

    def view(self, cycle=None):
        """The screen as of ``cycle`` (None: the latest state)."""
        big = float("inf") if cycle is None else cycle
        values = {}
        for name, hist in self.values.items():
            v = _at(hist, big)
            if v is not None:
                values[name] = v
        plots = {}
        for name, pts in self.plots.items():
            shown = []
            for c, x, y in pts:
                if c > big:
                    break
                if x is None:
                    shown = []
                else:
                    shown.append((x, y))
            plots[name] = shown
        return View(elements=list(self.elements.values()), values=values, plots=plots,
                    stack=_at(self.stack, big, ()),
                    enabled={a: _at(self.enabled[a], big, True) for a in AREAS},
                    prompt=_at(self.prompts, big, "") or "")

    def __bool__(self):
        return bool(self.elements) or bool(self.prompts)
