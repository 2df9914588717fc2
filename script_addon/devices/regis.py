"""The DEC VT125 ReGIS device: a stream of ReGIS text, live or into a ``.rgs`` file.

When the display opens (``initdisplay``) the stream starts with its setup::

    ESC P 0 p  S(A[0,0][767,479])S(I0)S(M0(D)1(R)2(Y)3(W))  W(V)W(P1)W(M1)W(I3)  LF  ESC \\

(without the spaces): enter ReGIS, map the whole VT125 address space onto the
screen, background register 0, the colour map (:mod:`.regis_palette`), overlay
writing with solid lines and unit pixel vectors; leave ReGIS. Then each
``flushdisplay`` writes one frame::

    ESC P 0 p  S(E)  W(I n) <lines of colour n>  W(I m) <lines of colour m> ...  LF  ESC \\

erase, then for each writing colour in the order it was first drawn since the
erase, ``W(I n)`` and its lines in the compact encoding of
:mod:`.regis_encode`. The line feed is *inside* ReGIS mode, where the terminal
ignores it: a ``.rgs`` file keeps one frame's commands per line, and nothing
between frames moves the text cursor or scrolls the screen.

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

from ..errors import ScriptRuntimeError
from .base import DISPLAY_HEIGHT, DISPLAY_WIDTH, Device
from .regis_encode import compact_commands, plain_commands
from .regis_palette import SCREEN_SETUP, WRITE_SETUP, writing_colors

VT_WIDTH = 768
VT_HEIGHT = 480
SCALE = (VT_HEIGHT - 1) / DISPLAY_HEIGHT
OFFSET_X = ((VT_WIDTH - 1) - DISPLAY_WIDTH * SCALE) / 2.0

ENTER = "\x1bP0p"
ERASE = "S(E)"
LEAVE = "\n\x1b\\"
SETUP = ENTER + SCREEN_SETUP + WRITE_SETUP + LEAVE


def to_vt125(x, y):
    """Display coordinates -> integer VT125 addresses (arrays)."""
    X = np.floor(OFFSET_X + SCALE * np.asarray(x, dtype=float) + 0.5)
    Y = np.floor((VT_HEIGHT - 1) - SCALE * np.asarray(y, dtype=float) + 0.5)
    X, Y = X.astype(np.int64), Y.astype(np.int64)
    return np.clip(X, 0, VT_WIDTH - 1), np.clip(Y, 0, VT_HEIGHT - 1)


def segments_to_vt125(segs):
    """(m, 4) display segments -> (m, 4) integer VT125 segments ``X0 Y0 X1 Y1``."""
    segs = np.asarray(segs, dtype=float).reshape(-1, 4)
    x0, y0 = to_vt125(segs[:, 0], segs[:, 1])
    x1, y1 = to_vt125(segs[:, 2], segs[:, 3])
    return np.column_stack([x0, y0, x1, y1])


def regis_commands(segs, start=None):
    """Compact ReGIS commands for (m, 4) display segments of one colour.

    ``start`` is the current position (X, Y) before them, or None. Returns the
    text and the position after it."""
    v = segments_to_vt125(segs)
    return compact_commands(v[:, 0], v[:, 1], v[:, 2], v[:, 3], start)


def frame_body(groups, compact=True) -> str:
    """The commands after ``S(E)`` for ``groups``: (writing register, (m, 4)
    integer VT125 segments) in drawing order; ``compact=False``: the plain
    encoding (:func:`.regis_encode.plain_commands`), to compare with."""
    encode = compact_commands if compact else plain_commands
    parts = []
    pos = None
    for index, v in groups:
        text, pos = encode(v[:, 0], v[:, 1], v[:, 2], v[:, 3], pos)
        if text:
            parts.append(f"W(I{index})" + text)
    return "".join(parts)


class RegisDevice(Device):
    """ReGIS written through ``write(text)``: the setup at once, then a frame per
    flush; ``finish()`` runs at close. ``mono``: every line in white;
    ``compact=False``: the plain encoding (for comparisons)."""

    kind = "regis"
    keeps_screen = True

    def __init__(self, write, finish=None, flush=None, mono=False, compact=True):
        super().__init__()
        self._write = write
        self._finish_cb = finish
        self._flush_cb = flush
        self.mono = bool(mono)
        self.compact = bool(compact)
        self._groups = {}       # writing register -> [(m, 4) int arrays], first use order
        self._next = None       # the next frame's text, once frame_bytes made it
        self._setup_bytes = len(SETUP)   # written already, not yet charged
        self._send(SETUP)

    def _send(self, text):
        """Write ``text`` and flush; an OS error (a full disk) is a Script error."""
        try:
            self._write(text)
            if self._flush_cb is not None:
                self._flush_cb()
        except OSError as exc:
            raise ScriptRuntimeError(
                f"regis: cannot write the stream: {exc.strerror}") from None

    def _erase(self):
        self._groups = {}

    def _draw(self, segs, colors=None):
        v = segments_to_vt125(segs)
        index = writing_colors(np.ones((len(v), 3)) if colors is None else colors,
                               self.mono)
        for i in dict.fromkeys(index.tolist()):
            self._groups.setdefault(i, []).append(v[index == i])

    def frame_text(self) -> str:
        """The text of the frame the next flush writes."""
        groups = [(i, np.concatenate(parts)) for i, parts in self._groups.items()]
        return ENTER + ERASE + frame_body(groups, self.compact) + LEAVE

    def frame_bytes(self):
        self._next = self.frame_text()     # kept for the _emit that follows
        return len(self._next) + self._setup_bytes

    def _emit(self):
        self._setup_bytes = 0             # the setup is charged with the first frame
        text, self._next = self._next, None
        self._send(text if text is not None else self.frame_text())

    def _finish(self):
        if self._finish_cb is not None:
            self._finish_cb()
