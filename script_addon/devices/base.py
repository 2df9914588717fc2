"""The display device protocol shared by regis, vs100 and none.

A device holds a *screen*: every line drawn since the last ``clear``. Lines
arrive in display coordinates (0..640 x 0..480, origin bottom left, floats) and
are clipped to the display rectangle on arrival. ``flush`` emits one frame that
shows the whole screen (a ReGIS frame starts with an erase, an XBM file is a
whole picture), so frames are self-contained whatever the program does between
them. ``close`` emits a last frame if something was drawn or erased since the
last flush, then releases the output.

Every line has a colour, an RGB triple in 0..1 (white unless given: ``displayobj``
passes each object's ``color``); a device may use it (regis maps it to a writing
colour) or not (vs100 is one bit per pixel).

Subclasses implement ``_erase()``, ``_draw(segs, colors)`` (the segments added
since the last flush, an (m, 4) float array, already clipped, and their (m, 3)
colours), ``_emit()``, ``_finish()`` and ``frame_bytes()`` (what the next
``_emit`` writes). ``segments`` counts the lines the device holds in memory
(for the memory budget); ``output_budget``, when set, is charged with every
frame before it is written (``--output-limit``).
"""

from __future__ import annotations

import numpy as np

from ..errors import ScriptRuntimeError
from ..view.clip import clip_box

DISPLAY_WIDTH = 640.0
DISPLAY_HEIGHT = 480.0
_LO = (0.0, 0.0)
_HI = (DISPLAY_WIDTH, DISPLAY_HEIGHT)
WHITE = (1.0, 1.0, 1.0)


def line_colors(colors, m) -> np.ndarray:
    """(m, 3) colours from None (white), one RGB triple, or (m, 3) values."""
    if colors is None:
        colors = WHITE
    c = np.asarray(colors, dtype=float)
    if c.ndim == 1:
        c = np.broadcast_to(c.reshape(3), (m, 3))
    return c.reshape(m, 3)


class Device:
    """Base class; see the module docstring."""

    kind = "none"
    keeps_screen = False         # True: the lines stay in memory until a clear

    def __init__(self):
        self.frames = 0          # frames emitted so far
        self.closed = False
        self.segments = 0        # lines held in memory
        self.output_budget = None
        self._pending = []       # clipped (m, 4) arrays not yet drawn
        self._dirty = False      # drawn or erased since the last flush

    def _check(self):
        if self.closed:
            raise ScriptRuntimeError("the display is closed; call initdisplay() first")

    def clear(self):
        """Erase the screen."""
        self._check()
        self._pending = []
        self.segments = 0
        self._erase()
        self._dirty = True

    def line(self, x0, y0, x1, y1, color=None):
        """Draw one line in display coordinates (``color``: RGB, default white)."""
        self.lines(np.array([[x0, y0, x1, y1]], dtype=float), color)

    def lines(self, segs, colors=None):
        """Draw (m, 4) display segments ``x0 y0 x1 y1``; parts off the display are
        cut. ``colors``: None (white), one RGB triple or one per segment (m, 3)."""
        self._check()
        segs = np.asarray(segs, dtype=float).reshape(-1, 4)
        if len(segs) == 0:
            return
        colors = line_colors(colors, len(segs))
        finite = np.all(np.isfinite(segs), axis=1)
        segs, colors = segs[finite], colors[finite]
        keep, a, b = clip_box(segs[:, :2], segs[:, 2:], _LO, _HI)
        if len(a):
            self._pending.append((np.hstack([a, b]), colors[keep]))
            self.segments += len(a)
            self._dirty = True

    def flush(self):
        """Emit one frame showing the whole screen."""
        self._check()
        if self._pending:
            batch = np.concatenate([p[0] for p in self._pending])
            colors = np.concatenate([p[1] for p in self._pending])
            self._pending = []
            self._draw(batch, colors)
        if not self.keeps_screen:
            self.segments = 0
        if self.output_budget is not None:
            self.output_budget.spend(self.frame_bytes())
        self._emit()
        self.frames += 1
        self._dirty = False

    def close(self):
        """Emit what was not flushed yet, then release the output. Idempotent."""
        if self.closed:
            return
        try:
            if self._dirty:
                self.flush()
        finally:
            self.closed = True
            self._finish()

    # hooks --------------------------------------------------------------

    def frame_bytes(self):
        return 0

    def _erase(self):
        pass

    def _draw(self, segs, colors):
        pass

    def _emit(self):
        pass

    def _finish(self):
        pass
