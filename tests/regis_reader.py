"""An independent, small ReGIS reader and rasteriser, for the tests.

It knows nothing of script_addon: it parses a ReGIS stream (the subset a VT125
program uses for lines: ``ESC P ... p`` to enter, ``S(E)`` erase, ``P`` position
and ``V`` vector with absolute ``[x,y]``, relative ``[+dx,-dy]`` or partial
``[,y]`` / ``[x]`` coordinates, several brackets after one command, ``(...)``
options, whitespace), and rasterises the lines of a frame onto the VS100
bitmap by sampling each line densely (not Bresenham), using the coordinate
mappings written down in docs/display.md:

    VT125 -> display:  x = (X - OX) / S,  y = (479 - Y) / S,
                       S = 479/480, OX = (767 - 640 S) / 2
    display -> VS100:  column = floor(1.7 x), row = floor(24 + 1.7 (480 - y))
"""

from __future__ import annotations

import math
import re

import numpy as np

ESC = "\x1b"
S = 479.0 / 480.0
OX = (767.0 - 640.0 * S) / 2.0
VS_W, VS_H = 1088, 864

_ENTER = re.compile(r"\x1bP\d*p")
_COORD = re.compile(r"\[([^\]]*)\]")


class Frame:
    """One ReGIS frame: whether it erased first, and its lines in VT125 units."""

    def __init__(self):
        self.erased = False
        self.lines = []   # (X0, Y0, X1, Y1)
        self.positions = 0
        self.vectors = 0


def _coord(text, cur):
    parts = text.split(",")
    if len(parts) == 1:
        parts.append("")
    out = []
    for s, c in zip(parts[:2], cur):
        s = s.strip()
        if s == "":
            out.append(c)
        elif s[0] in "+-":
            out.append(c + int(s))
        else:
            out.append(int(s))
    return tuple(out)


def read_frames(stream: str) -> list:
    """Parse every frame of a ReGIS text stream."""
    frames = []
    pos = 0
    while True:
        m = _ENTER.search(stream, pos)
        if not m:
            return frames
        end = stream.find(ESC + "\\", m.end())
        if end < 0:
            raise ValueError("unterminated ReGIS frame")
        frames.append(_parse_body(stream[m.end():end]))
        pos = end + 2


def _parse_body(body: str) -> Frame:
    fr = Frame()
    cur = (0, 0)
    i, n = 0, len(body)
    cmd = None
    while i < n:
        ch = body[i]
        if ch.isspace():
            i += 1
        elif ch == "(":
            j = body.index(")", i)
            opts = body[i + 1:j]
            if cmd == "S" and "E" in opts.upper():
                fr.erased = True
                fr.lines = []
            i = j + 1
        elif ch == "[":
            m = _COORD.match(body, i)
            if not m:
                raise ValueError(f"bad coordinate at {i}")
            new = _coord(m.group(1), cur)
            if cmd == "V":
                fr.lines.append((cur[0], cur[1], new[0], new[1]))
                fr.vectors += 1
            elif cmd == "P":
                fr.positions += 1
            else:
                raise ValueError(f"coordinates outside P or V at {i}")
            cur = new
            i = m.end()
        elif ch.isalpha():
            cmd = ch.upper()
            if cmd not in "PVSW":
                raise ValueError(f"unsupported ReGIS command {ch!r}")
            i += 1
        else:
            raise ValueError(f"unexpected {ch!r} at {i}")
    return fr


def vt_to_display(X, Y):
    return (np.asarray(X, float) - OX) / S, (479.0 - np.asarray(Y, float)) / S


def display_to_vs(x, y):
    return 1.7 * np.asarray(x, float), 24.0 + 1.7 * (480.0 - np.asarray(y, float))


def rasterise(lines, shape=(VS_H, VS_W)) -> np.ndarray:
    """Bool raster of VT125 lines on the VS100 bitmap, by dense sampling."""
    img = np.zeros(shape, dtype=bool)
    for X0, Y0, X1, Y1 in lines:
        x0, y0 = display_to_vs(*vt_to_display(X0, Y0))
        x1, y1 = display_to_vs(*vt_to_display(X1, Y1))
        k = max(2, int(math.ceil(4 * max(abs(x1 - x0), abs(y1 - y0)))) + 1)
        t = np.linspace(0.0, 1.0, k)
        cols = np.clip(np.floor(x0 + t * (x1 - x0)).astype(int), 0, shape[1] - 1)
        rows = np.clip(np.floor(y0 + t * (y1 - y0)).astype(int), 0, shape[0] - 1)
        img[rows, cols] = True
    return img


def dilate(img, r=1):
    """Chessboard dilation by ``r`` pixels."""
    out = img.copy()
    h, w = img.shape
    for dy in range(-r, r + 1):
        for dx in range(-r, r + 1):
            ys = slice(max(0, dy), h + min(0, dy))
            yd = slice(max(0, -dy), h + min(0, -dy))
            xs = slice(max(0, dx), w + min(0, dx))
            xd = slice(max(0, -dx), w + min(0, -dx))
            out[yd, xd] |= img[ys, xs]
    return out
