"""The DEC VT125 ReGIS device: frames of ReGIS text, live or into a ``.rgs`` file.

Each ``flushdisplay`` writes one frame::

    ESC P 0 p  S(E)  P[x,y]V[x,y]V[x,y]P[x,y]V[x,y]...  ESC \\  newline

(without the spaces): enter ReGIS, erase the screen, then for every line a
position ``P[x,y]`` and a vector ``V[x,y]``; a line that starts where the
previous one ended continues with just ``V[x,y]``. Then leave ReGIS. A newline
follows every frame, so a ``.rgs`` file holds one frame per line.

Coordinates are integers of the VT125 address space, 0..767 x 0..479 with y
downward. Address units are taken as square (as on an emulator that shows the
address space pixel for pixel), so the 640 x 480 display keeps its shape: it is
scaled by ``S = 479/480`` and centred horizontally::

    X = floor(OX + S * x + 1/2)      OX = (767 - 640 * S) / 2 = 64.1666...
    Y = floor(479 - S * y + 1/2)      (rounding halves up)

(x = 0..640 -> X = 64..703, y = 0..480 -> Y = 479..0).
"""

from __future__ import annotations

import numpy as np

from .base import DISPLAY_HEIGHT, DISPLAY_WIDTH, Device

VT_WIDTH = 768
VT_HEIGHT = 480
SCALE = (VT_HEIGHT - 1) / DISPLAY_HEIGHT
OFFSET_X = ((VT_WIDTH - 1) - DISPLAY_WIDTH * SCALE) / 2.0

ENTER = "\x1bP0p"
ERASE = "S(E)"
LEAVE = "\x1b\\"


def to_vt125(x, y):
    """Display coordinates -> integer VT125 addresses (arrays)."""
    X = np.floor(OFFSET_X + SCALE * np.asarray(x, dtype=float) + 0.5)
    Y = np.floor((VT_HEIGHT - 1) - SCALE * np.asarray(y, dtype=float) + 0.5)
    X, Y = X.astype(np.int64), Y.astype(np.int64)
    return np.clip(X, 0, VT_WIDTH - 1), np.clip(Y, 0, VT_HEIGHT - 1)


def regis_commands(segs, start=None):
    """ReGIS ``P[..]V[..]`` text for (m, 4) display segments.

    ``start`` is the current position (X, Y) before them, or None. Returns the
    text and the position after it.
    """
    segs = np.asarray(segs, dtype=float).reshape(-1, 4)
    if len(segs) == 0:
        return "", start
    x0, y0 = to_vt125(segs[:, 0], segs[:, 1])
    x1, y1 = to_vt125(segs[:, 2], segs[:, 3])
    cont = np.zeros(len(segs), dtype=bool)
    cont[1:] = (x0[1:] == x1[:-1]) & (y0[1:] == y1[:-1])
    if start is not None:
        cont[0] = (x0[0] == start[0]) and (y0[0] == start[1])
    parts = [f"V[{c},{d}]" if k else f"P[{a},{b}]V[{c},{d}]"
             for a, b, c, d, k in zip(x0.tolist(), y0.tolist(), x1.tolist(),
                                      y1.tolist(), cont.tolist())]
    return "".join(parts), (int(x1[-1]), int(y1[-1]))


class RegisDevice(Device):
    """ReGIS frames written through ``write(text)``; ``finish()`` runs at close."""

    kind = "regis"
    keeps_screen = True

    def __init__(self, write, finish=None, flush=None):
        super().__init__()
        self._write = write
        self._finish_cb = finish
        self._flush_cb = flush
        self._screen = []       # ReGIS text of the lines on the screen
        self._pos = None

    def _erase(self):
        self._screen = []
        self._pos = None

    def _draw(self, segs):
        text, self._pos = regis_commands(segs, self._pos)
        self._screen.append(text)

    def frame_text(self) -> str:
        """The text of the frame the next flush writes."""
        return ENTER + ERASE + "".join(self._screen) + LEAVE + "\n"

    def frame_bytes(self):
        return len(ENTER) + len(ERASE) + sum(map(len, self._screen)) + len(LEAVE) + 1

    def _emit(self):
        self._write(self.frame_text())
        if self._flush_cb is not None:
            self._flush_cb()

    def _finish(self):
        if self._finish_cb is not None:
            self._finish_cb()
