"""The VT125 colour map of a ReGIS stream and the writing colour of a line.

The VT125 has four colour registers: 0 is the background, 1..3 the writing
colours. A stream sets them once, when the display opens (``initdisplay``):

    0 black (the background)   1 red   2 yellow   3 white

A line's colour (an object's ``color``, white for ``displayline``) is drawn
with the *nearest* writing colour, compared at full brightness: the colour is
divided by its largest component (a VT125 line is drawn at the register's
intensity, so a dark red is red), then the register at the smallest Euclidean
distance in RGB wins, white on a tie. Black (0, 0, 0) and anything not finite
are white. So red and pink lines are red, orange, yellow and green are yellow,
greys, blues and cyan are white. With ``mono``, every line is white
(register 3): one intensity on any terminal.
"""

from __future__ import annotations

import numpy as np

#: (name, ReGIS colour letter, RGB) of registers 0..3.
REGISTERS = (("black", "D", (0.0, 0.0, 0.0)),
             ("red", "R", (1.0, 0.0, 0.0)),
             ("yellow", "Y", (1.0, 1.0, 0.0)),
             ("white", "W", (1.0, 1.0, 1.0)))
WHITE = 3
BACKGROUND = 0

#: The screen command of the stream's start: the whole 768 x 480 address
#: space, background register 0, the colour map.
SCREEN_SETUP = ("S(A[0,0][767,479])S(I0)S(M"
                + "".join(f"{i}({letter})" for i, (_, letter, _) in enumerate(REGISTERS))
                + ")")
#: Write controls of the stream's start: overlay, solid lines, pixel vectors
#: of one address unit, writing colour white.
WRITE_SETUP = f"W(V)W(P1)W(M1)W(I{WHITE})"

_WRITING = np.array([rgb for _, _, rgb in REGISTERS[1:]])


def writing_colors(colors, mono=False) -> np.ndarray:
    """The writing register (1..3) of each RGB colour of ``colors`` (m, 3)."""
    c = np.asarray(colors, dtype=float).reshape(-1, 3)
    if mono or len(c) == 0:
        return np.full(len(c), WHITE, dtype=np.int64)
    top = c.max(axis=1)
    ok = np.isfinite(c).all(axis=1) & (top > 0)
    full = np.where(ok[:, None], c / np.where(ok, top, 1.0)[:, None], 1.0)
    d = ((full[:, None, :] - _WRITING[None, :, :]) ** 2).sum(axis=2)
    # white first among equals: argmin over the registers in the order 3, 2, 1
    best = 2 - np.argmin(d[:, ::-1], axis=1)
    return best + 1
